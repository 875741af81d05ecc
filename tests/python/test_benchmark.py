"""The benchmark runner: suites, summaries and outputs."""

import json
import math

import pytest

import colregs_gym as cg
from colregs_gym.tools import benchmark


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
    # Every episode is a hull contact, which zeroes the score: contact takes all the points.
    assert "| los | contact | 5 | 1.000 | 1.000 |" in (tmp_path / "losses.md").read_text()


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


_ROLES = {"HO": "give-way", "OT-GW": "give-way", "CR-GW": "give-way", "OT-SO": "stand-on", "CR-SO": "stand-on", "none": "none"}


def _pair(situation, r_cpa, r_man, t_detect=0.0, t_man=10.0, t_cpa=100.0, **scores):
    return {"situation": situation, "role": _ROLES[situation], "r_cpa_m": r_cpa, "r_maneuver_m": r_man,
            "t_detect_s": t_detect, "t_maneuver_s": t_man, "t_cpa_s": t_cpa, "scores": {"safety": 0.9, **scores}}


def test_the_bottleneck_is_the_lowest_pair_and_its_rules_at_the_minimum():
    """Hand-made reports (reference §7: overall = the minimum over pairs and rules, 0 on contact)."""
    from colregs_gym.metrics import bottleneck

    rep = {"collision": False, "overall": 0.5, "pairs": [
        _pair("HO", 190.0, 1500.0, S8=0.9, S14=0.7),
        _pair("CR-SO", 140.0, 900.0, S8=0.8, S15=0.5, S17=0.5),   # S15 of a stand-on crossing is its S17
        _pair("OT-GW", 170.0, None, S8=0.6, S13=0.5, S16=0.55),   # ties pair 1: the first is named
    ]}
    # Its first manoeuvre (10 s) came while giving way to the head-on target ([0, 100] s): a conflict.
    assert bottleneck(rep) == {"bottleneck": "CR-SO S15/S17", "kind": "stand-on", "pair": 1, "r_maneuver_m": 900.0,
                               "r_cpa_m": 140.0, "conflict": True}
    rep["pairs"][1]["t_maneuver_s"] = 120.0  # after the give-way pairs' closest approaches (100 s)
    assert not bottleneck(rep)["conflict"]
    # The same stand-on pair passing inside R_col (reference §2 zeroes its scores) lost its points to
    # the pass, not to a role conflict (issue 30: such pairs were counted as conflicts).
    inside = {"collision": False, "overall": 0.0, "pairs": [
        _pair("HO", 190.0, 1500.0, S8=0.9, S14=0.7),
        _pair("CR-SO", 20.0, 900.0, S8=0.0, S15=0.0, S17=0.0),
    ]}
    assert bottleneck(inside)["bottleneck"] == "inside R_col" and not bottleneck(inside)["conflict"]
    rep["pairs"][1]["t_maneuver_s"] = 10.0
    rep["pairs"][1]["scores"]["S17"] = 0.52
    assert bottleneck(rep)["bottleneck"] == "CR-SO S15"
    rep["pairs"][1]["scores"]["S15"] = 0.6  # the overtaking pair (S13 0.5) is now the lowest
    assert (bottleneck(rep)["bottleneck"], bottleneck(rep)["kind"]) == ("OT-GW S13", "give-way")
    rep["pairs"][1]["scores"]["S15"] = 0.5
    # A pass inside R_col (30 m): the report zeroes that pair's scores.
    rep["pairs"][0] = _pair("HO", 20.0, 400.0, S8=0.0, S14=0.0)
    assert (bottleneck(rep)["bottleneck"], bottleneck(rep)["kind"]) == ("inside R_col", "contact")
    # The same zeros at 40 m are the rules' own.
    rep["pairs"][0]["r_cpa_m"] = 40.0
    assert bottleneck(rep)["bottleneck"] == "HO S8/S14"
    # A later pair inside R_col ties at 0: the pass inside R_col is named.
    rep["pairs"][2] = _pair("OT-GW", 25.0, 300.0, S8=0.0, S13=0.0, S16=0.0)
    assert bottleneck(rep)["bottleneck"] == "inside R_col" and bottleneck(rep)["pair"] == 2
    # Every rule at 1: nothing is lost.
    assert bottleneck({"collision": False, "overall": 1.0, "pairs": [_pair("HO", 300.0, 2000.0, S8=1.0, S14=1.0)]}) \
        ["bottleneck"] == "none"
    assert (bottleneck({**rep, "collision": True})["bottleneck"], bottleneck({**rep, "collision": True})["kind"]) == \
        ("contact", "contact")
    assert bottleneck({"collision": False, "overall": 1.0, "pairs": [_pair("none", 800.0, None)]})["bottleneck"] == "none"
    assert bottleneck(None)["bottleneck"] == ""
    assert math.isnan(bottleneck(None)["r_cpa_m"])


def test_score_losses_add_up_to_the_points_the_mean_score_misses():
    """Three hand-made episodes of one method: overall 0.5 and 0.8 set by a stand-on crossing, 0 by
    contact; the mean score is 0.4333, so 0.5667 is lost: 0.7/3 to the crossing, 1/3 to contact."""
    from colregs_gym.metrics import score_losses

    def row(overall, label, r_man, conflict=False):
        kind = "contact" if label == "contact" else "stand-on"
        return {"suite": "random", "method": "m", "overall": overall, "bottleneck": label, "bottleneck_kind": kind,
                "conflict": conflict,
                "bottleneck_r_maneuver_m": r_man, "bottleneck_r_cpa_m": math.nan if label == "contact" else 150.0}

    rows = [row(0.5, "CR-SO S15/S17", 900.0, conflict=True), row(0.8, "CR-SO S15/S17", 700.0), row(0.0, "contact", math.nan),
            {**row(math.nan, "", math.nan), "method": "m"}]  # no score: left out
    got = score_losses(rows)
    assert [(r["bottleneck"], r["episodes"]) for r in got] == [("contact", 1), ("CR-SO S15/S17", 2)]
    assert got[0]["points_lost"] == pytest.approx(1 / 3) and got[0]["share"] == pytest.approx(1 / 3)
    assert got[1]["points_lost"] == pytest.approx(0.7 / 3) and got[1]["points_lost_in_conflict"] == pytest.approx(0.5 / 3)
    assert got[1]["r_maneuver_median_m"] == pytest.approx(800.0) and got[1]["r_cpa_median_m"] == 150.0
    assert math.isnan(got[0]["r_maneuver_median_m"])
    assert sum(r["points_lost"] for r in got) == pytest.approx(1 - (0.5 + 0.8 + 0.0) / 3)
    assert [r["kind"] for r in got] == ["contact", "stand-on"]


def test_each_episodes_bottleneck_names_a_rule_at_its_overall_score():
    """On real episodes: the named pair's named rules score the report's overall score, and the
    points lost per method add up to 1 - its mean score in the summary."""
    from colregs_gym.metrics import score_losses

    res = benchmark.run_benchmark(["random"], ["sbmpc:improved", "vo:improved"], n_random=12, progress=False)
    labels = set()
    for (_, _), eps in res["episodes"].items():
        for ep in eps:
            rep = ep.colregs
            m = [r for r in res["rows"] if r["scenario"] == ep.scenario.name and r["method"] == ep.policy][0]
            labels.add(m["bottleneck"])
            if m["bottleneck"] in ("contact", "inside R_col"):
                assert rep["overall"] == 0.0
                continue
            situation, rules = m["bottleneck"].split(" ")
            pair = [p for p in rep["pairs"] if p["r_cpa_m"] == m["bottleneck_r_cpa_m"]][0]
            assert pair["situation"] == situation and m["bottleneck_kind"] == pair["role"]
            for r in rules.split("/"):
                assert pair["scores"][r] == pytest.approx(rep["overall"], abs=1e-12)
    assert len(labels) > 1
    summary = benchmark.summarise(res["rows"])
    for s in summary:
        lost = sum(r["points_lost"] for r in score_losses(res["rows"]) if r["method"] == s["method"])
        assert lost == pytest.approx(1 - s["overall_mean"])


def test_a_variant_is_a_baseline_with_parameters_under_its_own_label():
    """A variant with no override gives its policy's episodes; overrides are checked by name before
    any episode runs."""
    from colregs_gym import Policy

    res = benchmark.run_benchmark(["random"], ["sbmpc:improved"], n_random=4, progress=False,
                                  variants={"same": Policy("sbmpc:improved"),
                                            "close": Policy("sbmpc:improved", d_safe_m=100.0)})
    assert res["methods"] == ["sbmpc:improved", "same", "close"]
    assert {ep.policy for ep in res["episodes"][("random", "close")]} == {"close"}  # plots and reports name it
    by = {m: [r for r in res["rows"] if r["method"] == m] for m in res["methods"]}
    def same(x, y):
        return x == y or (isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y))

    for a, b in zip(by["sbmpc:improved"], by["same"], strict=True):
        assert a.keys() == b.keys() and all(same(a[k], b[k]) for k in a if k not in ("method", "policy"))
    # The override took: a 100 m berth instead of 190 m passes closer.
    assert sum(r["min_range_m"] for r in by["close"]) < sum(r["min_range_m"] for r in by["sbmpc:improved"])
    with pytest.raises(ValueError, match="stand_on_speed_share"):
        benchmark.run_benchmark(["thesis"], ["los"], progress=False,
                                variants={"bad": Policy("sbmpc:improved", stand_on_speed_share=2.0)})
    for taken in ("los", "sbmpc", "model:x"):  # a method given, a policy name, a model's label
        with pytest.raises(ValueError, match="label"):
            benchmark.run_benchmark(["thesis"], ["los"], progress=False, variants={taken: Policy("vo")})
