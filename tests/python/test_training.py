"""The training pipeline: a smoke run of a few thousand PPO steps, and model evaluation."""

import csv
import os
import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

import colregs_gym as cg  # noqa: E402
from colregs_gym.evaluation import ModelPolicy, model_runner  # noqa: E402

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
    # ... and through evaluate, by path or loaded: one record at the simulation step, the same episode.
    sc = cg.scenarios.thesis("head_on")
    by_path = cg.evaluate(sc, str(out / "best_model.zip"))
    loaded = cg.evaluate(sc, ModelPolicy.load(out / "best_model.zip"))
    assert np.array_equal(by_path.own, loaded.own) and by_path.colregs == loaded.colregs
    assert np.allclose(np.diff(by_path.t), sc.data["dt_s"])
    assert by_path.effort_s is not None and by_path.effort_s > 0


def test_bad_config_keys_are_refused(tmp_path):
    r = subprocess.run(
        [sys.executable, os.path.join(ROOT, "training", "train.py"), "--set", "ppo.learning_rat=1", "--out", str(tmp_path)],
        capture_output=True, text=True, check=False,
    )
    assert r.returncode != 0 and "learning_rat" in r.stderr
