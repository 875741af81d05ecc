"""The package's layout rule, kept by a test as the Rust layers are (docs/architecture.md):

* no two modules import each other, directly or round a loop (every import counts, those inside
  functions too);
* a module imports only from its own layer or the layers below it;
* a heavy optional dependency is imported only in the folder that needs it, so that ``import
  colregs_gym`` and the environment never pull it in.
"""

from __future__ import annotations

import ast
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "python" / "colregs_gym"

#: The layers, lowest first; a module may import from its own layer and those before it.
LAYERS: list[tuple[str, tuple[str, ...]]] = [
    ("environment", ("_core", "_compat", "_versions", "_pickling", "rules", "scenarios", "episode", "sim", "baselines", "env", "vector",
                     "registration", "metrics")),
    ("saved agents", ("agents", "agents.model_format", "agents.models", "agents.demonstrations")),
    ("resolution and evaluation", ("policies", "evaluation", "agents.shield")),
    ("adapters", ("adapters", "adapters.sb3", "adapters.sb3_multi", "adapters.pettingzoo", "adapters.rllib")),
    ("tools", ("tools",)),  # and every module under tools/
    ("package", ("__init__", "__main__")),
]

#: Heavy optional dependencies and the modules allowed to import them.
HEAVY = {
    "matplotlib": ("tools.plots", "tools.report_html"),  # the report: its colours from the figures, when installed
    "ray": ("tools.ray_backend", "adapters.rllib"),
    "pyarrow": ("tools.parquet", "tools.ais.read", "tools.ais.sample", "tools.ais.extract"),
    "pyais": ("tools.ais.read", "tools.ais.sample"),
    "scipy": ("tools.ais.encounters",),
    "minari": ("tools.minari",),
    "torch": ("agents.model_format", "agents.models", "agents.demonstrations"),
    "safetensors": ("agents.model_format",),
    "stable_baselines3": ("agents.models", "agents.demonstrations", "adapters.sb3", "adapters.sb3_multi"),
    "pettingzoo": ("adapters.pettingzoo", "adapters.rllib"),
    "moviepy": ("tools.video",),
    "imageio_ffmpeg": ("tools.video",),
    "pandas": ("tools.datasets", "tools.parquet"),
    "cma": ("tools.stress",),
}


def _name(path: pathlib.Path) -> str:
    rel = path.relative_to(PACKAGE).with_suffix("")
    parts = rel.parts[:-1] if rel.parts[-1] == "__init__" and len(rel.parts) > 1 else rel.parts
    return ".".join(parts)


def _modules() -> dict[str, pathlib.Path]:
    return {_name(p): p for p in sorted(PACKAGE.rglob("*.py"))} | {"_core": PACKAGE / "_core.pyi"}


def _imports(name: str, path: pathlib.Path, known: set[str]) -> tuple[set[str], set[str]]:
    """``(package modules, top-level external modules)`` that ``name`` imports anywhere."""
    if path.suffix == ".pyi":
        return set(), set()
    is_pkg = path.name == "__init__.py"
    here = name.split(".") if is_pkg else name.split(".")[:-1]
    inner: set[str] = set()
    outer: set[str] = set()

    def add(target: str) -> None:
        while target and target not in known:
            target = target.rpartition(".")[0]
        if target and target != name:
            inner.add(target)

    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("colregs_gym."):
                    add(a.name.removeprefix("colregs_gym."))
                elif a.name != "colregs_gym":
                    outer.add(a.name.split(".")[0])
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here[: len(here) - node.level + 1] if node.level > 1 else here
                prefix = ".".join([*base, node.module] if node.module else base)
            elif node.module and node.module.startswith("colregs_gym"):
                prefix = node.module.removeprefix("colregs_gym").lstrip(".")
            else:
                if node.module:
                    outer.add(node.module.split(".")[0])
                continue
            for a in node.names:
                full = f"{prefix}.{a.name}" if prefix else a.name
                add(full if full in known else prefix)
    return inner, outer


def _graph() -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    mods = _modules()
    known = set(mods)
    inner, outer = {}, {}
    for name, path in mods.items():
        inner[name], outer[name] = _imports(name, path, known)
    return inner, outer


def _layer(name: str) -> int:
    for i, (_, members) in enumerate(LAYERS):
        if name in members or (name.startswith("tools.") and "tools" in members):
            return i
    raise AssertionError(f"colregs_gym.{name} is in no layer of tests/python/test_layout.py (LAYERS): add it")


def test_every_module_has_a_layer():
    for name in _modules():
        _layer(name)


def test_no_module_imports_from_a_layer_above_its_own():
    inner, _ = _graph()
    wrong = [f"colregs_gym.{a} ({LAYERS[_layer(a)][0]}) imports colregs_gym.{b} ({LAYERS[_layer(b)][0]})"
             for a, targets in inner.items() for b in sorted(targets) if _layer(b) > _layer(a)]
    assert not wrong, "\n".join(wrong)


def test_the_package_has_no_import_loop():
    inner, _ = _graph()
    # Tarjan's strongly connected components: a loop is a component of two modules or more.
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    loops: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in inner[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                loops.append(sorted(comp))

    for v in inner:
        if v not in index:
            visit(v)
    assert not loops, f"import loops: {loops}"


@pytest.mark.parametrize("dependency", sorted(HEAVY))
def test_a_heavy_dependency_is_imported_only_where_it_is_needed(dependency):
    _, outer = _graph()
    users = sorted(m for m, deps in outer.items() if dependency in deps)
    assert set(users) <= set(HEAVY[dependency]), f"{dependency} imported by {users}; allowed: {HEAVY[dependency]}"


def test_the_layout_test_sees_imports():
    # The rule is only as good as the graph: known edges of the package must be in it.
    inner, outer = _graph()
    assert "policies" in inner["evaluation"]
    assert "agents.models" in inner["policies"]
    assert "progress" not in inner["tools.benchmark"] and "tools.progress" in inner["tools.benchmark"]
    assert "matplotlib" in outer["tools.plots"]
