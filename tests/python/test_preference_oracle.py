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


def test_a_saved_file_with_ragged_rows_is_refused(tmp_path):
    bad = tmp_path / "ragged.json"
    bad.write_text(json.dumps({"n": 5, "start": 0, "rows": {"1,1,190": [[0, 200, 0.5, 10, 1]] * 5,
                                                            "4,1,190": [[0, 200, 0.5]] * 5}}))
    r = subprocess.run([sys.executable, os.path.join(ROOT, "training", "preference_oracle.py"), "--from", str(bad)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "same 5 numbers" in r.stderr, r.stderr
