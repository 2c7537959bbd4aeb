"""The Python examples (examples/python, and examples/dask_sweep.py) run to completion; their
own asserts check their numbers."""

import pathlib
import subprocess
import sys

import pytest

_DIR = pathlib.Path(__file__).parents[3] / "examples"
EXAMPLES = sorted(_DIR.glob("python/*.py")) + sorted(_DIR.glob("*.py"))


def test_there_are_examples():
    assert len(EXAMPLES) >= 3 and any(p.name == "dask_sweep.py" for p in EXAMPLES)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_example_runs(path):
    out = subprocess.run([sys.executable, str(path)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip()
