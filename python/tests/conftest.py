# The pytest suite of the Python package. ctest runs it with PYTHONPATH at the build
# tree's python/ and QUADTUNE_BIN at the tools, so Python results can be compared with the CLI's.
import os
import pathlib
import subprocess

import pytest


@pytest.fixture(scope="session")
def bin_dir():
    d = os.environ.get("QUADTUNE_BIN")
    if not d:
        pytest.skip("QUADTUNE_BIN (the build's tools directory) is not set")
    return pathlib.Path(d)


@pytest.fixture
def cli(bin_dir, tmp_path):
    """Runs a quadtune tool with arguments in tmp_path; returns the CompletedProcess."""

    def run(tool, *args):
        sub = "benchmarks" if tool == "quadtune-bench" else "tools"
        exe = bin_dir.parent / sub / tool if sub == "benchmarks" else bin_dir / tool
        return subprocess.run([str(exe), *map(str, args)], cwd=tmp_path, capture_output=True,
                              text=True, timeout=600)

    return run
