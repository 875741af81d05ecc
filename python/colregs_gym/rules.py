"""The rule values the package uses, read from the core (its one definition), never copied:

* ``RULES``: the rule scores of a COLREGs report, in report order (``S8``, ``S13`` ... ``S17``);
* ``R_COL_M``: the default collision range R_col [m] (``colregs-scoring.md`` §2);
* ``R_MIN_M``: the default minimum acceptable passing distance R_min [m] (§2; a pair's report
  carries ``range_scale`` when its hulls scale it);
* ``IMAZU_CASES``: the number of Imazu problems;
* ``SITUATIONS``: every situation label (``HO``, ``OT-GW``, ...) with the own ship's role in it,
  ``"give-way (both)"`` (head-on), ``"give-way"``, ``"stand-on"`` or ``"none"``.
"""

from __future__ import annotations

from . import _core

__all__ = ["RULES", "R_COL_M", "R_MIN_M", "IMAZU_CASES", "SITUATIONS"]

_values = _core.rule_values()

RULES: tuple[str, ...] = tuple(_values["rules"])
R_COL_M: float = float(_values["r_col_m"])
R_MIN_M: float = float(_values["r_min_m"])
IMAZU_CASES: int = int(_values["imazu_cases"])


def _role(label: str, gives_way: bool, stands_on: bool) -> str:
    if gives_way:
        return "give-way (both)" if label == "HO" else "give-way"
    return "stand-on" if stands_on else "none"


SITUATIONS: dict[str, str] = {k: _role(k, *v) for k, v in _values["situations"].items()}
