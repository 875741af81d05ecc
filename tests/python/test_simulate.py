"""simulate(): shapes, determinism, the presets, and the analytic facts they are built on."""

import json
import math

import numpy as np
import pytest

import colregs_gym as cg


def test_episode_arrays_have_the_documented_shapes(head_on):
    ep = cg.simulate(head_on, policy="los")
    n = len(ep)
    assert ep.t.shape == (n,)
    assert ep.own.shape == (n, 6)
    assert ep.targets.shape == (1, n, 6)
    assert ep.tau.shape == (n, 3)
    assert ep.setpoint.shape == (n, 2)
    assert ep.own.dtype == np.float64
    assert np.all(np.isfinite(ep.own))
    assert np.allclose(np.diff(ep.t), 0.1)


def test_thesis_head_on_without_avoidance_collides_head_on(head_on):
    # The preset puts the target dead ahead on a reciprocal course, meeting after 40 s: with pure path
    # following the hulls touch just before then.
    ep = cg.simulate(head_on)
    assert ep.collision and ep.outcome == "collision"
    assert 38.0 < ep.contact["t"] <= 40.1
    assert ep.contact["target"] == 0


@pytest.mark.parametrize("name", ["head_on", "overtaking", "crossing_left", "crossing_right", "combined"])
def test_every_thesis_preset_runs_from_python(name):
    ep = cg.simulate(cg.scenarios.thesis(name))
    assert len(ep) > 10
    assert np.all(np.isfinite(ep.own))


@pytest.mark.parametrize("case", range(1, 23))
def test_every_imazu_case_runs_and_meets_at_the_origin(case):
    # imazu.json: with nobody manoeuvring every target reaches the origin when the own ship does
    # (here at 150 s, 8 m/s): so pure path following ends in contact close to the origin.
    ep = cg.simulate(cg.scenarios.imazu(case))
    assert ep.collision
    x, y = ep.own[-1, :2]
    assert math.hypot(x, y) < 40.0


def test_same_scenario_same_episode_bit_for_bit():
    a = cg.simulate("random:11")
    b = cg.simulate(cg.scenarios.random(11))
    assert np.array_equal(a.own, b.own) and np.array_equal(a.targets, b.targets)


def test_scenario_inputs_are_interchangeable(tmp_path, head_on):
    path = tmp_path / "s.json"
    head_on.save(path)
    eps = [
        cg.simulate(head_on),
        cg.simulate(head_on.data),
        cg.simulate(head_on.to_json()),
        cg.simulate(str(path)),
        cg.simulate(path),
        cg.simulate("thesis:head_on"),
    ]
    for e in eps[1:]:
        assert np.array_equal(e.own, eps[0].own)


def test_episode_json_round_trip(tmp_path, head_on):
    ep = cg.simulate(head_on)
    p = tmp_path / "ep.json"
    ep.save(p)
    d = json.loads(p.read_text())
    assert np.array_equal(np.array(d["own"]), ep.own)
    assert d["collision"] is True
    assert cg.Scenario(d["scenario"]) == head_on


def test_policy_object_and_unknown_policy(head_on):
    ep = cg.simulate(head_on, policy=cg.Policy("los"))
    assert ep.policy == "los"
    with pytest.raises(cg.UnknownNameError, match="teleport"):
        cg.simulate(head_on, policy="teleport")


def test_cpa_helper_matches_the_analytic_answer():
    # Head-on with 30 m lateral offset, closing at 10 m/s from 1000 m: t = 100 s, d = 30 m.
    t, d = cg.cpa([0, 0], [5, 0], [1000, 30], [-5, 0])
    assert t == pytest.approx(100.0) and d == pytest.approx(30.0)


def test_classifier_helper_on_imazu_case_2():
    s = cg.scenarios.imazu(2).data
    o, t = s["own_ship"], s["targets"][0]
    args = (o["position_m"], o["heading_deg"], o["speed_mps"], t["position_m"], t["heading_deg"], t["speed_mps"])
    assert cg.classify_encounter(*args) == "CR-GW"
    assert cg.classify_encounter(*args, classifier="thesis") == "CR-GW"


def test_simulate_many_equals_one_by_one_for_any_thread_count():
    specs = [f"random:{i}" for i in range(6)] + ["imazu:7", "thesis:combined"]
    single = [cg.simulate(s) for s in specs]
    for threads in (1, 2, 0):
        many = cg.simulate_many(specs, threads=threads)
        assert [e.scenario.name for e in many] == [e.scenario.name for e in single]
        for a, b in zip(many, single, strict=True):
            assert np.array_equal(a.own, b.own) and np.array_equal(a.targets, b.targets)
    with pytest.raises(cg.InvalidValueError, match="threads"):
        cg.simulate_many(specs, threads=-1)


def test_every_episode_carries_its_colregs_report(head_on):
    # The head-on preset collides under path following: the reference sets every score to 0 and the
    # report flags the collision.
    ep = cg.simulate(head_on)
    rep = ep.colregs
    assert rep["collision"] is True and rep["overall"] == 0.0
    assert rep["pairs"][0]["situation"] == "HO"
    assert rep["min_range_m"] == pytest.approx(ep.min_range.min(), abs=1e-6)


def test_scoring_overrides_are_validated(head_on):
    with pytest.raises(cg.ColregsError, match="r_pref"):
        cg.simulate(head_on, scoring={"ranges": {"r_pref_m": -1}})
    with pytest.raises(cg.ColregsError, match="nonsense"):
        cg.simulate(head_on, scoring={"nonsense": 1})


def test_every_documented_submodule_is_an_attribute_of_the_package():
    # The README and docs write `colregs_gym.tools.datasets.load(...)` etc. after a bare `import colregs_gym`
    # (in a fresh interpreter: nothing imported the submodules before).
    import subprocess
    import sys

    names = ("baselines", "evaluation", "metrics", "policies", "rules", "scenarios", "tools.datasets",
             "tools.benchmark", "tools.plots", "adapters.sb3", "agents.models", "agents.shield")
    code = ("import importlib, colregs_gym as cg; "
            + "; ".join(f"importlib.import_module('colregs_gym.{n}')" for n in names) + "; cg.tools.datasets.load")
    r = subprocess.run([sys.executable, "-W", "error", "-c", code], capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stderr
    with pytest.raises(AttributeError):
        cg.no_such_module  # noqa: B018


def test_import_colregs_gym_loads_nothing_heavy():
    # The environment is all a bare import loads: the heavy extras wait for the folder that needs them.
    import subprocess
    import sys

    heavy = ("matplotlib", "torch", "stable_baselines3", "ray", "pyarrow", "minari", "pettingzoo", "pandas")
    code = ("import sys, colregs_gym; " f"print([m for m in {heavy!r} if m in sys.modules])")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert r.stdout.strip() == "[]"


@pytest.mark.parametrize(("old", "new"), [("sb3", "adapters.sb3"), ("datasets", "tools.datasets"),
                                          ("shield", "agents.shield"), ("multiagent", "adapters.pettingzoo"),
                                          ("minari_export", "tools.minari"), ("distributed", "tools.ray_backend")])
def test_an_old_import_path_still_works_and_warns_with_the_new_one(old, new):
    import importlib
    import subprocess
    import sys
    import warnings

    # `import colregs_gym.OLD` and `colregs_gym.OLD` (in a fresh interpreter each) warn with the new path;
    # both give the new module.
    for access in (f"import colregs_gym.{old}", f"cg.{old}"):
        code = (f"import warnings; warnings.simplefilter('error'); import colregs_gym as cg\n"
                f"try:\n    {access}\nexcept DeprecationWarning as e:\n    print(e)\n")
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
        assert f"colregs_gym.{old} moved to colregs_gym.{new}" in r.stdout, access
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        mod = importlib.import_module(f"colregs_gym.{old}")
        assert getattr(cg, old) is mod
    assert mod is importlib.import_module(f"colregs_gym.{new}")
    # ... and the module keeps its own spec (its relative imports stay right after the old path).
    assert mod.__spec__.name == f"colregs_gym.{new}" and mod.__spec__.parent == mod.__package__


def test_the_model_names_that_left_evaluation_still_import_from_it_with_a_warning():
    from colregs_gym.agents import models

    with pytest.warns(DeprecationWarning, match="colregs_gym.agents.models.ModelPolicy"):
        from colregs_gym.evaluation import ModelPolicy
    assert ModelPolicy is models.ModelPolicy


def test_the_thesis_reproduction_left_the_package_and_says_where_it_went():
    with pytest.raises(ModuleNotFoundError, match="thesis/"):
        import colregs_gym.experiments  # noqa: F401


# -- sensing (issue 24) -----------------------------------------------------------------------------


def _sensed(sc, sensors, ais=None, seed=0):
    d = sc.data
    d["sensors"] = sensors
    d["sensors_seed"] = seed
    if ais is not None:
        for t in d["targets"]:
            t["ais"] = ais
    return cg.Scenario(d)


def test_a_blind_own_ship_sails_its_path_with_any_pilot():
    # AIS on but no target transmitting, no radar: no track, so VO steers as path following does.
    sc = cg.scenarios.imazu(6)
    los = cg.simulate(sc, "los")
    assert not np.array_equal(cg.simulate(sc, "vo").own, los.own)
    blind = cg.simulate(_sensed(sc, {"ais": {}}, ais="none"), "vo")
    assert np.array_equal(blind.own, los.own) and blind.outcome == los.outcome


def test_sensed_episodes_do_not_depend_on_the_threads():
    scs = [_sensed(cg.scenarios.imazu(c), "ais+radar", seed=c) for c in (1, 6, 13)]
    one = cg.simulate_many(scs, "vo", threads=1)
    two = cg.simulate_many(scs, "vo", threads=2)
    for a, b in zip(one, two, strict=True):
        assert np.array_equal(a.own, b.own) and np.array_equal(a.setpoint, b.setpoint)
    assert scs[0].data["sensors"] == "ais+radar"
    assert "sensors" not in cg.scenarios.imazu(1).data


def test_the_record_keeps_the_estimates_beside_the_truth():
    sc = cg.scenarios.imazu(13)
    perfect = cg.simulate(sc, "los")
    assert perfect.target_estimates is None and perfect.target_covariances is None
    assert set(perfect.to_dict()) >= {"target_estimates", "target_covariances"}
    ep = cg.simulate(_sensed(sc, "ais+radar"), "los")
    n, k = len(ep), ep.targets.shape[0]
    assert ep.target_estimates.shape == (n, k, 4)
    assert ep.target_covariances.shape == (n, k, 4, 4)
    # After 60 s every Class A target has its AIS-named track, within 30 m (six AIS position sigmas).
    err = np.linalg.norm(ep.target_estimates[600, :, :2] - ep.targets[:, 600, :2], axis=1)
    assert np.all(err < 30.0), err
    assert json.loads(ep.to_json())["target_estimates"][600][0][0] == ep.target_estimates[600, 0, 0]
