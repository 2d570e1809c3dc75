# The README's Python example runs as written: the first ```python block of the
# "## Python" section, executed in a scratch directory with matplotlib's Agg backend.
import os
import pathlib
import re

import pytest


def test_readme_python_example_runs(tmp_path, monkeypatch):
    readme = os.environ.get("QUADTUNE_README")
    if not readme:
        pytest.skip("QUADTUNE_README is not set")
    text = pathlib.Path(readme).read_text()
    section = text[text.index("## Python"):]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    exec(compile(code, "README.md", "exec"), {})
    assert (tmp_path / "helix.png").stat().st_size > 10_000
