"""Offline RL with d3rlpy on a Minari dataset (training/examples/d3rlpy_bc.py): the dataset is in the env's
own action space, so BC fits without an action scaler and the learned policy runs on
colregs_gym/Encounter-v2 unchanged. d3rlpy pins an old gymnasium: scripts/test_d3rlpy.sh runs this in a
venv of its own."""

import pytest

pytest.importorskip("d3rlpy")
pytest.importorskip("minari")


def test_bc_on_a_minari_dataset_runs_on_the_env(tmp_path, monkeypatch):
    import gymnasium as gym
    import minari

    from colregs_gym.tools import minari as minari_export
    from training.examples import d3rlpy_bc

    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "minari"))
    minari_export.generate(6, "colregs/bc-vo-v0", policy="vo", random_config={"duration_s": 60.0}, progress=False)
    ds = minari.load_dataset("colregs/bc-vo-v0")
    assert ds.action_space == gym.make("colregs_gym/Encounter-v2").action_space
    out = d3rlpy_bc.main(["--dataset-id", "colregs/bc-vo-v0", "--steps", "200", "--episodes", "2"])
    # Issue 29 measured BC on the set-point form (Box([-pi, 0], [pi, 9.67])) at a loss of 23.7
    # without an action scaler; on actions in [-1, 1] the squared error of a fitted policy is far
    # below 1 (0.0017 after 5000 steps there).
    assert out["loss"] < 0.1 and out["loss"] <= out["loss_first_epoch"]
    assert 0.0 <= out["arrival"] <= 1.0 and out["transitions"] == ds.total_steps
