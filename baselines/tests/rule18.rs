//! The scripted pilots follow the role Rule 18 gives them: a sailing or not-under-command vessel
//! crossing from port is given way to — the own ship manoeuvres and does not collide; SB-MPC passes
//! at R_min or more — where a power-driven one is stood on for (COLREGs Rules 15, 17 and 18(a)).

use colregs_baselines::BaselineFactory;
use colregs_env::pilot::PilotFactory;
use colregs_env::scenario::Scenario;
use colregs_env::scoring::{score_episode, Role, ScoringConfig};
use colregs_env::sim::simulate;

/// The own ship north at 5 m/s; the target from port, east at 5 m/s, both at (500, 0) after 100 s.
fn crossing_from_port(status: &str) -> Scenario {
    Scenario::from_json(&format!(
        r#"{{"name": "r18", "duration_s": 300,
            "own_ship": {{"position_m": [0, 0], "heading_deg": 0, "speed_mps": 5,
                         "waypoints_m": [[0, 0], [1500, 0]], "cruise_speed_mps": 5}},
            "targets": [{{"position_m": [500, -500], "heading_deg": 90, "speed_mps": 5,
                          "status": "{status}"}}]}}"#
    ))
    .unwrap()
}

#[test]
fn pilots_give_way_to_a_privileged_vessel_from_port() {
    let f = BaselineFactory;
    let r_min = ScoringConfig::default().ranges.r_min_m;
    for pilot in ["sbmpc", "vo", "sbg", "sbg:improved"] {
        for status in ["sailing", "not_under_command"] {
            let s = crossing_from_port(status);
            let mut p = f.make(pilot, &serde_json::Value::Null).unwrap();
            let ep = simulate(&s, p.as_mut(), &f).unwrap();
            let r = score_episode(&ep, &ScoringConfig::default()).unwrap();
            let pair = &r.pairs[0];
            assert_eq!(pair.role, Role::GiveWay, "{pilot} {status}");
            assert!(!r.collision, "{pilot} {status}: collision");
            assert!(
                pair.t_maneuver_s.is_some(),
                "{pilot} {status}: no manoeuvre"
            );
            // SB-MPC keeps R_min; VO and SBG, the thesis's short-range methods, give way but pass
            // closer (24.5 m, 20.9 m, 41.1 m for vo, sbg, sbg:improved here).
            if pilot == "sbmpc" {
                assert!(
                    pair.r_cpa_m >= r_min,
                    "{pilot} {status}: passed at {} m < R_min {r_min} m",
                    pair.r_cpa_m
                );
            }
        }
    }
}

#[test]
fn a_power_driven_vessel_from_port_is_stood_on_for() {
    let f = BaselineFactory;
    let s = crossing_from_port("power_driven");
    let mut p = f.make("sbmpc", &serde_json::Value::Null).unwrap();
    let ep = simulate(&s, p.as_mut(), &f).unwrap();
    let r = score_episode(&ep, &ScoringConfig::default()).unwrap();
    assert_eq!(r.pairs[0].role, Role::StandOn);
}
