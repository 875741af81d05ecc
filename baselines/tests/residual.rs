//! The env's residual action mode over the baselines (issue 30): a zero correction is the base
//! planner's own episode, bit for bit, and a correction moves the ship by what it says.

mod common;

use std::sync::Arc;

use colregs_baselines::BaselineFactory;
use colregs_env::agent::{ActionConfig, ActionKind, ObsConfig, ResidualConfig};
use colregs_env::gym::{EnvConfig, FixedSource, GymEnv, SourceConfig};
use colregs_env::presets::{imazu, random, RandomConfig};
use colregs_env::scenario::Scenario;
use colregs_env::sim::Episode;
use common::run;

fn env(s: &Scenario, base: &str, kind: ActionKind, base_obs: bool) -> GymEnv {
    let config = EnvConfig {
        source: SourceConfig::Fixed(FixedSource {
            scenario: s.clone(),
        }),
        action: ActionConfig {
            kind,
            ..Default::default()
        },
        observation: ObsConfig {
            base_setpoint: base_obs,
            ..Default::default()
        },
        residual: Some(ResidualConfig {
            base: base.into(),
            ..Default::default()
        }),
        ..Default::default()
    };
    GymEnv::with_factory(config, Arc::new(BaselineFactory)).unwrap()
}

/// Runs the env to its end with `action` at every decision step; the record.
fn run_env(env: &mut GymEnv, action: impl Fn(usize) -> Vec<f64>) -> Episode {
    let mut obs = vec![0.0; env.obs_dim()];
    env.reset(Some(0), None, &mut obs).unwrap();
    for k in 0.. {
        let out = env.step(&action(k), &mut obs).unwrap();
        assert!(obs.iter().all(|v| v.is_finite()));
        if out.terminated || out.truncated {
            break;
        }
    }
    env.history().clone()
}

fn assert_same(a: &Episode, b: &Episode, what: &str) {
    assert_eq!(a.own, b.own, "{what}: own track");
    assert_eq!(a.targets, b.targets, "{what}: targets");
    assert_eq!(a.setpoint, b.setpoint, "{what}: set-points");
    assert_eq!(a.tau, b.tau, "{what}: forces");
    assert_eq!(a.outcome, b.outcome, "{what}: outcome");
    assert_eq!(a.effort_s.to_bits(), b.effort_s.to_bits(), "{what}: effort");
}

/// The zero action (continuous) is the base planner's own episode, for every baseline, over Imazu
/// cases with three and two targets and a random encounter; the discrete zero cell too, over SB-MPC.
#[test]
fn a_zero_residual_is_the_base_planner_bit_for_bit() {
    let scenarios = [
        imazu(13, 8.0, 150.0).unwrap(),
        imazu(6, 8.0, 150.0).unwrap(),
        random(3, &RandomConfig::default()).unwrap(),
    ];
    let zero_cell = ActionConfig {
        kind: ActionKind::Discrete,
        ..Default::default()
    }
    .zero_cell() as f64;
    for (k, s) in scenarios.iter().enumerate() {
        for base in ["sbmpc:improved", "vo:improved", "sbg:improved"] {
            let native = run(s, base);
            let mut e = env(s, base, ActionKind::Continuous, true);
            assert_same(&run_env(&mut e, |_| vec![0.0, 0.0]), &native, base);
            if k == 0 && base.starts_with("sbmpc") {
                let mut d = env(s, base, ActionKind::Discrete, false);
                assert_same(&run_env(&mut d, |_| vec![zero_cell]), &native, base);
            }
        }
    }
}

/// A full starboard correction over SB-MPC turns the applied set-point by θ_r = 30° at the rate
/// limit's pace, and a speed command scales its speed by 1 ± σ: compared with the base's set-point
/// at the same state (the observation's base features), sample for sample.
#[test]
fn a_correction_moves_the_set_point_by_its_bounds() {
    let s = imazu(1, 8.0, 150.0).unwrap();
    let mut e = env(&s, "sbmpc:improved", ActionKind::Continuous, true);
    let mut obs = vec![0.0; e.obs_dim()];
    e.reset(Some(0), None, &mut obs).unwrap();
    let n = obs.len();
    // The base features: SB-MPC's first set-point beside the LOS course and over the cruise speed.
    let base = e.base_setpoint().unwrap();
    let psi_los = e.world().own_guide.los_out.psi_d;
    let off = colregs_env::frame::wrap_pi(base.psi_d - psi_los);
    assert_eq!(obs[n - 2], (off / std::f64::consts::PI) as f32);
    assert_eq!(obs[n - 1], (base.u_d / s.own_ship.cruise_speed_mps) as f32);
    let dt = s.dt_s;
    let decision = e.config().decision_steps;
    e.step(&[1.0, -1.0], &mut obs).unwrap();
    let h = e.history();
    // The first simulation step's applied set-point: base + 5°/s · dt, speed × (1 − 0.5).
    let [u0, psi0] = h.setpoint[0];
    assert!((psi0 - (base.psi_d + (5.0 * dt).to_radians())).abs() < 1e-12);
    assert_eq!(u0, base.u_d * 0.5);
    // After 60 decision steps (30 s > 30° / 5°/s) the offset is the full 30°.
    for _ in 0..60 {
        let b = e.base_setpoint().unwrap();
        e.step(&[1.0, 0.0], &mut obs).unwrap();
        let last = e.history().setpoint.len();
        assert_eq!(e.history().setpoint[last - decision][0], b.u_d);
    }
    let b = e.base_setpoint().unwrap();
    e.step(&[1.0, 0.0], &mut obs).unwrap();
    let last = e.history().setpoint.len();
    let [_, psi] = e.history().setpoint[last - decision];
    assert!((psi - (b.psi_d + 30f64.to_radians())).abs() < 1e-12);
    // The inverse: the env action of a set-point 15° to port of the base at 1.25 × its speed.
    let b = e.base_setpoint().unwrap();
    let mut a = [0.0; 2];
    let sp = colregs_env::SetPoint::new(b.u_d * 1.25, b.psi_d - 15f64.to_radians());
    e.action_from_setpoint(sp, &mut a).unwrap();
    assert!(
        (a[0] + 0.5).abs() < 1e-6 && (a[1] - 0.5).abs() < 1e-6,
        "{a:?}"
    );
}

/// Bad residual fields are refused by name; a set-point action kind, the base features without a
/// base, and an unknown base name too.
#[test]
fn bad_residual_configs_are_refused_by_name() {
    let s = imazu(1, 8.0, 150.0).unwrap();
    let base = EnvConfig {
        source: SourceConfig::Fixed(FixedSource { scenario: s }),
        residual: Some(ResidualConfig::default()),
        ..Default::default()
    };
    let err = |c: EnvConfig| {
        GymEnv::with_factory(c, Arc::new(BaselineFactory))
            .err()
            .unwrap()
            .to_string()
    };
    let mut c = base.clone();
    c.action.kind = ActionKind::Setpoint;
    assert!(err(c).contains("action.kind"));
    let mut c = base.clone();
    c.residual = None;
    c.observation.base_setpoint = true;
    assert!(err(c).contains("observation.base_setpoint"));
    let mut c = base.clone();
    c.residual.as_mut().unwrap().base = "sbmpc:nope".into();
    let e = err(c);
    assert!(e.contains("nope") && e.contains("residual"), "{e}");
    let mut c = base.clone();
    c.residual.as_mut().unwrap().params = serde_json::json!({"horizon_sx": 3});
    let e = err(c);
    assert!(e.contains("horizon_sx") && e.contains("residual"), "{e}");
    let mut c = base;
    c.residual.as_mut().unwrap().max_speed_factor = -0.1;
    assert!(err(c).contains("residual.max_speed_factor"));
}

/// In the fleet env, agent ships with a zero residual over SB-MPC sail exactly as SB-MPC-driven
/// ships do: a ring of four with two agents against the same ring with four pilots, ship for ship,
/// at every decision step.
#[test]
fn a_zero_residual_fleet_agent_is_the_fleet_pilot_bit_for_bit() {
    use colregs_env::multi::{FleetSource, MultiBuffers, MultiConfig, MultiEnv, RingSource};
    use colregs_env::reward::N_TERMS;

    let base = "sbmpc:improved";
    let ring = FleetSource::Ring(RingSource {
        ships: 4,
        ..RingSource::default()
    });
    let make = |drivers: Vec<&str>, residual: bool| {
        let c = MultiConfig {
            source: ring.clone(),
            drivers: drivers.into_iter().map(String::from).collect(),
            residual: residual.then(|| ResidualConfig {
                base: base.into(),
                ..Default::default()
            }),
            observation: ObsConfig {
                base_setpoint: residual,
                ..Default::default()
            },
            ..MultiConfig::default()
        };
        MultiEnv::new(c, Arc::new(BaselineFactory)).unwrap()
    };
    let mut agents = make(vec!["agent", base, "agent", base], true);
    let mut pilots = make(vec![base; 4], false);
    let step = |m: &mut MultiEnv, reset: bool| {
        let (n, d) = (m.n_agents(), m.obs_dim());
        let (mut o, mut r, mut te, mut tr, mut t) = (
            vec![0.0f32; n * d],
            vec![0.0; n],
            vec![false; n],
            vec![false; n],
            vec![0.0; n * N_TERMS],
        );
        let b = MultiBuffers {
            obs: &mut o,
            rewards: &mut r,
            terminated: &mut te,
            truncated: &mut tr,
            terms: &mut t,
        };
        if reset {
            m.reset(Some(5), None, b).unwrap();
        } else {
            m.step(&vec![0.0; n * m.action_dim()], b).unwrap();
        }
        assert!(o.iter().all(|v| v.is_finite()));
    };
    step(&mut agents, true);
    step(&mut pilots, true);
    let mut steps = 0;
    while agents.running() {
        step(&mut agents, false);
        step(&mut pilots, false);
        steps += 1;
        let (a, p) = (agents.fleet(), pilots.fleet());
        for i in 0..4 {
            assert_eq!(a.present[i], p.present[i], "ship {i} at step {steps}");
            if a.present[i] {
                assert_eq!(
                    a.ships[i].state, p.ships[i].state,
                    "ship {i} at step {steps}"
                );
            }
        }
    }
    assert!(steps > 100, "{steps}");
}
