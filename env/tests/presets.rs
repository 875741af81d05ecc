//! Properties of the built-in scenarios that follow from their definitions.

use colregs_env::cpa::cpa;
use colregs_env::encounter::{classify_two_angle, PairGeometry, Situation};
use colregs_env::frame::unit;
use colregs_env::presets::{imazu, random, thesis, RandomConfig, IMAZU_CASES, THESIS_NAMES};
use colregs_env::sim::{simulate, Outcome};
use colregs_env::{CoreFactory, PathFollowing, Scenario, Vec2};

fn velocity(heading_deg: f64, speed: f64) -> Vec2 {
    unit(heading_deg.to_radians()) * speed
}

/// imazu.json: "with own ship holding course and speed, every target reaches the origin at the same
/// time as the own ship (TCPA = 6 NM / own speed); DCPA <= 0.0005 NM". Rescaled by 1200 m / 6 NM
/// units, 0.0005 units = 0.1 m; the file's 3-decimal rounding allows a little more.
#[test]
fn imazu_targets_meet_the_own_ship_at_the_origin_at_the_meeting_time() {
    for case in 1..=IMAZU_CASES {
        let s = imazu(case, 8.0, 150.0).unwrap();
        let o = &s.own_ship;
        let po = Vec2::new(o.position_m[0], o.position_m[1]);
        let vo = velocity(o.heading_deg, o.speed_mps);
        assert!(
            (po + vo * 150.0).norm() < 1e-9,
            "own ship reaches the origin at 150 s"
        );
        for t in &s.targets {
            let c = cpa(
                po,
                vo,
                Vec2::new(t.position_m[0], t.position_m[1]),
                velocity(t.heading_deg, t.speed_mps),
            );
            assert!(
                (c.t_cpa - 150.0).abs() < 0.1,
                "case {case}: tcpa {}",
                c.t_cpa
            );
            assert!(c.d_cpa < 0.2, "case {case}: dcpa {}", c.d_cpa);
        }
    }
}

/// Nobody manoeuvres under pure path following, so every Imazu case ends in hull contact just before
/// the meeting time (150 s): at the latest when the centres meet, at the earliest when the closing
/// speed (≤ 16 m/s head-on, ≥ 2.4 m/s overtaking) has covered a hull-length-plus-beam gap (≤ 11.5 m).
#[test]
fn imazu_path_following_collides_at_the_meeting_point() {
    for case in 1..=IMAZU_CASES {
        let s = imazu(case, 8.0, 150.0).unwrap();
        let ep = simulate(&s, &mut PathFollowing, &CoreFactory).unwrap();
        assert_eq!(ep.outcome, Outcome::Collision, "case {case}");
        let c = ep.collision.unwrap();
        assert!(
            c.t > 150.0 - 11.5 / 2.4 && c.t <= 150.1,
            "case {case}: contact at {}",
            c.t
        );
    }
}

/// The thesis presets are built on collision courses: without avoidance the own ship hits a target.
#[test]
fn thesis_presets_collide_without_avoidance() {
    for name in THESIS_NAMES {
        let s = thesis(name).unwrap();
        let ep = simulate(&s, &mut PathFollowing, &CoreFactory).unwrap();
        assert_eq!(ep.outcome, Outcome::Collision, "{name}");
        assert_eq!(
            ep.collision.unwrap().target,
            0,
            "{name}: the first encounter comes first"
        );
    }
    assert!(thesis("nope").is_err());
}

#[test]
fn random_encounters_are_seeded_labelled_and_on_target() {
    let cfg = RandomConfig::default();
    for seed in 0..200u64 {
        let s = random(seed, &cfg).unwrap();
        assert_eq!(s, random(seed, &cfg).unwrap(), "same seed, same scenario");
        assert!((1..=3).contains(&s.targets.len()));
        let po = Vec2::zeros();
        let vo = velocity(0.0, cfg.own_speed_mps);
        for t in &s.targets {
            let pt = Vec2::new(t.position_m[0], t.position_m[1]);
            let vt = velocity(t.heading_deg, t.speed_mps);
            let c = cpa(po, vo, pt, vt);
            assert!(
                c.t_cpa >= cfg.tcpa_s[0] - 1e-6 && c.t_cpa <= cfg.tcpa_s[1] + 1e-6,
                "seed {seed}: {}",
                c.t_cpa
            );
            assert!(c.d_cpa <= cfg.dcpa_m[1] + 1e-6, "seed {seed}: {}", c.d_cpa);
            let g = PairGeometry::new(
                po,
                0.0,
                cfg.own_speed_mps,
                pt,
                t.heading_deg.to_radians(),
                t.speed_mps,
            );
            let label = t.label.as_deref().unwrap();
            assert_eq!(classify_two_angle(&g).label(), label, "seed {seed}");
            assert!(pt.norm() >= cfg.min_start_range_m);
        }
        // The scenario round-trips through JSON.
        assert_eq!(Scenario::from_json(&s.to_json()).unwrap(), s);
    }
    assert_ne!(random(1, &cfg).unwrap(), random(2, &cfg).unwrap());
}

#[test]
fn random_generator_honours_requested_situations() {
    for sit in [
        Situation::HeadOn,
        Situation::OvertakingGiveWay,
        Situation::OvertakenStandOn,
        Situation::CrossingGiveWay,
        Situation::CrossingStandOn,
    ] {
        let cfg = RandomConfig {
            situations: vec![sit],
            min_targets: 2,
            max_targets: 2,
            ..Default::default()
        };
        for seed in 0..20 {
            let s = random(seed, &cfg).unwrap();
            assert!(s
                .targets
                .iter()
                .all(|t| t.label.as_deref() == Some(sit.label())));
        }
    }
    let bad = RandomConfig {
        max_targets: 0,
        ..Default::default()
    };
    let e = random(0, &bad).unwrap_err().to_string();
    assert!(e.contains("max_targets"), "{e}");
}
