//! Helpers shared by the integration tests of the multi-agent core.

use colregs_env::multi::{Driver, FleetScenario, MultiBuffers};
use colregs_env::reward::N_TERMS;
use colregs_env::scenario::{Behaviour, Scenario};

/// Owned output buffers of `rows` rows, lent as [`MultiBuffers`].
pub struct Bufs {
    pub obs: Vec<f32>,
    pub rewards: Vec<f64>,
    pub terminated: Vec<bool>,
    pub truncated: Vec<bool>,
    pub terms: Vec<f64>,
}

impl Bufs {
    pub fn new(rows: usize, d: usize) -> Bufs {
        Bufs {
            obs: vec![0.0; rows * d],
            rewards: vec![0.0; rows],
            terminated: vec![false; rows],
            truncated: vec![false; rows],
            terms: vec![0.0; rows * N_TERMS],
        }
    }
    pub fn b(&mut self) -> MultiBuffers<'_> {
        MultiBuffers {
            obs: &mut self.obs,
            rewards: &mut self.rewards,
            terminated: &mut self.terminated,
            truncated: &mut self.truncated,
            terms: &mut self.terms,
        }
    }
}

/// A single-agent scenario as a fleet whose ships 1.. are LOS pilots (target paths over
/// `horizon_s`), and the single-agent scenario with the same LOS-driven targets: the two seas in
/// which agent ship 0 and the own ship must see and earn the same.
pub fn los_twins(single: &Scenario, horizon_s: f64) -> (FleetScenario, Scenario) {
    let mut fleet = FleetScenario::from_scenario(single, horizon_s).unwrap();
    for s in &mut fleet.ships[1..] {
        s.driver = Driver::Pilot {
            name: "los".into(),
            params: serde_json::Value::Null,
        };
    }
    let mut sc = single.clone();
    for (t, f) in sc.targets.iter_mut().zip(&fleet.ships[1..]) {
        t.behaviour = Behaviour::Policy {
            name: "los".into(),
            waypoints_m: Some(f.waypoints_m.clone()),
            cruise_speed_mps: Some(f.cruise_speed_mps),
            params: serde_json::Value::Null,
        };
    }
    (fleet, sc)
}
