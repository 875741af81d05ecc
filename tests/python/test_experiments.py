"""The thesis reproduction (thesis.reproduce, with its parts runs, measure, figures and
report): it writes its outputs, and every fact in its table agrees with the episode arrays, recomputed
here independently of the module's own helpers."""

import json
import math

import numpy as np
import pytest

import colregs_gym as cg
from thesis import measure, runs
from thesis import reproduce as th

SITUATIONS = ["head_on", "crossing_right"]
METHODS = ["los", "vo:thesis", "sbg:thesis"]
IMAZU = [1, 6]
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def experiment(tmp_path_factory):
    out = tmp_path_factory.mktemp("thesis")
    res = th.run_experiment(str(out), SITUATIONS, METHODS, IMAZU, ablation=False, figures=True, command="pytest")
    with open(out / "results.json", encoding="utf-8") as f:
        written = json.load(f)
    return out, res, written


def test_outputs_exist(experiment):
    out, _, written = experiment
    assert (out / "results.md").read_text(encoding="utf-8").startswith("# Thesis Chapter 6 reproduction")
    expected = [
        "fig6_01_head_on_vo.png",
        "fig6_03_crossing_right_vo.png",
        "fig6_04_head_on_sbg.png",
        "fig6_06_crossing_right_sbg.png",
        "overview.png",
        "imazu_min_distance.png",
    ]
    for name in expected:
        assert name in written["figures"], name
        assert (out / name).read_bytes()[:8] == PNG, name
    assert set(written["thesis"]) == set(SITUATIONS)
    for s in SITUATIONS:
        assert set(written["thesis"][s]) == set(METHODS)
    assert [r["case"] for r in written["imazu"]["rows"]] == IMAZU


def _arrays(situation, method):
    ep = cg.simulate(cg.scenarios.thesis(situation), method)
    return ep, np.linalg.norm(ep.targets[:, :, :2] - ep.own[None, :, :2], axis=2)


@pytest.mark.parametrize("situation", SITUATIONS)
@pytest.mark.parametrize("method", METHODS)
def test_table_matches_the_arrays(experiment, situation, method):
    _, _, written = experiment
    row = written["thesis"][situation][method]
    ep, rng = _arrays(situation, method)
    assert row["collision"] == ep.collision
    assert row["t_goal_s"] == (pytest.approx(ep.t[-1]) if ep.outcome == "goal" else None)
    for k, t in enumerate(row["targets"]):
        i = int(np.argmin(rng[k]))
        assert t["d_min_m"] == pytest.approx(rng[k, i], abs=1e-9)
        assert t["t_cpa_s"] == pytest.approx(ep.t[i])
        # Side: the z component of heading x (target - own) is positive for a target to starboard
        # (x north, y east, heading clockwise from north); within 1 deg of dead ahead it is "ahead".
        h = np.array([math.cos(ep.own[i, 2]), math.sin(ep.own[i, 2])])
        d = ep.targets[k, i, :2] - ep.own[i, :2]
        cross = h[0] * d[1] - h[1] * d[0]
        if np.dot(h, d) > 0 and abs(cross) < math.sin(math.radians(1.0)) * np.linalg.norm(d):
            assert t["side"] == "ahead"
        else:
            assert t["side"] == ("starboard" if cross > 0 else "port")
    # Normalised yaw-force integral, from the raw tau column and the scenario's limit.
    fy_lim = ep.scenario.data["vessel"]["actuator"]["fy_max"]
    assert row["int_fy"] == pytest.approx(np.abs(ep.tau[:-1, 1]).sum() / fy_lim * ep.dt)
    assert row["overall"] == pytest.approx(ep.colregs["overall"])
    assert row["wiggles"] == ep.colregs["wiggles"]


@pytest.mark.parametrize("method", ["vo:thesis", "sbg:thesis"])
def test_crossing_from_the_right_passes_astern(experiment, method):
    # Rule 15: the give-way vessel avoids crossing ahead of the other. The target of the preset goes
    # west along a constant north coordinate; where the own ship reaches that line, the own ship is
    # astern of the target if it is east of it.
    _, _, written = experiment
    t = written["thesis"]["crossing_right"][method]["targets"][0]
    ep, _ = _arrays("crossing_right", method)
    line_x = ep.targets[0, 0, 0]
    assert ep.targets[0, 0, 2] == pytest.approx(-math.pi / 2)
    i = int(np.argmax(ep.own[:, 0] >= line_x))
    astern = ep.own[i, 1] > ep.targets[0, i, 1]
    assert t["crossing"] == ("astern" if astern else "ahead")
    assert t["crossing"] == "astern"
    assert t["situation"] == "CR-GW"


def test_thesis_chapter6_findings_that_must_hold(experiment):
    # Chapter 6: both methods avoid the target and pass port to port in the head-on situation
    # (Rule 14); pure path following is hit (the presets are collision courses).
    _, _, written = experiment
    for m in ("vo:thesis", "sbg:thesis"):
        row = written["thesis"]["head_on"][m]
        assert not row["collision"]
        assert row["targets"][0]["side"] == "port"
    assert written["thesis"]["head_on"]["los"]["collision"]
    # Rule 16 (Chapter 7): VO acts as soon as the target is a threat, SBG only inside its 70 m outer
    # radius (thesis §4), so SBG's first manoeuvre comes at a range below 70 m plus the turn's delay.
    vo = written["thesis"]["head_on"]["vo:thesis"]
    sbg = written["thesis"]["head_on"]["sbg:thesis"]
    assert vo["t_manoeuvre_s"] < sbg["t_manoeuvre_s"]
    assert sbg["r_manoeuvre_m"] < runs.SBG_OUTER_M


def test_imazu_rows_match_the_arrays(experiment):
    _, _, written = experiment
    for r in written["imazu"]["rows"]:
        sc = cg.scenarios.imazu(r["case"])
        for m in METHODS:
            ep = cg.simulate(sc, m)
            x = r["methods"][m]
            assert x["collision"] == ep.collision
            rng = np.linalg.norm(ep.targets[:, :, :2] - ep.own[None, :, :2], axis=2)
            assert x["d_min_m"] == pytest.approx(rng.min(), abs=1e-9)
        # Every Imazu case is a collision course for pure path following.
        assert r["methods"]["los"]["collision"]
    s = written["imazu"]["summary"]["los"]
    assert s["collisions"] == len(IMAZU)


def test_reference_equals_los_until_contact(experiment):
    # The targets do not act on the own ship, so path following with and without them is the same run
    # until the contact.
    _, _, written = experiment
    for s in SITUATIONS:
        assert written["reference_check"][s]["max_position_difference_m"] == 0.0


def test_reversals_detector():
    # 0 -> 5 -> -5 -> 5 -> 0 with a 2 deg hysteresis: turning points at 5, -5, 5 (the last extreme is
    # not reversed); ripples below the hysteresis are none.
    zig = [0.0, 2.5, 5.0, 2.0, -1.0, -5.0, -2.0, 1.0, 5.0, 3.0, 0.0]
    assert [s for _, s in measure.reversals(zig, 2.0)] == [5.0, 10.0, 10.0]
    assert measure.reversals([0.9, -0.9] * 50, 2.0) == []
    assert measure.reversals([], 2.0) == []


@pytest.mark.parametrize("situation", SITUATIONS)
@pytest.mark.parametrize("method", ["vo:thesis", "sbg:thesis"])
def test_reversals_is_the_report_wiggle_detector(situation, method):
    # The reversal detector behind the `reversals` columns is the COLREGs report's wiggle detector with
    # every swing kept: on the course over ground, its swings inside the core's wiggle band are the
    # report's Rule 8(b) count.
    band = cg._core.validate_scoring({})["rule8"]
    lo, hi = band["wiggle_min_deg"], band["wiggle_max_deg"]
    ep, _ = _arrays(situation, method)
    chi = np.degrees(np.unwrap(ep.own[:, 2] + np.arctan2(ep.own[:, 4], ep.own[:, 3])))
    swings = [s for _, s in measure.reversals(chi, lo)]
    assert sum(lo < s < hi for s in swings) == ep.colregs["wiggles"]


def test_cli_writes_tables(tmp_path, capsys):
    rc = th.main(["--out", str(tmp_path), "--situations", "head_on", "--methods", "los", "vo:thesis", "--imazu",
                  "--no-ablation", "--no-figures"])
    assert rc == 0
    assert "| head_on | vo:thesis |" in capsys.readouterr().out
    res = json.loads((tmp_path / "results.json").read_text(encoding="utf-8"))
    assert res["figures"] == [] and res["imazu"] == {}
