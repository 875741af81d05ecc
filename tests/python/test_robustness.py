"""Bad input never panics, never raises anything but a ValueError subclass, and never yields a
non-finite or out-of-space observation: seeded single-field mutations of a scenario and of the env
config, run through ``simulate`` and the env with extreme actions."""

from __future__ import annotations

import copy
import math
import random
from collections.abc import Iterator
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import colregs_gym as cg

#: Values a field is replaced by: extremes, zero, signs, wrong types.
VALUES: list[Any] = [
    0, -1, 3, 0.5, 2.0, 100.0, 359.9, -720.0, 1e-9, 1e-300, 1e6, -1e6, 1e308, -1e308,
    "x", None, [], {}, True, [1, 2], [[0, 0], [0, 0]],
]


def leaves(o: Any, path: tuple = ()) -> Iterator[tuple]:
    """Every path into a JSON document (dict keys and list indices), the root excluded."""
    if isinstance(o, dict):
        for k, v in o.items():
            yield from leaves(v, path + (k,))
    elif isinstance(o, list):
        for i, v in enumerate(o):
            yield from leaves(v, path + (i,))
    if path:
        yield path


def mutated(doc: dict, rng: random.Random) -> tuple[dict, tuple, Any]:
    d = copy.deepcopy(doc)
    path = rng.choice(list(leaves(d)))
    parent = d
    for k in path[:-1]:
        parent = parent[k]
    value = rng.choice(VALUES)
    parent[path[-1]] = value
    return d, path, value


def check_obs(env: gym.Env, obs: np.ndarray, what: str) -> None:
    assert np.isfinite(obs).all(), f"{what}: non-finite observation"
    assert env.observation_space.contains(obs), f"{what}: observation outside its space"


EXTREME_ACTIONS = [0.0, 0.5, -1.0, 3.0, 1e30, -1e30]


@pytest.mark.parametrize("seed", range(4))
def test_mutated_scenarios_are_refused_or_run_finite(seed):
    rng = random.Random(seed)
    base = cg.scenarios.random(seed).data
    ran = 0
    for _ in range(40):
        d, path, value = mutated(base, rng)
        what = f"scenario field {path} = {value!r}"
        try:
            ep = cg.simulate(d, policy=rng.choice(["los", "vo", "sbg:improved"]))
        except ValueError:
            continue  # refused (a ColregsError: InvalidValueError, ParseError, ...)
        ran += 1
        assert np.isfinite(ep.own).all() and np.isfinite(ep.targets).all(), what
        assert math.isfinite(ep.colregs["overall"]), what
        env = cg.ColregsEnv(source={"type": "fixed", "scenario": d})
        obs, _ = env.reset(seed=0)
        check_obs(env, obs, what)
        for _ in range(40):
            a = np.array([rng.choice(EXTREME_ACTIONS), rng.choice(EXTREME_ACTIONS)], dtype=np.float32)
            obs, r, terminated, truncated, _ = env.step(a)
            check_obs(env, obs, what)
            assert math.isfinite(r), what
            if terminated or truncated:
                break
    assert ran >= 5, "too few mutations were accepted to test anything"


@pytest.mark.parametrize("seed", range(3))
def test_mutated_env_configs_are_refused_or_step_finite(seed):
    rng = random.Random(100 + seed)
    base = gym.make("colregs_gym/Encounter-v2").unwrapped._core.config()
    ran = 0
    for _ in range(40):
        d, path, value = mutated(base, rng)
        what = f"config field {path} = {value!r}"
        try:
            env = gym.make("colregs_gym/Encounter-v2", **d)
            obs, _ = env.reset(seed=seed)
        except ValueError:
            continue
        ran += 1
        env.action_space.seed(seed)
        check_obs(env, obs, what)
        for _ in range(20):
            obs, r, terminated, truncated, _ = env.step(env.action_space.sample())
            check_obs(env, obs, what)
            assert math.isfinite(r), what
            if terminated or truncated:
                obs, _ = env.reset()
                check_obs(env, obs, what)
    assert ran >= 5, "too few mutations were accepted to test anything"


@pytest.mark.parametrize("mode", ["NextStep", "SameStep"])
def test_mutated_configs_in_the_vector_and_sb3_envs(mode):
    # Option combinations only the vector path meets: autoreset, infos, reports at episode ends, the
    # SB3 adapter's float32 rewards (pytest turns an overflow warning into an error).
    from colregs_gym.adapters.sb3 import ColregsVecEnv

    rng = random.Random(7 if mode == "NextStep" else 8)
    base = gym.make("colregs_gym/Encounter-v2").unwrapped._core.config()
    base["decision_steps"] = 50  # short episodes, so that many end within the run
    ran = 0
    for k in range(80):
        d, path, value = mutated(base, rng)
        what = f"config field {path} = {value!r}"
        try:
            venv = cg.make_vec("colregs_gym/Encounter-v2", 3, autoreset_mode=mode, **d)
        except ValueError:
            continue
        ran += 1
        venv.reset(seed=k)
        venv.action_space.seed(k)
        for _ in range(60):
            obs, rewards, _, _, _ = venv.step(venv.action_space.sample())
            assert np.isfinite(obs).all() and np.isfinite(rewards).all(), what
            assert all(venv.single_observation_space.contains(o) for o in obs), what
        sb3 = ColregsVecEnv("colregs_gym/Encounter-v2", num_envs=2, seed=k, **d)
        sb3.reset()
        for _ in range(60):
            obs, rewards, _, _ = sb3.step(np.stack([sb3.action_space.sample() for _ in range(2)]))
            assert np.isfinite(obs).all() and np.isfinite(rewards).all(), what
    assert ran >= 5, "too few mutations were accepted to test anything"
