"""Current, wind and LOS compensation through the Python API: the scenario's ``environment`` section,
the random generator's current, the optional observation features, and the path-following measurement
of docs/environment.md (plain LOS's steady cross-track against its analytic value)."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import colregs_gym as cg
from thesis import disturbances


def _scenario(**extra: object) -> dict:
    doc = {
        "name": "sea",
        "duration_s": 60,
        "own_ship": {
            "position_m": [0, 0],
            "heading_deg": 0,
            "speed_mps": 8,
            "waypoints_m": [[0, 0], [2000, 0]],
            "cruise_speed_mps": 8,
        },
    }
    doc.update(extra)
    return doc


def test_environment_section_runs_and_round_trips():
    doc = _scenario(
        environment={"current": {"speed_mps": 1.0, "direction_deg": 90}, "wind": {"speed_mps": 10, "direction_deg": 270}}
    )
    sc = cg.Scenario(doc)
    assert sc.data["environment"]["current"] == {"speed_mps": 1.0, "direction_deg": 90.0}
    ep = cg.simulate(sc)
    calm = cg.simulate(_scenario())
    # A current flowing east and a wind from the west both push the ship to starboard of its path.
    assert ep.cross_track[-1] > calm.cross_track[-1] + 1.0
    # A calm scenario writes no environment section.
    assert "environment" not in cg.scenarios.thesis("head_on").data


@pytest.mark.parametrize(
    ("environment", "field"),
    [
        ({"current": {"speed_mps": 1, "direction_deg": 0, "typo": 1}}, "typo"),
        ({"waves": {}}, "waves"),
        ({"current": {"speed_mps": 7, "direction_deg": 0}}, "environment.current.speed_mps"),
        ({"wind": {"speed_mps": -1, "direction_deg": 0}}, "environment.wind.speed_mps"),
    ],
)
def test_bad_environment_is_refused_by_name(environment: dict, field: str):
    with pytest.raises(cg.ColregsError, match=field.replace(".", r"\.")):
        cg.simulate(_scenario(environment=environment))


def test_random_current_keeps_the_encounter():
    a = cg.scenarios.random(5)
    b = cg.scenarios.random(5, current_speed_mps=[0.5, 1.0])
    assert a.data["targets"] == b.data["targets"]
    c = b.data["environment"]["current"]
    assert 0.5 <= c["speed_mps"] < 1.0 and 0.0 <= c["direction_deg"] < 360.0
    assert "environment" not in a.data
    d = cg.scenarios.random(5, current_speed_mps=[0.5, 1.0], wind_speed_mps=[5, 10], current_variation={"time_constant_s": 100})
    assert d.data["targets"] == a.data["targets"]
    assert d.data["environment"]["current"]["variation"]["time_constant_s"] == 100
    assert 5 <= d.data["environment"]["wind"]["speed_mps"] < 10
    with pytest.raises(cg.ColregsError, match="wind_speed_mps"):
        cg.scenarios.random(5, wind_speed_mps=[5, 50])
    e = cg.scenarios.random(5, los={"compensation": "integral"}, controller={"surge_feedforward": "water"})
    assert e.data["los"]["compensation"] == "integral" and e.data["controller"]["surge_feedforward"] == "water"
    assert e.data["targets"] == a.data["targets"]


def test_disturbance_features_are_optional_and_in_bounds():
    plain = gym.make("colregs_gym/HeadOn-v2")
    env = gym.make("colregs_gym/Encounter-v2", observation={"disturbances": True},
                   source={"type": "random", "current_speed_mps": [1.0, 2.0]})
    n0 = plain.observation_space.shape[0]
    assert env.observation_space.shape[0] == n0 + 4
    names = env.unwrapped.core.obs_names()
    assert names[-4:] == ["current_x", "current_y", "wind_x", "wind_y"]
    obs, _ = env.reset(seed=2)
    current = env.unwrapped.scenario.data["environment"]["current"]
    # The body-frame current has the scenario's speed (the own ship starts heading north: no turn yet).
    assert math.hypot(obs[-4] * 2.0, obs[-3] * 2.0) == pytest.approx(current["speed_mps"], rel=1e-5)
    for _ in range(20):
        obs, *_ = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs) and np.isfinite(obs).all()


def test_plain_los_settles_at_the_analytic_offset_and_ilos_on_the_path():
    e, u_r = disturbances.steady_cross_track("none", 1.0)
    assert e == pytest.approx(40.0 * 1.0 / math.sqrt(u_r**2 - 1.0), rel=0.01)
    e_ilos, _ = disturbances.steady_cross_track("integral", 1.0)
    assert abs(e_ilos) < 0.05
