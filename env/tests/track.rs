//! The `"track"` target: a replayed, time-stamped track against analytic interpolation, its
//! handover to a pilot, and the validation of its fields.

use colregs_env::scenario::Scenario;
use colregs_env::track::Track;
use colregs_env::{CoreFactory, EnvError, SetPoint, World};

/// A scenario with a still own ship far away and one target whose behaviour is `behaviour` and
/// whose start is `start` (`"position_m": ..., "heading_deg": ..., "speed_mps": ...`).
fn scenario(start: &str, behaviour: &str) -> String {
    format!(
        r#"{{"name": "track", "dt_s": 0.1, "duration_s": 100,
            "own_ship": {{"position_m": [-5000, -5000], "heading_deg": 0, "speed_mps": 0,
                         "waypoints_m": [[-5000, -5000], [-4000, -5000]], "cruise_speed_mps": 0}},
            "targets": [{{{start}, "behaviour": {behaviour}}}]}}"#
    )
}

fn world(start: &str, behaviour: &str) -> World {
    let s = Scenario::from_json(&scenario(start, behaviour)).unwrap();
    World::from_scenario(&s, &CoreFactory).unwrap()
}

fn run_to(w: &mut World, t: f64) {
    while (w.t - t).abs() > 1e-9 && w.t < t {
        w.step(SetPoint::new(0.0, 0.0));
    }
}

const LINEAR: &str = r#"{"type": "track", "times_s": [0, 10, 30],
    "positions_m": [[0, 0], [50, 0], [50, 100]]}"#;
const LINEAR_START: &str = r#""position_m": [0, 0], "heading_deg": 0, "speed_mps": 5"#;

/// Linear interpolation by hand: 5 m/s north for 10 s, then 5 m/s east for 20 s, then dead reckoning
/// east. At 5 s: (25, 0), course 0°; at 20 s: (50, 50), course 90°; at 40 s: (50, 150).
#[test]
fn linear_track_is_replayed_exactly() {
    let mut w = world(LINEAR_START, LINEAR);
    for (t, x, y, psi_deg) in [
        (5.0, 25.0, 0.0, 0.0),
        (20.0, 50.0, 50.0, 90.0),
        (40.0, 50.0, 150.0, 90.0),
    ] {
        run_to(&mut w, t);
        let s = w.targets[0].ship.state;
        assert!(
            (s.x - x).abs() < 1e-9 && (s.y - y).abs() < 1e-9,
            "t={t}: {s:?}"
        );
        assert!((s.psi.to_degrees() - psi_deg).abs() < 1e-9, "t={t}: {s:?}");
        assert!(
            (s.u - 5.0).abs() < 1e-9 && s.v == 0.0 && s.r == 0.0,
            "t={t}: {s:?}"
        );
    }
}

/// The cubic p(t) = (t + 0.01 t², 0.001 t³ − 0.02 t²) and its velocity at the fixes: a cubic
/// Hermite spline reproduces every cubic exactly, so the replay equals the analytic curve, its
/// speed |ṗ| and its turn rate χ̇ = (ṗ_N p̈_E − ṗ_E p̈_N)/|ṗ|² between the fixes.
#[test]
fn hermite_track_reproduces_a_cubic() {
    let p = |t: f64| [t + 0.01 * t * t, 0.001 * t.powi(3) - 0.02 * t * t];
    let v = |t: f64| [1.0 + 0.02 * t, 0.003 * t * t - 0.04 * t];
    let a = |t: f64| [0.02, 0.006 * t - 0.04];
    let times = [0.0, 10.0, 25.0, 40.0];
    let pos: Vec<[f64; 2]> = times.iter().map(|&t| p(t)).collect();
    let vel: Vec<[f64; 2]> = times.iter().map(|&t| v(t)).collect();
    let track = Track::new("t", &times, &pos, Some(&vel)).unwrap();
    for t in [0.0, 3.3, 10.0, 17.5, 31.0, 39.9] {
        let s = track.state(t, 0.0);
        let (pt, vt, at) = (p(t), v(t), a(t));
        assert!(
            (s.x - pt[0]).abs() < 1e-9 && (s.y - pt[1]).abs() < 1e-9,
            "t={t}"
        );
        assert!((s.u - vt[0].hypot(vt[1])).abs() < 1e-9, "t={t}");
        assert!((s.psi - vt[1].atan2(vt[0])).abs() < 1e-9, "t={t}");
        let r = (vt[0] * at[1] - vt[1] * at[0]) / (vt[0] * vt[0] + vt[1] * vt[1]);
        assert!((s.r - r).abs() < 1e-9, "t={t}: {} vs {r}", s.r);
    }
    // And the world replays it: the target at 17.5 s is the curve's point.
    let json = |pts: &[[f64; 2]]| serde_json::to_string(pts).unwrap();
    let behaviour = format!(
        r#"{{"type": "track", "times_s": [0, 10, 25, 40], "positions_m": {}, "velocities_mps": {}}}"#,
        json(&pos),
        json(&vel)
    );
    let mut w = world(
        r#""position_m": [0, 0], "heading_deg": 0, "speed_mps": 1"#,
        &behaviour,
    );
    run_to(&mut w, 17.5);
    let s = w.targets[0].ship.state;
    assert!((s.x - p(17.5)[0]).abs() < 1e-9 && (s.y - p(17.5)[1]).abs() < 1e-9);
}

/// With `then`, the ship replays its track until `after_s` and is then guided by its pilot from the
/// replayed state: LOS straight ahead at the replayed 5 m/s keeps it on the line (within a metre
/// over 20 s: the controller starts at the set-point).
#[test]
fn handover_to_a_pilot_continues_from_the_replayed_state() {
    let behaviour = r#"{"type": "track", "times_s": [0, 10],
        "positions_m": [[0, 0], [50, 0]], "then": {"after_s": 20, "name": "los"}}"#;
    let mut w = world(LINEAR_START, behaviour);
    run_to(&mut w, 19.9);
    assert!(matches!(
        w.targets[0].motion,
        colregs_env::world::Motion::Track { .. }
    ));
    run_to(&mut w, 20.0);
    assert!(matches!(
        w.targets[0].motion,
        colregs_env::world::Motion::Guided { pilot: Some(_), .. }
    ));
    run_to(&mut w, 40.0);
    let s = w.targets[0].ship.state;
    assert!((s.x - 200.0).abs() < 1.0 && s.y.abs() < 0.5, "{s:?}");
}

fn field_of(text: &str) -> String {
    match Scenario::from_json(text).unwrap_err() {
        EnvError::InvalidValue { field, .. } => field,
        e => panic!("{e}"),
    }
}

#[test]
fn bad_tracks_name_the_field() {
    let cases = [
        (
            LINEAR_START,
            r#"{"type": "track", "times_s": [1, 10], "positions_m": [[0, 0], [50, 0]]}"#,
            "targets[0].behaviour.times_s[0]",
        ),
        (
            LINEAR_START,
            r#"{"type": "track", "times_s": [0, 10, 10], "positions_m": [[0, 0], [50, 0], [60, 0]]}"#,
            "targets[0].behaviour.times_s[2]",
        ),
        (
            LINEAR_START,
            r#"{"type": "track", "times_s": [0, 10], "positions_m": [[0, 0]]}"#,
            "targets[0].behaviour.positions_m",
        ),
        (
            LINEAR_START,
            r#"{"type": "track", "times_s": [0], "positions_m": [[0, 0]]}"#,
            "targets[0].behaviour.times_s",
        ),
        (
            LINEAR_START,
            r#"{"type": "track", "times_s": [0, 10], "positions_m": [[0, 0], [50, 0]],
                "velocities_mps": [[5, 0]]}"#,
            "targets[0].behaviour.velocities_mps",
        ),
        (
            r#""position_m": [3, 0], "heading_deg": 0, "speed_mps": 5"#,
            LINEAR,
            "targets[0].position_m",
        ),
        (
            r#""position_m": [0, 0], "heading_deg": 0, "speed_mps": 7"#,
            LINEAR,
            "targets[0].speed_mps",
        ),
        (
            r#""position_m": [0, 0], "heading_deg": 20, "speed_mps": 5"#,
            LINEAR,
            "targets[0].heading_deg",
        ),
        (
            LINEAR_START,
            r#"{"type": "track", "times_s": [0, 10], "positions_m": [[0, 0], [50, 0]],
                "then": {"after_s": 0, "name": "los"}}"#,
            "targets[0].behaviour.then.after_s",
        ),
    ];
    for (start, behaviour, field) in cases {
        assert_eq!(field_of(&scenario(start, behaviour)), field, "{behaviour}");
    }
    // An unknown pilot is refused when the world is built.
    let s = Scenario::from_json(&scenario(
        LINEAR_START,
        r#"{"type": "track", "times_s": [0, 10], "positions_m": [[0, 0], [50, 0]],
            "then": {"after_s": 5, "name": "nobody"}}"#,
    ))
    .unwrap();
    assert!(World::from_scenario(&s, &CoreFactory).is_err());
}

/// A track document reads and writes as itself.
#[test]
fn track_documents_round_trip() {
    let s = Scenario::from_json(&scenario(
        LINEAR_START,
        r#"{"type": "track", "times_s": [0, 10], "positions_m": [[0, 0], [50, 0]],
            "velocities_mps": [[5, 0], [5, 0]], "then": {"after_s": 5, "name": "los", "cruise_speed_mps": 4}}"#,
    ))
    .unwrap();
    assert_eq!(Scenario::from_json(&s.to_json()).unwrap(), s);
}
