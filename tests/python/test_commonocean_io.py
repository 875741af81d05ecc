"""What colregs-gym writes as CommonOcean XML, read by CommonOcean's own reader (commonocean-io), and
what CommonOcean's own writer writes, read by colregs-gym. commonocean-io pins numpy 1.24, so it runs in
the throwaway venv of scripts/test_commonocean.sh (COMMONOCEAN_PYTHON names its Python); without it these
tests skip."""

from __future__ import annotations

import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import colregs_gym as cg
from colregs_gym.tools import convert

CHECK = Path(__file__).resolve().parents[2] / "scripts" / "commonocean_io_check.py"
PYTHON = os.environ.get("COMMONOCEAN_PYTHON")
pytestmark = pytest.mark.skipif(not PYTHON, reason="needs scripts/test_commonocean.sh's venv (COMMONOCEAN_PYTHON)")

SCENARIOS = [*cg.scenarios.suite("thesis"), cg.scenarios.imazu(1), cg.scenarios.imazu(13), cg.scenarios.imazu(22),
             cg.scenarios.random(0), cg.scenarios.random(3)]


def _run(*args: str) -> str:
    done = subprocess.run([PYTHON, str(CHECK), *args], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_commonocean_reads_what_is_written(tmp_path):
    paths = []
    for i, sc in enumerate(SCENARIOS):
        p = tmp_path / f"{i}.xml"
        convert.write(sc, p, "commonocean")
        paths.append(str(p))
    facts = json.loads(_run("read", *paths))
    for sc, path in zip(SCENARIOS, paths, strict=True):
        d, f = sc.data, facts[path]
        o = d["own_ship"]
        # CommonOcean's x is east, y north, orientation counter-clockwise from east.
        assert f["dt"] == d["dt_s"]
        assert f["own"][:2] == pytest.approx([o["position_m"][1], o["position_m"][0]])
        assert f["own"][2] == pytest.approx(math.atan2(math.cos(math.radians(o["heading_deg"])),
                                                       math.sin(math.radians(o["heading_deg"]))))
        assert f["own"][3] == pytest.approx(o["speed_mps"])
        assert f["goal"] == pytest.approx([o["waypoints_m"][-1][1], o["waypoints_m"][-1][0],
                                           d["los"]["acceptance_radius_m"]])
        assert f["goal_end"] == round(d["duration_s"] / d["dt_s"])
        assert len(f["obstacles"]) == sc.n_targets
        for t, ob in zip(d["targets"], f["obstacles"], strict=True):
            assert ob["initial"][:2] == pytest.approx([t["position_m"][1], t["position_m"][0]])
            assert ob["initial"][3] == pytest.approx(t["speed_mps"])
            assert (ob["length"], ob["width"]) == (d["vessel"]["length"], d["vessel"]["beam"])
            assert ob["first_step"] == 1 and ob["last_step"] == round(d["duration_s"] / d["dt_s"])
            if t["behaviour"]["type"] == "constant":  # a straight line at its speed, to the last step
                psi = math.radians(t["heading_deg"])
                end = np.array(t["position_m"]) + t["speed_mps"] * d["duration_s"] * np.array([math.cos(psi), math.sin(psi)])
                assert ob["last"][:2] == pytest.approx([end[1], end[0]], abs=1e-6)


def test_what_commonocean_writes_reads_as_its_scenario(tmp_path):
    path = tmp_path / "theirs.xml"
    _run("write", str(path))
    sc = convert.read(path)
    d = sc.data
    assert d["dt_s"] == 0.5 and d["duration_s"] == pytest.approx(100.0)
    o = d["own_ship"]
    assert o["position_m"] == [0.0, 0.0] and o["heading_deg"] == pytest.approx(0.0, abs=0.01) and o["speed_mps"] == 4.0
    assert o["waypoints_m"] == [[0.0, 0.0], [1500.0, 0.0]]
    (t,) = d["targets"]
    assert t["position_m"] == [1000.0, 600.0] and t["heading_deg"] == pytest.approx(270.0, abs=0.01)
    assert t["speed_mps"] == pytest.approx(5.0)
    ep = cg.simulate(sc, "los")
    # The target replays its trajectory: 2.5 m west per 0.5 s step (their writer rounds angles to 4 decimals).
    k = 80
    assert ep.targets[0][k, :2] == pytest.approx([1000.0, 600.0 - 2.5 * k])
