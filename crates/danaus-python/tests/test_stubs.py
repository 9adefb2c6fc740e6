"""The type stubs describe the native module: every class, method and function they name
exists, and every public name of the module has a stub; everything public is documented."""

import ast
import pathlib

import danaus
from danaus import _danaus

STUB = pathlib.Path(danaus.__file__).with_name("_danaus.pyi")


def stub_names():
    tree = ast.parse(STUB.read_text())
    top = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            methods = [n.name for n in node.body if isinstance(n, ast.FunctionDef)]
            fields = [n.target.id for n in node.body if isinstance(n, ast.AnnAssign)]
            top[node.name] = methods + fields
        elif isinstance(node, ast.FunctionDef):
            top[node.name] = []
    return top


def test_stubs_match_the_module():
    names = stub_names()
    for name, members in names.items():
        obj = getattr(_danaus, name)
        for m in members:
            assert hasattr(obj, m), f"{name}.{m}"
    public = {n for n in dir(_danaus) if not n.startswith("_")}
    assert public <= set(names), public - set(names)


def test_everything_public_is_documented():
    for name in dir(_danaus):
        if name.startswith("_"):
            continue
        obj = getattr(_danaus, name)
        assert obj.__doc__ and obj.__doc__.strip(), name
        for m, member in vars(obj).items() if isinstance(obj, type) else []:
            if not m.startswith("_") and callable(getattr(member, "__get__", None)):
                assert getattr(obj, m).__doc__, f"{name}.{m}"
    for f in (danaus.sweep, danaus.mocap.process, danaus.aero.QuasiSteady.wing_load):
        assert "Raises" in f.__doc__, f
