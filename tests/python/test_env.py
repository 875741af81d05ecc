"""ColregsEnv: Gymnasium's and SB3's checkers, registration, config errors, spaces, actions, seeding,
the zero action, pickling, the subprocess vectoriser and rendering.

Expected numbers come from Gymnasium's and SB3's checkers, the documented contracts (the class
docstring, ``docs/environment.md``, the scoring reference) or an independent computation here.
"""

from __future__ import annotations

import importlib
import json
import math
import os
import pickle
import re
import warnings
from pathlib import Path

# With pygame installed, check_env also opens render_mode="human" windows. Headless, SDL would pick its
# "offscreen" (EGL) driver, whose libraries crash a later import of triton (torch.optim) in the same
# process; the dummy driver needs no display and loads nothing.
os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from gymnasium.utils.env_match import check_environments_match
from gymnasium.utils.seeding import np_random as gym_np_random

import colregs_gym as cg
from colregs_gym import _core

IDS = list(cg.ENV_IDS)
#: Settings of the checks: both action spaces, and a range-finder observation.
VARIANTS = {
    "continuous": {},
    "discrete": {"action": {"kind": "discrete"}},
    "sectors16": {"observation": {"sectors": 16}},
}
#: The decision period of the presets: decision_steps (default 5) times dt = 0.1 s [s].
DECISION_PERIOD_S = 5 * 0.1


def empty_sea(duration_s: float = 30.0) -> dict:
    """A scenario without targets whose last waypoint is out of reach within ``duration_s``."""
    s = cg.scenarios.thesis("head_on").data
    s["targets"] = []
    s["duration_s"] = duration_s
    s["own_ship"]["waypoints_m"] = [[0.0, 0.0], [20_000.0, 0.0]]
    return s


def rollout(env, actions, seed=None, reset=True):
    """Steps ``env`` through ``actions`` (stopping at an episode end); returns the trajectory."""
    out = {"obs": [], "rewards": [], "flags": [], "infos": []}
    if reset:
        obs, info = env.reset(seed=seed)
        out["obs"].append(obs)
    for a in actions:
        obs, r, te, tr, info = env.step(a)
        out["obs"].append(obs)
        out["rewards"].append(r)
        out["flags"].append((te, tr))
        out["infos"].append(info)
        if te or tr:
            break
    return out


def assert_same_trajectory(a, b):
    assert len(a["obs"]) == len(b["obs"])
    for x, y in zip(a["obs"], b["obs"], strict=True):
        assert x.tobytes() == y.tobytes()
    assert a["rewards"] == b["rewards"]  # bit-identical floats
    assert a["flags"] == b["flags"]
    assert a["infos"] == b["infos"]


def random_actions(space, n, seed=0):
    space = type(space)(**_space_args(space))
    space.seed(seed)
    return [space.sample() for _ in range(n)]


def _space_args(space):
    if isinstance(space, gym.spaces.Discrete):
        return {"n": int(space.n)}
    return {"low": space.low, "high": space.high, "dtype": space.dtype}


# -- checkers -------------------------------------------------------------------------------------


@pytest.mark.parametrize("variant", list(VARIANTS))
@pytest.mark.parametrize("env_id", IDS)
def test_gymnasium_and_sb3_checkers_pass_without_warnings(env_id, variant):
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = gym.make(env_id, **VARIANTS[variant])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        gym_check_env(env.unwrapped)
        sb3_check_env(env.unwrapped, warn=True)
    assert [str(w.message) for w in caught] == []


def test_the_checkers_also_pass_with_a_render_mode():
    env = gym.make("colregs_gym/Combined-v2", render_mode="rgb_array", render_config={"width": 64, "height": 48})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        gym_check_env(env.unwrapped)
    assert [str(w.message) for w in caught] == []


# -- registration ---------------------------------------------------------------------------------


def test_every_id_is_registered_namespaced_and_versioned():
    assert len(IDS) == 8
    for env_id in IDS:
        spec = gym.spec(env_id)
        assert spec.namespace == "colregs_gym" and spec.version == 2
        assert spec.entry_point == "colregs_gym.registration:make_env"
        assert spec.vector_entry_point == "colregs_gym.vector:ColregsVectorEnv"
        assert spec.kwargs == cg.ENV_IDS[env_id]


def test_registration_is_idempotent():
    before = {k: v for k, v in gym.registry.items() if k.startswith("colregs_gym/")}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        cg.register_envs()
        cg.register_envs()
        importlib.import_module("colregs_gym")
        importlib.reload(importlib.import_module("colregs_gym.registration")).register_envs()
    assert [str(w.message) for w in caught] == []  # Gymnasium warns when an id is overridden
    after = {k: v for k, v in gym.registry.items() if k.startswith("colregs_gym/")}
    assert after == before


def test_registration_adds_no_time_limit():
    for env_id in IDS:
        env = gym.make(env_id)
        assert env.spec.max_episode_steps is None
        w = env
        while isinstance(w, gym.Wrapper):
            assert not isinstance(w, gym.wrappers.TimeLimit), env
            w = w.env


@pytest.mark.parametrize("decision_steps", [5, 7, 1])
def test_the_core_truncates_at_the_scenario_duration(decision_steps):
    # 30 s at dt = 0.1 s is 300 simulation steps: ceil(300 / decision_steps) env steps.
    expected = math.ceil(300 / decision_steps)
    env = gym.make("colregs_gym/Encounter-v2", source={"type": "fixed", "scenario": empty_sea(30.0)},
                   decision_steps=decision_steps)
    traj = rollout(env, [np.zeros(2, np.float32)] * (expected + 5), seed=0)
    assert len(traj["flags"]) == expected
    assert traj["flags"][-1] == (False, True)
    assert all(f == (False, False) for f in traj["flags"][:-1])
    t = env.unwrapped.history()["t"]
    assert t[-1] == pytest.approx(30.0)
    with pytest.raises(gym.error.ResetNeeded):
        env.step(np.zeros(2, np.float32))


# -- config ---------------------------------------------------------------------------------------


def test_make_takes_the_whole_config():
    cfg = _core.env_config_defaults()
    cfg["source"] = {"type": "imazu", "case": 7, "own_speed_mps": 6.0, "meeting_time_s": 120.0}
    cfg["decision_steps"] = 3
    cfg["action"].update(kind="discrete", course_cells=7, speed_cells=3, max_course_offset_deg=60.0)
    cfg["observation"].update(max_targets=2, sectors=8, sector_range_m=300.0)
    cfg["risk"]["horizon_s"] = 200.0
    cfg["reward"]["weights"]["collision"] = 3.0
    cfg["classifier"] = "thesis"
    cfg["record_tracks"] = False
    env = gym.make("colregs_gym/Imazu-v2", **cfg)
    assert env.unwrapped.config == cfg
    # The spaces follow: Discrete(7 · 3); 11 own + 19 per target slot + 8 sectors (class docstring).
    assert env.action_space == gym.spaces.Discrete(21)
    assert env.observation_space.shape == (12 + 19 * 2 + 8,)
    env.reset(seed=0)
    assert env.unwrapped.scenario.data["targets"] == cg.scenarios.imazu(7, 6.0, 120.0).data["targets"]


@pytest.mark.parametrize(
    "kwargs, named",
    [
        ({"decision_steps": 0}, "decision_steps"),
        ({"decision_steps": 10_001}, "decision_steps"),
        ({"decision_steps": "5"}, "decision_steps"),
        ({"decision_steps": float("nan")}, "decision_steps"),
        ({"record_tracks": "no"}, "record_tracks"),  # a bool is not read by truthiness
        ({"reward": {"weights": {"goal": "x"}}}, r"at `reward\.weights\.goal`: invalid type: string"),
        ({"reward": {"weights": {"goal": float("inf")}}}, r"reward\.weights\.goal"),
        ({"reward": {"weights": {"goal": object()}}}, r"reward\.weights\.goal"),
        ({"observation": {"max_targets": 99}}, "max_targets"),
        ({"observation": {"sectors": 361}}, "sectors"),
        ({"observation": {"max_rang_m": 10}}, "max_rang_m"),
        ({"typo": 1}, "typo"),
        ({"reward": {"weights": {"nope": 1}}}, "nope"),
        ({"action": {"kind": "discrete", "course_cells": 4}}, "course_cells"),
        ({"action": {"max_course_offset_deg": 0}}, "max_course_offset_deg"),
        ({"action": {"kind": "wobbly"}}, "wobbly"),
        ({"source": {"type": "thesis", "name": "nowhere"}}, "nowhere"),
        ({"source": {"type": "imazu", "case": 23}}, "case"),
        ({"source": {"type": "lottery"}}, "lottery"),
        ({"risk": {"safe_distance_m": 10.0}}, "safe_distance_m"),
        ({"classifier": "psychic"}, "psychic"),
        ({"scoring": {"nope": 1}}, "nope"),
        ({"render_config": {"width": 5}}, "width"),
        ({"render_config": {"wdth": 320}}, "wdth"),
    ],
)
def test_a_bad_config_raises_a_value_error_naming_the_field(kwargs, named):
    with pytest.raises(cg.ColregsError, match=named) as e:
        gym.make("colregs_gym/HeadOn-v2", **kwargs)
    assert isinstance(e.value, ValueError)


def test_a_bad_render_mode_is_refused():
    # Through gymnasium.make Gymnasium warns first (an error under -W error); the env itself refuses.
    with pytest.raises(cg.InvalidValueError, match="render_mode"):
        cg.ColregsEnv(render_mode="vr")
    if "human" not in cg.ColregsEnv.metadata["render_modes"]:  # pygame is not installed
        with pytest.raises(cg.InvalidValueError, match="pygame"):
            cg.ColregsEnv(render_mode="human")


# -- spaces, observations, rewards, infos ----------------------------------------------------------


def _check_step_types(env, obs, r, te, tr, info, final):
    assert obs.dtype == np.float32 and obs.shape == env.observation_space.shape
    assert np.all(np.isfinite(obs))
    assert env.observation_space.contains(obs)
    assert type(r) is float and type(te) is bool and type(tr) is bool
    assert list(info["rewards"]) == list(_core.reward_term_names())
    assert all(type(v) is float for v in info["rewards"].values())
    # The terms are float32 in the core's buffers; the reward is their float64 sum.
    assert abs(math.fsum(info["rewards"].values()) - r) <= 1e-5
    assert type(info["collision"]) is bool and type(info["goal"]) is bool
    assert ("colregs" in info) == final


@pytest.mark.parametrize("variant", list(VARIANTS))
@pytest.mark.parametrize("env_id", IDS)
def test_observations_stay_in_the_box_over_long_random_rollouts(env_id, variant):
    env = gym.make(env_id, **VARIANTS[variant])
    rng = np.random.default_rng(1)
    if isinstance(env.action_space, gym.spaces.Box):
        # Three times the box, so most actions are out of it and clipped.
        actions = rng.uniform(-3.0, 3.0, (1500, 2)).astype(np.float32)
    else:
        actions = rng.integers(0, env.action_space.n, 1500)
    obs, info = env.reset(seed=1)
    _check_step_types(env, obs, 0.0, False, False, info, final=False)
    episodes = 0
    for a in actions:
        obs, r, te, tr, info = env.step(a)
        _check_step_types(env, obs, r, te, tr, info, final=te or tr)
        if te or tr:
            episodes += 1
            obs, info = env.reset()
            _check_step_types(env, obs, 0.0, False, False, info, final=False)
    assert episodes >= 1


#: The fuzz finding of 2026-12-24: coastal:harbour with dt_s 5.1 s, at which the integration diverges.
DIVERGING = Path(__file__).parents[2] / "fuzz" / "regressions" / "scenario_json" / "rk4-dt-5.1-diverges.json"


def test_a_state_that_stops_being_finite_is_an_error_naming_it_not_an_observation():
    source = {"type": "fixed", "scenario": json.loads(DIVERGING.read_text())}
    env = gym.make("colregs_gym/Encounter-v2", source=source)
    first, _ = env.reset(seed=0)
    obs = first
    with pytest.raises(cg.InvalidValueError) as e:
        for _ in range(20):
            assert env.observation_space.contains(obs), obs  # the check a NaN would fail
            obs, r, te, tr, _ = env.step(np.zeros(2, np.float32))
            assert math.isfinite(r) and not (te or tr)
    message = str(e.value)
    assert "state of the own ship" in message and ("NaN" in message or "inf" in message), message
    assert "dt_s" in message and "5.1" in message, message
    # The episode has ended; a reset starts it afresh.
    with pytest.raises(gym.error.ResetNeeded):
        env.step(np.zeros(2, np.float32))
    again, _ = env.reset(seed=0)
    assert again.tobytes() == first.tobytes()
    # The vector env names the env too.
    venv = cg.ColregsVectorEnv(num_envs=2, source=source)
    venv.reset(seed=0)
    with pytest.raises(cg.InvalidValueError, match=r"env 0\.state of the own ship"):
        for _ in range(20):
            venv.step(np.zeros((2, 2), np.float32))


def test_the_reset_info_has_the_step_keys_with_zero_terms():
    obs, info = gym.make("colregs_gym/HeadOn-v2").reset(seed=0)
    assert info["rewards"] == {name: 0.0 for name in _core.reward_term_names()}
    assert info["collision"] is False and info["goal"] is False


def test_the_reward_is_the_weighted_sum_of_its_terms():
    # Doubling one weight doubles that term and nothing else (reward = Σ w_k x_k, class docstring).
    actions = random_actions(gym.spaces.Box(-1, 1, (2,), np.float32), 60, seed=3)
    base = rollout(gym.make("colregs_gym/CrossingRight-v2"), actions, seed=0)
    w = _core.env_config_defaults()["reward"]["weights"]
    doubled = {"weights": {"risk": 2 * w["risk"]}}
    twice = rollout(gym.make("colregs_gym/CrossingRight-v2", reward=doubled), actions, seed=0)
    for a, b in zip(base["infos"], twice["infos"], strict=True):
        assert b["rewards"]["risk"] == pytest.approx(2 * a["rewards"]["risk"], rel=1e-6)
        for name in _core.reward_term_names():
            if name != "risk":
                assert b["rewards"][name] == a["rewards"][name]
    zero = rollout(gym.make("colregs_gym/CrossingRight-v2", reward={"weights": {k: 0.0 for k in w}}), actions, seed=0)
    assert all(r == 0.0 for r in zero["rewards"])


def test_the_final_colregs_report_has_the_documented_shape():
    # The scoring reference §7: per episode a collision flag, the minimum range, an overall score in
    # [0, 1] (0 on collision), a wiggle count, per-rule summaries and one entry per target.
    for env_id, expect_collision in [("colregs_gym/HeadOn-v2", True), ("colregs_gym/Combined-v2", None)]:
        env = gym.make(env_id)
        traj = rollout(env, [np.zeros(2, np.float32)] * 1000, seed=0)
        info = traj["infos"][-1]
        rep = info["colregs"]
        assert {"collision", "overall", "wiggles", "rules", "pairs"} <= set(rep)
        assert isinstance(rep["collision"], bool) and rep["collision"] == info["collision"]
        assert 0.0 <= rep["overall"] <= 1.0
        assert isinstance(rep["wiggles"], int) and rep["wiggles"] >= 0
        assert len(rep["pairs"]) == env.unwrapped.scenario.n_targets
        assert [p["target"] for p in rep["pairs"]] == list(range(len(rep["pairs"])))
        assert rep["min_range_m"] == pytest.approx(min(p["r_cpa_m"] for p in rep["pairs"]))
        if expect_collision is not None:
            assert rep["collision"] is expect_collision
        if rep["collision"]:
            assert rep["overall"] == 0.0
            assert rep["collision_target"] == env.unwrapped.history()["contact"]["target"]
        assert rep == env.unwrapped.colregs_report()


# -- actions ---------------------------------------------------------------------------------------


BAD_BOX_ACTIONS = {
    "three values": np.zeros(3, np.float32),
    "a row": np.zeros((1, 2), np.float32),
    "a scalar": np.float32(0.0),
    "empty": [],
    "None": None,
    "strings": ["a", "b"],
    "numeric strings": np.array(["0", "0"]),
    "one string": "00",
    "booleans": np.array([True, False]),
    "complex": np.array([1j, 0]),
    "NaN": np.array([np.nan, 0.0], np.float32),
    "inf": np.array([0.0, np.inf]),
    "-inf": [-np.inf, 0.0],
    "a dict": {"a": 1},
}


@pytest.mark.parametrize("name", list(BAD_BOX_ACTIONS))
def test_a_bad_action_raises_and_leaves_the_state_untouched(name):
    good = random_actions(gym.spaces.Box(-1, 1, (2,), np.float32), 30, seed=4)
    env, twin = gym.make("colregs_gym/CrossingLeft-v2"), gym.make("colregs_gym/CrossingLeft-v2")
    rollout(env, good[:10], seed=9)
    rollout(twin, good[:10], seed=9)
    with pytest.raises(cg.ColregsError, match="action") as e:
        env.step(BAD_BOX_ACTIONS[name])
    assert isinstance(e.value, ValueError)
    assert_same_trajectory(rollout(env, good[10:], reset=False), rollout(twin, good[10:], reset=False))
    assert len(env.unwrapped.history()["actions"]) == len(twin.unwrapped.history()["actions"])


@pytest.mark.parametrize("bad", [65, -1, 3.5, np.float32(2.0), "3", [1, 2], np.array([[1]]), True, None, np.nan])
def test_a_bad_discrete_action_raises_and_leaves_the_state_untouched(bad):
    env = gym.make("colregs_gym/HeadOn-v2", action={"kind": "discrete"})
    twin = gym.make("colregs_gym/HeadOn-v2", action={"kind": "discrete"})
    assert env.action_space == gym.spaces.Discrete(13 * 5)
    good = random_actions(env.action_space, 20, seed=2)
    rollout(env, good[:5], seed=0)
    rollout(twin, good[:5], seed=0)
    with pytest.raises(cg.ColregsError, match="action"):
        env.step(bad)
    assert_same_trajectory(rollout(env, good[5:], reset=False), rollout(twin, good[5:], reset=False))


def test_discrete_actions_accept_numpy_and_python_integers():
    env = gym.make("colregs_gym/HeadOn-v2", action={"kind": "discrete"})
    twin = gym.make("colregs_gym/HeadOn-v2", action={"kind": "discrete"})
    ks = [0, 64, 32, 7, 50]
    a = rollout(env, [int(k) for k in ks], seed=0)
    b = rollout(twin, [np.array([k], dtype=np.int32) if i % 2 else np.int64(k) for i, k in enumerate(ks)], seed=0)
    assert_same_trajectory(a, b)


def test_out_of_box_actions_are_clipped():
    rng = np.random.default_rng(5)
    raw = [rng.uniform(-4, 4, 2) for _ in range(60)]
    raw[3] = np.array([1e40, -1e300])  # finite, beyond float32's range
    raw[4] = np.array([7, -9], dtype=np.int64)
    clipped = [np.clip(a, -1, 1).astype(np.float32) for a in raw]
    env, twin = gym.make("colregs_gym/Combined-v2"), gym.make("colregs_gym/Combined-v2")
    assert_same_trajectory(rollout(env, raw, seed=0), rollout(twin, clipped, seed=0))


def test_the_zero_action_is_path_following():
    # The zero action is pure LOS path following at cruise speed (class docstring): with it the own
    # ship meets the head-on target when colregs_gym.simulate(..., "los") does.
    ep = cg.simulate("thesis:head_on", "los")
    assert ep.collision
    env = gym.make("colregs_gym/HeadOn-v2")
    traj = rollout(env, [np.zeros(2, np.float32)] * 1000, seed=0)
    assert traj["flags"][-1] == (True, False)
    info = traj["infos"][-1]
    assert info["collision"] and info["rewards"]["collision"] < 0
    contact = env.unwrapped.history()["contact"]
    assert abs(contact["t"] - ep.contact["t"]) <= DECISION_PERIOD_S
    assert contact["target"] == ep.contact["target"]
    # The same with the discrete zero cell, (speed_cells // 2) · course_cells + course_cells // 2.
    denv = gym.make("colregs_gym/HeadOn-v2", action={"kind": "discrete"})
    dtraj = rollout(denv, [(5 // 2) * 13 + 13 // 2] * 1000, seed=0)
    assert [o.tobytes() for o in dtraj["obs"]] == [o.tobytes() for o in traj["obs"]]


def test_step_before_reset_and_after_the_end_is_refused():
    env = gym.make("colregs_gym/HeadOn-v2")
    with pytest.raises(gym.error.ResetNeeded):
        env.step(np.zeros(2, np.float32))
    raw = cg.ColregsEnv(source={"type": "thesis", "name": "head_on"})
    with pytest.raises(gym.error.ResetNeeded):
        raw.step(np.zeros(2, np.float32))
    rollout(raw, [np.zeros(2, np.float32)] * 1000, seed=0)
    with pytest.raises(gym.error.ResetNeeded):
        raw.step(np.zeros(2, np.float32))


# -- seeding ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("env_id", IDS)
def test_the_same_seed_gives_bit_identical_episodes(env_id):
    actions = random_actions(gym.spaces.Box(-1, 1, (2,), np.float32), 400, seed=8)
    a = rollout(gym.make(env_id), actions, seed=123)
    b = rollout(gym.make(env_id), actions, seed=123)
    assert_same_trajectory(a, b)
    # Gymnasium's own tool agrees (reset and step with its seeded random actions).
    check_environments_match(gym.make(env_id).unwrapped, gym.make(env_id).unwrapped, num_steps=50, seed=4)


def test_different_seeds_give_different_episodes():
    env = gym.make("colregs_gym/Encounter-v2")
    scenarios = []
    for seed in range(5):
        env.reset(seed=seed)
        scenarios.append(env.unwrapped.scenario.data)
    assert all(scenarios[i] != scenarios[j] for i in range(5) for j in range(i))
    obs = [env.reset(seed=s)[0].tobytes() for s in (0, 1)]
    assert obs[0] != obs[1]
    imazu = gym.make("colregs_gym/Imazu-v2")
    cases = set()
    for seed in range(12):
        imazu.reset(seed=seed)
        cases.add(json.dumps(imazu.unwrapped.scenario.data["targets"]))
    assert len(cases) > 1  # the case is drawn from the seed


def test_reset_without_a_seed_continues_deterministically():
    actions = random_actions(gym.spaces.Box(-1, 1, (2,), np.float32), 200, seed=1)

    def three_episodes():
        env = gym.make("colregs_gym/Encounter-v2", decision_steps=25)
        runs = [rollout(env, actions, seed=42)]
        runs += [rollout(env, actions) for _ in range(2)]
        return runs, env

    a, env = three_episodes()
    b, _ = three_episodes()
    for x, y in zip(a, b, strict=True):
        assert_same_trajectory(x, y)
    assert a[1]["obs"][0].tobytes() != a[0]["obs"][0].tobytes()  # a new scenario, not a replay


def test_an_unseeded_first_reset_is_random():
    firsts = {gym.make("colregs_gym/Encounter-v2").reset()[0].tobytes() for _ in range(3)}
    assert len(firsts) == 3


def test_reset_seeds_np_random():
    env = gym.make("colregs_gym/Imazu-v2")
    env.reset(seed=7)
    expected, _ = gym_np_random(7)
    assert env.unwrapped.np_random_seed == 7
    assert env.unwrapped.np_random.random() == expected.random()
    env.reset(seed=np.uint32(7))  # numpy integers are accepted as seeds
    assert env.unwrapped.np_random_seed == 7


@pytest.mark.parametrize("seed", [-1, 1.5, "3", True])
def test_a_bad_seed_is_refused(seed):
    with pytest.raises(cg.InvalidValueError, match="seed"):
        cg.ColregsEnv().reset(seed=seed)


@pytest.mark.parametrize("case", range(1, 23))
def test_options_case_gives_the_imazu_case(case):
    env = gym.make("colregs_gym/Imazu-v2")
    env.reset(seed=0, options={"case": case})
    got, want = env.unwrapped.scenario.data, cg.scenarios.imazu(case).data
    assert got["targets"] == want["targets"]
    assert got["own_ship"] == want["own_ship"]


def test_options_case_on_the_thesis_ids_and_bad_cases():
    env = gym.make("colregs_gym/HeadOn-v2")
    for i, name in enumerate(cg.scenarios.thesis_names(), start=1):
        env.reset(options={"case": i})
        assert env.unwrapped.scenario.data["targets"] == cg.scenarios.thesis(name).data["targets"]
    raw = cg.ColregsEnv(source={"type": "imazu"})
    for bad in (0, 23, -1, 2**70, "1", 1.0, True):
        with pytest.raises(cg.ColregsError, match="case"):
            raw.reset(seed=0, options={"case": bad})
    with pytest.raises(cg.ColregsError, match="case"):
        cg.ColregsEnv().reset(options={"case": 1})  # a random source has no cases
    with pytest.raises(cg.ColregsError, match="options"):
        raw.reset(options={"cas": 1})


# -- pickling and the subprocess vectoriser --------------------------------------------------------


@pytest.mark.parametrize("env_id", ["colregs_gym/Encounter-v2", "colregs_gym/Combined-v2"])
def test_a_pickle_round_trip_mid_episode_continues_bit_identically(env_id):
    actions = random_actions(gym.spaces.Box(-1, 1, (2,), np.float32), 400, seed=6)
    env = gym.make(env_id, observation={"sectors": 8}, scoring={"ranges": {"r_pref_m": 150}})
    rollout(env, actions[:25], seed=11)
    clone = pickle.loads(pickle.dumps(env))
    assert type(clone) is type(env) and clone.spec == env.spec
    assert clone.unwrapped.np_random_seed == env.unwrapped.np_random_seed == 11
    assert_same_trajectory(rollout(env, actions[25:], reset=False), rollout(clone, actions[25:], reset=False))
    # The RNG streams came along too: the next unseeded episodes are the same.
    assert_same_trajectory(rollout(env, actions), rollout(clone, actions))
    assert env.unwrapped.np_random.random() == clone.unwrapped.np_random.random()


def test_pickling_a_fresh_and_a_finished_env():
    fresh = pickle.loads(pickle.dumps(cg.ColregsEnv()))
    with pytest.raises(gym.error.ResetNeeded):
        fresh.step(np.zeros(2, np.float32))
    env = cg.ColregsEnv(source={"type": "thesis", "name": "head_on"})
    rollout(env, [np.zeros(2, np.float32)] * 1000, seed=0)
    done = pickle.loads(pickle.dumps(env))
    assert done.colregs_report() == env.colregs_report()
    with pytest.raises(gym.error.ResetNeeded):
        done.step(np.zeros(2, np.float32))


def test_gymnasium_async_vector_env_over_make():
    # The subprocess vectoriser pickles the env constructors and steps ColregsEnvs in other processes;
    # with the same seeds it gives what the native vector env gives.
    n, env_id = 2, "colregs_gym/Encounter-v2"
    actions = random_actions(gym.spaces.Box(-1, 1, (n, 2), np.float32), 30, seed=0)
    asyn = gym.make_vec(env_id, n, vectorization_mode="async", vector_kwargs={"context": "spawn"}, decision_steps=10)
    native = cg.make_vec(env_id, n, decision_steps=10)
    try:
        o1, _ = asyn.reset(seed=3)
        o2, _ = native.reset(seed=3)
        assert np.array_equal(o1, o2)
        for a in actions:
            r1, r2 = asyn.step(a), native.step(a)
            for x, y in zip(r1[:4], r2[:4], strict=True):
                assert np.array_equal(x, y)
    finally:
        asyn.close()
        native.close()


# -- rendering -------------------------------------------------------------------------------------


def test_rgb_array_frames_have_the_default_size_and_change():
    env = gym.make("colregs_gym/CrossingRight-v2", render_mode="rgb_array")
    env.reset(seed=0)
    first = env.render()
    assert first.shape == (600, 600, 3) and first.dtype == np.uint8
    for _ in range(20):
        env.step(np.zeros(2, np.float32))
    later = env.render()
    assert later.shape == (600, 600, 3)
    assert np.count_nonzero(np.any(first != later, axis=2)) > 100  # ships, tracks and time moved


def test_the_render_config_is_honoured():
    env = gym.make("colregs_gym/HeadOn-v2", render_mode="rgb_array", render_config={"width": 320, "height": 240})
    env.reset(seed=0)
    assert env.render().shape == (240, 320, 3)


def test_render_without_a_mode_warns_and_returns_none():
    env = cg.ColregsEnv()
    env.reset(seed=0)
    with pytest.warns(UserWarning, match="render_mode"):
        assert env.render() is None


def test_human_mode_shows_the_frames_in_a_pygame_window():
    pytest.importorskip("pygame", reason="render_mode='human' needs pygame: pip install 'colregs-gym[human]'")
    env = gym.make("colregs_gym/HeadOn-v2", render_mode="human", render_config={"width": 120, "height": 90})
    env.reset(seed=0)
    env.step(np.zeros(2, np.float32))
    assert env.render() is None
    window = env.unwrapped._window
    assert window is not None and window.get_size() == (120, 90)
    env.close()
    assert env.unwrapped._window is None


def test_record_video_writes_an_mp4(tmp_path):
    pytest.importorskip("moviepy", reason="RecordVideo needs moviepy: pip install moviepy")
    env = gym.make("colregs_gym/HeadOn-v2", render_mode="rgb_array", render_config={"width": 160, "height": 160},
                   decision_steps=20)
    env = gym.wrappers.RecordVideo(env, str(tmp_path / "videos"), episode_trigger=lambda i: i == 0,
                                   name_prefix="headon")
    env.reset(seed=0)
    done = False
    while not done:
        _, _, te, tr, _ = env.step(np.zeros(2, np.float32))
        done = te or tr
    env.close()
    videos = list((tmp_path / "videos").glob("headon-episode-0.mp4"))
    assert len(videos) == 1 and videos[0].stat().st_size > 1000


# -- the user guide ----------------------------------------------------------------------------------


def test_the_guide_examples_run():
    guide = Path(__file__).resolve().parents[2] / "docs" / "environment.md"
    blocks = re.findall(r"```python\n(.*?)```", guide.read_text(encoding="utf-8"), flags=re.S)
    assert len(blocks) >= 7
    _one_torch_thread()
    for i, code in enumerate(blocks):
        exec(compile(code, f"docs/environment.md[python block {i}]", "exec"), {"__name__": "__guide__"})


def _one_torch_thread():
    """PPO's tiny updates run ~20x slower with torch's thread pool fighting for 2 shared cores."""
    try:
        import torch
    except ImportError:
        return
    torch.set_num_threads(1)


def test_an_unknown_keyword_argument_is_a_parse_error_and_pythons_type_error():
    # Python's own wording for an unexpected keyword argument, which wrappers that probe a constructor
    # catch (TorchRL's GymEnv passes frameskip); still a ParseError (a ValueError) naming the key.
    with pytest.raises(TypeError, match="unexpected keyword argument 'frameskip'") as e:
        gym.make("colregs_gym/Encounter-v2", frameskip=None)
    assert isinstance(e.value, cg.ParseError) and isinstance(e.value, ValueError)
    assert "decision_steps" in str(e.value)  # what is allowed
    with pytest.raises(cg.ParseError, match="obsrvation"):
        cg.make_vec("colregs_gym/Encounter-v2", 2, obsrvation={})


def test_the_env_config_sensors_reach_a_scripted_pilot():
    env = gym.make("colregs_gym/Imazu-v2", sensors="ais+radar")
    env.reset(seed=0)
    assert env.unwrapped.config["sensors"] == "ais+radar"
    assert env.unwrapped.scenario.data["sensors"] == "ais+radar"
    assert gym.make("colregs_gym/Imazu-v2").unwrapped.config["sensors"] is None
    # Through the env, as natively: a blind own ship's VO sails path following's track.
    d = cg.scenarios.imazu(6).data
    d["sensors"] = {"ais": {}}
    for t in d["targets"]:
        t["ais"] = "none"
    blind = cg.evaluate(cg.Scenario(d), "vo", engine="env")
    assert np.array_equal(blind.own, cg.evaluate(cg.scenarios.imazu(6), "los", engine="env").own)
    with pytest.raises(cg.ColregsError, match="sonar"):
        gym.make("colregs_gym/Imazu-v2", sensors="sonar")


def test_vessel_features_are_opt_in_and_read_the_targets_status_and_length():
    import colregs_gym as cg
    from colregs_gym import _core

    base = _core.obs_features({})
    names = [n for n, *_ in _core.obs_features({"observation": {"vessels": True}})]
    assert len(names) == len(base) + 3 * 4
    assert names[-3:] == ["target3.privileged", "target3.status", "target3.length"]
    sc = {"name": "r18", "duration_s": 100,
          "own_ship": {"position_m": [0, 0], "heading_deg": 0, "speed_mps": 5,
                       "waypoints_m": [[0, 0], [1500, 0]], "cruise_speed_mps": 5},
          "targets": [{"position_m": [500, -500], "heading_deg": 90, "speed_mps": 5,
                       "status": "sailing", "vessel": "kvlcc2"}]}
    env = cg.ColregsEnv(source={"type": "fixed", "scenario": sc}, observation={"vessels": True})
    obs, _ = env.reset(seed=0)
    i = names.index("target0.privileged")
    # Sailing: privileged (Rule 18(a)), status code 1 of 5; the KVLCC2's 320 m over 400 m.
    assert obs[i] == 1.0 and abs(obs[i + 1] - 0.2) < 1e-6 and abs(obs[i + 2] - 0.8) < 1e-6


def test_the_sensed_id_observes_tracks_and_their_quality():
    # One line: AIS and radar at their defaults, the observation from the tracks (issue 24).
    env = gym.make("colregs_gym/SensedEncounter-v2")
    obs, _ = env.reset(seed=3)
    core = env.unwrapped
    assert core.config["sensors"] == "ais+radar"
    names = core.core.obs_names()
    k = core.config["observation"]["max_targets"]
    assert names[-2 * k:] == [f"target{i}.{f}" for i in range(k)
                              for f in ("track_age", "track_position_std")]
    assert obs.shape == env.observation_space.shape == (12 + 19 * k + 2 * k,)
    # After 20 s the own ship has a track of some target (Class A AIS reports every 10 s at these
    # speeds, ITU-R M.1371-5; radar confirms on 2 of 3 scans, 2.5 s apart).
    truth = gym.make("colregs_gym/Encounter-v2")
    t_obs, _ = truth.reset(seed=3)
    present = [names.index(f"target{i}.present") for i in range(k)]
    for _ in range(40):  # 20 s
        obs, *_ = env.step(np.zeros(2, np.float32))
    assert obs[present].sum() >= 1
    # A seen slot's quality is finite, inside its bounds, and its uncertainty positive.
    seen = [i for i in range(k) if obs[present[i]] == 1.0]
    std = [obs[names.index(f"target{i}.track_position_std")] for i in seen]
    assert all(0.0 < s <= 1.0 for s in std), std
    # The episodes are Encounter-v2's: the same targets for the same seed.
    assert core.scenario.data["targets"][0]["position_m"] == \
        truth.unwrapped.scenario.data["targets"][0]["position_m"]
    assert t_obs[present].sum() >= 1
