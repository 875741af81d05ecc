"""ColregsVecEnv (stable-baselines3) against SB3's own reference vectoriser, ``DummyVecEnv`` over
``gymnasium.make``: same observations, rewards, dones, ``terminal_observation`` and
``TimeLimit.truncated``; SB3's wrappers and a short PPO run; the VecEnv attribute API."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

import gymnasium as gym  # noqa: E402
from stable_baselines3.common.monitor import Monitor  # noqa: E402
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecMonitor, VecNormalize  # noqa: E402

import colregs_gym as cg  # noqa: E402
from colregs_gym.adapters.sb3 import ColregsVecEnv  # noqa: E402


def empty_sea(duration_s: float) -> dict:
    s = cg.scenarios.thesis("head_on").data
    s["targets"] = []
    s["duration_s"] = duration_s
    s["own_ship"]["waypoints_m"] = [[0.0, 0.0], [20_000.0, 0.0]]
    return s


CASES = {
    # Head-on with short decisions: most episodes end in collision (terminated).
    "terminated": ("colregs_gym/HeadOn-v2", {"decision_steps": 20}),
    # An empty sea for 30 s: every episode is truncated at the duration.
    "truncated": ("colregs_gym/Encounter-v2",
                  {"decision_steps": 10, "source": {"type": "fixed", "scenario": empty_sea(30.0)}}),
    "discrete": ("colregs_gym/CrossingRight-v2", {"decision_steps": 30, "action": {"kind": "discrete"}}),
    "random": ("colregs_gym/Encounter-v2", {"decision_steps": 40}),
}


def dummy(env_id, n, seed, **config):
    venv = DummyVecEnv([lambda: gym.make(env_id, **config) for _ in range(n)])
    venv.seed(seed)
    return venv


def sample_actions(venv: VecEnv, steps: int, seed: int):
    space = venv.action_space
    rng = np.random.default_rng(seed)
    if isinstance(space, gym.spaces.Discrete):
        return rng.integers(0, space.n, (steps, venv.num_envs))
    return rng.uniform(-1.0, 1.0, (steps, venv.num_envs, 2)).astype(np.float32)


@pytest.mark.parametrize("case", list(CASES))
def test_colregs_vec_env_returns_what_dummy_vec_env_returns(case):
    env_id, config = CASES[case]
    n = 3
    ours, ref = ColregsVecEnv(env_id, num_envs=n, seed=7, **config), dummy(env_id, n, 7, **config)
    assert ours.observation_space == ref.observation_space and ours.action_space == ref.action_space
    o1, o2 = ours.reset(), ref.reset()
    assert o1.dtype == o2.dtype == np.float32 and o1.tobytes() == o2.tobytes()
    dones = {"terminated": 0, "truncated": 0}
    for a in sample_actions(ours, 150, seed=1):
        obs1, rew1, done1, infos1 = ours.step(a)
        obs2, rew2, done2, infos2 = ref.step(a)
        assert obs1.tobytes() == obs2.tobytes()
        assert rew1.dtype == rew2.dtype == np.float32 and rew1.tobytes() == rew2.tobytes()
        assert np.array_equal(done1, done2)
        for i in range(n):
            i1, i2 = infos1[i], infos2[i]
            assert i1["rewards"] == i2["rewards"]
            assert i1.get("TimeLimit.truncated", False) == i2["TimeLimit.truncated"]
            assert ("terminal_observation" in i1) == ("terminal_observation" in i2) == bool(done2[i])
            if done2[i]:
                assert i1["terminal_observation"].tobytes() == i2["terminal_observation"].tobytes()
                assert ours.observation_space.contains(i1["terminal_observation"])
                for key in ("colregs", "collision", "goal"):
                    assert i1[key] == i2[key]
                dones["truncated" if i2["TimeLimit.truncated"] else "terminated"] += 1
    if case in ("terminated", "truncated"):
        assert dones[case] >= n
    if case == "truncated":  # nothing to hit and the goal out of reach
        assert dones["terminated"] == 0
    ours.close()
    ref.close()


@pytest.mark.parametrize("case", ["terminated", "truncated"])
def test_without_term_infos_only_the_ending_envs_get_an_info(case):
    """term_infos=False: the same steps, and the ending envs' infos (their terms included) as with
    the default; the other envs' infos are empty."""
    env_id, config = CASES[case]
    full = ColregsVecEnv(env_id, num_envs=3, seed=5, **config)
    lean = ColregsVecEnv(env_id, num_envs=3, seed=5, term_infos=False, **config)
    assert full.reset().tobytes() == lean.reset().tobytes()
    ended = 0
    for a in sample_actions(full, 120, seed=2):
        o1, r1, d1, i1 = full.step(a)
        o2, r2, d2, i2 = lean.step(a)
        assert o1.tobytes() == o2.tobytes() and r1.tobytes() == r2.tobytes() and np.array_equal(d1, d2)
        for i in range(3):
            if d1[i]:
                ended += 1
                assert i2[i].keys() == i1[i].keys()
                for key, value in i1[i].items():
                    assert np.array_equal(i2[i][key], value) if key == "terminal_observation" else i2[i][key] == value
            else:
                assert i2[i] == {}
    assert ended >= 3


def test_vec_monitor_sees_the_episodes():
    env_id, config = CASES["terminated"]
    venv = VecMonitor(ColregsVecEnv(env_id, num_envs=2, seed=0, **config))
    venv.reset()
    returns, lengths, seen = np.zeros(2), np.zeros(2, int), 0
    for a in sample_actions(venv, 120, seed=3):
        _, rew, done, infos = venv.step(a)
        returns += rew
        lengths += 1
        for i in np.flatnonzero(done):
            ep = infos[i]["episode"]
            assert ep["l"] == lengths[i]
            assert ep["r"] == pytest.approx(returns[i], rel=1e-5, abs=1e-5)
            returns[i], lengths[i] = 0.0, 0
            seen += 1
    assert seen >= 2


def test_ppo_trains_a_few_hundred_steps_through_vec_normalize():
    """PPO runs its updates on the native vector env through VecNormalize: every policy weight moves
    (its gradient reached them), the losses are finite (the rollout's observations, rewards and
    advantages were), and VecNormalize saw every observation. (A few hundred steps teach nothing
    measurable; the training smoke tests and docs/results.md are about learning.)"""
    import torch
    from stable_baselines3 import PPO

    torch.set_num_threads(1)  # tiny updates: torch's thread pool only fights for the 2 shared cores
    venv = VecNormalize(VecMonitor(ColregsVecEnv("colregs_gym/Encounter-v2", num_envs=4, seed=0, decision_steps=20)))
    model = PPO("MlpPolicy", venv, n_steps=32, batch_size=64, n_epochs=2, device="cpu", seed=0, verbose=0)
    before = {k: v.clone() for k, v in model.policy.state_dict().items()}
    model.learn(total_timesteps=256)
    assert model.num_timesteps >= 256
    after = model.policy.state_dict()
    moved = [k for k in before if not torch.equal(before[k], after[k])]
    assert set(moved) == set(before), f"weights that did not move: {set(before) - set(moved)}"
    logged = model.logger.name_to_value
    assert all(np.isfinite(logged[k]) for k in ("train/loss", "train/value_loss", "train/policy_gradient_loss"))
    assert venv.obs_rms.count > 256  # VecNormalize saw every observation
    obs = venv.reset()
    action, _ = model.predict(obs, deterministic=True)
    assert action.shape == (4, 2) and np.all(np.abs(action) <= 1.0)


def test_seed_applies_at_the_next_reset_with_seed_plus_i():
    venv = ColregsVecEnv("colregs_gym/Encounter-v2", num_envs=3)
    assert venv.seed(40) == [40, 41, 42]
    obs = venv.reset()
    for i in range(3):
        assert obs[i].tobytes() == cg.ColregsEnv().reset(seed=40 + i)[0].tobytes()
    # The seeds are used once: the next reset continues the streams (as DummyVecEnv's envs do).
    ref = dummy("colregs_gym/Encounter-v2", 3, 40)
    ref.reset()
    assert venv.reset().tobytes() == ref.reset().tobytes()


def test_set_options_forces_a_case():
    venv = ColregsVecEnv("colregs_gym/Imazu-v2", num_envs=2, seed=0)
    venv.set_options({"case": 3})
    venv.reset()
    want = cg.scenarios.imazu(3).data["targets"]
    assert [s.data["targets"] for s in venv.env_method("scenario")] == [want, want]


def test_get_attr_set_attr_env_method_and_env_is_wrapped():
    env_id = "colregs_gym/CrossingLeft-v2"
    venv = ColregsVecEnv(env_id, num_envs=3, seed=2)
    venv.reset()
    single = gym.make(env_id, record_tracks=False)  # the vector env keeps no record by default
    assert venv.get_attr("render_mode") == [None] * 3
    assert venv.get_attr("observation_space", indices=[0, 2]) == [single.observation_space] * 2
    assert [s.id for s in venv.get_attr("spec")] == [env_id] * 3
    assert venv.get_attr("config", indices=1) == [single.unwrapped.config]
    venv.set_attr("difficulty", 0.5, indices=[1])
    assert venv.get_attr("difficulty", indices=1) == [0.5]
    with pytest.raises(AttributeError):
        venv.get_attr("difficulty", indices=0)
    assert not venv.has_attr("difficulty")
    venv.set_attr("difficulty", 0.7)
    assert venv.has_attr("difficulty") and venv.get_attr("difficulty") == [0.7] * 3
    scenarios = venv.env_method("scenario")
    assert [s.data for s in scenarios] == [single.unwrapped.scenario.data] * 3
    reports = venv.env_method("colregs_report", indices=[0])
    assert len(reports) == 1 and {"collision", "overall", "pairs"} <= set(reports[0])
    hist = venv.env_method("history", indices=2)[0]
    assert hist["own"].shape == (0, 6)  # no record by default
    with_tracks = ColregsVecEnv(env_id, num_envs=1, seed=2, record_tracks=True)
    with_tracks.reset()
    assert with_tracks.env_method("history")[0]["own"].shape == (1, 6)  # the reset sample only
    with pytest.raises(cg.ColregsError, match="nope"):
        venv.env_method("nope")
    assert venv.env_is_wrapped(Monitor) == [False] * 3


def test_rendering_tiles_the_frames():
    venv = ColregsVecEnv("colregs_gym/HeadOn-v2", num_envs=2, seed=0, render_mode="rgb_array")
    venv.reset()
    frames = venv.get_images()
    assert len(frames) == 2 and all(f.shape == (600, 600, 3) and f.dtype == np.uint8 for f in frames)
    assert venv.render().ndim == 3
    assert ColregsVecEnv("colregs_gym/HeadOn-v2", num_envs=2).get_images() == [None, None]


def test_an_unknown_id_is_refused():
    with pytest.raises(cg.UnknownNameError, match="Nowhere"):
        ColregsVecEnv("colregs_gym/Nowhere-v2")
