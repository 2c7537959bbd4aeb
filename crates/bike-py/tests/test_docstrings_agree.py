"""The compiled module's own docstrings (what help() and IPython show) say what the type
stubs say: for every class, function, method and property of ``bikedyn._bikedyn`` documented
in the stubs, the first paragraph of the compiled docstring equals the stub's."""

import ast
import inspect
import pathlib

import bikedyn
from bikedyn import _bikedyn


def summary(doc):
    """The first paragraph of a docstring, whitespace normalized."""
    if not doc:
        return ""
    first = inspect.cleandoc(doc).split("\n\n")[0]
    return " ".join(first.split())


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
        ours = summary(compiled(name).__doc__)
        if ours != summary(doc):
            mismatches.append(f"{name}:\n  compiled: {ours!r}\n  stub:     {summary(doc)!r}")
    assert not mismatches, "\n".join(mismatches)
