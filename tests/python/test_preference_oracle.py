"""training/preference_oracle.py: the per-episode oracle and the chooser's decision rule, and its
arguments (issue 30's diagnosis of the residual's preference mode)."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)

from training import preference_oracle as po  # noqa: E402


def _table() -> po.Table:
    # Two episodes, three settings: collision, min range, COLREGs, largest |xt|, arrived.
    rows = {
        "1,1,190": [[0, 200, 0.50, 240, 1], [0, 200, 0.40, 100, 1]],
        "16,1,190": [[0, 200, 0.70, 50, 0], [0, 200, 0.60, 20, 1]],
        "0.25,1,190": [[0, 20, 0.90, 60, 1], [1, 0, 0.00, 10, 1]],
    }
    return po.Table({"n": 2, "start": 0, "rows": rows})


def test_the_oracle_prices_cross_track_arrival_and_close_passes_as_documented():
    t = _table()
    # λ = 0, μ = 0: episode 0's best is 0.25,1,190 (0.90) but it passed inside R_col (20 m < 30 m),
    # which costs 2; so 16,1,190 (0.70). Episode 1: 16,1,190 (0.60).
    f = t.figures(t.utility(0.0, 0.0).argmax(axis=0))
    assert f["colregs"] == pytest.approx((0.70 + 0.60) / 2) and f["inside_rcol"] == 0
    # μ = 1: episode 0's 16,1,190 did not arrive (0.70 − 1 < 0.50), so the preset.
    f = t.figures(t.utility(0.0, 1.0).argmax(axis=0))
    assert f["colregs"] == pytest.approx((0.50 + 0.60) / 2) and f["arrival"] == 1.0


def test_the_chooser_takes_the_best_predicted_among_those_predicted_to_arrive_else_the_preset():
    t = _table()
    k = len(t.keys)
    colregs = np.array([[0.5, 0.5], [0.9, 0.8], [0.95, 0.99]])
    over = np.zeros((k, 2))
    arrived = np.array([[1.0, 1.0], [0.95, 0.5], [0.99, 0.99]])
    bad = np.array([[0.0, 0.0], [0.0, 0.0], [0.9, 0.0]])
    choice = po.choose(np.stack([colregs, over, arrived, bad]), t, lam=0.3, arrive=0.9)
    # Episode 0: setting 2 is predicted to pass inside R_col, setting 1 arrives (0.95 ≥ 0.9).
    # Episode 1: setting 1 is predicted not to arrive; setting 2 is best.
    assert list(choice) == [1, 2]
    arrived[:] = 0.0
    assert list(po.choose(np.stack([colregs, over, arrived, bad]), t, lam=0.3, arrive=0.9)) == [0, 0]


def test_the_settings_are_the_presets_weights_scaled():
    o = po.overrides(4.0, 0.25, 130.0)
    assert o["k_chi_starboard"] == 4 * 1.3 and o["k_chi_port"] == 4 * 2.6 and o["k_dchi_port"] == 4 * 1.2
    assert o["k_p"] == 0.25 * 2.5 and o["d_safe_m"] == 130.0
    from colregs_gym import _core

    # The preset's own weights are the ones scaled (baselines/src/sbmpc.rs, Johansen et al. 2016).
    p = _core.PilotCore("sbmpc:improved").params()
    assert {k: p[k] for k in (*po.COURSE_WEIGHTS, *po.SPEED_WEIGHT)} == po.COURSE_WEIGHTS | po.SPEED_WEIGHT


@pytest.mark.parametrize("args, says", [
    (["--n", "3"], "--n 3: at least 5"),
    (["--course", "1,x"], "--course '1,x'"),
    (["--speed", "0,1"], "--speed '0,1'"),
    (["--course", "4,16"], "the preset's own"),
    (["--random-config", '{"own_sped_mps": 5}'], "own_sped_mps"),
    (["--random-config", '{"own_speed_mps": 50}'], "own_speed_mps"),
    (["--random-config", "[1]"], "a JSON object"),
    (["--ensemble", "0"], "--ensemble 0"),
    (["--seeds", "0"], "--seeds 0"),
    (["--at", "later"], "--at"),
])
def test_bad_arguments_are_refused_before_anything_runs(args, says):
    r = subprocess.run([sys.executable, os.path.join(ROOT, "training", "preference_oracle.py"), *args],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and says in r.stderr, r.stderr


def test_a_saved_file_without_the_presets_row_is_refused(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"n": 1, "start": 0, "rows": {"4,1,190": [[0, 200, 0.5, 10, 1]]}}))
    r = subprocess.run([sys.executable, os.path.join(ROOT, "training", "preference_oracle.py"), "--from", str(bad)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "1,1,190" in r.stderr, r.stderr


def test_a_missing_or_unreadable_file_is_refused_by_name(tmp_path):
    (tmp_path / "notjson.json").write_text("{")
    (tmp_path / "nostart.json").write_text(json.dumps({"rows": {"1,1,190": [[0, 200, 0.5, 10, 1]] * 5}}))
    for name, says in (("missing.json", "cannot read"), ("notjson.json", "cannot read"), ("nostart.json", "`n` and `start`")):
        r = subprocess.run([sys.executable, os.path.join(ROOT, "training", "preference_oracle.py"), "--from",
                            str(tmp_path / name)], capture_output=True, text=True, timeout=120)
        assert r.returncode == 2 and name in r.stderr and says in r.stderr, r.stderr


def test_a_saved_file_with_ragged_rows_is_refused(tmp_path):
    bad = tmp_path / "ragged.json"
    bad.write_text(json.dumps({"n": 5, "start": 0, "rows": {"1,1,190": [[0, 200, 0.5, 10, 1]] * 5,
                                                            "4,1,190": [[0, 200, 0.5]] * 5}}))
    r = subprocess.run([sys.executable, os.path.join(ROOT, "training", "preference_oracle.py"), "--from", str(bad)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "same 5 numbers" in r.stderr, r.stderr


def test_runs_of_different_settings_are_not_merged(tmp_path):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    row = [[0, 200, 0.5, 10, 1]] * 5
    a.write_text(json.dumps({"n": 5, "start": 0, "rows": {"1,1,190": row, "4,1,190": row}}))
    b.write_text(json.dumps({"n": 5, "start": 5, "rows": {"1,1,190": row, "16,1,190": row}}))
    r = subprocess.run([sys.executable, os.path.join(ROOT, "training", "preference_oracle.py"), "--from", f"{a},{b}"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "different settings" in r.stderr, r.stderr
    # Runs of the same settings merge: their episodes in turn, each part kept for its observations.
    m = po.merge([json.loads(a.read_text()), {"n": 5, "start": 5, "rows": {"1,1,190": row, "4,1,190": row}}])
    assert m["n"] == 10 and len(m["rows"]["4,1,190"]) == 10 and [p["start"] for p in m["parts"]] == [0, 5]


def test_the_detection_observation_is_the_first_with_the_target_inside_max_range():
    """A head-on meeting that starts 4,000 m apart at 5 m/s each: the target enters Encounter-v2's
    observation (max_range_m 2,500, docs/environment.md) after (4,000 - 2,500) / 10 = 150 s."""
    import gymnasium as gym

    from colregs_gym import _core
    from colregs_gym.scenarios import Scenario

    sc = Scenario({"name": "far head-on", "dt_s": 0.1, "duration_s": 600,
                   "own_ship": {"position_m": [0, 0], "heading_deg": 0, "speed_mps": 5,
                                "waypoints_m": [[0, 0], [6000, 0]], "cruise_speed_mps": 5},
                   "targets": [{"position_m": [4000, 0], "heading_deg": 180, "speed_mps": 5}]})
    names = [n for n, *_ in _core.obs_features(dict(gym.spec("colregs_gym/Encounter-v2").kwargs))]
    first, det = po.first_observations([sc], "first")[0], po.first_observations([sc], "detection")[0]
    assert first[names.index("target0.present")] == 0 and det[names.index("target0.present")] == 1
    # Detected at the first step inside 2,500 m: within one env step's closing (0.5 s at 10 m/s).
    rng = det[names.index("target0.range")] * 2500.0
    assert 2495.0 <= rng <= 2500.0
    t = det[names.index("time")] * 600.0
    assert 149.5 <= t <= 150.5


def test_loaded_runs_are_restricted_to_the_settings_asked_for(tmp_path):
    # Three d_safe values, two course factors: --d-safe 190 keeps the two settings with d = 190 (the
    # ones the residual's two-dimensional preference action can set), in the file's order.
    row = [[0, 200, 0.5, 10, 1]] * 5
    rows = {f"{c},1,{d}": row for c in (1, 4) for d in (130, 160, 190)}
    data = {"n": 5, "start": 0, "rows": rows}
    assert list(po.restrict(data, d_safe=[190.0])["rows"]) == ["1,1,190", "4,1,190"]
    assert list(po.restrict(data, course=[1.0], d_safe=[160.0, 190.0])["rows"]) == ["1,1,160", "1,1,190"]
    assert po.restrict(data)["rows"] == rows
    with pytest.raises(ValueError, match="preset's own 1,1,190"):
        po.restrict(data, d_safe=[130.0])
    with pytest.raises(ValueError, match="--speed 4 was not run"):
        po.restrict(data, speed=[1.0, 4.0])
    # Through the program: the table has the kept settings only, and a subset without the preset
    # is refused by name.
    path = tmp_path / "runs.json"
    path.write_text(json.dumps(data))
    prog = [sys.executable, os.path.join(ROOT, "training", "preference_oracle.py"), "--from", str(path)]
    r = subprocess.run([*prog, "--d-safe", "190"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and "5 episodes, 2 settings" in r.stdout and "4,1,130" not in r.stdout, r.stderr
    r = subprocess.run([*prog, "--d-safe", "130"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "--from" in r.stderr and "1,1,190" in r.stderr, r.stderr
