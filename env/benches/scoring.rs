//! Scoring cost for a typical episode: 3000 samples (300 s at 0.1 s) and 4 targets, the own ship
//! weaving slightly so every pass (detection, closest approach, changes, wiggles) does real work.

use colregs_env::scoring::{score_tracks, ScoringConfig};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn straight(n: usize, dt: f64, p0: [f64; 2], course_deg: f64, speed: f64) -> Vec<[f64; 6]> {
    let c = course_deg.to_radians();
    (0..n)
        .map(|k| {
            let t = k as f64 * dt;
            [
                p0[0] + speed * c.cos() * t,
                p0[1] + speed * c.sin() * t,
                c,
                speed,
                0.0,
                0.0,
            ]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let (n, dt) = (3000, 0.1);
    let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    let mut p = [0.0, 0.0];
    let own: Vec<[f64; 6]> = t
        .iter()
        .map(|&tk| {
            let psi = (3.0f64).to_radians() * (tk / 20.0).sin();
            p = [p[0] + 8.0 * psi.cos() * dt, p[1] + 8.0 * psi.sin() * dt];
            [p[0], p[1], psi, 8.0, 0.0, 0.0]
        })
        .collect();
    let targets = vec![
        straight(n, dt, [2400.0, 20.0], 180.0, 6.0),
        straight(n, dt, [1200.0, 1200.0], 270.0, 8.0),
        straight(n, dt, [1200.0, -1200.0], 90.0, 8.0),
        straight(n, dt, [300.0, 30.0], 0.0, 4.0),
    ];
    let cfg = ScoringConfig::default();
    c.bench_function("score_tracks 3000 samples x 4 targets", |b| {
        b.iter(|| {
            score_tracks(
                black_box(&t),
                black_box(&own),
                black_box(&targets),
                None,
                &cfg,
            )
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
