//! Time to render one 600×600 frame of an encounter with the own ship, 4 targets and tracks of 3001
//! points each (a 300 s episode at dt = 0.1 s), with SBG-style safety circles (20 m and 70 m), VO-style
//! cones, extra waypoints and labels.
//!
//! `cargo bench -p colregs-env --bench render` runs criterion and then prints the median of 300
//! individually timed frames. With `COLREGS_RENDER_OUT=<dir>` it also writes two frames there as PPM
//! (`render_final.ppm` at the end of the episode, `render_mid.ppm` at t = 90 s, follow view).

use std::time::Instant;

use colregs_env::frame::bearing;
use colregs_env::presets::{random, RandomConfig};
use colregs_env::render::{
    render, write_ppm, Circle, Cone, LineStyle, Palette, RenderConfig, Scene, View,
};
use colregs_env::{simulate, CoreFactory, Episode, PathFollowing, Vec2, VesselState};
use criterion::{black_box, Criterion};

/// Owned data for a scene at sample `k` of an episode.
struct Frame {
    t: f64,
    own: VesselState,
    targets: Vec<VesselState>,
    path: Vec<Vec2>,
    own_track: Vec<Vec2>,
    target_tracks: Vec<Vec<Vec2>>,
    circles: Vec<Circle>,
    cones: Vec<Cone>,
    extra: Vec<Vec2>,
    labels: Vec<String>,
}

impl Frame {
    fn at(ep: &Episode, path: &[Vec2], labels: &[String], k: usize) -> Frame {
        let pos = |s: &[f64; 6]| Vec2::new(s[0], s[1]);
        let own = VesselState::from_array(ep.own[k]);
        let targets: Vec<VesselState> = ep
            .targets
            .iter()
            .map(|tr| VesselState::from_array(tr[k]))
            .collect();
        let palette = Palette::default();
        let mut circles = Vec::new();
        let mut cones = Vec::new();
        let mut extra = Vec::new();
        for (i, t) in targets.iter().enumerate() {
            let c = palette.target(i);
            circles.push(Circle {
                fill_alpha: 0.12,
                ..Circle::new(t.position(), 20.0, c)
            });
            circles.push(Circle {
                style: LineStyle::Dashed,
                ..Circle::new(t.position(), 70.0, c)
            });
            let d = (t.position() - own.position()).norm();
            if d > 20.0 && d < 600.0 {
                let b = bearing(own.position(), t.position());
                let half = (20.0 / d).asin();
                cones.push(Cone {
                    apex: own.position(),
                    left: b - half,
                    right: b + half,
                    length: d,
                    colour: c,
                    fill_alpha: 0.15,
                });
                // An avoidance waypoint 70 m to the target's side, to starboard of the line of sight.
                extra.push(t.position() + colregs_env::frame::unit(b + 1.5) * 70.0);
            }
        }
        Frame {
            t: ep.t[k],
            own,
            targets,
            path: path.to_vec(),
            own_track: ep.own[..=k].iter().map(pos).collect(),
            target_tracks: ep
                .targets
                .iter()
                .map(|tr| tr[..=k].iter().map(pos).collect())
                .collect(),
            circles,
            cones,
            extra,
            labels: labels.to_vec(),
        }
    }

    fn scene(&self) -> Scene<'_> {
        Scene {
            t: self.t,
            own: self.own,
            targets: &self.targets,
            own_path: &self.path,
            own_track: &self.own_track,
            target_tracks: &self.target_tracks,
            circles: &self.circles,
            extra_waypoints: &self.extra,
            cones: &self.cones,
            labels: &self.labels,
            ..Scene::default()
        }
    }
}

fn main() {
    let cfg = RandomConfig {
        min_targets: 4,
        max_targets: 4,
        dcpa_m: [40.0, 90.0],
        duration_s: 300.0,
        ..RandomConfig::default()
    };
    let mut scenario = random(7, &cfg).expect("valid random config");
    scenario.stop_at_goal = false;
    let ep = simulate(&scenario, &mut PathFollowing, &CoreFactory).expect("valid scenario");
    let path: Vec<Vec2> = scenario
        .own_ship
        .waypoints_m
        .iter()
        .map(|p| Vec2::new(p[0], p[1]))
        .collect();
    let labels: Vec<String> = scenario
        .targets
        .iter()
        .enumerate()
        .map(|(i, t)| format!("T{} {}", i + 1, t.label.as_deref().unwrap_or("")))
        .collect();
    let last = ep.len() - 1;
    let frame = Frame::at(&ep, &path, &labels, last);
    let scene = frame.scene();
    let rc = RenderConfig::default();
    let mut buf = vec![0u8; rc.frame_len()];
    println!(
        "scene: {} targets, {} track points each, outcome {:?}",
        scene.targets.len(),
        scene.own_track.len(),
        ep.outcome
    );

    let mut c = Criterion::default().configure_from_args();
    c.bench_function("render 600x600, 4 targets, 3001-point tracks", |b| {
        b.iter(|| render(black_box(&scene), &rc, &mut buf).expect("valid scene"))
    });
    c.final_summary();

    let mut times: Vec<f64> = (0..300)
        .map(|_| {
            let t0 = Instant::now();
            render(black_box(&scene), &rc, &mut buf).expect("valid scene");
            t0.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    println!(
        "render 600x600 (own + 4 targets, 5 tracks × {} points): median {:.3} ms, p10 {:.3} ms, p90 {:.3} ms over {} frames",
        scene.own_track.len(),
        times[times.len() / 2],
        times[times.len() / 10],
        times[times.len() * 9 / 10],
        times.len()
    );

    if let Ok(dir) = std::env::var("COLREGS_RENDER_OUT") {
        let dir = std::path::Path::new(&dir);
        render(&scene, &rc, &mut buf).expect("valid scene");
        write_ppm(&dir.join("render_final.ppm"), rc.width, rc.height, &buf).expect("writable");
        let mid = Frame::at(&ep, &path, &labels, 900.min(last));
        let follow = RenderConfig {
            view: View::Follow {
                half_width_m: 250.0,
            },
            ..RenderConfig::default()
        };
        render(&mid.scene(), &follow, &mut buf).expect("valid scene");
        write_ppm(&dir.join("render_mid.ppm"), rc.width, rc.height, &buf).expect("writable");
        println!(
            "wrote {}/render_final.ppm and render_mid.ppm",
            dir.display()
        );
    }
}
