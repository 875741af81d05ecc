"""The residual action mode (issue 30): the env's action corrects a base planner's set-point. A zero
correction is the planner's own episode, bit for bit, through colregs_gym.evaluate; a saved model
with a residual env config (its JSON carries it) runs through every driver that takes a model; bad
fields are refused by name."""

import json

import numpy as np
import pytest

import colregs_gym as cg
from colregs_gym.scenarios import imazu, suite

RESIDUAL = {"residual": {"base": "sbmpc:improved"}, "observation": {"base_setpoint": True}}


def _zero(obs):
    return np.zeros(2, np.float32)


def _same(a, b) -> None:
    assert np.array_equal(a.own, b.own)
    assert np.array_equal(a.targets, b.targets)
    assert np.array_equal(a.setpoint, b.setpoint)
    assert a.outcome == b.outcome
    assert a.colregs == b.colregs
    assert a.effort_s == b.effort_s


@pytest.mark.parametrize("base", ["sbmpc:improved", "vo:improved"])
def test_a_zero_residual_is_the_planner_through_evaluate(base):
    cfg = {**RESIDUAL, "residual": {"base": base}}
    for sc in [imazu(1), imazu(13), *suite("random")[:2]]:
        _same(cg.evaluate(sc, _zero, env_config=cfg), cg.evaluate(sc, base))


def test_a_zero_scale_residual_is_the_planner_and_cannot_steer_a_path_follower():
    # The "scale" course mode: a₀ scales the base's alteration from the LOS course. Zero is SB-MPC.
    cfg = {**RESIDUAL, "residual": {"base": "sbmpc:improved", "course": "scale"}}
    for sc in [imazu(13), suite("random")[3]]:
        _same(cg.evaluate(sc, _zero, env_config=cfg), cg.evaluate(sc, "sbmpc:improved"))
    # Over pure path following the base never alters its course (its course is the LOS course), so
    # no course command moves the ship: any a₀ with a₁ = 0 is LOS's own episode.
    rng = np.random.default_rng(0)
    cfg = {"residual": {"base": "los", "course": "scale"}}
    for sc in [imazu(5), suite("random")[1]]:
        ep = cg.evaluate(sc, lambda obs: np.array([rng.uniform(-1, 1), 0.0], np.float32), env_config=cfg)
        _same(ep, cg.evaluate(sc, "los"))


PREFERENCE = {"residual": {"base": "sbmpc:improved", "mode": "preference"}, "observation": {"base_setpoint": True}}


def test_a_zero_preference_is_sbmpc_and_a_constant_one_is_sbmpc_with_scaled_weights():
    # The "preference" mode: the action scales SB-MPC's cost weights (a₀ its course weights by
    # 16^a₀ above 0 and (1/4)^-a₀ below, a₁ its slow-down weight K_P the same with [1/4, 4]) and
    # its set-point is applied as it is. Zero (every factor 1) is SB-MPC.
    for sc in [imazu(1), imazu(13), *suite("random")[:2]]:
        _same(cg.evaluate(sc, _zero, env_config=PREFERENCE), cg.evaluate(sc, "sbmpc:improved"))
    # A constant [1, -1] is SB-MPC with its course weights x16 and K_P x1/4, built as parameter
    # overrides of the weights of the SB-MPC implementations the preset cites (K_χ 1.3 starboard,
    # 2.6 port, K_Δχ 0.9 / 1.2, K_P 2.5). Met 300 s ahead, the decision at the reset (before any
    # action) is path following whatever the weights.
    peer = cg.baselines.ScenarioBasedMpc(
        "improved", k_chi_starboard=1.3 * 16, k_chi_port=2.6 * 16, k_dchi_starboard=0.9 * 16,
        k_dchi_port=1.2 * 16, k_p=2.5 / 4)
    sc = imazu(5, meeting_time=300.0)
    ep = cg.evaluate(sc, lambda obs: np.array([1.0, -1.0], np.float32), env_config=PREFERENCE)
    _same(ep, cg.evaluate(sc, peer))
    assert not np.array_equal(ep.own, cg.evaluate(sc, "sbmpc:improved").own)


def test_the_observation_shows_the_base_set_point_within_its_bounds():
    env = cg.ColregsEnv(**RESIDUAL)
    names = [f[0] for f in cg._core.obs_features(env.config)]
    assert names[-2:] == ["base_course_offset", "base_speed"]
    obs, _ = env.reset(seed=0)
    for _ in range(200):
        assert env.observation_space.contains(obs)
        obs, _, term, trunc, _ = env.step(env.action_space.sample())
        if term or trunc:
            break
    # SB-MPC's speed is a share of the cruise speed (1, 1/2 or 0): the feature is that share.
    assert obs[-1] in (np.float32(0.0), np.float32(0.5), np.float32(1.0))


@pytest.mark.parametrize(
    ("config", "match"),
    [
        ({"residual": {"base": "sbmpc:nope"}}, "residual.base"),
        ({"residual": {"params": {"horizon_sx": 1}}}, "horizon_sx"),
        ({"residual": {"max_course_offset_deg": 0}}, "residual.max_course_offset_deg"),
        ({"residual": {"max_speed_factor": 2}}, "residual.max_speed_factor"),
        ({"residual": {"bse": "sbmpc"}}, "bse"),
        ({"residual": {"course": "rotate"}}, "course"),
        ({"residual": {"course": "scale", "max_scale": 3}}, "residual.max_scale"),
        ({"residual": {}, "action": {"kind": "setpoint"}}, "action.kind"),
        ({"observation": {"base_setpoint": True}}, "observation.base_setpoint"),
        ({"residual": {"mode": "prefer"}}, "residual.mode"),
        ({"residual": {"base": "vo:improved", "mode": "preference"}}, "residual.base"),
        ({"residual": {"base": "los", "mode": "preference"}}, "residual.base"),
        ({"residual": {"mode": "preference", "course_preference": [0.25, 200]}}, r"residual.course_preference\[1\]"),
        ({"residual": {"mode": "preference", "speed_preference": [0.25, 4, 1]}}, "residual.speed_preference"),
    ],
)
def test_bad_residual_fields_are_refused_by_name(config, match):
    with pytest.raises(cg.ColregsError, match=match):
        cg.ColregsEnv(**config)


def _zero_model(tmp_path, config=RESIDUAL):
    """A PPO model whose action head is zero (its action is 0 exactly), saved in the safe format
    with the residual env config ``config``: SB-MPC itself, as a saved model."""
    sb3 = pytest.importorskip("stable_baselines3")
    torch = pytest.importorskip("torch")
    pytest.importorskip("safetensors")
    from colregs_gym.agents.models import save_model

    model = sb3.PPO("MlpPolicy", cg.ColregsEnv(**config), n_steps=16, batch_size=16, device="cpu", seed=0,
                    policy_kwargs={"net_arch": [16]})
    with torch.no_grad():
        model.policy.action_net.weight.zero_()
        model.policy.action_net.bias.zero_()
    path = tmp_path / "zero.json"
    save_model(path, model, None, {"env_config": config})
    # The residual config travels in the model's JSON: loading needs nothing else.
    assert json.loads(path.read_text())["env_config"]["residual"] == config["residual"]
    return str(path)


def test_a_saved_preference_model_is_sbmpc_through_evaluate(tmp_path):
    path = _zero_model(tmp_path, PREFERENCE)
    for sc in [imazu(6), suite("random")[4]]:
        _same(cg.evaluate(sc, path), cg.evaluate(sc, "sbmpc:improved"))


def test_a_saved_residual_model_runs_through_every_driver(tmp_path, capsys):
    from colregs_gym.evaluation import model_runner
    from colregs_gym.tools import benchmark, datasets
    from colregs_gym.tools.cli import main

    path = _zero_model(tmp_path)
    sc = imazu(6)
    # evaluate: the model brings its own env config, nothing else is needed.
    _same(cg.evaluate(sc, path), cg.evaluate(sc, "sbmpc:improved"))
    # benchmark --model: the model's rows are SB-MPC's.
    res = benchmark.run_benchmark(["thesis"], ["sbmpc:improved"], model_runner=model_runner(path),
                                  model_name="zero", progress=False)
    rows = res["rows"]
    ours = [r for r in rows if r["method"] == "model:zero"]
    theirs = [r for r in rows if r["method"] == "sbmpc:improved"]
    assert len(ours) == len(theirs) == 5
    for a, b in zip(ours, theirs, strict=True):
        assert a.keys() == b.keys()
        for k in a.keys() - {"method", "policy"}:
            assert a[k] == b[k] or (a[k] != a[k] and b[k] != b[k]), k
    # compare (the CLI) and the dataset generator take the model by path.
    assert main(["compare", "imazu:6", "--policies", f"sbmpc:improved,{path}"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1].split()[1:] == out[2].split()[1:]
    a, b = tmp_path / "a.jsonl", tmp_path / "b.jsonl"
    datasets.generate(2, a, policy=path, suite="imazu", progress=False)
    datasets.generate(2, b, policy="sbmpc:improved", suite="imazu", progress=False)
    ra, rb = list(datasets.iter_records(a)), list(datasets.iter_records(b))
    for x, y in zip(ra, rb, strict=True):
        assert x["own"] == y["own"] and x["colregs"] == y["colregs"]


def test_a_saved_residual_model_runs_in_the_fleet_drivers(tmp_path):
    """The multi-agent drivers (evaluate_fleet, training/evaluate_multi.py): every ship an agent with
    the zero residual over SB-MPC is every ship SB-MPC."""
    from colregs_gym.adapters.pettingzoo import evaluate_fleet
    from colregs_gym.agents.models import ModelPolicy
    from training.evaluate_multi import load_policy

    path = _zero_model(tmp_path)
    policy, cfg = load_policy(path)
    assert isinstance(policy, ModelPolicy) and cfg["residual"]["base"] == "sbmpc:improved"
    ring = {"type": "ring", "ships": 4}
    assert evaluate_fleet(policy, ring, [0, 1], cfg) == evaluate_fleet("sbmpc:improved", ring, [0, 1])
    # The fleet env refuses the same bad fields by name.
    with pytest.raises(cg.ColregsError, match="observation.base_setpoint"):
        cg._core.MultiCore({"observation": {"base_setpoint": True}})
