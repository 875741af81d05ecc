"""The scripted baselines through simulate(): the thesis's Chapter 6 outcomes and parameter errors."""

import numpy as np
import pytest

import colregs_gym as cg

# Thesis Chapter 6: "both SBG and VO were able to avoid the obstacles and pass on the right side
# according to COLREGs rules 13-15" in head-on, overtaking, crossing (from the right) and combined.
AVOIDED = ["head_on", "overtaking", "crossing_right", "combined"]


@pytest.mark.parametrize("name", AVOIDED)
@pytest.mark.parametrize("policy", ["vo", "sbg", "vo:improved", "sbg:improved"])
def test_thesis_situations_are_avoided(name, policy):
    ep = cg.simulate(cg.scenarios.thesis(name), policy=policy)
    assert not ep.collision, ep.summary()


def test_head_on_passes_port_to_port():
    # Rule 14: both turn to starboard, so at the closest approach the target is on the own port side.
    for policy in ("vo", "sbg"):
        ep = cg.simulate("thesis:head_on", policy=policy)
        i = int(np.argmin(np.linalg.norm(ep.targets[0, :, :2] - ep.own[:, :2], axis=1)))
        rel = ep.targets[0, i, :2] - ep.own[i, :2]
        psi = ep.own[i, 2]
        starboard = -rel[0] * np.sin(psi) + rel[1] * np.cos(psi)  # body-frame y (to starboard)
        assert starboard < 0, f"{policy}: target passed on the starboard side"


def test_crossing_from_the_left_thesis_sbg_does_not_act_but_improved_does():
    # Thesis Chapter 7/8: SBG has no safety net when the give-way vessel (crossing from the left)
    # does not give way; its Chapter 9 net is meant to fix that.
    assert cg.simulate("thesis:crossing_left", policy="sbg:thesis").collision
    assert not cg.simulate("thesis:crossing_left", policy="sbg:improved").collision


def test_policy_parameters_are_validated():
    with pytest.raises(cg.ColregsError, match="inner_radius_m"):
        cg.simulate("thesis:head_on", policy=cg.Policy("sbg", inner_radius_m=80.0))
    with pytest.raises(cg.ColregsError, match="n_u"):
        cg.simulate("thesis:head_on", policy=cg.Policy("vo", n_u=0))
    with pytest.raises(cg.ColregsError, match="bogus"):
        cg.simulate("thesis:head_on", policy=cg.Policy("vo", bogus=1))
    with pytest.raises(cg.UnknownNameError):
        cg.simulate("thesis:head_on", policy="vo:fancy")
    ep = cg.simulate("thesis:head_on", policy=cg.Policy("vo:improved", t_max_s=90.0))
    assert not ep.collision


def test_reactive_targets_run_policies_too():
    d = cg.scenarios.thesis("head_on").data
    d["targets"][0]["behaviour"] = {"type": "policy", "name": "vo"}
    ep = cg.simulate(d, policy="vo")
    assert not ep.collision
    # The target manoeuvred: its heading left 180°.
    assert np.max(np.abs(np.unwrap(ep.targets[0, :, 2]) - ep.targets[0, 0, 2])) > np.radians(5)
