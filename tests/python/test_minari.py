"""Minari datasets: recorded through the Gym env, loaded back, replayed to the same observations."""

import json
import subprocess
import sys

import numpy as np
import pytest

import colregs_gym as cg
from colregs_gym.tools import datasets

minari = pytest.importorskip("minari")

# Short random encounters: every step of a baseline is a decision (setpoint action kind, 0.1 s).
_SHORT = {"min_targets": 2, "max_targets": 2, "duration_s": 40.0}


@pytest.fixture(autouse=True)
def _datasets_in_tmp_path(tmp_path, monkeypatch):
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "minari"))


def _metadata(ds, i):
    return next(iter(ds.storage.get_episode_metadata([i])))


def _replay(ds, i):
    """Replays episode i's actions on the recovered env from its seed and options; checks every step."""
    env = ds.recover_environment()
    ep = ds[i]
    meta = _metadata(ds, i)
    options = {k: int(v) for k, v in meta["options"].items()} if "options" in meta else None
    obs, _ = env.reset(seed=int(meta["seed"]), options=options)
    assert np.array_equal(obs, ep.observations[0])
    for k, a in enumerate(ep.actions):
        obs, r, term, trunc, info = env.step(a)
        assert np.array_equal(obs, ep.observations[k + 1]), k
        assert r == ep.rewards[k] and term == ep.terminations[k] and trunc == ep.truncations[k]
    assert term or trunc
    env.close()
    return ep, meta, info


def test_a_baseline_dataset_loads_and_replays(tmp_path):
    r = datasets.generate(5, policy="vo:thesis", seed=3, random_config=_SHORT, format="minari",
                          dataset_id="colregs/encounter-vo-v0", progress=False, shard_size=2)
    assert r["episodes"] == 5 and r["dataset_id"] == "colregs/encounter-vo-v0"
    ds = minari.load_dataset("colregs/encounter-vo-v0")
    assert ds.total_episodes == 5
    assert ds.spec.env_spec.id == "colregs_gym/Encounter-v2"
    assert ds.spec.env_spec.kwargs["action"] == {"kind": "setpoint"}
    ep, meta, info = _replay(ds, 3)
    assert int(meta["seed"]) == 3 + 3
    # The infos carry every weighted reward term; they sum to the reward.
    terms = ep.infos["rewards"]
    assert set(terms) == set(cg._core.reward_term_names())
    total = sum(np.asarray(v)[1:] for v in terms.values())
    assert np.allclose(total, ep.rewards, atol=1e-9)
    # The report in the metadata is the one the env gave at the end, which evaluate's env path gives too.
    assert json.loads(meta["colregs_report"]) == info["colregs"]
    assert meta["policy"] == "vo:thesis" and meta["outcome"] in ("goal", "collision", "time_limit")
    assert not (tmp_path / "minari" / ".colregs-gym-partial").exists()


def test_the_imazu_suite_and_a_callable_policy(tmp_path):
    def hard_port(obs):
        return np.array([-0.5, 0.0], np.float32)

    from colregs_gym.tools import minari as minari_export

    minari_export.generate(3, "imazu-port-v0", policy=hard_port, suite="imazu", progress=False)
    ds = minari.load_dataset("imazu-port-v0")
    ep, meta, _ = _replay(ds, 2)
    assert int(meta["options"]["case"]) == 3 and meta["scenario_name"].startswith("imazu")
    assert np.allclose(ep.actions, [-0.5, 0.0])


def test_an_interrupted_run_resumes_and_nothing_appears_before(tmp_path, monkeypatch):
    from colregs_gym.tools import minari as minari_export

    real = minari_export._episodes
    calls = {"n": 0}

    def flaky(*args):
        calls["n"] += 1
        if calls["n"] == 2:
            raise KeyboardInterrupt
        return real(*args)

    monkeypatch.setattr(minari_export, "_episodes", flaky)
    kw = dict(policy="los", random_config=_SHORT, format="minari", dataset_id="colregs/los-v0", progress=False,
              shard_size=2)
    with pytest.raises(KeyboardInterrupt):
        datasets.generate(5, **kw)
    assert "colregs/los-v0" not in minari.list_local_datasets()
    r = datasets.generate(5, resume=True, **kw)
    assert r["resumed"] == 2 and calls["n"] == 4
    monkeypatch.setattr(minari_export, "_episodes", real)
    datasets.generate(5, **dict(kw, dataset_id="colregs/los-v1"))
    a, b = minari.load_dataset("colregs/los-v0"), minari.load_dataset("colregs/los-v1")
    for i in range(5):
        assert np.array_equal(a[i].observations, b[i].observations) and np.array_equal(a[i].actions, b[i].actions)
    with pytest.raises(cg.ColregsIOError, match="exists already"):
        datasets.generate(5, **kw)


def test_the_cli_writes_a_dataset(tmp_path):
    env = dict(__import__("os").environ, MINARI_DATASETS_PATH=str(tmp_path / "minari"))
    args = [sys.executable, "-m", "colregs_gym", "generate", "--format", "minari", "--dataset-id",
            "colregs/encounter-sbg-v0", "--n", "2", "--policy", "sbg:improved", "--suite", "thesis", "--no-progress"]
    out = subprocess.run(args, capture_output=True, text=True, env=env, timeout=300)
    assert out.returncode == 0, out.stderr
    assert "wrote 2 episodes" in out.stdout and "episodes/s" in out.stdout
    bad = subprocess.run(args[:-6] + ["--n", "2"], capture_output=True, text=True, env=env, timeout=300)
    assert bad.returncode == 2 and "--dataset-id" in bad.stderr


def test_a_saved_model_records_in_its_own_action_space(tmp_path):
    sb3 = pytest.importorskip("stable_baselines3")
    from colregs_gym.agents.models import save_model

    model = sb3.PPO("MlpPolicy", cg.ColregsEnv(), n_steps=16, batch_size=16, device="cpu", seed=0)
    path = tmp_path / "tiny.json"
    save_model(path, model, None, {})
    datasets.generate(2, policy=str(path), suite="thesis", format="minari", dataset_id="colregs/tiny-v0",
                      progress=False)
    ds = minari.load_dataset("colregs/tiny-v0")
    assert "action" not in ds.spec.env_spec.kwargs  # the model's own (default) action space
    ep, meta, _ = _replay(ds, 1)
    assert meta["policy"] == "model:tiny" and ep.actions.shape[1] == 2 and ep.actions.dtype == np.float32
