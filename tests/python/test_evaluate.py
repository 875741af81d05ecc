"""One evaluation path: every baseline gives the same episode by name, as an object acting through the
Gymnasium env, and through ``simulate`` (the contract of ``colregs_gym.evaluate``)."""

import math

import numpy as np
import pytest

import colregs_gym as cg
from colregs_gym import scenarios
from colregs_gym.baselines import PathFollowing, SetBasedGuidance, VelocityObstacle
from colregs_gym.episode import ARRAYS

BASELINES = {
    "los": PathFollowing,
    "vo:thesis": lambda: VelocityObstacle(preset="thesis"),
    "vo:improved": lambda: VelocityObstacle(preset="improved"),
    "sbg:thesis": lambda: SetBasedGuidance(preset="thesis"),
    "sbg:improved": lambda: SetBasedGuidance(preset="improved"),
}
SUITE = [f"imazu:{i}" for i in range(1, scenarios.IMAZU_CASES + 1)] + [f"random:{i}" for i in range(50)]


def assert_reports_equal(a, b, path="colregs"):
    """COLREGs reports equal to 1e-9 (numbers), exactly otherwise."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), path
        for k in a:
            assert_reports_equal(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_reports_equal(x, y, f"{path}[{i}]")
    elif isinstance(a, float) and not isinstance(a, bool):
        assert isinstance(b, (int, float)) and (a == b or math.isclose(a, b, rel_tol=0, abs_tol=1e-9)), (path, a, b)
    else:
        assert a == b, (path, a, b)


def assert_same_episode(a, b, what):
    for name in ARRAYS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape, f"{what}: {name} shape {x.shape} vs {y.shape}"
        assert np.allclose(x, y, rtol=0, atol=1e-9), f"{what}: {name} differs by {np.max(np.abs(x - y))}"
    assert a.outcome == b.outcome and a.collision == b.collision and a.contact == b.contact, what
    assert math.isclose(a.effort_s, b.effort_s, rel_tol=0, abs_tol=1e-9), what
    assert_reports_equal(a.colregs, b.colregs)


@pytest.mark.parametrize("name", list(BASELINES))
def test_a_baseline_gives_one_episode_by_name_object_env_and_simulate(name):
    for spec in SUITE:
        sc = scenarios.resolve(spec)
        ref = cg.simulate(sc, name)
        by_name = cg.evaluate(sc, name)
        by_object = cg.evaluate(sc, BASELINES[name]())
        through_env = cg.evaluate(sc, BASELINES[name](), engine="env")
        assert_same_episode(by_name, ref, f"{name} on {spec}: evaluate(name) vs simulate")
        assert_same_episode(by_object, ref, f"{name} on {spec}: evaluate(object) vs simulate")
        assert_same_episode(through_env, ref, f"{name} on {spec}: evaluate(object, engine='env') vs simulate")


def test_a_callable_and_the_zero_action_are_path_following():
    # The zero action of the learning action space is LOS path following at cruise speed: a callable
    # that always returns it gives simulate's `los` episode, at any decision period.
    sc = scenarios.imazu(5)
    ref = cg.simulate(sc, "los")
    for decision_steps in (1, 5, 7):
        ep = cg.evaluate(sc, lambda obs: np.zeros(2, np.float32), env_config={"decision_steps": decision_steps})
        assert_same_episode(ep, ref, f"zero action, decision_steps={decision_steps}")
        assert ep.policy.startswith("callable")


def test_evaluate_many_is_evaluate_in_order():
    scs = [scenarios.resolve(s) for s in SUITE[:6]]
    many = cg.evaluate_many(scs, "vo:improved", threads=2)
    for sc, ep in zip(scs, many, strict=True):
        assert_same_episode(ep, cg.evaluate(sc, "vo:improved"), sc.name)


def test_bad_engine_and_policy_are_refused_by_name():
    sc = scenarios.imazu(1)
    with pytest.raises(cg.InvalidValueError, match="engine"):
        cg.evaluate(sc, "los", engine="gpu")
    with pytest.raises(cg.InvalidValueError, match="engine"):
        cg.evaluate(sc, lambda obs: np.zeros(2), engine="native")
    with pytest.raises(cg.UnknownNameError, match="vx"):
        cg.evaluate(sc, "vx:improved")
    with pytest.raises(cg.InvalidValueError, match="policy"):
        cg.evaluate(sc, 42)


def test_a_model_trained_on_another_observation_layout_is_refused_by_name(tmp_path):
    # A model whose observation space differs from what this version's env gives for the config
    # saved beside it (as a model trained on an older env version would): refused before any step.
    import json

    import gymnasium as gym
    from stable_baselines3 import PPO

    from colregs_gym.agents.models import ModelPolicy, save_model

    env = gym.make("colregs_gym/Imazu-v2", observation={"max_targets": 3})
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=64, seed=0, device="cpu")
    config = {"env_id": "colregs_gym/Imazu-v2", "env_config": {}, "vecnormalize": {"norm_obs": False}}
    save_model(tmp_path / "m.json", model, None, config)
    with pytest.raises(ValueError, match=r"`model`.*observations of 69 features.*88 features"):
        ModelPolicy.load(tmp_path / "m.json")
    # ... and so is the SB3 zip it came from, trusted.
    model.save(tmp_path / "m.zip")
    (tmp_path / "config.json").write_text(json.dumps(config))
    with pytest.raises(ValueError, match=r"`model`.*observations of 69 features.*88 features"):
        ModelPolicy.load(tmp_path / "m.zip", trusted=True)
