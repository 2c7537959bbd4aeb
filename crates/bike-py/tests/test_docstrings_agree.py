"""The compiled module's own docstrings (what help() and IPython show) are the type stubs':
for every class, function, method and property of ``bikedyn._bikedyn`` documented in the
stubs, the compiled docstring equals the stub's, whole (the build copies them over), and
``help()`` shows it."""

import ast
import inspect
import pathlib
import pydoc

import bikedyn
from bikedyn import _bikedyn


def cleaned(doc):
    """A docstring as ``inspect.cleandoc`` leaves it."""
    return inspect.cleandoc(doc) if doc else ""


def stub_docs():
    stub = pathlib.Path(bikedyn.__file__).with_name("_bikedyn.pyi")
    tree = ast.parse(stub.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            if ast.get_docstring(node):
                out[node.name] = ast.get_docstring(node)
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and ast.get_docstring(item):
                    out[f"{node.name}.{item.name}"] = ast.get_docstring(item)
        elif isinstance(node, ast.FunctionDef) and ast.get_docstring(node):
            out[node.name] = ast.get_docstring(node)
    return out


def compiled(name):
    obj = _bikedyn
    for part in name.split("."):
        obj = getattr(obj, part)
    return obj


def test_compiled_docstrings_say_what_the_stubs_say():
    docs = stub_docs()
    assert len(docs) > 50
    mismatches = []
    for name, doc in sorted(docs.items()):
        if name.split(".")[-1].startswith("__"):
            continue
        ours = cleaned(compiled(name).__doc__)
        if ours != cleaned(doc):
            mismatches.append(f"{name}:\n  compiled: {ours!r}\n  stub:     {cleaned(doc)!r}")
    assert not mismatches, "\n".join(mismatches)


def test_help_shows_the_stub_text():
    """What a user reads with help(): units, the bounds and an example, not a pointer."""
    text = pydoc.render_doc(bikedyn.Bicycle.circular_families, renderer=pydoc.plaintext)
    assert "max_step" in text and "[0.001, 0.2]" in text and ">>>" in text
    text = pydoc.render_doc(bikedyn.Bicycle.eigenvalues, renderer=pydoc.plaintext)
    assert "1/s" in text
    for name in ("steady_turn", "circular_families", "steer_torque_map", "moore_parameters"):
        doc = getattr(bikedyn.Bicycle, name).__doc__
        assert "stub" not in doc and "Examples" in doc, name
