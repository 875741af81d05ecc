//! The env's residual action mode over the baselines (issue 30): a zero correction is the base
//! planner's own episode, bit for bit, and a correction moves the ship by what it says.

mod common;

use std::sync::Arc;

use colregs_env::pilot::PilotFactory;

use colregs_baselines::BaselineFactory;
use colregs_env::agent::{ActionConfig, ActionKind, ObsConfig, ResidualConfig, ResidualMode};
use colregs_env::gym::{EnvConfig, FixedSource, GymEnv, SourceConfig};
use colregs_env::presets::{imazu, random, RandomConfig};
use colregs_env::scenario::Scenario;
use colregs_env::sim::Episode;
use common::run;

fn env(s: &Scenario, base: &str, kind: ActionKind, base_obs: bool) -> GymEnv {
    env_in_mode(s, base, kind, base_obs, ResidualMode::default())
}

/// An env over `base` with the residual in `mode`.
fn env_in_mode(
    s: &Scenario,
    base: &str,
    kind: ActionKind,
    base_obs: bool,
    mode: ResidualMode,
) -> GymEnv {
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
            mode,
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

/// An env over SB-MPC in the `"preference"` mode ([`colregs_env::agent::residual`]).
fn preference_env(s: &Scenario, kind: ActionKind) -> GymEnv {
    env_in_mode(s, "sbmpc:improved", kind, false, ResidualMode::Preference)
}

/// The zero preference (`ρ⁰ = 1` on every weight) is SB-MPC's own episode, bit for bit, continuous
/// and discrete, over Imazu cases with three and two targets and a random encounter.
#[test]
fn a_zero_preference_is_sbmpc_bit_for_bit() {
    let zero_cell = ActionConfig {
        kind: ActionKind::Discrete,
        ..Default::default()
    }
    .zero_cell() as f64;
    for (k, s) in [
        imazu(13, 8.0, 150.0).unwrap(),
        imazu(6, 8.0, 150.0).unwrap(),
        random(3, &RandomConfig::default()).unwrap(),
    ]
    .iter()
    .enumerate()
    {
        let native = run(s, "sbmpc:improved");
        let mut e = preference_env(s, ActionKind::Continuous);
        assert_same(&run_env(&mut e, |_| vec![0.0, 0.0]), &native, "continuous");
        if k == 0 {
            let mut d = preference_env(s, ActionKind::Discrete);
            assert_same(&run_env(&mut d, |_| vec![zero_cell]), &native, "discrete");
        }
    }
}

/// A constant preference `[a₀, a₁]` is SB-MPC with its course weights (`K_χ`, `K_Δχ`, both sides)
/// and its speed weight `K_P` times the factors of `a₀` and `a₁` (the documented mapping), checked against
/// the planner built with those weights as parameter overrides: bit for bit, over Imazu cases met
/// 300 s ahead (so the first decision, taken at the reset before any action, is path following
/// whatever the weights: the targets are 4.8 km off, out of SB-MPC's reach). The default ranges'
/// ends (16, ¼ and 4) are powers of two, so the overrides' products are exact too. And the
/// preference changes the episode.
#[test]
fn a_constant_preference_is_sbmpc_with_its_weights_scaled() {
    let p = colregs_baselines::SbmpcParams::improved();
    let mut changed = Vec::new();
    for case in [1, 5, 13] {
        let s = imazu(case, 8.0, 300.0).unwrap();
        for (a, f) in [([1.0, -1.0], [16.0, 0.25]), ([-1.0, 1.0], [0.25, 4.0])] {
            let overrides = serde_json::json!({
                "k_chi_starboard": p.k_chi_starboard * f[0],
                "k_chi_port": p.k_chi_port * f[0],
                "k_dchi_starboard": p.k_dchi_starboard * f[0],
                "k_dchi_port": p.k_dchi_port * f[0],
                "k_p": p.k_p * f[1],
            });
            let factory = BaselineFactory;
            let mut peer = factory.make("sbmpc:improved", &overrides).unwrap();
            let native = colregs_env::sim::simulate(&s, peer.as_mut(), &factory).unwrap();
            let mut e = preference_env(&s, ActionKind::Continuous);
            let ep = run_env(&mut e, |_| a.to_vec());
            assert_same(&ep, &native, &format!("case {case}, a = {a:?}"));
            let zero = run(&s, "sbmpc:improved");
            changed.push(ep.own != zero.own);
        }
    }
    // Dearer turns and a cheaper slow-down change every case (SB-MPC turns in each of them), so the
    // comparison above is not of episodes the weights cannot reach.
    assert!(changed.iter().step_by(2).all(|&c| c), "{changed:?}");
}

/// A base without preferences is refused in the `"preference"` mode when the env is built, naming
/// the field, the base and what is allowed; so are a bad preference range and a set-point inverse.
#[test]
fn a_base_without_preferences_is_refused() {
    let s = imazu(1, 8.0, 150.0).unwrap();
    for base in ["vo:improved", "sbg:improved", "los"] {
        let config = EnvConfig {
            source: SourceConfig::Fixed(FixedSource {
                scenario: s.clone(),
            }),
            residual: Some(ResidualConfig {
                base: base.into(),
                mode: ResidualMode::Preference,
                ..Default::default()
            }),
            ..Default::default()
        };
        let e = GymEnv::with_factory(config, Arc::new(BaselineFactory))
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains("residual.base") && e.contains(base) && e.contains("sbmpc"),
            "{e}"
        );
    }
    let config = EnvConfig {
        source: SourceConfig::Fixed(FixedSource { scenario: s }),
        residual: Some(ResidualConfig {
            mode: ResidualMode::Preference,
            course_preference: [0.5, 0.5],
            ..Default::default()
        }),
        ..Default::default()
    };
    let e = GymEnv::with_factory(config.clone(), Arc::new(BaselineFactory))
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("residual.course_preference[1]") && e.contains("0.5"),
        "{e}"
    );
    let mut good = config;
    good.residual.as_mut().unwrap().course_preference = [0.5, 2.0];
    let mut env = GymEnv::with_factory(good, Arc::new(BaselineFactory)).unwrap();
    let mut obs = vec![0.0; env.obs_dim()];
    env.reset(Some(0), None, &mut obs).unwrap();
    let mut a = [0.0; 2];
    let e = env
        .action_from_setpoint(colregs_env::SetPoint::new(4.0, 0.0), &mut a)
        .unwrap_err()
        .to_string();
    assert!(e.contains("residual.mode"), "{e}");
}

/// In the fleet env, agent ships with a zero residual over SB-MPC sail exactly as SB-MPC-driven
/// ships do: a ring of four with two agents against the same ring with four pilots, ship for ship,
/// at every decision step; in both residual modes.
#[test]
fn a_zero_residual_fleet_agent_is_the_fleet_pilot_bit_for_bit() {
    for mode in [ResidualMode::Setpoint, ResidualMode::Preference] {
        zero_fleet_agents_are_pilots(mode);
    }
}

fn zero_fleet_agents_are_pilots(mode: ResidualMode) {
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
                mode,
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
