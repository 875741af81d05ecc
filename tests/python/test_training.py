"""The training pipeline: a smoke run of a few thousand PPO steps, and model evaluation."""

import csv
import os
import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

import colregs_gym as cg  # noqa: E402
from colregs_gym.evaluation import model_runner, path_geometry  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_smoke_training_run_writes_models_and_evaluations(tmp_path):
    out = tmp_path / "run"
    r = subprocess.run(
        [sys.executable, "-W", "error", os.path.join(ROOT, "training", "train.py"),
         "--config", os.path.join(ROOT, "training", "configs", "smoke.toml"), "--out", str(out), "--quiet"],
        capture_output=True, text=True, check=False, timeout=600,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    for name in ("config.json", "best_model.zip", "best_model_vecnormalize.pkl", "final_model.zip", "eval.csv"):
        assert (out / name).exists(), name
    with open(out / "eval.csv", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert rows and all(0.0 <= float(r["collision_rate"]) <= 1.0 for r in rows)
    # The saved model runs through the benchmark's runner on a thesis scenario.
    ep = model_runner(str(out / "best_model.zip"))(cg.scenarios.thesis("head_on"))
    assert ep.colregs is not None and ep.own.shape[1] == 6


def test_bad_config_keys_are_refused(tmp_path):
    r = subprocess.run(
        [sys.executable, os.path.join(ROOT, "training", "train.py"), "--set", "ppo.learning_rat=1", "--out", str(tmp_path)],
        capture_output=True, text=True, check=False,
    )
    assert r.returncode != 0 and "learning_rat" in r.stderr


def test_path_geometry_is_the_signed_distance_to_the_polyline():
    # An L-shaped path north then east. A point 10 m east of the first leg at 50 m along it is 10 m
    # to starboard with progress 50; a point 5 m north of the second leg, 30 m along it, is 5 m to
    # port (cross-track −5) with progress 100 + 30.
    wps = np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 100.0]])
    cross, prog = path_geometry(wps, np.array([[50.0, 10.0], [105.0, 30.0]]))
    assert cross == pytest.approx([10.0, -5.0])
    assert prog == pytest.approx([50.0, 130.0])
