//! The pilots as target ships (`{"type": "policy", "name": ...}`), determinism and reset.

mod common;

use colregs_baselines::BaselineFactory;
use colregs_env::pilot::PilotFactory;
use colregs_env::presets::thesis;
use colregs_env::scenario::Behaviour;
use colregs_env::sim::{simulate, Outcome};
use common::*;

fn with_policy_target(scenario: &str, name: &str) -> colregs_env::Scenario {
    let mut s = thesis(scenario).unwrap();
    s.targets[0].behaviour = Behaviour::Policy {
        name: name.into(),
        waypoints_m: None,
        cruise_speed_mps: None,
        params: serde_json::Value::Null,
    };
    s
}

#[test]
fn a_vo_or_sbg_target_gives_way_to_a_path_following_own_ship() {
    // The roles swapped: the own ship only follows its path, the target (5 m/s) runs the pilot.
    // In `head_on` both must turn to starboard (Rule 14): the target passes the own ship on its port
    // side. In `crossing_left` the own ship is on the target's starboard side, so the target gives
    // way (Rule 15) and must cross astern of the own ship.
    //
    // Not asserted, and why: `sbg:thesis` on a 5 m/s target is hit head-on (its 70 m trigger leaves
    // 4.8 s, and at half the own ship's speed the same yaw response gives half the sideways offset);
    // in `crossing_right` the target is the stand-on vessel and the 9.7 m/s own ship rams it whatever
    // a 5 m/s vessel does 80 m out.
    for name in ["vo", "vo:improved", "sbg:improved"] {
        let ep = run(&with_policy_target("head_on", name), "los");
        assert_eq!(ep.outcome, Outcome::Goal, "{name}");
        let (d, i) = closest(&ep, 0);
        assert!(beta_deg(&ep, 0, i) < 0.0, "{name}: not port to port");
        println!("head_on, target {name}: d_min {d:.1} m");

        let ep = run(&with_policy_target("crossing_left", name), "los");
        assert_eq!(ep.outcome, Outcome::Goal, "{name}");
        // The own ship holds its course (x axis); the target must pass behind it, i.e. cross the
        // own ship's track (y = 0) only once the own ship has gone past.
        let i = ep.targets[0].iter().position(|t| t[1] >= 0.0).unwrap();
        assert!(
            ep.targets[0][i][0] < ep.own[i][0],
            "{name}: target crossed ahead"
        );
        println!(
            "crossing_left, target {name}: d_min {:.1} m",
            closest(&ep, 0).0
        );
    }
}

#[test]
fn policy_params_in_a_scenario_are_checked() {
    let mut s = thesis("head_on").unwrap();
    s.targets[0].behaviour = Behaviour::Policy {
        name: "sbg".into(),
        waypoints_m: None,
        cruise_speed_mps: None,
        params: serde_json::json!({"outer_radius_m": 10.0}),
    };
    let f = BaselineFactory;
    let mut own = f.make("los", &serde_json::Value::Null).unwrap();
    let e = simulate(&s, own.as_mut(), &f).unwrap_err().to_string();
    assert!(e.contains("inner_radius_m"), "{e}");
}

#[test]
fn same_inputs_give_bit_identical_episodes_and_reset_forgets() {
    let f = BaselineFactory;
    for method in ["vo:thesis", "vo:improved", "sbg:thesis", "sbg:improved"] {
        for name in ["combined", "crossing_left"] {
            let s = thesis(name).unwrap();
            let mut pilot = f.make(method, &serde_json::Value::Null).unwrap();
            let a = simulate(&s, pilot.as_mut(), &f).unwrap();
            // The same pilot object again (simulate resets it), and a fresh clone.
            let b = simulate(&s, pilot.as_mut(), &f).unwrap();
            let mut other = pilot.clone_box();
            let c = simulate(&s, other.as_mut(), &f).unwrap();
            for e in [&b, &c] {
                assert_eq!(a.own, e.own, "{method} {name}");
                assert_eq!(a.setpoint, e.setpoint, "{method} {name}");
            }
            assert!(a.own.iter().flatten().all(|x| x.is_finite()));
        }
    }
}
