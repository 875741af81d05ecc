//! SBG's Algorithm 2 (thesis §4.3): "if wp_list_oa is empty, the mode is path following". Standing
//! on for one target (a plan without waypoints) must not lock out the avoidance of another. Imazu 17
//! and 21 have a crossing-from-the-left (stand-on) target beside give-way ones; with the lock the
//! thesis's SBG was hit by a give-way target while locked on the stand-on one.

use colregs_baselines::BaselineFactory;
use colregs_env::presets::{self, IMAZU_MEETING_TIME_S, IMAZU_OWN_SPEED_MPS};
use colregs_env::sim::simulate_observed;
use colregs_env::PilotFactory;
use serde_json::Value;

/// One sample of the pilot's state: time, mode, the active obstacle's situation and member ids, the
/// number of avoidance waypoints, and every obstacle's `(ids, σ, R_outer, σ̇)`.
struct Sample {
    t: f64,
    mode: String,
    active: Option<(String, Vec<u64>)>,
    waypoints: usize,
    obstacles: Vec<(Vec<u64>, f64, f64, f64)>,
}

fn trace(case: usize) -> (Vec<Sample>, colregs_env::Episode) {
    let sc = presets::imazu(case, IMAZU_OWN_SPEED_MPS, IMAZU_MEETING_TIME_S).unwrap();
    let factory = BaselineFactory;
    let mut pilot = factory.make("sbg:thesis", &Value::Null).unwrap();
    let mut log = Vec::new();
    let ep = simulate_observed(&sc, pilot.as_mut(), &factory, &mut |w, p| {
        let d = p.debug_state();
        let ids = |v: &Value| -> Vec<u64> {
            v["ids"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_u64().unwrap())
                .collect()
        };
        let circles = d["circles"].as_array().unwrap();
        let active = d["active"].as_object().map(|a| {
            let sit = a["situation"].as_str().unwrap().to_string();
            let members = circles
                .iter()
                .find(|c| c["active"].as_bool() == Some(true))
                .map(ids)
                .unwrap_or_default();
            (sit, members)
        });
        log.push(Sample {
            t: w.t,
            mode: d["mode"].to_string(),
            active,
            waypoints: d["oa_waypoints"].as_array().unwrap().len(),
            obstacles: circles
                .iter()
                .map(|c| {
                    (
                        ids(c),
                        c["sigma_m"].as_f64().unwrap(),
                        c["outer_m"].as_f64().unwrap(),
                        c["sigma_dot_mps"].as_f64().unwrap(),
                    )
                })
                .collect(),
        });
    })
    .unwrap();
    (log, ep)
}

fn is_avoidance(mode: &str) -> bool {
    mode.contains("bstacle")
}

#[test]
fn standing_on_is_path_following_and_another_target_still_triggers_avoidance() {
    for case in [17, 21] {
        let (log, _ep) = trace(case);
        // Never in obstacle avoidance without waypoints: that was the lock.
        for s in &log {
            assert!(
                !(is_avoidance(&s.mode) && s.waypoints == 0),
                "Imazu {case}: locked at t = {} s on {:?}",
                s.t,
                s.active
            );
        }
        // Some sample avoids a give-way target while a stand-on target is inside its own outer
        // circle and closing (with the lock, that target held the avoidance).
        let stand_on_ids: Vec<Vec<u64>> = log
            .iter()
            .filter_map(|s| s.active.as_ref())
            .filter(|(sit, _)| sit == "CR-SO" || sit == "OT-SO")
            .map(|(_, ids)| ids.clone())
            .collect();
        assert!(
            !stand_on_ids.is_empty(),
            "Imazu {case}: no stand-on target was planned for"
        );
        let avoided_beside = log.iter().find(|s| {
            let Some((sit, ids)) = &s.active else {
                return false;
            };
            is_avoidance(&s.mode)
                && s.waypoints > 0
                && sit != "CR-SO"
                && sit != "OT-SO"
                && s.obstacles.iter().any(|(oids, sigma, outer, sdot)| {
                    oids != ids && stand_on_ids.contains(oids) && sigma <= outer && *sdot < 0.0
                })
        });
        let s = avoided_beside.unwrap_or_else(|| {
            panic!("Imazu {case}: no give-way avoidance while a stand-on target was close")
        });
        eprintln!(
            "Imazu {case}: at t = {:.1} s SBG avoids {:?} beside the stand-on target",
            s.t, s.active
        );
    }
}
