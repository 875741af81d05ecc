//! The scenario schema: what must load, what must be refused, and what the refusal says.

use colregs_env::sim::{simulate, Outcome};
use colregs_env::{CoreFactory, PathFollowing, Scenario};

const ISSUE_SCHEMA: &str = r#"{"name": "demo", "dt_s": 0.1, "duration_s": 300,
  "own_ship": {"position_m": [0, 0], "heading_deg": 0, "speed_mps": 5,
               "waypoints_m": [[0, 0], [500, 0], [500, 500]], "cruise_speed_mps": 6},
  "targets": [{"position_m": [1000, 50], "heading_deg": 180, "speed_mps": 4, "behaviour": {"type": "constant"}},
              {"position_m": [200, 800], "heading_deg": 270, "speed_mps": 3,
               "behaviour": {"type": "waypoints", "waypoints_m": [[200, 800], [200, -800]], "cruise_speed_mps": 3}}]}"#;

#[test]
fn the_documented_schema_loads_and_runs() {
    let s = Scenario::from_json(ISSUE_SCHEMA).unwrap();
    assert_eq!(s.targets.len(), 2);
    let ep = simulate(&s, &mut PathFollowing, &CoreFactory).unwrap();
    assert!(ep.len() > 10);
    assert!(ep.own.iter().flatten().all(|x| x.is_finite()));
    assert!(matches!(
        ep.outcome,
        Outcome::Goal | Outcome::TimeLimit | Outcome::Collision
    ));
}

fn refused(json: &str, needle: &str) {
    let e = Scenario::from_json(json).unwrap_err().to_string();
    assert!(e.contains(needle), "error `{e}` should mention `{needle}`");
}

#[test]
fn bad_scenarios_are_refused_with_the_field_named() {
    refused(
        &ISSUE_SCHEMA.replace("\"dt_s\": 0.1", "\"dt_s\": 0"),
        "dt_s",
    );
    refused(
        &ISSUE_SCHEMA.replace("\"dt_s\": 0.1", "\"dt_s\": -0.1"),
        "dt_s",
    );
    refused(
        &ISSUE_SCHEMA.replace("\"duration_s\": 300", "\"duration_s\": 300, \"speling\": 1"),
        "speling",
    );
    refused(
        &ISSUE_SCHEMA.replace("[[0, 0], [500, 0], [500, 500]]", "[[0, 0]]"),
        "own_ship.waypoints_m",
    );
    refused(
        &ISSUE_SCHEMA.replace(
            "\"duration_s\": 300",
            "\"duration_s\": 300, \"vessel\": {\"m\": -3980}",
        ),
        "vessel.m",
    );
    refused(
        &ISSUE_SCHEMA.replace("\"speed_mps\": 4", "\"speed_mps\": -4"),
        "targets[0].speed_mps",
    );
    refused(
        &ISSUE_SCHEMA.replace("\"type\": \"constant\"", "\"type\": \"teleport\""),
        "teleport",
    );
    refused(r#"{"name": "x"}"#, "own_ship");
    refused("not json", "scenario");
}

#[test]
fn defaults_are_filled_in() {
    let s = Scenario::from_json(
        r#"{"name": "d", "own_ship": {"position_m": [0, 0], "heading_deg": 0, "speed_mps": 0,
            "waypoints_m": [[0, 0], [10, 0]], "cruise_speed_mps": 1}}"#,
    )
    .unwrap();
    assert_eq!(s.dt_s, 0.1);
    assert_eq!(s.duration_s, 300.0);
    assert!(s.targets.is_empty());
    assert_eq!(s.own_model().unwrap().params.m, 3980.0);
    assert_eq!(s.los.lookahead_m, 40.0);
}
