"""The guides in docs/ are tested: their Python blocks run (each alone, in a namespace of its
own, printing its headline numbers, its asserts checking the numbers the text quotes), and every `bike ...`
line of their shell blocks runs with the built binary and exits 0. Their Rust blocks are
doc tests of the test crate (see `guides` in tests/src/lib.rs). The package's own README
(its page on a package index) runs too."""

import os
import pathlib
import re
import subprocess

import pytest

DOCS = pathlib.Path(__file__).parents[3] / "docs"
GUIDES = ["getting-started", "linear-analysis", "simulation", "steady-turns", "design-studies",
          "nonlinear-stability", "manoeuvres", "measuring"]
REPO = DOCS.parent


def with_repository_data(directory):
    """Guides that read the repository's data files name them from its root
    (``tests/data/...``): the scratch directory they run in links to it."""
    (directory / "tests").symlink_to(REPO / "tests", target_is_directory=True)
BLOCK = re.compile(r"^```(\w+)\n(.*?)^```", re.S | re.M)


def blocks(name, language):
    text = (DOCS / f"{name}.md").read_text()
    return [body for lang, body in BLOCK.findall(text) if lang == language]


def test_every_guide_exists_and_has_code():
    for name in GUIDES:
        assert blocks(name, "python"), name
        assert blocks(name, "sh"), name
    for name in GUIDES[1:]:
        assert blocks(name, "rust"), name


@pytest.mark.parametrize("name", GUIDES)
def test_python_blocks(name, tmp_path, monkeypatch, capsys):
    """Each block alone, as a reader copies it into a fresh session: in its own namespace
    (no names from an earlier block), and it prints its headline numbers."""
    with_repository_data(tmp_path)
    monkeypatch.chdir(tmp_path)
    for i, code in enumerate(blocks(name, "python")):
        where = f"docs/{name}.md[python {i}]"
        exec(compile(code, where, "exec"), {"__name__": f"docs_{name}_{i}"})
        assert capsys.readouterr().out.strip(), f"{where} prints nothing"


@pytest.mark.parametrize("name", GUIDES)
def test_shell_commands(name, tmp_path, bike_bin):
    env = dict(os.environ, PATH=f"{pathlib.Path(bike_bin).parent}{os.pathsep}{os.environ['PATH']}")
    with_repository_data(tmp_path)
    ran = 0
    for code in blocks(name, "sh"):
        for line in code.splitlines():
            command = line.split("#")[0].strip()
            # Build and install lines (cargo, pip, maturin, scripts) are for the reader.
            if not (command.startswith("bike ") or command.startswith("printf ")):
                continue
            out = subprocess.run(command, shell=True, cwd=tmp_path, env=env,
                                 capture_output=True, text=True)
            assert out.returncode == 0, f"{command}: {out.stderr}"
            ran += 1
    assert ran > 0


def test_package_readme_runs(tmp_path, monkeypatch):
    readme = pathlib.Path(__file__).parents[1] / "README.md"
    code = [body for lang, body in BLOCK.findall(readme.read_text()) if lang == "python"]
    assert code
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "bikedyn_readme"}
    for i, body in enumerate(code):
        exec(compile(body, f"crates/bike-py/README.md[python {i}]", "exec"), namespace)
    assert abs(namespace["c"]["weave_speed"] - 4.2923825) < 1e-6
    assert namespace["run"].end_reason == "end_time"


def test_repository_readme_runs(tmp_path, monkeypatch, bike_bin):
    """The front page's examples: its Python block, and its `bike` line printing the weave
    and capsize speeds (its Rust block is a doc test of the test crate)."""
    readme = pathlib.Path(__file__).parents[3] / "README.md"
    text = readme.read_text()
    code = [body for lang, body in BLOCK.findall(text) if lang == "python"]
    assert code
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "repository_readme"}
    for i, body in enumerate(code):
        exec(compile(body, f"README.md[python {i}]", "exec"), namespace)
    env = dict(os.environ, PATH=f"{pathlib.Path(bike_bin).parent}{os.pathsep}{os.environ['PATH']}")
    lines = [line for lang, body in BLOCK.findall(text) if lang == "sh"
             for line in body.splitlines() if line.startswith("bike ")]
    assert lines
    for command in lines:
        out = subprocess.run(command, shell=True, cwd=tmp_path, env=env, capture_output=True, text=True)
        assert out.returncode == 0, f"{command}: {out.stderr}"
        weave, capsize = (float(x) for x in out.stdout.split())
        assert abs(weave - 4.292382536341) < 1e-9 and abs(capsize - 6.024262015388) < 1e-9
