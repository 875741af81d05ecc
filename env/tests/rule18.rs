//! Rule 18 on hand-built geometry: the own ship's role for every navigational status of the target,
//! as the scorer (the encounter tracker replayed over straight tracks) freezes it. The expected
//! roles are COLREGs': Rule 13 before Rule 18 (an overtaken vessel stands on whatever the
//! overtaker's status), Rule 18(a) makes a power-driven vessel keep out of the way of a vessel not
//! under command, restricted, fishing or sailing, Rule 18(d) not impede one constrained by her
//! draught, and Rules 14/15 apply between power-driven vessels (issue 25's Targets).

use colregs_env::scoring::{score_tracks_of, Responsibility, Role, ScoringConfig, Vessels};
use colregs_env::status::NavStatus;
use colregs_env::Situation;

/// A straight track from `p0` on `course_deg` at `speed` (heading = course), sampled at `t`.
fn straight(t: &[f64], p0: [f64; 2], course_deg: f64, speed: f64) -> Vec<[f64; 6]> {
    let c = course_deg.to_radians();
    t.iter()
        .map(|&t| {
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

/// The own ship heads north at 5 m/s from the origin; the target meets it at (1000, 0) after 200 s
/// from bearing `from_deg` on course `course_deg`, unless `overtaking` sets its own geometry.
fn encounter(geometry: &str, status: NavStatus) -> (Situation, Role, Option<Responsibility>) {
    let t: Vec<f64> = (0..=4000).map(|k| k as f64 * 0.1).collect();
    let meet = [1000.0, 0.0];
    let own_speed = 5.0;
    let (own, tgt) = match geometry {
        // Head-on: the target comes south down the own ship's line.
        "head_on" => (
            straight(&t, [0.0, 0.0], 0.0, own_speed),
            straight(&t, [2000.0, 0.0], 180.0, own_speed),
        ),
        // Crossing from port (target westerly of the track, heading east) and from starboard.
        "crossing_from_port" => (
            straight(&t, [0.0, 0.0], 0.0, own_speed),
            straight(&t, [meet[0], -1000.0], 90.0, own_speed),
        ),
        "crossing_from_starboard" => (
            straight(&t, [0.0, 0.0], 0.0, own_speed),
            straight(&t, [meet[0], 1000.0], 270.0, own_speed),
        ),
        // The own ship is overtaken: the target comes up from astern at 8 m/s.
        "overtaken" => (
            straight(&t, [0.0, 0.0], 0.0, own_speed),
            straight(&t, [-600.0, 0.0], 0.0, 8.0),
        ),
        // The own ship overtakes a target doing 2 m/s.
        "overtaking" => (
            straight(&t, [0.0, 0.0], 0.0, own_speed),
            straight(&t, [600.0, 0.0], 0.0, 2.0),
        ),
        _ => unreachable!(),
    };
    let vessels = Vessels {
        own_length_m: 8.5,
        targets: vec![(status, 8.5)],
    };
    let r = score_tracks_of(
        &t,
        &own,
        &[tgt],
        None,
        &ScoringConfig::default(),
        Some(&vessels),
    )
    .unwrap();
    let p = &r.pairs[0];
    (p.situation, p.role, p.responsibility)
}

#[test]
fn roles_for_every_status_follow_rules_13_then_14_15_18() {
    use NavStatus::*;
    let special = [Sailing, Fishing, Restricted, NotUnderCommand];
    for status in NavStatus::ALL {
        let (sit, role, resp) = encounter("crossing_from_port", status);
        assert_eq!(sit, Situation::CrossingStandOn);
        let want = match status {
            PowerDriven => (Role::StandOn, None),
            ConstrainedByDraught => (Role::GiveWay, Some(Responsibility::Rule18d)),
            _ => (Role::GiveWay, Some(Responsibility::Rule18a)),
        };
        assert_eq!((role, resp), want, "crossing from port, {status:?}");

        let (sit, role, _) = encounter("crossing_from_starboard", status);
        assert_eq!(
            (sit, role),
            (Situation::CrossingGiveWay, Role::GiveWay),
            "{status:?}"
        );

        let (sit, role, resp) = encounter("head_on", status);
        assert_eq!(
            (sit, role),
            (Situation::HeadOn, Role::GiveWay),
            "{status:?}"
        );
        if special.contains(&status) {
            assert_eq!(resp, Some(Responsibility::Rule18a), "head-on, {status:?}");
        }

        // Rule 13 first: overtaken by a vessel of any status, the own ship stands on.
        let (sit, role, resp) = encounter("overtaken", status);
        assert_eq!(
            (sit, role),
            (Situation::OvertakenStandOn, Role::StandOn),
            "{status:?}"
        );
        if status != PowerDriven {
            assert_eq!(
                resp,
                Some(Responsibility::Overtaking),
                "overtaken, {status:?}"
            );
        }
        let (sit, role, _) = encounter("overtaking", status);
        assert_eq!(
            (sit, role),
            (Situation::OvertakingGiveWay, Role::GiveWay),
            "{status:?}"
        );
    }
}

#[test]
fn rule18_give_way_is_scored_as_give_way_without_rules_14_and_15() {
    let t: Vec<f64> = (0..=4000).map(|k| k as f64 * 0.1).collect();
    let own = straight(&t, [0.0, 0.0], 0.0, 5.0);
    let tgt = straight(&t, [1000.0, -1000.0], 90.0, 5.0);
    let v = Vessels {
        own_length_m: 8.5,
        targets: vec![(NavStatus::Sailing, 8.5)],
    };
    let cfg = ScoringConfig::default();
    let r = score_tracks_of(&t, &own, &[tgt], None, &cfg, Some(&v)).unwrap();
    let s = &r.pairs[0].scores;
    // Standing on (no manoeuvre) where Rule 18 asks to give way: S8 and S16 apply and are low
    // (P_delay = P_app = 1 without a manoeuvre, so S16 = 0); S15 and S17 do not apply.
    assert_eq!(s.s16, Some(0.0));
    assert!(s.s8.is_some() && s.s15.is_none() && s.s17.is_none() && s.s14.is_none());
    // The same tracks with a power-driven target: stand-on, S17 and S15.
    let r = score_tracks_of(&t, &own, &[tgt_clone(&t)], None, &cfg, None).unwrap();
    let s = &r.pairs[0].scores;
    assert!(s.s17.is_some() && s.s15.is_some() && s.s16.is_none());
}

fn tgt_clone(t: &[f64]) -> Vec<[f64; 6]> {
    straight(t, [1000.0, -1000.0], 90.0, 5.0)
}

#[test]
fn ranges_scale_with_the_longer_hull_and_not_for_default_pairs() {
    let cfg = ScoringConfig::default().ranges;
    // Two Viknes 830 hulls: the ranges themselves, bit for bit.
    assert_eq!(cfg.for_pair(8.5, 8.5), cfg);
    assert_eq!(cfg.for_pair(8.5, 2.0), cfg);
    // A 17 m hull doubles every range (the reference: "scale linearly with hull length").
    let r = cfg.for_pair(8.5, 17.0);
    assert_eq!(r.r_min_m, 200.0);
    assert_eq!(r.r_col_m, 60.0);
    assert_eq!(r.r_detect_m, 5000.0);
    // Capped at max_length_scale = 4.
    assert_eq!(cfg.for_pair(320.0, 8.5).r_min_m, 400.0);
    // Two Otters (2 m): a quarter-scale R_min.
    assert!((cfg.for_pair(2.0, 2.0).r_min_m - 100.0 * 2.0 / 8.5).abs() < 1e-12);
}
