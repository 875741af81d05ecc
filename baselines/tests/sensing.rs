//! The baselines steer by what their sensors show them (issue 24, phase 2): the scenario's `sensors`
//! reach every pilot through the world, the record stays on the truth.

mod common;

use colregs_env::presets::imazu;
use colregs_env::scenario::Scenario;
use colregs_env::sensing::{AisClass, SensorsConfig};
use common::run;

/// Imazu cases with one (1: head-on), two (6) and three (13) targets, where every method acts.
const CASES: [usize; 3] = [1, 6, 13];
const METHODS: [&str; 3] = ["vo", "sbg", "sbmpc"];

/// `s` sensed by `sensors`, every target carrying the AIS `ais`.
fn sensed(s: &Scenario, sensors: &str, ais: AisClass) -> Scenario {
    let mut s = s.clone();
    s.sensors = SensorsConfig::preset(sensors).unwrap();
    for t in &mut s.targets {
        t.ais = ais;
    }
    s
}

/// A blind own ship (an AIS receiver, but no target transmits; no radar) sees no target, so every
/// method follows its path: its episode is path following's, sample for sample. With the truth the
/// same methods leave the path, so the pilots read the tracks and not the truth.
#[test]
fn a_blind_own_ship_follows_its_path() {
    for case in CASES {
        let s = imazu(case, 8.0, 150.0).unwrap();
        let los = run(&s, "los");
        let blind = sensed(&s, "ais", AisClass::None);
        for m in METHODS {
            let seeing = run(&s, m);
            assert_ne!(seeing.own, los.own, "case {case}: {m} acts on the truth");
            let ep = run(&blind, m);
            assert_eq!(ep.own, los.own, "case {case}: {m} blind");
            assert_eq!(ep.targets, los.targets, "case {case}: {m} blind");
            assert_eq!(ep.outcome, los.outcome, "case {case}: {m} blind");
        }
    }
}

/// With AIS and radar every method still keeps clear in the head-on case, and the same scenario and
/// `sensors_seed` give the same episode, bit for bit; another seed another one.
#[test]
fn sensed_episodes_repeat_bit_for_bit() {
    let s = sensed(&imazu(1, 8.0, 150.0).unwrap(), "ais+radar", AisClass::A);
    for m in METHODS {
        let a = run(&s, m);
        let b = run(&s, m);
        // Field by field: the estimates hold NaN where a target has no track.
        assert_eq!(
            (&a.own, &a.targets, &a.setpoint),
            (&b.own, &b.targets, &b.setpoint),
            "{m}"
        );
        let bits = |e: &colregs_env::Episode| -> Vec<u64> {
            let est = e.target_estimates.iter().flatten().flatten();
            est.map(|x| x.to_bits()).collect()
        };
        assert_eq!(bits(&a), bits(&b), "{m}");
        assert_eq!(a.target_estimates.len(), a.t.len());
        assert!(a.collision.is_none(), "{m}: {:?}", a.collision);
    }
    let mut other = s.clone();
    other.sensors_seed = 7;
    assert_ne!(run(&s, "vo").setpoint, run(&other, "vo").setpoint);
}
