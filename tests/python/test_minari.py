"""Minari datasets: recorded through the Gym env, loaded back, replayed to the same observations."""

import json
import subprocess
import sys

import numpy as np
import pytest

import colregs_gym as cg
from colregs_gym.tools import datasets

minari = pytest.importorskip("minari")

# Short random encounters: 40 s, so 80 decisions of 0.5 s (the env's own action space) or 400 of 0.1 s
# (a baseline's set-points).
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
    # By default the baseline acts in the env's own action space at its decision rate: the recovered
    # env is the id's own (no action or decision_steps override) and what is learned from the
    # actions runs there.
    assert set(ds.spec.env_spec.kwargs) == {"source"}
    assert ds.action_space == cg.ColregsEnv().action_space  # Box(-1, 1, (2,), float32)
    ep, meta, info = _replay(ds, 3)
    assert int(meta["seed"]) == 3 + 3
    assert ep.actions.dtype == np.float32 and np.all(np.abs(ep.actions) <= 1.0)
    # README: a decision every 0.5 s; an episode ends at the latest at the 40 s limit (80 decisions).
    assert all(len(ds[i].actions) <= 40.0 / 0.5 for i in range(5)) and len(ep.actions) > 10
    # The infos carry every weighted reward term; they sum to the reward.
    terms = ep.infos["rewards"]
    assert set(terms) == set(cg._core.reward_term_names())
    total = sum(np.asarray(v)[1:] for v in terms.values())
    assert np.allclose(total, ep.rewards, atol=1e-9)
    # The report in the metadata is the one the env gave at the end, which evaluate's env path gives too.
    assert json.loads(meta["colregs_report"]) == info["colregs"]
    assert meta["policy"] == "vo:thesis" and meta["outcome"] in ("goal", "collision", "time_limit")
    assert not (tmp_path / "minari" / ".colregs-gym-partial").exists()


def test_a_baseline_can_record_its_set_points_at_every_simulation_step(tmp_path):
    from colregs_gym.tools import minari as minari_export

    minari_export.generate(1, "colregs/setpoint-vo-v0", policy="vo", suite="thesis", actions="setpoint", progress=False)
    ds = minari.load_dataset("colregs/setpoint-vo-v0")
    assert ds.spec.env_spec.kwargs["action"] == {"kind": "setpoint"} and ds.spec.env_spec.kwargs["decision_steps"] == 1
    ep, meta, _ = _replay(ds, 0)
    # The set-point form: course [rad] and speed [m/s] as float64, the native episode's length in 0.1 s steps.
    assert ep.actions.dtype == np.float64 and np.all(ep.actions[:, 1] >= 0.0)
    native = cg.simulate(cg.scenarios.thesis(meta["scenario_name"].removeprefix("thesis/")), "vo")
    assert len(ep.actions) == len(native) - 1
    with pytest.raises(cg.InvalidValueError, match="actions"):
        minari_export.generate(1, "colregs/bad-v0", policy="vo", suite="thesis", actions="rudder", progress=False)
    with pytest.raises(cg.InvalidValueError, match="actions"):
        datasets.generate(1, tmp_path / "d.jsonl", policy="vo", actions="env", progress=False)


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


@pytest.mark.filterwarnings("ignore:.*no observation statistics:UserWarning")  # an untrained bare model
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


def test_plain_torch_bc_on_a_dataset_acts_on_the_envs_id():
    # docs/clients.md's plain-torch recipe: (observation, action) pairs from the episodes, an MLP fitted
    # by least squares, then run on gymnasium.make("colregs_gym/Encounter-v2") as it is.
    torch = pytest.importorskip("torch")
    import gymnasium as gym

    from colregs_gym.tools import minari as minari_export

    minari_export.generate(4, "colregs/torch-bc-v0", policy="vo", random_config=_SHORT, progress=False)
    ds = minari.load_dataset("colregs/torch-bc-v0")
    obs = torch.as_tensor(np.concatenate([ep.observations[:-1] for ep in ds.iterate_episodes()]))
    act = torch.as_tensor(np.concatenate([ep.actions for ep in ds.iterate_episodes()]))
    torch.manual_seed(0)
    net = torch.nn.Sequential(torch.nn.Linear(obs.shape[1], 64), torch.nn.Tanh(), torch.nn.Linear(64, 2), torch.nn.Tanh())
    opt = torch.optim.Adam(net.parameters(), lr=3e-3)
    first = None
    for _ in range(60):
        loss = torch.nn.functional.mse_loss(net(obs), act)
        first = loss.item() if first is None else first
        opt.zero_grad()
        loss.backward()
        opt.step()
    assert loss.item() < first
    env = gym.make("colregs_gym/Encounter-v2")
    o, _ = env.reset(seed=0)
    for _ in range(20):
        with torch.no_grad():
            a = net(torch.as_tensor(o)[None])[0].numpy()
        assert env.action_space.contains(a)
        o, *_ = env.step(a)
