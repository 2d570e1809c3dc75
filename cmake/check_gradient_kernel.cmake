# ctest -P script for a gradient kernel object (lib/CMakeLists.txt):
# 1. its only global symbols are its entries ENTRIES (comma-separated): everything else compiled
#    for the wider instruction set is local, so the linker cannot pick it for the portable code's
#    calls;
# 2. its static initialisers (the .text.startup section, run by the loader on any processor,
#    before gradient_kernels.cpp checks the processor) hold no instruction of the wider sets:
#    nothing VEX- or EVEX-encoded (every AVX mnemonic starts with v), no 256- or 512-bit
#    register, no BMI, LZCNT or MOVBE.
#   cmake -DNM=... -DOBJDUMP=... -DOBJECT=... -DENTRIES=a,b -P check_gradient_kernel.cmake
if(NOT EXISTS ${OBJECT})
  message(FATAL_ERROR "${OBJECT}: no such file")
endif()
execute_process(COMMAND ${NM} -g --defined-only ${OBJECT} RESULT_VARIABLE rc
                OUTPUT_VARIABLE globals ERROR_VARIABLE err)
string(STRIP "${globals}" globals)
string(REPLACE "," ";" entries "${ENTRIES}")
list(SORT entries)
string(REGEX REPLACE "[0-9a-f]+ T ([A-Za-z0-9_]+)" "\\1" defined "${globals}")
string(REPLACE "\n" ";" defined "${defined}")
list(SORT defined)
if(NOT rc EQUAL 0 OR NOT globals MATCHES "^([0-9a-f]+ T [A-Za-z0-9_]+\n?)+$"
   OR NOT defined STREQUAL entries)
  message(FATAL_ERROR "${OBJECT}: global symbols other than ${ENTRIES}:\n${globals}${err}")
endif()
execute_process(COMMAND ${OBJDUMP} -d --no-show-raw-insn -j .text.startup ${OBJECT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE code ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  if(err MATCHES "not found")
    message(STATUS "${OBJECT}: no static initialisers")
    return()
  endif()
  message(FATAL_ERROR "${OBJDUMP} failed on ${OBJECT}: ${err}")
endif()
string(REGEX MATCH "\t(v[a-z]|andn|bextr|blsi|blsmsk|blsr|bzhi|mulx|pdep|pext|rorx|sarx|shlx|shrx|lzcnt|tzcnt|movbe)[^\n]*|%[yz]mm[0-9]+|%k[1-7]" bad "${code}")
if(bad)
  message(FATAL_ERROR "${OBJECT}: a static initialiser uses '${bad}'")
endif()
string(REGEX MATCHALL "<_GLOBAL__sub_I[^>]*>:" inits "${code}")
list(LENGTH inits n)
message(STATUS "${OBJECT}: ${n} static initialisers, none with a wider instruction")
