"""docs/PYTHON.md's examples and python/examples/ run as written."""

import re
import runpy

import pytest


def blocks(text):
    """The ```python blocks, except those after a `<!-- not run` comment."""
    out = []
    for m in re.finditer(r"(<!-- not run[^>]*-->\s*)?```python\n(.*?)```", text, re.S):
        if not m.group(1):
            out.append(m.group(2))
    return out


def test_python_md_examples_run(root, monkeypatch, tmp_path):
    pytest.importorskip("gymnasium")
    pytest.importorskip("pandas")
    monkeypatch.chdir(root)
    code = blocks((root / "docs" / "PYTHON.md").read_text())
    assert len(code) >= 6
    namespace = {}
    for block in code:
        # Recordings the examples write go to a scratch folder, not the clone's out/.
        block = block.replace('"out/', f'"{tmp_path}/')
        exec(compile(block, "docs/PYTHON.md", "exec"), namespace)


def test_rollout_example(root, capsys):
    pytest.importorskip("gymnasium")
    runpy.run_path(str(root / "python" / "examples" / "rollout.py"), run_name="__main__")
    out = capsys.readouterr().out
    assert "feedback policy" in out and "scene PID" in out
