//! SB-MPC's behaviours in hand-built encounters. The own ship starts at the origin heading north at
//! 8 m/s on a straight path due north; each target holds course and speed and never gives way. The
//! targets are placed by their time and distance of closest approach (`place_target`), so every
//! encounter is an exact collision course without avoidance.
//!
//! The thresholds come from the rules and the scoring reference (`colregs-scoring.md`):
//! a manoeuvre is a course change of 3° or a speed change of 1 m/s; `R_min` = 100 m is the minimum
//! acceptable passing distance, `R_col` = 30 m the range scored as a collision; close quarters
//! (where a stand-on vessel may act, Rule 17(a)(ii)) begins at `L_max` = 1100 m.

mod common;

use colregs_baselines::BaselineFactory;
use colregs_env::frame::{wrap_pi, Vec2};
use colregs_env::pilot::PilotFactory;
use colregs_env::presets::place_target;
use colregs_env::scenario::Scenario;
use colregs_env::sim::{simulate, Episode, Outcome};
use common::*;
use serde_json::{json, Value};

const OWN_SPEED: f64 = 8.0;
/// Scoring reference: the minimum acceptable passing distance `R_min` `[m]`.
const R_MIN_M: f64 = 100.0;
/// Scoring reference: close quarters, `L_max` `[m]`.
const L_MAX_M: f64 = 1100.0;
/// Scoring reference: a manoeuvre is a course change of this much `[deg]` ...
const MANOEUVRE_COURSE_DEG: f64 = 3.0;
/// ... or a speed change of this much `[m/s]`.
const MANOEUVRE_SPEED_MPS: f64 = 1.0;

/// One target on an exact collision course: course `[deg]`, speed `[m/s]`, meeting after `tcpa`.
fn encounter(course_deg: f64, speed: f64, tcpa: f64) -> Scenario {
    let p = place_target(
        Vec2::zeros(),
        Vec2::new(OWN_SPEED, 0.0),
        course_deg.to_radians(),
        speed,
        tcpa,
        0.0,
    )
    .unwrap();
    let goal = 2.0 * OWN_SPEED * tcpa + 1000.0;
    let s = json!({
        "name": "hand-built",
        "duration_s": 2.0 * goal / OWN_SPEED,
        "own_ship": {"position_m": [0.0, 0.0], "heading_deg": 0.0, "speed_mps": OWN_SPEED,
                     "waypoints_m": [[0.0, 0.0], [goal, 0.0]], "cruise_speed_mps": OWN_SPEED},
        "targets": [{"position_m": [p.x, p.y], "heading_deg": course_deg, "speed_mps": speed}],
    });
    Scenario::from_json(&s.to_string()).unwrap()
}

fn run_with(s: &Scenario, params: Value) -> Episode {
    let f = BaselineFactory;
    let mut pilot = f.make("sbmpc", &params).unwrap();
    simulate(s, pilot.as_mut(), &f).unwrap()
}

/// Heading change from the start at sample `i` `[deg]`, positive to starboard.
fn dpsi(ep: &Episode, i: usize) -> f64 {
    wrap_pi(ep.own[i][2] - ep.own[0][2]).to_degrees()
}

fn speed(ep: &Episode, i: usize) -> f64 {
    ep.own[i][3].hypot(ep.own[i][4])
}

/// The first sample of a manoeuvre by the scoring reference's thresholds.
fn manoeuvre(ep: &Episode) -> Option<usize> {
    (0..ep.len()).find(|&i| {
        dpsi(ep, i).abs() >= MANOEUVRE_COURSE_DEG
            || (speed(ep, i) - speed(ep, 0)).abs() >= MANOEUVRE_SPEED_MPS
    })
}

fn range(ep: &Episode, i: usize) -> f64 {
    let (o, t) = (&ep.own[i], &ep.targets[0][i]);
    (o[0] - t[0]).hypot(o[1] - t[1])
}

#[test]
fn head_on_alters_to_starboard_and_passes_port_to_port() {
    // Reciprocal courses, 8 m/s each, meeting after 100 s: 1600 m apart at the start.
    let ep = run(&encounter(180.0, 8.0, 100.0), "sbmpc");
    assert_eq!(ep.outcome, Outcome::Goal);
    let m = manoeuvre(&ep).expect("it must manoeuvre");
    assert!(dpsi(&ep, m) > 0.0, "first alteration {:.1}°", dpsi(&ep, m));
    let (d, i) = closest(&ep, 0);
    // Rule 14: port to port, the target on the own port side at the closest approach.
    let beta = beta_deg(&ep, 0, i);
    assert!(beta < 0.0, "β at CPA {beta:.1}°");
    assert!(d >= R_MIN_M, "passed at {d:.1} m");
    println!(
        "head-on: first manoeuvre at {:.1} s ({:.0} m), d_min {d:.1} m, β {beta:.1}°",
        ep.t[m],
        range(&ep, m)
    );
}

#[test]
fn give_way_crossing_alters_to_starboard_and_passes_astern() {
    // The target comes from the starboard side heading west at 6 m/s, meeting after 100 s.
    let ep = run(&encounter(-90.0, 6.0, 100.0), "sbmpc");
    assert_eq!(ep.outcome, Outcome::Goal);
    let m = manoeuvre(&ep).expect("it must manoeuvre");
    assert!(dpsi(&ep, m) > 0.0, "first alteration {:.1}°", dpsi(&ep, m));
    let (d, _) = closest(&ep, 0);
    // Rule 15: avoid crossing ahead of the stand-on vessel.
    assert_eq!(crossed_astern(&ep, 0), Some(true));
    assert!(d >= R_MIN_M, "passed at {d:.1} m");
    println!(
        "crossing give-way: first manoeuvre at {:.1} s, d_min {d:.1} m",
        ep.t[m]
    );
}

#[test]
fn stand_on_keeps_course_and_speed_until_close_quarters() {
    // The target comes from the port side heading east at 6 m/s, meeting after 150 s: 1500 m
    // away at the start, it is the give-way vessel and never acts.
    let ep = run(&encounter(90.0, 6.0, 150.0), "sbmpc");
    assert_ne!(ep.outcome, Outcome::Collision);
    assert!(range(&ep, 0) > L_MAX_M);
    // Rule 17(a)(i): course and speed kept at least until close quarters.
    let m = manoeuvre(&ep).expect("it must act once the give-way vessel evidently does not");
    assert!(range(&ep, m) <= L_MAX_M, "acted at {:.0} m", range(&ep, m));
    // Rule 17(c): no alteration to port for a vessel on the own port side, until it is passed.
    let (d, i) = closest(&ep, 0);
    assert!(max_port_alteration_deg(&ep, i) < MANOEUVRE_COURSE_DEG);
    println!(
        "stand-on: acted at {:.1} s, {:.0} m; d_min {d:.1} m",
        ep.t[m],
        range(&ep, m)
    );
}

#[test]
fn reduces_speed_when_it_cannot_turn() {
    // A narrow channel: no course offset is available, only the path and the speed factors. The
    // target comes from starboard heading west at 6 m/s, meeting after 60 s (480 m ahead on the
    // path); slowing lets it cross ahead.
    let s = encounter(-90.0, 6.0, 60.0);
    let ep = run_with(&s, json!({"course_offsets_deg": [0.0]}));
    assert_ne!(ep.outcome, Outcome::Collision);
    let (d, i) = closest(&ep, 0);
    let slowest = (0..=i).map(|k| speed(&ep, k)).fold(f64::INFINITY, f64::min);
    assert!(
        slowest <= OWN_SPEED - MANOEUVRE_SPEED_MPS,
        "slowest {slowest:.2} m/s"
    );
    let max_turn = (0..=i).map(|k| dpsi(&ep, k).abs()).fold(0.0, f64::max);
    assert!(max_turn < MANOEUVRE_COURSE_DEG, "turned {max_turn:.1}°");
    assert_eq!(crossed_astern(&ep, 0), Some(true));
    println!("narrow channel: slowest {slowest:.2} m/s, d_min {d:.1} m");
}

/// Two targets: `give_way` the course, speed and TCPA of one the own ship gives way to, `stand_on`
/// those of one it stands on for, each on an exact collision course.
fn two_targets(give_way: (f64, f64, f64), stand_on: (f64, f64, f64)) -> Scenario {
    let a = encounter(give_way.0, give_way.1, give_way.2);
    let b = encounter(stand_on.0, stand_on.1, stand_on.2);
    let mut s = a.clone();
    s.targets.push(b.targets[0].clone());
    s
}

#[test]
fn with_both_roles_a_cheap_stand_on_speed_change_slows_instead_of_turning() {
    // Give way to a target from starboard heading 300° at 6 m/s (meeting after 90 s; slowing lets
    // it cross ahead) while standing on for one from port heading east at 6 m/s (meeting after
    // 150 s). By default every departure from the nominal behaviour
    // costs the same while standing on, and the own ship turns; with a speed change charged 1/6 of
    // it (the reference's Rule 17 weights, 0.25 against 1.5) it keeps its course and slows.
    let s = two_targets((-60.0, 6.0, 90.0), (90.0, 6.0, 150.0));
    let turned = |ep: &Episode, until: f64| {
        (0..ep.len())
            .filter(|&k| ep.t[k] <= until)
            .map(|k| dpsi(ep, k).abs())
            .fold(0.0, f64::max)
    };
    let slowest = |ep: &Episode, until: f64| {
        (0..ep.len())
            .filter(|&k| ep.t[k] <= until)
            .map(|k| speed(ep, k))
            .fold(f64::INFINITY, f64::min)
    };
    let t_a = 90.0; // the give-way target's closest approach without avoidance
    let default = run_with(&s, json!({}));
    assert!(turned(&default, t_a) >= MANOEUVRE_COURSE_DEG);
    let cheap = run_with(&s, json!({"stand_on_speed_share": 1.0 / 6.0}));
    assert_ne!(cheap.outcome, Outcome::Collision);
    assert!(
        turned(&cheap, t_a) < MANOEUVRE_COURSE_DEG,
        "turned {:.1}°",
        turned(&cheap, t_a)
    );
    assert!(slowest(&cheap, t_a) <= OWN_SPEED - MANOEUVRE_SPEED_MPS);
    assert_eq!(crossed_astern(&cheap, 0), Some(true));
    println!(
        "both roles: default turned {:.1}°; share 1/6 slowest {:.2} m/s, d_min {:.1} m",
        turned(&default, t_a),
        slowest(&cheap, t_a),
        closest(&cheap, 0).0
    );
}

#[test]
fn bad_parameters_are_refused_by_name() {
    let f = BaselineFactory;
    for (params, field, allowed) in [
        (json!({"horizon_s": 0.0}), "horizon_s", "> 0"),
        (
            json!({"speed_factors": [1.0, -0.5]}),
            "speed_factors[1]",
            "[0, 1.5]",
        ),
        (
            json!({"course_offsets_deg": []}),
            "course_offsets_deg",
            "1 to 37",
        ),
        (json!({"d_close_m": 50.0}), "d_close_m", "190"),
        (json!({"kappa": -1.0}), "kappa", ">= 0"),
        (
            json!({"stand_on_speed_share": 1.5}),
            "stand_on_speed_share",
            "[0, 1]",
        ),
        (
            json!({"prediction_step_s": 1.5}),
            "prediction_step_s",
            "[0, 1]",
        ),
    ] {
        let e = f.make("sbmpc", &params).err().unwrap().to_string();
        assert!(e.contains(field) && e.contains(allowed), "{params}: {e}");
    }
    let e = f
        .make("sbmpc", &json!({"d_safe": 100.0}))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("d_safe") && e.contains("d_safe_m"), "{e}");
}

#[test]
fn thesis_situations_without_collision() {
    // The thesis's five situations (Chapters 6-7, own ship at its 9.67 m/s top speed): no contact;
    // head-on port to port, crossing from the right astern of the target.
    for name in colregs_env::presets::THESIS_NAMES {
        let ep = run(&colregs_env::presets::thesis(name).unwrap(), "sbmpc");
        assert_ne!(ep.outcome, Outcome::Collision, "{name}");
        println!("{name}: {:?}, d_min {:.1} m", ep.outcome, min_distance(&ep));
    }
    let ep = run(&colregs_env::presets::thesis("head_on").unwrap(), "sbmpc");
    let (_, i) = closest(&ep, 0);
    assert!(beta_deg(&ep, 0, i) < 0.0);
    let ep = run(
        &colregs_env::presets::thesis("crossing_right").unwrap(),
        "sbmpc",
    );
    assert_eq!(crossed_astern(&ep, 0), Some(true));
}

/// The set-points SB-MPC gives over `s` (own ship steered by them) and the role it holds for the
/// target, with a far-off track of id `ghost_id` added first to what it sees while `t` lies in
/// `window` `[s]`.
fn setpoints_with_ghost(
    s: &Scenario,
    window: (f64, f64),
    ghost_id: usize,
) -> Vec<(f64, f64, Value)> {
    use colregs_env::pilot::Observed;
    use colregs_env::world::World;
    let f = BaselineFactory;
    let mut pilot = f.make("sbmpc", &Value::Null).unwrap();
    let mut w = World::from_scenario(s, &f).unwrap();
    let mut out = Vec::new();
    for _ in 0..s.n_steps() {
        let mut seen = w.observe_targets();
        let ghost = w.t >= window.0 && w.t < window.1;
        if ghost {
            // A radar false alarm's track 50 km away, at rest: never a hazard.
            seen.insert(
                0,
                Observed {
                    id: ghost_id,
                    position: Vec2::new(50_000.0, 50_000.0),
                    velocity: Vec2::zeros(),
                    heading: 0.0,
                    course: 0.0,
                    speed: 0.0,
                    length: 8.5,
                    beam: 3.0,
                    status: Default::default(),
                },
            );
        }
        let sp = pilot.decide(&w.own_input(&seen));
        let role = pilot.debug_state()["targets"][usize::from(ghost)]["situation"].clone();
        out.push((sp.u_d, sp.psi_d, role));
        w.step(sp);
    }
    out
}

/// SB-MPC keeps an encounter's memory by target id (issue 24): a track that appears and vanishes
/// (a confirmed false alarm, far away) while the own ship gives way, stands on or meets a target
/// head-on changes neither the role it holds for the target nor any set-point. (Keyed by position,
/// the pairs shift when it appears and the encounters restart: the give-way role is lost while the
/// own ship's manoeuvre keeps the predicted pass wide.)
#[test]
fn a_passing_false_track_leaves_the_encounters_as_they_were() {
    for (course, speed, tcpa) in [(-90.0, 6.0, 100.0), (90.0, 6.0, 150.0), (180.0, 8.0, 100.0)] {
        let s = encounter(course, speed, tcpa);
        let clean = setpoints_with_ghost(&s, (0.0, 0.0), 1_000_007);
        assert!(
            clean.iter().any(|x| !x.2.is_null()),
            "an encounter under way"
        );
        for window in [(20.0, 40.0), (60.0, 90.0), (120.0, 140.0)] {
            let ghost = setpoints_with_ghost(&s, window, 1_000_007);
            assert_eq!(
                ghost, clean,
                "target course {course}°, ghost in {window:?} s"
            );
        }
    }
}
