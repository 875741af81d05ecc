"""training/preference_chooser.py: the closed-loop chooser of SB-MPC's preferences (issue 30,
session 15): its action map, its detections, its branching labels and its figures."""

import math
import os
import subprocess
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)

import colregs_gym as cg  # noqa: E402
from colregs_gym.scenarios import Scenario, imazu  # noqa: E402
from training import preference_chooser as pc  # noqa: E402
from training import preference_oracle as po  # noqa: E402


def _two_abeam() -> Scenario:
    """Two targets meeting the own ship head-on 1,000 m abeam, one 4,000 m and one 7,000 m ahead, all
    at 5 m/s: the observation (max_range_m 2,500, docs/environment.md) shows target A once its range
    is 2,500 m, after (4,000 − √(2,500² − 1,000²)) / 10 = 170.9 s, and B after (7,000 − 2,291.3) / 10
    = 470.9 s; neither needs avoiding, so the own ship keeps its course."""
    return Scenario({"name": "two abeam", "dt_s": 0.1, "duration_s": 600,
                     "own_ship": {"position_m": [0, 0], "heading_deg": 0, "speed_mps": 5,
                                  "waypoints_m": [[0, 0], [8000, 0]], "cruise_speed_mps": 5},
                     "targets": [{"position_m": [4000, 1000], "heading_deg": 180, "speed_mps": 5},
                                 {"position_m": [7000, -1000], "heading_deg": 180, "speed_mps": 5}]})


def _far_head_on() -> Scenario:
    """One target met head-on 4,000 m ahead: one detection."""
    return Scenario({"name": "far head-on", "dt_s": 0.1, "duration_s": 600,
                     "own_ship": {"position_m": [0, 0], "heading_deg": 0, "speed_mps": 5,
                                  "waypoints_m": [[0, 0], [6000, 0]], "cruise_speed_mps": 5},
                     "targets": [{"position_m": [4000, 0], "heading_deg": 180, "speed_mps": 5}]})


def test_the_action_of_a_setting_is_the_inverse_of_the_preference_map():
    # environment.md: w = 16^a (a >= 0), (1/4)^-a (a < 0) for the course; 4^a, (1/4)^-a for speed.
    assert pc.action(16, 1).tolist() == [1.0, 0.0] and pc.action(0.25, 4).tolist() == [-1.0, 1.0]
    assert pc.action(4, 0.25).tolist() == [0.5, -1.0] and pc.action(1, 1).tolist() == [0.0, 0.0]
    assert len(pc.SETTINGS) == 12 and pc.PRESET in pc.SETTINGS
    with pytest.raises(ValueError, match="factor 32"):
        pc.action(32, 1)


def test_a_held_setting_is_sbmpc_with_those_weights_through_evaluate():
    # Imazu case 5 met 300 s ahead starts beyond the observation's range: until the detection the
    # policy is SB-MPC, which keeps to its path that far out whatever its weights; from there the
    # held action (4, 1/4) is SB-MPC with its course weights x4 and K_P x1/4 as parameter overrides
    # (16^0.5 = 4 exactly), bit for bit.
    sc = imazu(5, meeting_time=300.0)
    pol = pc.EventPolicy(pc.schedule([pc.SETTINGS.index((4.0, 0.25))]))
    ep = cg.evaluate(sc, pol)
    peer = cg.evaluate(sc, cg.baselines.baseline("sbmpc:improved", **po.overrides(4.0, 0.25, 190.0)))
    assert len(pol.events) >= 1
    assert np.array_equal(ep.own, peer.own)
    assert not np.array_equal(ep.own, cg.evaluate(sc, "sbmpc:improved").own)


def test_a_detection_is_each_step_with_more_targets_present():
    seen = []
    pol = pc.EventPolicy(lambda obs, held, index: seen.append((held, index)) or index)
    cg.evaluate(_two_abeam(), pol)
    steps = [s for s, *_ in pol.events]
    # One env step is 0.5 s (decision_steps 5 at dt 0.1 s): detected within a step of 170.9 s, 470.9 s.
    assert len(steps) == 2 and 170.9 <= 0.5 * steps[0] <= 171.5 and 470.9 <= 0.5 * steps[1] <= 471.5
    # Each decision sees what it held before: nothing (SB-MPC), then its first choice (index 0).
    assert seen == [(None, 0), (0, 1)]
    assert [h for *_, h, _ in pol.events] == [None, 0]


def test_the_branches_replay_the_prefix_and_hold_the_last_choice():
    scs = [_two_abeam(), _far_head_on()]
    samples = pc.labels(scs, [0, 1], rounds=2, lam=0.2, arrive=0.8)
    first = [s for s in samples if s["round"] == 0]
    second = [s for s in samples if s["round"] == 1]
    assert [s["scenario"] for s in first] == [0, 1] and [s["scenario"] for s in second] == [0]
    s0, s1 = first[0], second[0]
    assert len(s0["y"]) == len(s1["y"]) == 12 and s1["step"] > s0["step"]
    # The second detection's branch of the setting held is the first round's run of that setting:
    # "A at detection 1, A again at 2" is "A held", recomputed here as its own replay.
    held = pc.held_setting(s1)
    assert pc.held_setting(s0) == pc.SETTINGS.index(pc.PRESET)
    again, _ = pc.run(scs[0], [held, held])
    assert s1["y"][held] == s0["y"][held] == again
    # Another setting from the second detection on is its own replay.
    other = (held + 1) % 12
    assert s1["y"][other] == pc.run(scs[0], [held, other])[0]


def test_the_chooser_takes_the_rules_setting_at_each_detection_or_at_the_first_only():
    k = len(pc.SETTINGS)
    # A prediction that rates the setting after the held one best (the preset's successor first):
    # the chooser must take it at each detection, so its episode is that schedule's.
    def predict(x):
        held = x[0, -3:-1]
        i = next((j for j, s in enumerate(pc.SETTINGS) if np.allclose(pc.action(*s), held)), 0)
        colregs = np.zeros((k, 1))
        colregs[(i + 1) % k] = 1.0
        return np.stack([colregs, np.zeros((k, 1)), np.ones((k, 1)), np.zeros((k, 1))])

    sc = _two_abeam()
    preset = pc.SETTINGS.index(pc.PRESET)
    ep = cg.evaluate(sc, pc.Chooser(predict))
    assert np.array_equal(ep.own, cg.evaluate(sc, pc.EventPolicy(pc.schedule([preset + 1, preset + 2]))).own)
    once = cg.evaluate(sc, pc.Chooser(predict, once=True))
    assert np.array_equal(once.own, cg.evaluate(sc, pc.EventPolicy(pc.schedule([preset + 1]))).own)


def test_the_suite_figures_are_the_targets_measures():
    ms = [{"collision": 0, "min_range_m": 200, "overall": 0.5, "max_cross_track_m": 100, "arrived": 1,
           "cross_track_after_clear_m": 10, "effort": 100},
          {"collision": 0, "min_range_m": 20, "overall": 0.3, "max_cross_track_m": 300, "arrived": 0,
           "cross_track_after_clear_m": 80, "effort": 200},
          {"collision": 1, "min_range_m": 5, "overall": 0.0, "max_cross_track_m": 200, "arrived": 1,
           "cross_track_after_clear_m": math.nan, "effort": 300}]
    f = pc.suite_figures(ms)
    assert f["collisions"] == 1 and f["inside_rcol"] == 2
    assert f["colregs"] == pytest.approx(0.8 / 3) and f["xt_median_m"] == 200 and f["arrival"] == pytest.approx(2 / 3)
    # The cross-track after past and clear over the episodes that have one: median 45 m, 1 of 2 within 50 m.
    assert f["after_clear_median_m"] == 45 and f["after_clear_within"] == 0.5 and f["effort_s"] == 200


@pytest.mark.parametrize("args, says", [
    (["--families", "b5"], "'b5' is not one of"),
    (["--rounds", "0"], "--rounds 0"),
    (["--ensemble", "0"], "--ensemble 0"),
    (["--arrive", "1.5"], "--arrive 1.5"),
    (["--n", "3", "--families", ""], "at least 10"),
    (["--test", "harbour"], "--test 'harbour'"),
    (["--from", "missing.json"], "missing.json"),
    (["--cv", "0.2,x"], "--cv '0.2,x'"),
])
def test_bad_arguments_are_refused_before_anything_runs(args, says):
    r = subprocess.run([sys.executable, os.path.join(ROOT, "training", "preference_chooser.py"), *args],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and says in r.stderr, r.stderr


def test_the_oracle_takes_each_episodes_best_setting_held_from_the_first_detection():
    sc = _far_head_on()
    runs = [pc.run(sc, [b])[0] for b in range(len(pc.SETTINGS))]
    # Recomputed by hand: COLREGs − 0.2·[xt > 150 m] − [not arrived] − 2·[inside R_col].
    def u(r):
        return r[2] - 0.2 * (r[3] > 150) - (1 - r[4]) - 2 * (r[0] > 0 or r[1] < 30)

    best = runs[int(np.argmax([u(r) for r in runs]))]
    f = pc.oracle_figures([sc], 0.2)
    assert f["colregs"] == best[2] and f["xt_median_m"] == best[3] and f["arrival"] == best[4]
    # Choosing again at the second detection, in hindsight: the best of the 12 branches from there
    # (the first choice held among them), recomputed as their own replays.
    sc = _two_abeam()
    first = [pc.run(sc, [b])[0] for b in range(len(pc.SETTINGS))]
    b1 = int(np.argmax([u(y) for y in first]))
    second = [pc.run(sc, [b1, b])[0] for b in range(len(pc.SETTINGS))]
    b2 = int(np.argmax([u(y) for y in second]))
    f = pc.oracle_figures([sc], 0.2, rounds=2)
    assert f["colregs"] == second[b2][2] and u(second[b2]) >= u(first[b1])


def test_the_cross_validated_predictions_of_an_encounter_never_see_its_own_outcomes():
    rng = np.random.default_rng(0)
    k = len(pc.SETTINGS)

    def sample(i, r, colregs):
        return {"x": rng.normal(size=6).tolist(), "scenario": i, "round": r,
                "y": [[0, 200, colregs, 100, 1, 0, 100]] * k}

    samples = [sample(i, 0, 0.5) for i in range(10)] + [sample(3, 1, 0.5)]
    pred = pc.cross_validated(samples)
    # Encounter 3 (fold 3, both its detections) scored 0 instead: the predictions of fold 3 stay,
    # those of every other fold move.
    changed = [dict(s, y=[[0, 200, 0.0, 100, 1, 0, 100]] * k) if s["scenario"] == 3 else s for s in samples]
    again = pc.cross_validated(changed)
    fold3 = [i for i, s in enumerate(samples) if s["scenario"] % 5 == 3]
    others = [i for i in range(len(samples)) if i not in fold3]
    assert np.array_equal(pred[:, :, fold3], again[:, :, fold3])
    assert not np.allclose(pred[:, :, others], again[:, :, others])


def test_the_first_preference_reaches_sbmpc_at_its_second_decision():
    # environment.md: "a factor applies from the planner's next decision". The planner decides at
    # the reset, before any action, with its own weights, and SB-MPC holds a decision for 5 s. A
    # random encounter's targets are in sight at the reset, so a setting held from the first step
    # gives SB-MPC's own episode for those 5 s (50 steps of 0.1 s), and not the episode of the
    # weights scaled from t = 0.
    sc = cg.scenarios.suite("random", 1, 2_000_000)[0]
    held = cg.evaluate(sc, pc.EventPolicy(pc.schedule([pc.SETTINGS.index((16.0, 1.0))])))
    own = cg.evaluate(sc, "sbmpc:improved")
    scaled = cg.evaluate(sc, cg.baselines.baseline("sbmpc:improved", **po.overrides(16.0, 1.0, 190.0)))
    assert held.t[50] == pytest.approx(5.0)
    assert np.array_equal(held.own[:51], own.own[:51])
    assert not np.array_equal(held.own[:51], scaled.own[:51])


def test_a_chooser_fitted_twice_with_its_seeds_is_the_same_policy():
    rng = np.random.default_rng(1)
    k = len(pc.SETTINGS)
    n = len(pc.features(np.zeros(len(cg._core.obs_features(pc.ENV_CONFIG))), None, 0))
    samples = [{"x": rng.normal(size=n).tolist(), "scenario": i, "round": 0,
                "y": [[0, 200, float(rng.uniform()), float(rng.uniform(0, 300)), 1, 0, 100] for _ in range(k)]}
               for i in range(12)]
    a, b = pc.fit_samples(samples, 2, 5), pc.fit_samples(samples, 2, 5)
    sc = _two_abeam()
    ea, eb = cg.evaluate(sc, pc.Chooser(a)), cg.evaluate(sc, pc.Chooser(b))
    assert np.array_equal(ea.own, eb.own)
    x = np.array([s["x"] for s in samples])
    assert np.array_equal(a(x), b(x)) and not np.array_equal(a(x), pc.fit_samples(samples, 2, 7)(x))
