//! The cost of one decision with 4 targets (`cargo bench -p colregs-baselines --bench decide`).
//!
//! The own ship sails north at 9.67 m/s on a straight path; the four targets are a head-on ship
//! 500 m ahead, one crossing from the right, one from the left and a slower one 60 m ahead, all on
//! collision course, so VO scores every candidate against 4 cones, SBG is in obstacle avoidance and
//! SB-MPC simulates every behaviour (14 courses × 3 speeds, 300 RK4 steps each) against 4 targets.
//! SB-MPC decides every 5 s of simulated time (every 50th step at the scenarios' 0.1 s); its bench
//! is one full decision.

use colregs_baselines::{
    SbgParams, Sbmpc, SbmpcParams, SetBasedGuidance, VelocityObstacle, VoParams,
};
use colregs_env::frame::{unit, Vec2};
use colregs_env::guidance::{Los, LosParams, Path};
use colregs_env::pilot::{Observed, Pilot, PilotInput};
use colregs_env::presets::place_target;
use colregs_env::vessel::{VesselParams, VesselState};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn targets(u: f64) -> Vec<Observed> {
    let own_v = Vec2::new(u, 0.0);
    [
        (180.0, 5.0, 35.0),
        (-90.0, 5.0, 40.0),
        (90.0, 5.0, 45.0),
        (0.0, 3.0, 9.0),
    ]
    .iter()
    .enumerate()
    .map(|(i, &(course_deg, speed, tcpa))| {
        let c: f64 = f64::to_radians(course_deg);
        let p = place_target(Vec2::zeros(), own_v, c, speed, tcpa, 0.0).unwrap();
        Observed {
            id: i + 1,
            position: p,
            velocity: unit(c) * speed,
            heading: c,
            course: c,
            speed,
            length: 8.5,
            beam: 3.0,
            status: Default::default(),
        }
    })
    .collect()
}

fn bench(c: &mut Criterion) {
    let vessel = VesselParams::default();
    let gains = colregs_env::control::ControllerParams::default();
    let u = vessel.max_surge_speed();
    let state = VesselState {
        u,
        ..Default::default()
    };
    let path = Path::new("wp", &[[0.0, 0.0], [2000.0, 0.0]]).unwrap();
    let los_params = LosParams::default();
    let los = Los::default().output(&path, &los_params, state.position());
    let others = targets(u);
    let mut t = 0.0;
    let input = |t: f64| PilotInput {
        t,
        dt: 0.1,
        state: &state,
        vessel: &vessel,
        controller: &gains,
        path: &path,
        los_params: &los_params,
        los,
        cruise_speed: 10.0,
        others: &others,
        land: &[],
    };

    for (label, params) in [
        ("vo:thesis", VoParams::thesis()),
        ("vo:improved", VoParams::improved()),
    ] {
        // Decide at every call (no held set-point).
        let mut vo = VelocityObstacle::new(VoParams {
            decision_period_s: 0.0,
            ..params
        })
        .unwrap();
        c.bench_function(&format!("{label} decision, 4 targets"), |b| {
            b.iter(|| {
                t += 0.1;
                black_box(vo.decide(black_box(&input(t))))
            })
        });
    }
    for (label, params) in [
        ("sbg:thesis", SbgParams::thesis()),
        ("sbg:improved", SbgParams::improved()),
    ] {
        let mut sbg = SetBasedGuidance::new(params).unwrap();
        sbg.decide(&input(0.0)); // enter obstacle avoidance (plans once)
        c.bench_function(&format!("{label} decision, 4 targets"), |b| {
            b.iter(|| black_box(sbg.decide(black_box(&input(0.0)))))
        });
    }
    // Decide at every call; time runs on so that the encounter tracker sees a monotone clock.
    let mut mpc = Sbmpc::new(SbmpcParams {
        decision_period_s: 0.0,
        ..SbmpcParams::johansen2016()
    })
    .unwrap();
    let mut t = 0.0;
    c.bench_function("sbmpc:johansen2016 decision, 4 targets", |b| {
        b.iter(|| {
            t += 0.1;
            black_box(mpc.decide(black_box(&input(t))))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
