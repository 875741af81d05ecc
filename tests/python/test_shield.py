"""The safety shield (colregs_gym.agents.shield): its CPA trigger on analytic geometry, that it changes
nothing while it does not fire, that its fallback avoids what the bare policy hits, and its errors."""

import math

import numpy as np
import pytest

import colregs_gym as cg
from colregs_gym import scenarios
from colregs_gym.agents.shield import Shielded, imminent
from colregs_gym.evaluation import run_episode


def ship(x: float, y: float, heading_deg: float, u: float, v: float = 0.0) -> np.ndarray:
    return np.array([x, y, math.radians(heading_deg), u, v, 0.0])


def straight(obs: np.ndarray) -> np.ndarray:
    """The LOS course at the action's middle speed: runs into every thesis scenario's target."""
    return np.zeros(2, dtype=np.float32)


def test_trigger_head_on_fires_inside_the_horizon_only():
    # Reciprocal courses 1000 m apart at 5 m/s each: CPA 0 m after 1000 / 10 = 100 s.
    own, tgt = ship(0, 0, 0, 5), ship(1000, 0, 180, 5)
    assert imminent(own, tgt[None], dcpa_m=10, tcpa_s=120)
    assert not imminent(own, tgt[None], dcpa_m=10, tcpa_s=90)


def test_trigger_uses_the_passing_distance():
    # The same meeting with the target 50 m to starboard: CPA 50 m.
    own, tgt = ship(0, 0, 0, 5), ship(1000, 50, 180, 5)
    assert imminent(own, tgt[None], dcpa_m=60, tcpa_s=120)
    assert not imminent(own, tgt[None], dcpa_m=45, tcpa_s=120)


def test_trigger_uses_velocity_over_ground():
    # Own heading east (ψ = 90°) and a target 1000 m east heading west: head-on, CPA 0 after 100 s.
    own, tgt = ship(0, 0, 90, 5), ship(0, 1000, -90, 5)
    assert imminent(own, tgt[None], dcpa_m=10, tcpa_s=120)
    # Pure sway: heading north, drifting east at 5 m/s (v > 0 is to starboard) toward the same target.
    own_sway = ship(0, 0, 0, 0, v=5)
    assert imminent(own_sway, tgt[None], dcpa_m=10, tcpa_s=120)
    # An opening target (behind, going away) never fires, however large the thresholds.
    away = ship(-100, 0, 180, 5)
    assert not imminent(ship(0, 0, 0, 5), away[None], dcpa_m=1e6, tcpa_s=1e6)
    assert not imminent(own, np.zeros((0, 6)), dcpa_m=1e6, tcpa_s=1e6)


def test_a_shield_that_never_fires_changes_nothing():
    sc = scenarios.imazu(12)
    bare = run_episode(lambda obs, env: straight(obs), sc)
    shielded = Shielded(straight, fallback="vo:improved", dcpa_m=1e-9, tcpa_s=1e-9)
    ep = cg.evaluate(sc, shielded)
    assert shielded.shares == [0.0]
    np.testing.assert_array_equal(ep.own, bare.own)
    assert ep.outcome == bare.outcome
    assert ep.policy == "callable:straight+shield:vo:improved"


@pytest.mark.parametrize("name", ["head_on", "crossing_right"])
def test_the_fallback_avoids_what_the_bare_policy_hits(name):
    sc = scenarios.thesis(name)
    assert run_episode(lambda obs, env: straight(obs), sc).collision  # the bare policy collides
    shielded = Shielded(straight, fallback="sbmpc")
    ep = cg.evaluate(sc, shielded)
    assert not ep.collision
    assert 0.0 < shielded.shares[-1] < 1.0  # it took over for a part of the episode only


def test_bad_settings_are_refused_by_name():
    with pytest.raises(cg.ColregsError, match="policy"):
        Shielded(straight, fallback="no-such-policy")
    with pytest.raises(cg.ColregsError, match="dcpa_m"):
        Shielded(straight, dcpa_m=-1)
    with pytest.raises(cg.ColregsError, match="tcpa_s"):
        Shielded(straight, tcpa_s=float("nan"))
    with pytest.raises(cg.ColregsError, match="policy"):
        Shielded(42)


def test_cli_shield_needs_a_model(tmp_path, capsys):
    from colregs_gym.tools import cli

    code = cli.main(["benchmark", "--suites", "thesis", "--methods", "los", "--shield", "sbmpc",
                     "--out", str(tmp_path / "b"), "--no-plots", "--no-progress"])
    assert code == 2
    assert "--shield" in capsys.readouterr().err
    assert not (tmp_path / "b").exists()  # refused before any episode ran
