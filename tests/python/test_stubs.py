"""``_core.pyi`` against the compiled module: the same public names, the same methods and properties
per class, the same parameters (names, order, defaults). The stub is parsed with ``ast``, the module
is read with ``inspect`` (PyO3 gives every function and method a text signature)."""

from __future__ import annotations

import ast
import inspect
import os
import subprocess
import sys
from pathlib import Path

import pytest

import colregs_gym
from colregs_gym import _core

STUB = Path(__file__).resolve().parents[2] / "python" / "colregs_gym" / "_core.pyi"


@pytest.fixture(scope="module")
def stub() -> ast.Module:
    return ast.parse(STUB.read_text(encoding="utf-8"))


def stub_names(tree: ast.Module) -> dict[str, ast.AST]:
    out: dict[str, ast.AST] = {}
    for node in tree.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            out[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out[node.target.id] = node
        elif isinstance(node, ast.Assign):
            out.update({t.id: node for t in node.targets if isinstance(t, ast.Name)})
    return out


def module_names() -> set[str]:
    return {n for n in dir(_core) if not n.startswith("_")} | {"__version__"}


def stub_all(tree: ast.Module) -> list[str]:
    (node,) = [n for n in tree.body if isinstance(n, ast.Assign) and n.targets[0].id == "__all__"]
    return ast.literal_eval(node.value)


def decorators(fn: ast.FunctionDef) -> set[str]:
    return {d.id for d in fn.decorator_list if isinstance(d, ast.Name)}


def stub_params(fn: ast.FunctionDef) -> list[tuple[str, object]]:
    """``(name, default)`` of a stub function's parameters (``NO`` for none), without self/cls."""
    args = fn.args
    positional = args.posonlyargs + args.args
    defaults = [NO] * (len(positional) - len(args.defaults)) + [_literal(d) for d in args.defaults]
    params = list(zip([a.arg for a in positional], defaults, strict=True))
    params += [(a.arg, NO if d is None else _literal(d)) for a, d in zip(args.kwonlyargs, args.kw_defaults, strict=True)]
    if params and params[0][0] in ("self", "cls") and "staticmethod" not in decorators(fn):
        params = params[1:]
    return params


def compiled_params(obj) -> list[tuple[str, object]]:
    sig = inspect.signature(obj)
    out = []
    for p in sig.parameters.values():
        if p.name in ("self", "cls") and p.kind is p.POSITIONAL_ONLY:
            continue
        out.append((p.name, NO if p.default is p.empty else p.default))
    return out


class _No:
    def __repr__(self):
        return "<no default>"


NO = _No()


def _literal(node: ast.AST) -> object:
    try:
        return ast.literal_eval(node)
    except ValueError:
        return Ellipsis


def same_params(stub_p, compiled_p) -> bool:
    if [n for n, _ in stub_p] != [n for n, _ in compiled_p]:
        return False
    for (_, s), (_, c) in zip(stub_p, compiled_p, strict=True):
        if (s is NO) != (c is NO):
            return False
        # PyO3 shows a default it cannot print as `...`; the stub then holds the real value.
        if c is not NO and c is not Ellipsis and s != c:
            return False
    return True


def test_every_public_name_of_the_module_is_in_the_stub_and_vice_versa(stub):
    assert set(_core.__all__) == module_names()
    assert sorted(stub_all(stub)) == sorted(_core.__all__)
    names = set(stub_names(stub)) - {"__all__"}
    assert sorted(module_names() - names) == [], "in _core but not in _core.pyi"
    assert sorted(names - module_names()) == [], "in _core.pyi but not in _core"


def test_every_class_has_the_same_bases_methods_and_properties(stub):
    for name, node in stub_names(stub).items():
        if name == "__all__":
            continue
        obj = getattr(_core, name)
        if not isinstance(node, ast.ClassDef):
            assert not inspect.isclass(obj), name
            continue
        assert inspect.isclass(obj), name
        bases = [b.__name__ for b in obj.__bases__ if b is not object]
        assert [b.id for b in node.bases if isinstance(b, ast.Name)] == bases, name
        members = {k: v for k, v in vars(obj).items() if not k.startswith("_")}
        if obj.__text_signature__ is not None:  # a constructor (`#[new]`)
            members["__new__"] = obj
        defs = {f.name: f for f in node.body if isinstance(f, ast.FunctionDef)}
        assert sorted(set(members) - set(defs)) == [], f"{name}: missing from the stub"
        assert sorted(set(defs) - set(members)) == [], f"{name}: not in the compiled class"
        for m, fn in defs.items():
            raw = members[m]
            kind = type(raw).__name__
            assert ("property" in decorators(fn)) == (kind == "getset_descriptor"), f"{name}.{m}"
            assert ("staticmethod" in decorators(fn)) == isinstance(raw, staticmethod), f"{name}.{m}"


def test_every_signature_matches(stub):
    checked = 0
    for name, node in stub_names(stub).items():
        if name == "__all__":
            continue
        obj = getattr(_core, name)
        if isinstance(node, ast.FunctionDef):
            assert same_params(stub_params(node), compiled_params(obj)), (name, stub_params(node), compiled_params(obj))
            checked += 1
        elif isinstance(node, ast.ClassDef):
            for fn in (f for f in node.body if isinstance(f, ast.FunctionDef)):
                if "property" in decorators(fn):
                    continue
                target = obj if fn.name == "__new__" else getattr(obj, fn.name)
                got = compiled_params(target)
                assert same_params(stub_params(fn), got), (f"{name}.{fn.name}", stub_params(fn), got)
                checked += 1
    assert checked > 40


def test_the_stub_ships_with_the_package():
    pkg = Path(colregs_gym.__file__).parent
    assert (pkg / "py.typed").exists()
    installed = pkg / "_core.pyi"
    assert installed.exists(), "reinstall the package: the wheel carries _core.pyi"
    assert installed.read_text(encoding="utf-8") == STUB.read_text(encoding="utf-8")


@pytest.mark.slow
def test_mypy_stubtest_agrees(tmp_path):
    # pydantic-core's check of its own stub; about a minute (mypy reads numpy and gymnasium).
    pytest.importorskip("mypy", reason="mypy.stubtest needs mypy: pip install mypy")
    config = tmp_path / "mypy.ini"
    config.write_text(
        "[mypy]\nignore_missing_imports = True\n"
        "[mypy-colregs_gym.*]\nignore_errors = True\n"  # the package's own typing is not under test
        "[mypy-colregs_gym._core]\nignore_errors = False\n"
    )
    out = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "colregs_gym._core", "--mypy-config-file", str(config)],
        capture_output=True, text=True, timeout=600, env=dict(os.environ, MYPYPATH=str(STUB.parents[1])),
    )
    assert out.returncode == 0, out.stdout + out.stderr
