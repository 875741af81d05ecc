"""The benchmark runner: suites, summaries and outputs."""

import json

import pytest

import colregs_gym as cg
from colregs_gym import benchmark


def test_thesis_suite_with_path_following_collides_every_time(tmp_path):
    # The thesis presets are collision courses by construction (docs/scenarios.md), so pure path
    # following must collide in all five.
    res = benchmark.run_benchmark(["thesis"], ["los"], progress=False)
    summary = benchmark.summarise(res["rows"])
    assert summary[0]["episodes"] == 5
    assert summary[0]["collision_rate"] == 1.0
    table = benchmark.format_table(summary, "thesis")
    assert "los" in table and "coll" in table
    files = benchmark.write_outputs(res, str(tmp_path), plots=False)
    # Strict JSON (no NaN): path following never reaches the goal here, so its time is null.
    d = json.loads((tmp_path / "summary.json").read_text(), parse_constant=lambda c: pytest.fail(f"non-JSON {c}"))
    assert d["summary"][0]["method"] == "los"
    assert d["summary"][0]["time_to_goal_mean_s"] is None
    md = (tmp_path / "summary.md").read_text()
    assert "### thesis" in md and "| los | 5 | 1.000 |" in md
    assert any(f.endswith("episodes.csv") for f in files)


def test_suites_and_errors():
    assert len(benchmark.suite_scenarios("imazu")) == 22
    assert len(benchmark.suite_scenarios("random", n_random=7)) == 7
    with pytest.raises(cg.UnknownNameError):
        benchmark.suite_scenarios("nope")
    with pytest.raises(cg.InvalidValueError):
        benchmark.suite_scenarios("random", n_random=0)


@pytest.mark.parametrize("spec", ["thesis:overtaking", "imazu:5", "random:3"])
def test_env_path_integrates_the_same_effort_as_simulate(spec):
    # The zero action is pure path following, so the env's effort integral (every simulation step,
    # tracks sampled per decision) must equal the one computed from simulate's per-step tau.
    import numpy as np

    from colregs_gym.evaluation import run_episode
    from colregs_gym.metrics import episode_metrics

    sc = cg.scenarios.from_spec(spec)
    ref = cg.simulate(sc, policy="los")
    ep = run_episode(lambda obs, env: np.zeros(2, np.float32), sc)
    assert ep.t[-1] == pytest.approx(ref.t[-1])
    got, want = episode_metrics(ep)["effort"], episode_metrics(ref)["effort"]
    assert want > 1.0
    assert got == pytest.approx(want, rel=1e-9)


def test_the_validation_row_aggregates_the_episode_metrics():
    """train.py's eval.csv row (and evaluate_demonstrator.py's line): rates and means over the episodes,
    medians for the closest range and the largest cross-track; three hand-made episodes."""
    from colregs_gym.metrics import validation_row

    ms = [
        {"collision": True, "goal": False, "arrived": False, "overall": 0.0, "min_range_m": 5.0, "max_cross_track_m": 10.0, "effort": 90.0},
        {"collision": False, "goal": True, "arrived": False, "overall": 0.3, "min_range_m": 150.0, "max_cross_track_m": 200.0, "effort": 180.0},
        {"collision": False, "goal": True, "arrived": True, "overall": 0.6, "min_range_m": 60.0, "max_cross_track_m": 40.0, "effort": 270.0},
    ]
    assert validation_row(ms) == pytest.approx({
        "collision_rate": 1 / 3, "goal_rate": 2 / 3, "arrival_rate": 1 / 3, "colregs_overall": 0.3,
        "min_range_median_m": 60.0, "max_cross_track_median_m": 40.0, "effort_mean_s": 180.0,
    })
