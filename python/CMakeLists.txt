# The Python package `quadtune`: pybind11 over the library (no subprocess calls).
# Built into <build>/python/quadtune (importable with PYTHONPATH=<build>/python) and installed to
# <prefix>/lib/python3/dist-packages/quadtune.
# The Debian interpreter, whose numpy, pytest and pybind11 scripts/install-deps installs (a
# pyenv or venv python3 earlier on PATH has none of them); -DPython_EXECUTABLE=... overrides.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_quadtune MODULE NO_EXTRAS quadtune_module.cpp)
target_link_libraries(_quadtune PRIVATE quadtune-tool-support)
set(QUADTUNE_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR}/quadtune)
set_target_properties(_quadtune PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${QUADTUNE_PYTHON_DIR})
configure_file(quadtune/__init__.py ${QUADTUNE_PYTHON_DIR}/__init__.py COPYONLY)
install(TARGETS _quadtune LIBRARY DESTINATION lib/python3/dist-packages/quadtune)
install(FILES quadtune/__init__.py DESTINATION lib/python3/dist-packages/quadtune)

if(QUADTUNE_BUILD_TESTS)
  # pytest (Debian python3-pytest): Python against the CLI, margins() on textbook loops, bad
  # input, interrupts, and the README's Python example.
  add_test(NAME python-pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python-pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};QUADTUNE_BIN=${CMAKE_BINARY_DIR}/tools;QUADTUNE_README=${PROJECT_SOURCE_DIR}/README.md;MPLBACKEND=Agg")
endif()
