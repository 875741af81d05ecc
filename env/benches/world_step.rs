//! The cost of one world step: 1 own ship and 4 targets (2 constant, 2 LOS-guided with dynamics).

use colregs_env::{CoreFactory, Scenario, SetPoint, World};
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

fn bench(c: &mut Criterion) {
    let s = scenario();
    let fresh = World::from_scenario(&s, &CoreFactory).unwrap();
    let mut w = fresh.clone();
    c.bench_function("world_step_1_own_4_targets", |b| {
        b.iter(|| {
            if w.step_count > 50_000 {
                w = fresh.clone();
            }
            let sp = SetPoint::new(8.0, w.own_guide.los_out.psi_d);
            w.step(black_box(sp));
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
