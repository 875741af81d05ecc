//! Both methods in the thesis's situations (`colregs_env::presets::thesis`), Chapter 6 and 7: the
//! targets hold course and speed and never give way.
//!
//! What COLREGs require, and how it is measured:
//! * head-on (Rule 14): port to port, the target on the own ship's port side at the closest approach
//!   (relative bearing β < 0);
//! * overtaking (Rule 13): keep clear of the overtaken vessel; the thesis overtakes on the starboard
//!   side (target to port at the closest approach) and never inside SBG's 20 m inner radius;
//! * crossing from the right (Rule 15): cross astern of the target;
//! * crossing from the left (Rule 17): stand on; the thesis's SBG has no safety net and is hit.

mod common;

use colregs_env::presets::thesis;
use colregs_env::sim::Outcome;
use common::*;

/// SBG's inner safety radius in the thesis (§4), the closest an overtaking pass may come `[m]`.
const INNER_RADIUS_M: f64 = 20.0;

/// The thesis presets, which the thesis's figures show; the improved presets must do as well.
const METHODS: [&str; 4] = ["vo:thesis", "sbg:thesis", "vo:improved", "sbg:improved"];

#[test]
fn path_following_alone_collides_in_every_situation() {
    // The scenarios are built so that without avoidance the own ship is hit: a baseline for the rest.
    for name in colregs_env::presets::THESIS_NAMES {
        let ep = run(&thesis(name).unwrap(), "los");
        assert_eq!(ep.outcome, Outcome::Collision, "{name}");
    }
}

#[test]
fn head_on_passes_port_to_port() {
    let s = thesis("head_on").unwrap();
    for m in METHODS {
        let ep = run(&s, m);
        assert_eq!(ep.outcome, Outcome::Goal, "{m}");
        let (d, i) = closest(&ep, 0);
        let beta = beta_deg(&ep, 0, i);
        assert!(
            beta < 0.0,
            "{m}: target at β = {beta:.1}° at CPA (must be to port)"
        );
        println!("head_on {m}: d_min {d:.1} m, β_cpa {beta:.1}°");
    }
}

#[test]
fn overtaking_keeps_clear_on_the_starboard_side() {
    let s = thesis("overtaking").unwrap();
    for m in METHODS {
        let ep = run(&s, m);
        assert_eq!(ep.outcome, Outcome::Goal, "{m}");
        let (d, i) = closest(&ep, 0);
        let beta = beta_deg(&ep, 0, i);
        assert!(beta < 0.0, "{m}: overtaken target at β = {beta:.1}°");
        assert!(
            d >= INNER_RADIUS_M,
            "{m}: passed {d:.1} m from the overtaken vessel"
        );
        println!("overtaking {m}: d_min {d:.1} m, β_cpa {beta:.1}°");
    }
}

#[test]
fn crossing_from_the_right_passes_astern() {
    let s = thesis("crossing_right").unwrap();
    for m in METHODS {
        let ep = run(&s, m);
        assert_eq!(ep.outcome, Outcome::Goal, "{m}");
        assert_eq!(crossed_astern(&ep, 0), Some(true), "{m}: crossed ahead");
        println!("crossing_right {m}: d_min {:.1} m", closest(&ep, 0).0);
    }
}

#[test]
fn combined_head_on_then_crossing_from_the_right() {
    let s = thesis("combined").unwrap();
    for m in METHODS {
        let ep = run(&s, m);
        assert_eq!(ep.outcome, Outcome::Goal, "{m}");
        let (_, i) = closest(&ep, 0);
        assert!(beta_deg(&ep, 0, i) < 0.0, "{m}: head-on target not to port");
        assert_eq!(
            crossed_astern(&ep, 1),
            Some(true),
            "{m}: crossed ahead of target 2"
        );
    }
}

#[test]
fn crossing_from_the_left_thesis_sbg_stands_on_and_is_hit() {
    // The thesis's own finding (Chapters 7 and 8): SBG keeps course and speed as the stand-on vessel
    // and has no safety net, so a give-way vessel that never acts runs into it.
    let s = thesis("crossing_left").unwrap();
    let ep = run(&s, "sbg:thesis");
    assert_eq!(ep.outcome, Outcome::Collision);
    assert_eq!(
        first_manoeuvre(&ep),
        None,
        "it never altered course or speed"
    );
    // Its Chapter 9 safety net saves it, with a turn to starboard, never to port (Rule 17(c)).
    let ep = run(&s, "sbg:improved");
    assert_eq!(ep.outcome, Outcome::Goal);
    let (d, i) = closest(&ep, 0);
    assert!(max_port_alteration_deg(&ep, i) < 3.0, "turned to port");
    assert!(d >= INNER_RADIUS_M, "passed {d:.1} m");
    println!(
        "crossing_left sbg:improved: manoeuvre at {:?} s, d_min {d:.1} m",
        first_manoeuvre(&ep)
    );
}

#[test]
fn crossing_from_the_left_vo_improved_stands_on_longer() {
    let s = thesis("crossing_left").unwrap();
    let thesis_ep = run(&s, "vo:thesis");
    let improved_ep = run(&s, "vo:improved");
    // Both avoid the target that does not give way.
    assert_eq!(thesis_ep.outcome, Outcome::Goal);
    assert_eq!(improved_ep.outcome, Outcome::Goal);
    let t_thesis = first_manoeuvre(&thesis_ep).unwrap();
    let t_improved = first_manoeuvre(&improved_ep).unwrap();
    println!("crossing_left: vo:thesis manoeuvres at {t_thesis} s, vo:improved at {t_improved} s");
    assert!(t_improved > t_thesis);
    // The scenario puts the CPA at t = 45 s with both on constant velocities, so the TCPA at time t
    // is 45 − t; `vo:improved` acts at TCPA ≤ 20 s (or range ≤ 200 m, reached later, at t ≈ 26.6 s),
    // i.e. not before t = 25 s.
    assert!(t_improved >= 25.0, "{t_improved}");
    // Rule 17(c): its action is no turn to port for the target on its port side.
    let (_, i) = closest(&improved_ep, 0);
    assert!(max_port_alteration_deg(&improved_ep, i) < 3.0);
}
