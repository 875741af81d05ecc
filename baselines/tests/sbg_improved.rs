//! Regression tests for `sbg:improved`'s stand-on net, in hand-built encounters where the targets
//! hold course and speed and never give way. The own ship starts at the origin heading north at
//! 8 m/s on a straight path due north (the random generator's own ship).
//!
//! The thresholds are the rules': a turn of 3° or more is a manoeuvre (the scoring reference's
//! course-change threshold), Rule 17(c) forbids a stand-on vessel to alter to port for a vessel
//! crossing from its own port side.

mod common;

use colregs_env::scenario::Scenario;
use colregs_env::sim::Outcome;
use common::*;
use serde_json::json;

const OWN_SPEED: f64 = 8.0;
/// SBG's inner radius `R_s,inner` (thesis §4) `[m]`: the circle the own ship must stay out of.
const INNER_RADIUS_M: f64 = 20.0;

/// Constant-velocity targets `(x, y, course_deg, speed)` round an own ship going north.
fn encounter(targets: &[(f64, f64, f64, f64)], duration_s: f64) -> Scenario {
    let goal = OWN_SPEED * (duration_s - 60.0);
    let t: Vec<_> = targets
        .iter()
        .map(|&(x, y, c, u)| json!({"position_m": [x, y], "heading_deg": c, "speed_mps": u}))
        .collect();
    let s = json!({
        "name": "hand-built",
        "duration_s": duration_s,
        "own_ship": {"position_m": [0.0, 0.0], "heading_deg": 0.0, "speed_mps": OWN_SPEED,
                     "waypoints_m": [[0.0, 0.0], [goal, 0.0]], "cruise_speed_mps": OWN_SPEED},
        "targets": t,
    });
    Scenario::from_json(&s.to_string()).unwrap()
}

/// Heading change from the start at sample `i` `[deg]`, positive to starboard.
fn dpsi(ep: &colregs_env::Episode, i: usize) -> f64 {
    colregs_env::frame::wrap_pi(ep.own[i][2] - ep.own[0][2]).to_degrees()
}

#[test]
fn the_net_turns_away_from_a_vessel_overtaking_on_the_starboard_side() {
    // A 12.5 m/s vessel comes up from 610 m astern, a little to port, heading 4.7°: it drifts
    // east at 1 m/s and would pass the own ship's closest point on its starboard side (random
    // seed 71's geometry). The own ship is overtaken (Rule 13) and stands on (Rule 17) until the
    // net fires; turning 60° to starboard then steered across the overtaking vessel's bow and was
    // hit. Away from it is to port.
    let s = encounter(&[(-609.0, -92.0, 4.7, 12.5)], 300.0);
    let ep = run(&s, "sbg:improved");
    assert_ne!(ep.outcome, Outcome::Collision);
    let (d, i) = closest(&ep, 0);
    assert!(d > INNER_RADIUS_M, "passed at {d:.1} m");
    let first = (0..i)
        .find(|&k| dpsi(&ep, k).abs() >= 3.0)
        .expect("the net fires");
    assert!(
        dpsi(&ep, first) < 0.0,
        "first turn {:.1}°",
        dpsi(&ep, first)
    );
    // The mirror image, overtaken from the starboard quarter drifting west: away is to
    // starboard.
    let s = encounter(&[(-609.0, 92.0, -4.7, 12.5)], 300.0);
    let ep = run(&s, "sbg:improved");
    assert_ne!(ep.outcome, Outcome::Collision);
    let (d, i) = closest(&ep, 0);
    assert!(d > INNER_RADIUS_M, "passed at {d:.1} m");
    let first = (0..i)
        .find(|&k| dpsi(&ep, k).abs() >= 3.0)
        .expect("the net fires");
    assert!(
        dpsi(&ep, first) > 0.0,
        "first turn {:.1}°",
        dpsi(&ep, first)
    );
}

#[test]
fn the_net_holds_while_any_member_of_a_stand_on_cluster_is_ahead() {
    // Two vessels crossing from the port side, 140 m apart (their 100 m outer circles overlap:
    // one cluster), both on near-collision courses (random seed 117's geometry: closest approach
    // 31 m after 115 s and 27 m after 105 s if nobody acts). The net fires for the nearer one;
    // when it has passed, the other is still forward of the beam and closing, and the own ship
    // must not turn back to port across its bow (Rule 17(c)): before, the hold watched only the
    // target the net fired for, and the own ship was hit by the other.
    let s = encounter(
        &[(461.0, -718.0, 58.1, 7.15), (574.0, -637.0, 68.0, 6.33)],
        330.0,
    );
    let ep = run(&s, "sbg:improved");
    assert_ne!(ep.outcome, Outcome::Collision);
    let (d0, _) = closest(&ep, 0);
    let (d1, _) = closest(&ep, 1);
    assert!(
        d0.min(d1) > INNER_RADIUS_M,
        "passed at {d0:.1} m, {d1:.1} m"
    );
}

#[test]
fn a_vessel_overtaking_from_astern_is_not_merged_with_one_ahead() {
    // A vessel crossing from starboard 1140 m ahead (the own ship gives way) and a faster one
    // (11.6 m/s) coming up from 460 m astern on the port quarter (random seed 21's geometry).
    // Merged into one cluster as the own ship passes between them, the cluster's centre fell
    // beside the own ship, Algorithm 2 released it on the cluster's mean motion, and it was hit
    // by the crossing vessel.
    let s = encounter(
        &[(1097.9, 304.7, -141.0, 4.57), (-437.1, -149.0, 5.5, 11.57)],
        400.0,
    );
    let ep = run(&s, "sbg:improved");
    assert_ne!(ep.outcome, Outcome::Collision);
    let (d0, _) = closest(&ep, 0);
    let (d1, _) = closest(&ep, 1);
    // (SBG's tangent construction keeps it about the inner radius off the crossing vessel.)
    println!("passed at {d0:.1} m and {d1:.1} m");
    // Rule 15: the give-way own ship crosses astern of the vessel on its starboard side.
    assert_eq!(crossed_astern(&ep, 0), Some(true));
}

#[test]
fn after_the_net_the_return_waits_until_it_clears_the_target() {
    // A vessel crossing from port (5.8 m/s, heading 75°) that never gives way, nearly parallel to
    // the net leg once the own ship has turned (random seed 187's geometry). The net fires; the
    // return to the course stood on, once the target was abeam, crossed its bow at 8 m. The
    // net leg's course is kept until the return passes outside the inner circle.
    let s = encounter(&[(704.1, -543.6, 75.0, 5.77)], 330.0);
    let ep = run(&s, "sbg:improved");
    assert_ne!(ep.outcome, Outcome::Collision);
    let (d, _) = closest(&ep, 0);
    assert!(d > INNER_RADIUS_M, "passed at {d:.1} m");
}

/// Runs `scenario` with `sbg:improved` and parameter overrides.
fn run_with(s: &Scenario, params: serde_json::Value) -> colregs_env::Episode {
    use colregs_baselines::BaselineFactory;
    use colregs_env::pilot::PilotFactory;
    let f = BaselineFactory;
    let mut pilot = f.make("sbg:improved", &params).unwrap();
    colregs_env::sim::simulate(s, pilot.as_mut(), &f).unwrap()
}

#[test]
fn the_leg_after_the_overtaking_waypoint_is_checked_against_the_target() {
    // A slow vessel (4.4 m/s, heading 12°: drifting to starboard at 0.9 m/s) 470 m ahead, a little
    // to port (random seed 150's target 1, which never gives way). SBG overtakes it on its
    // starboard side (Step 2, θ ≤ 5π/4) with one waypoint tangent to its circles at the present
    // and CPA positions, predicted once at the switch. The own ship reached that waypoint while
    // the target was still 54 m ahead, and the leg to the next path waypoint turned 50° to port
    // across its bow; Algorithm 2 neither released (σ̇ < 0) nor planned again. With the
    // clear-course check the return waits until its course clears the inner circle.
    let s = encounter(&[(468.0, -69.0, 12.0, 4.4)], 250.0);
    let off = run_with(&s, json!({"clear_time_s": 0.0}));
    assert_eq!(off.outcome, Outcome::Collision, "the plan-once failure");
    let ep = run(&s, "sbg:improved");
    assert_ne!(ep.outcome, Outcome::Collision);
    // The overtaking pass stays on the target's starboard side (Step 2's side): while the own
    // ship draws level, the target is on its port side.
    let (_, i) = closest(&ep, 0);
    assert!(
        beta_deg(&ep, 0, i) < 0.0,
        "β at the closest approach {:.1}°",
        beta_deg(&ep, 0, i)
    );
}
