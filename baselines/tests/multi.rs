//! The baselines as traffic in the multi-agent env: per-ship drivers by name.

use std::sync::Arc;

use colregs_baselines::BaselineFactory;
use colregs_env::gym::obs;
use colregs_env::multi::{Finish, FleetSource, MultiBuffers, MultiConfig, MultiEnv, RingSource};
use colregs_env::reward::N_TERMS;
use colregs_env::scoring::Role;
use colregs_env::Situation;

fn run(c: MultiConfig) -> MultiEnv {
    let mut m = MultiEnv::new(c, Arc::new(BaselineFactory)).unwrap();
    let (n, d) = (m.n_agents(), m.obs_dim());
    let (mut o, mut r, mut te, mut tr, mut t) = (
        vec![0.0f32; n * d],
        vec![0.0; n],
        vec![false; n],
        vec![false; n],
        vec![0.0; n * N_TERMS],
    );
    let low = obs::low(&m.config().observation);
    let high = obs::high(&m.config().observation);
    macro_rules! bufs {
        () => {
            MultiBuffers {
                obs: &mut o,
                rewards: &mut r,
                terminated: &mut te,
                truncated: &mut tr,
                terms: &mut t,
            }
        };
    }
    m.reset(Some(3), None, bufs!()).unwrap();
    let zero = vec![0.0; n * m.action_dim()];
    while m.running() {
        m.step(&zero, bufs!()).unwrap();
        for (i, x) in o.iter().enumerate() {
            let j = i % d;
            assert!(
                x.is_finite() && *x >= low[j] && *x <= high[j],
                "obs[{i}] = {x}"
            );
        }
        assert!(r.iter().all(|x| x.is_finite()));
    }
    m
}

/// Two ships meeting head-on (a ring of two: Imazu case 1's geometry): the agent holds its course,
/// the baseline ship meets it. Read off the baseline ship's own COLREGs report: the pair is head-on
/// with the give-way role and both ships arrive without contact; its closest approach is the
/// `d_min` that docs/thesis-reproduction.md ("Imazu cases", case 1) quotes for the method. VO and
/// SB-MPC give way as Rule 14 asks (S14 > 0: a starboard manoeuvre of at least the scoring
/// reference's 3°, the pass outside R_col = 30 m); SBG turns to starboard but passes inside R_col,
/// which S14 scores 0 (as the docs record: 6.4 m and 20.4 m).
#[test]
fn each_baseline_meets_a_head_on_agent_as_in_imazu_case_1() {
    // (pilot, d_min of Imazu case 1 [m] from the docs' table or None, gives way under Rule 14)
    let cases = [
        ("vo", Some(32.1), true),
        ("vo:improved", Some(32.2), true),
        ("sbg", Some(6.4), false),
        ("sbg:improved", Some(20.4), false),
        ("sbmpc", None, true),
        ("sbmpc:improved", None, true),
    ];
    for (pilot, d_min, gives_way) in cases {
        let c = MultiConfig {
            source: FleetSource::Ring(RingSource {
                ships: 2,
                ..RingSource::default()
            }),
            drivers: vec!["agent".into(), pilot.into()],
            ..MultiConfig::default()
        };
        let m = run(c);
        assert_eq!(m.n_agents(), 1);
        assert_eq!(m.finish(0), Some(Finish::Arrival), "{pilot}");
        assert!(!m.colregs_report(0).unwrap().collision, "{pilot}");
        let pair = &m.ship_report(1).unwrap().pairs[0];
        assert_eq!(pair.situation, Situation::HeadOn, "{pilot}");
        assert_eq!(pair.role, Role::GiveWay, "{pilot}");
        if let Some(d) = d_min {
            assert_eq!(
                (pair.r_cpa_m * 10.0).round() / 10.0,
                d,
                "{pilot}: closest approach"
            );
        }
        let stbd = pair.dpsi_starboard_deg.unwrap();
        assert!(stbd >= 3.0, "{pilot}: turned {stbd:.1}° to starboard");
        let s14 = pair.scores.s14.unwrap();
        if gives_way {
            assert!(
                s14 > 0.0 && pair.r_cpa_m >= 30.0,
                "{pilot}: S14 {s14}, r_cpa {}",
                pair.r_cpa_m
            );
        } else {
            assert!(
                s14 == 0.0 && pair.r_cpa_m < 30.0,
                "{pilot}: S14 {s14}, r_cpa {}",
                pair.r_cpa_m
            );
        }
    }
}

/// Mixed traffic on a ring of eight: agents and every baseline, per ship.
#[test]
fn mixed_traffic_runs_to_the_end() {
    let drivers = [
        "agent",
        "vo",
        "agent",
        "sbg:improved",
        "agent",
        "sbmpc",
        "los",
        "vo:improved",
    ];
    let c = MultiConfig {
        source: FleetSource::Ring(RingSource {
            ships: 8,
            ..RingSource::default()
        }),
        drivers: drivers.iter().map(|s| s.to_string()).collect(),
        ..MultiConfig::default()
    };
    let m = run(c);
    assert_eq!(m.agent_ships(), vec![0, 2, 4]);
    for k in 0..3 {
        assert!(m.finish(k).is_some());
    }
}
