"""The import paths of release 0.1, kept for one release: ``colregs_gym.sb3`` is now
``colregs_gym.adapters.sb3``, ``colregs_gym.datasets`` is ``colregs_gym.tools.datasets``, and so
on (:data:`MOVED`). Importing an old path, or reading it as an attribute of the package, gives the
new module with a ``DeprecationWarning`` that names the new path. The thesis reproduction
(``colregs_gym.experiments``) left the package for the repository's ``thesis/`` folder; importing
it says so."""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import sys
import warnings
from types import ModuleType
from typing import Any

__all__ = ["MOVED", "install", "moved_module"]

#: Old module (under ``colregs_gym``) -> its new home.
MOVED = {
    "sb3": "adapters.sb3",
    "multiagent": "adapters.pettingzoo",
    "multiagent_sb3": "adapters.sb3_multi",
    "rllib": "adapters.rllib",
    "shield": "agents.shield",
    "demonstrations": "agents.demonstrations",
    "cli": "tools.cli",
    "benchmark": "tools.benchmark",
    "datasets": "tools.datasets",
    "parquet": "tools.parquet",
    "minari_export": "tools.minari",
    "distributed": "tools.ray_backend",
    "plots": "tools.plots",
    "report_html": "tools.report_html",
    "video": "tools.video",
    "geojson": "tools.geojson",
}

_GONE = {"experiments": "the thesis reproduction moved out of the package to the repository's thesis/ folder: "
                        "run `python thesis/reproduce.py --out out/thesis` from a checkout (docs/thesis-reproduction.md)"}


def moved_module(old: str) -> ModuleType:
    """The new module of an old name (:data:`MOVED`), with a DeprecationWarning."""
    new = MOVED[old]
    warnings.warn(f"colregs_gym.{old} moved to colregs_gym.{new}; the old path goes in the next release",
                  DeprecationWarning, stacklevel=3)
    return importlib.import_module(f"colregs_gym.{new}")


class _Alias(importlib.abc.Loader):
    def __init__(self, old: str):
        self.old = old
        self._spec: importlib.machinery.ModuleSpec | None = None

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> ModuleType:
        module = moved_module(self.old)
        self._spec = module.__spec__
        return module

    def exec_module(self, module: ModuleType) -> None:
        # The import system has just set the alias's spec on the module (colregs_gym.OLD, parent
        # colregs_gym): the module keeps its own, or its relative imports run against the wrong
        # package (an ImportWarning, __package__ != __spec__.parent).
        module.__spec__ = self._spec


class _Finder(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname: str, path: Any, target: Any = None) -> importlib.machinery.ModuleSpec | None:
        pkg, _, old = fullname.partition(".")
        if pkg != "colregs_gym" or "." in old:
            return None
        if old in _GONE:
            raise ModuleNotFoundError(f"colregs_gym.{old}: {_GONE[old]}", name=fullname)
        if old in MOVED:
            return importlib.machinery.ModuleSpec(fullname, _Alias(old))
        return None


def install() -> None:
    """Puts the old paths' finder on ``sys.meta_path`` (once)."""
    if not any(isinstance(f, _Finder) for f in sys.meta_path):
        sys.meta_path.append(_Finder())
