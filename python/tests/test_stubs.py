"""The type stubs name every public function with the module's own keyword defaults."""

import ast
import re
from pathlib import Path

import rectatlas
import rectatlas._rectatlas as compiled

STUB = Path(rectatlas.__file__).parent / "_rectatlas.pyi"


def stub_defaults(name: str) -> dict:
    tree = ast.parse(STUB.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef) and node.name == name:
            args = node.args
            return {a.arg: ast.literal_eval(d) for a, d in zip(args.kwonlyargs, args.kw_defaults)
                    if d is not None and not isinstance(d, ast.Call)}
    raise AssertionError(f"{name} is not in {STUB}")


def runtime_defaults(function) -> dict:
    signature = function.__doc__.splitlines()[0]
    found = {}
    for name, value in re.findall(r"(\w+): \w+ = ([^,)]+)", signature):
        found[name] = ast.literal_eval(value)
    return found


def test_stub_defaults_are_the_modules():
    assert STUB.is_file()
    for name in ("make_atlas", "parametrize", "read_mesh"):
        stub, runtime = stub_defaults(name), runtime_defaults(getattr(compiled, name))
        assert runtime, name
        assert stub == runtime, name


def test_everything_exported_is_stubbed():
    text = STUB.read_text()
    for name in rectatlas.__all__:
        if name != "__version__":
            assert re.search(rf"^(class|def) {name}\b", text, re.M), name
