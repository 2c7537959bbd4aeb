"""Run the examples in the package docstrings and in the type stubs."""

import ast
import doctest
import pathlib

import bikedyn


def test_package_docstrings():
    failures, tried = doctest.testmod(bikedyn, verbose=False)
    assert tried > 0 and failures == 0


def test_stub_docstring_examples():
    stub = pathlib.Path(bikedyn.__file__).with_name("_bikedyn.pyi")
    tree = ast.parse(stub.read_text())
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    examples = 0
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef)):
            doc = ast.get_docstring(node)
            if doc and ">>>" in doc:
                name = getattr(node, "name", stub.name)
                test = parser.get_doctest(doc, {}, name, str(stub), node.lineno)
                examples += len(test.examples)
                runner.run(test)
    assert examples > 0, "the stubs carry examples"
    assert runner.failures == 0


def test_geometry_module_docstrings():
    failures, tried = doctest.testmod(bikedyn.geometry, verbose=False)
    assert tried > 0 and failures == 0
