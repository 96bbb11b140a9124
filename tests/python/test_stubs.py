"""The generated type stubs exist, parse, and name every public class and function with its docs."""
import ast
import os
import pathlib

import pytest

import mcnn

pytestmark = pytest.mark.skipif(os.environ.get("MCNN_SANITIZED") == "1",
                                reason="sanitizer build: no stubs, examples too slow under instrumentation")

MODULES = ("learning", "cerebellum", "control", "plants", "experiments")


@pytest.mark.parametrize("name", MODULES)
def test_stub_covers_the_module(name):
    stub = pathlib.Path(mcnn.__file__).parent / f"{name}.pyi"
    tree = ast.parse(stub.read_text())
    defined = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    module = getattr(mcnn, name)
    assert set(module.__all__) <= defined
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            assert ast.get_docstring(node), node.name


def test_stub_has_signatures_and_field_docs():
    text = (pathlib.Path(mcnn.__file__).parent / "learning.pyi").read_text()
    assert "def update(self, x: Any, y: Any) -> None:" in text
    assert "def w_gen(self) -> float:" in text and "becomes the centre of a new field" in text
