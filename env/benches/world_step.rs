//! The cost of one world step: 1 own ship and 4 targets (2 constant, 2 LOS-guided with dynamics),
//! in calm water, with the own ship sensing by AIS and radar (`"ais+radar"`: its sensors and
//! tracker stepped with the world), and with the disturbances of `env/src/disturbance.rs`; and one
//! hull's RK4 step,
//! calm and disturbed. (The world-level figures with disturbances also differ in trajectory: e.g.
//! the calm run's overtaking pair touches early, after which contact is no longer tested.)

use colregs_env::disturbance::{CurrentConfig, Environment, GaussMarkov, Sea, WindConfig};
use colregs_env::guidance::Compensation;
use colregs_env::sensing::SensorsConfig;
use colregs_env::vessel::{step, step_in};
use colregs_env::{CoreFactory, Integrator, Scenario, SetPoint, VesselParams, VesselState, World};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn scenario() -> Scenario {
    Scenario::from_json(
        r#"{"name": "bench", "duration_s": 1e6, "stop_at_goal": false,
            "own_ship": {"position_m": [0, 0], "heading_deg": 0, "speed_mps": 8,
                         "waypoints_m": [[0, 0], [1e6, 0]], "cruise_speed_mps": 8},
            "targets": [
              {"position_m": [2000, 10], "heading_deg": 180, "speed_mps": 6},
              {"position_m": [800, 900], "heading_deg": 270, "speed_mps": 5},
              {"position_m": [900, -900], "heading_deg": 90, "speed_mps": 5,
               "behaviour": {"type": "waypoints", "waypoints_m": [[900, -900], [900, 1e6]], "cruise_speed_mps": 5}},
              {"position_m": [300, 0], "heading_deg": 0, "speed_mps": 4,
               "behaviour": {"type": "waypoints", "waypoints_m": [[300, 0], [1e6, 0]], "cruise_speed_mps": 4}}]}"#,
    )
    .unwrap()
}

fn bench_world(c: &mut Criterion, name: &str, s: &Scenario) {
    let fresh = World::from_scenario(s, &CoreFactory).unwrap();
    let mut w = fresh.clone();
    c.bench_function(name, |b| {
        b.iter(|| {
            if w.step_count > 50_000 {
                w = fresh.clone();
            }
            let sp = SetPoint::new(8.0, w.own_guide.los_out.psi_d);
            w.step(black_box(sp));
        })
    });
}

/// One RK4 step of one hull, calm and disturbed (the same state and force: a like-for-like cost).
fn bench_vessel(c: &mut Criterion) {
    let p = VesselParams::default();
    let s = VesselState {
        x: 0.0,
        y: 0.0,
        psi: 0.3,
        u: 8.0,
        v: 0.1,
        r: 0.01,
    };
    let tau = [9000.0, 100.0, 400.0];
    c.bench_function("vessel_step_calm", |b| {
        b.iter(|| step(&p, black_box(&s), &tau, 0.1, Integrator::Rk4))
    });
    let env = |wind: bool| Environment {
        current: Some(CurrentConfig {
            speed_mps: 1.0,
            direction_deg: 90.0,
            variation: None,
        }),
        wind: wind.then_some(WindConfig {
            speed_mps: 10.0,
            direction_deg: 45.0,
            hull: Default::default(),
        }),
    };
    for (name, wind) in [
        ("vessel_step_current", false),
        ("vessel_step_current_wind", true),
    ] {
        let sea = Sea::new(&env(wind), p.length);
        c.bench_function(name, |b| {
            b.iter(|| step_in(&p, black_box(&s), &tau, 0.1, Integrator::Rk4, sea.flow()))
        });
    }
}

fn bench(c: &mut Criterion) {
    bench_vessel(c);
    let s = scenario();
    bench_world(c, "world_step_1_own_4_targets", &s);
    let mut sensed = s.clone();
    sensed.sensors = SensorsConfig::preset("ais+radar").unwrap();
    bench_world(c, "world_step_1_own_4_targets_ais_radar", &sensed);
    let current = CurrentConfig {
        speed_mps: 1.0,
        direction_deg: 90.0,
        variation: None,
    };
    let wind = WindConfig {
        speed_mps: 10.0,
        direction_deg: 45.0,
        hull: Default::default(),
    };
    let mut wet = s.clone();
    wet.environment.current = Some(current);
    bench_world(c, "world_step_1_own_4_targets_current", &wet);
    wet.environment.wind = Some(wind);
    bench_world(c, "world_step_1_own_4_targets_current_wind", &wet);
    wet.environment.current = Some(CurrentConfig {
        variation: Some(GaussMarkov::default()),
        ..current
    });
    wet.los.compensation = Compensation::Integral;
    bench_world(
        c,
        "world_step_1_own_4_targets_varying_current_wind_ilos",
        &wet,
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
