"""The type stub _granmod.pyi describes exactly what the compiled module has, and every public
name carries a docstring."""

import ast
import inspect
import pathlib

import granmod
from granmod import _granmod

STUB = pathlib.Path(granmod.__file__).with_name("_granmod.pyi")
PRIVATE_STUB_HELPERS = {"ArrayLike", "FloatArray", "IntArray", "PathLike", "_ContactFields",
                        "_Moduli"}


def stub_names():
    tree = ast.parse(STUB.read_text())
    top, members = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top.add(node.name)
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            target = node.targets[0] if isinstance(node, ast.Assign) else node.target
            top.add(target.id)
        if isinstance(node, ast.ClassDef):
            names = set()
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    names.add(item.name)
                elif isinstance(item, ast.AnnAssign):
                    names.add(item.target.id)
            members[node.name] = (names, [b.id for b in node.bases if isinstance(b, ast.Name)])
    return top - PRIVATE_STUB_HELPERS, members


def test_stub_matches_the_module():
    top, members = stub_names()
    public = {n for n in dir(_granmod) if not n.startswith("__")} | {"__version__"}
    assert top == public
    for cls, (names, bases) in members.items():
        if cls in PRIVATE_STUB_HELPERS or not hasattr(_granmod, cls):
            continue
        for base in bases:
            names |= members.get(base, (set(), []))[0]
        have = {n for n in vars(getattr(_granmod, cls)) if not n.startswith("_")}
        names = {n for n in names if not n.startswith("_")} - {"preparation"}
        assert names == have, cls


def test_public_names_have_docstrings():
    for name in granmod.__all__:
        obj = getattr(granmod, name)
        if callable(obj):
            assert inspect.getdoc(obj), name
