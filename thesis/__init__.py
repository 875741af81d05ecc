"""Experiments that reproduce published results with colregs-gym.

* :mod:`thesis.reproduce`: the thesis's Chapter 6 (VO and SBG in the head-on, overtaking,
  crossing and combined situations, Figures 6.1-6.13), the 22 Imazu cases, and the measurements behind
  each claim of its Chapters 6-8. Run ``python -m thesis.reproduce --out DIR``. Its parts:
  :mod:`~thesis.runs` (situations, methods, ablation variants, the runs),
  :mod:`~thesis.measure` (the measurements), :mod:`~thesis.figures`
  (matplotlib drawing) and :mod:`~thesis.report` (Markdown).

Submodules are imported on first use, so that ``python -m thesis.reproduce`` does not
import the module twice.
"""

import importlib
from typing import Any

__all__ = ["reproduce", "runs", "measure", "figures", "report", "disturbances"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
