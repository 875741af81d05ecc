"""benchmarks/sensing_study.py (issue 24's sensing study) on a small plan: it senses each scenario
with its setting and its own seed, and path following, which reads no target, is the same under
every setting."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import colregs_gym as cg

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "sensing_study.py"


def _study():
    spec = importlib.util.spec_from_file_location("sensing_study", SCRIPT)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_study_senses_each_scenario_and_tabulates_it():
    study = _study()
    base = cg.scenarios.suite("imazu")[:4]
    sensed = study.sensed(base, study.SETTINGS["degraded"])
    # (a seed of 0 is left out when written, as every default)
    assert [s.data.get("sensors_seed", 0) for s in sensed] == [0, 1, 2, 3]
    assert sensed[0].data["sensors"]["ais"]["dropout_probability"] == 0.3
    assert "sensors" not in study.sensed(base, "perfect")[0].data
    settings = {k: study.SETTINGS[k] for k in ("perfect", "ais+radar")}
    rows = study.run(["imazu"], {"los": "los", "vo": "vo:thesis"}, settings, n_random=0)
    assert len(rows) == 22 * 2 * 2
    los = {st: [(r["collision"], r["min_range_m"]) for r in rows if r["method"] == "los" and r["sensing"] == st]
           for st in settings}
    assert los["perfect"] == los["ais+radar"]
    vo = {st: [r["min_range_m"] for r in rows if r["method"] == "vo" and r["sensing"] == st] for st in settings}
    assert vo["perfect"] != vo["ais+radar"]  # VO steers by its tracks
    table = study.table(rows, "imazu")
    assert "| `los` |" in table and table.count("\n| `") == 2
