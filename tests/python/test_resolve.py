"""colregs_gym.policies.resolve_policy: the one place a policy is classified. Every form a user can pass
comes out as what runs, its env config and its name, and an episode run from the resolved form is the
episode evaluate gives."""

import os

import numpy as np
import pytest

import colregs_gym as cg
from colregs_gym.baselines import VelocityObstacle
from colregs_gym.policies import Resolved, resolve_policy, scripted_env_config

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
PPO = os.path.join(ROOT, "training", "models", "ppo-encounter-v2", "best_model.json")


@pytest.mark.parametrize("given", ["vo:improved", cg.Policy("vo:improved"), VelocityObstacle(preset="improved")])
def test_a_baseline_by_name_policy_or_object_is_scripted_and_acts_through_setpoints(given):
    r = resolve_policy(given)
    assert (r.kind, r.name) == ("scripted", "vo:improved")
    assert r.scripted is not None and r.scripted.name == "vo:improved"
    # Through the env a baseline passes its set-point as it is, at every simulation step.
    assert r.env_config == {"action": {"kind": "setpoint"}, "decision_steps": 1}
    assert scripted_env_config({"action": {"kind": "discrete"}, "observation": {"max_targets": 2}}) == {
        "action": {"kind": "setpoint"}, "decision_steps": 1, "observation": {"max_targets": 2}}


def test_parameters_of_a_scripted_policy_are_kept():
    r = resolve_policy(cg.Policy("vo:improved", t_max_s=60))
    assert r.scripted is not None and r.scripted.params == {"t_max_s": 60}
    assert r.kind == "scripted"


def test_a_callable_is_a_callable_with_the_given_env_config():
    def zero(obs):
        return np.zeros(2, np.float32)

    r = resolve_policy(zero, {"decision_steps": 3})
    assert (r.kind, r.name, r.env_config, r.scripted) == ("callable", "callable:zero", {"decision_steps": 3}, None)
    act = r.start_episode()
    assert np.array_equal(act(np.zeros(5), None), np.zeros(2))


def test_a_saved_model_brings_its_env_config_unless_one_is_given():
    pytest.importorskip("safetensors")
    r = resolve_policy(PPO)
    assert r.kind == "model" and r.name == "model:best_model" and r.scripted is None
    assert r.env_config == r.policy.env_config
    assert resolve_policy(f"model:{PPO}").name == "model:best_model"
    assert resolve_policy(PPO, {"decision_steps": 5}).env_config == {"decision_steps": 5}


def test_an_episode_policy_such_as_the_shield_runs_its_own_episodes():
    pytest.importorskip("safetensors")
    from colregs_gym.agents.shield import Shielded

    sh = Shielded(PPO, fallback="sbmpc")
    r = resolve_policy(sh)
    assert (r.kind, r.name, r.policy) == ("episode", "model:best_model+shield:sbmpc", sh)
    ep = cg.evaluate("imazu:1", r)
    assert len(sh.shares) == 1 and 0.0 <= sh.shares[0] <= 1.0
    assert ep.policy == "model:best_model+shield:sbmpc"


def test_a_resolved_policy_is_itself_and_gives_evaluate_s_episode():
    r = resolve_policy("sbg:improved")
    assert resolve_policy(r) is r
    a, b = cg.evaluate("imazu:12", r, engine="env"), cg.evaluate("imazu:12", "sbg:improved")
    assert np.array_equal(a.own, b.own) and a.colregs == b.colregs


def test_what_is_no_policy_is_refused_by_name():
    with pytest.raises(cg.InvalidValueError, match="policy.*a baseline name or object, a saved SB3 model"):
        resolve_policy(42)
    assert isinstance(resolve_policy("los"), Resolved)
