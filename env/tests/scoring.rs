//! COLREGs scoring (`shared/reference/colregs-scoring.md`) on synthesised tracks whose scores follow
//! by hand from the reference's formulas.
//!
//! Tracks are piecewise straight: each ship holds a course and speed, and may switch to a new course
//! at a turn time (the sample at the turn time still carries the old course, the next one the new
//! course). Heading = course, `v = r = 0`, so course over ground = heading. Every expected number
//! below is derived in its comment from straight-line geometry: with relative position `d` and
//! relative velocity `w` (target minus own), the closest approach is `|d × ŵ|` after
//! `−d·w/|w|²` seconds, and for equal speeds `U` on courses `a`, `b` the relative velocity
//! `U(ê_b − ê_a)` points along `(a + b)/2 + 180°` with magnitude `2U sin(|b − a|/2)`.
//! Default constants throughout: r_pref 190, R_min 100, R_nm 50, R_col 30, r_detect 2500,
//! L_max 1100, L_min 200 m.

use colregs_env::presets;
use colregs_env::scoring::{score_episode, score_tracks, ColregsReport, Role, ScoringConfig};
use colregs_env::{simulate, CoreFactory, EnvError, PathFollowing, Situation};
use serde_json::Value;

// ---------------------------------------------------------------------------------------------
// Track synthesis and small geometry helpers for the expected values.

/// `(n, 6)` states `[x, y, ψ, u, v, r]`.
type Track = Vec<[f64; 6]>;

fn sind(a: f64) -> f64 {
    a.to_radians().sin()
}
fn cosd(a: f64) -> f64 {
    a.to_radians().cos()
}

/// `t_k = k dt` for `k = 0..=t_end/dt`.
fn times(dt: f64, t_end: f64) -> Vec<f64> {
    let n = (t_end / dt).round() as usize;
    (0..=n).map(|k| k as f64 * dt).collect()
}

/// A ship at `p0` at t = 0 with `course_deg` and `speed` `[m/s]`; each `(t_turn, course, speed)`
/// starts a new straight leg after `t_turn`.
fn track(
    t: &[f64],
    p0: [f64; 2],
    course_deg: f64,
    speed: f64,
    turns: &[(f64, f64, f64)],
) -> Vec<[f64; 6]> {
    // (start time, start position, course, speed)
    let mut legs = vec![(0.0, p0, course_deg, speed)];
    for &(tt, c, u) in turns {
        let (t0, p, c0, u0) = *legs.last().unwrap();
        let p_turn = [
            p[0] + u0 * cosd(c0) * (tt - t0),
            p[1] + u0 * sind(c0) * (tt - t0),
        ];
        legs.push((tt, p_turn, c, u));
    }
    t.iter()
        .map(|&tk| {
            let &(t0, p, c, u) = legs.iter().rev().find(|l| l.0 < tk).unwrap_or(&legs[0]);
            [
                p[0] + u * cosd(c) * (tk - t0),
                p[1] + u * sind(c) * (tk - t0),
                c.to_radians(),
                u,
                0.0,
                0.0,
            ]
        })
        .collect()
}

/// Start position of a ship that is at `p` at time `t_at` on a straight course.
fn back(p: [f64; 2], t_at: f64, course_deg: f64, speed: f64) -> [f64; 2] {
    [
        p[0] - speed * cosd(course_deg) * t_at,
        p[1] - speed * sind(course_deg) * t_at,
    ]
}

fn norm(a: [f64; 2]) -> f64 {
    a[0].hypot(a[1])
}

fn approx(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want} (diff {:e})",
        (got - want).abs()
    );
}

fn score(t: &[f64], own: &[[f64; 6]], targets: &[Vec<[f64; 6]>]) -> ColregsReport {
    score_tracks(t, own, targets, None, &ScoringConfig::default()).unwrap()
}

// ---------------------------------------------------------------------------------------------
// Scenario A: crossing from starboard, the own ship gives way and never manoeuvres.
//
// Own: origin, course 0°, 5 m/s. Target: course 270°, 5 m/s, placed so that at t = 400 s it is
// 70 m from the own ship at bearing −45° (ahead-left: it has crossed ahead). Relative velocity
// w = (0, −5) − (5, 0) = (−5, −5) ⟂ (1, −1), so the CPA is 70 m at t = 400 s (a sample).
fn scenario_a(t: &[f64]) -> (Vec<[f64; 6]>, Vec<[f64; 6]>) {
    let own = track(t, [0.0, 0.0], 0.0, 5.0, &[]);
    let h = 70.0 / 2f64.sqrt();
    let at_cpa = [2000.0 + h, -h];
    let tgt = track(t, back(at_cpa, 400.0, 270.0, 5.0), 270.0, 5.0, &[]);
    (own, tgt)
}

/// A give-way ship that never manoeuvres: P_delay = 1, P_app = 1, S16 = 0 (reference §§4-5).
#[test]
fn give_way_that_never_manoeuvres() {
    let t = times(0.5, 450.0);
    let (own, tgt) = scenario_a(&t);
    let rep = score(&t, &own, &[tgt]);
    let p = &rep.pairs[0];
    // |d(t)|² = 70² + 50 (t − 400)² reaches 2500² at t = 400 − √((2500² − 70²)/50) = 46.585 s; the
    // first sample inside is t = 47 s, where d ≈ (1814, 1716): β = 43.4°, α = 223.4° − 270° = −46.6°.
    assert_eq!(p.situation, Situation::CrossingGiveWay);
    assert_eq!(p.role, Role::GiveWay);
    approx(p.t_detect_s.unwrap(), 47.0, 1e-12, "t_detect");
    approx(
        p.r_detect_m.unwrap(),
        (70.0f64.powi(2) + 50.0 * 353.0f64.powi(2)).sqrt(),
        1e-9,
        "r_detect",
    );
    assert_eq!(p.r_maneuver_m, None);
    approx(p.r_cpa_m, 70.0, 1e-9, "r_cpa");
    approx(p.t_cpa_s, 400.0, 1e-9, "t_cpa");
    approx(p.beta_cpa_deg, -45.0, 1e-9, "beta_cpa");
    approx(p.alpha_cpa_deg, -135.0, 1e-9, "alpha_cpa");
    let pen = &p.penalties;
    assert_eq!(pen.p_delay, Some(1.0));
    assert_eq!(pen.p_dpsi_app, Some(1.0));
    assert_eq!(pen.p_du_app, Some(1.0));
    assert_eq!(pen.p_app, Some(1.0));
    // S_r(70) = 0.8 − 0.3·30/50 = 0.62; S_Θ = 0.25·1 + 0.75(1 − cos 45°) = 0.4696699;
    // S_safety = 0.65·0.62 + 0.35·0.4696699 = 0.5673845.
    let safety = 0.65 * 0.62 + 0.35 * (0.25 + 0.75 * (1.0 - cosd(45.0)));
    approx(p.scores.safety, safety, 1e-9, "safety");
    approx(p.scores.s16.unwrap(), 0.0, 0.0, "S16");
    // α_cpa = −135° is outside (−25°, 165°): no deduction, S15 = max(0, S16) = 0.
    approx(p.scores.s15.unwrap(), 0.0, 0.0, "S15");
    // S8 = 1 − 0.33·1 − 0.33·(1 − 0.62) − 0.33·1 = 0.2146.
    approx(p.scores.s8.unwrap(), 0.2146, 1e-9, "S8");
    assert_eq!(
        (p.scores.s13, p.scores.s14, p.scores.s17),
        (None, None, None)
    );
    approx(rep.overall, 0.0, 0.0, "overall");
    // Past and clear once the bearing to the target passes 247.5°: own course 0° is then more
    // than 112.5° from it, and the target's course 270° more than 112.5° from the reverse bearing.
    // tan(67.5°) = (h + 5τ)/(5τ − h) gives τ = 23.90 s after the CPA: first sample t = 424 s.
    approx(p.t_clear_s.unwrap(), 424.0, 1e-12, "t_clear");
}

/// Fourth listed defect (pose cut-off before the wrap): β_cpa = −45° (β₃₆₀ = 315°) must be
/// penalised as 1 − cos 45°, not scored 1 because 315° > 90°.
#[test]
fn regression_beta_is_wrapped_before_the_pose_cut_off() {
    let t = times(0.5, 450.0);
    let (own, tgt) = scenario_a(&t);
    let rep = score(&t, &own, &[tgt]);
    let c = ScoringConfig::default();
    approx(
        c.pose_score(rep.pairs[0].alpha_cpa_deg, rep.pairs[0].beta_cpa_deg),
        0.25 + 0.75 * (1.0 - cosd(45.0)),
        1e-9,
        "S_theta",
    );
    approx(
        c.pose_term(315.0),
        1.0 - cosd(45.0),
        1e-12,
        "S_theta_beta(315)",
    );
}

// ---------------------------------------------------------------------------------------------
// Scenario B: crossing from starboard; the own ship turns 35° to starboard at t_detect = 0.
//
// Own: origin, course 0°, 5 m/s, course 35° after t = 0. Target: 2000 m at bearing 45°, course
// 270°, 5 m/s: on a collision course (w = (−5, −5) points from it straight at the own ship), so it
// is detected at t = 0 with r_detect = 2000 m, β = 45°, α = 225° − 270° = −45°: CR-GW.
// After the turn w = 5(ê270 − ê35): direction 242.5°, |w| = 10 sin 117.5° = 8.870 m/s. The angle from
// ŵ to d₀ is 45° − 242.5° = −197.5°, so r_cpa = 2000 sin 17.5° = 601.4 m, the CPA at bearing
// 332.5° from the own ship: β_cpa = 332.5° − 35° − 360° = −62.5°, α_cpa = 152.5° − 270° = −117.5°.
#[test]
fn give_way_turning_35_degrees_passes_astern() {
    let dt = 0.1;
    let t = times(dt, 400.0);
    let own = track(&t, [0.0, 0.0], 0.0, 5.0, &[(0.0, 35.0, 5.0)]);
    let d0 = [2000.0 * cosd(45.0), 2000.0 * sind(45.0)];
    let tgt = track(&t, d0, 270.0, 5.0, &[]);
    let rep = score(&t, &own, &[tgt]);
    let p = &rep.pairs[0];
    assert_eq!(p.situation, Situation::CrossingGiveWay);
    approx(p.t_detect_s.unwrap(), 0.0, 0.0, "t_detect");
    approx(p.r_detect_m.unwrap(), 2000.0, 1e-9, "r_detect");
    let r_cpa = 2000.0 * sind(17.5);
    approx(p.r_cpa_m, r_cpa, 1e-6, "r_cpa");
    approx(p.beta_cpa_deg, -62.5, 1e-6, "beta_cpa");
    approx(p.alpha_cpa_deg, -117.5, 1e-6, "alpha_cpa");
    approx(p.dpsi_deg.unwrap(), 35.0, 1e-9, "dpsi");
    approx(p.dpsi_starboard_deg.unwrap(), 35.0, 1e-9, "dpsi+");
    approx(p.dpsi_port_deg.unwrap(), 0.0, 1e-9, "dpsi-");
    // The manoeuvre shows at the first sample after t_detect (t = 0.1 s), at the range
    // |d₀ + 0.1 w| with w = (−5 cos 35°, −5 − 5 sin 35°): P_delay = (2000 − r_m)/(2000 − r_cpa)
    // = 6.05e-4, i.e. 0 up to one sample of closing.
    let w = [-5.0 * cosd(35.0), -5.0 - 5.0 * sind(35.0)];
    let r_m = norm([d0[0] + dt * w[0], d0[1] + dt * w[1]]);
    approx(p.t_maneuver_s.unwrap(), 0.1, 1e-12, "t_maneuver");
    approx(p.r_maneuver_m.unwrap(), r_m, 1e-9, "r_maneuver");
    let p_delay = (2000.0 - r_m) / (2000.0 - r_cpa);
    assert!(p_delay < 1e-3);
    approx(p.penalties.p_delay.unwrap(), p_delay, 1e-9, "P_delay");
    // |Δψ| = 35° ≥ 30°: P_Δψ,app = 0, so P_app = 0 whatever the speed.
    assert_eq!(p.penalties.p_dpsi_app, Some(0.0));
    assert_eq!(p.penalties.p_app, Some(0.0));
    // S_r = 1 (601 m ≥ r_pref); S_Θ = 0.25·1 + 0.75(1 − cos 62.5°) = 0.6536886;
    // S_safety = 0.65 + 0.35·0.6536886 = 0.8787910; S16 = S_safety (1 − P_delay)(1 − 0).
    let safety = 0.65 + 0.35 * (0.25 + 0.75 * (1.0 - cosd(62.5)));
    approx(p.scores.safety, safety, 1e-6, "safety");
    let s16 = p.scores.s16.unwrap();
    approx(s16, safety * (1.0 - p_delay), 1e-6, "S16");
    // α_cpa = −117.5° is outside (−25°, 165°): the own ship did not cross ahead, S15 = S16.
    assert_eq!(p.scores.s15, Some(s16));
    // S8 = 1 − 0.33·0 − 0.33·(1 − 1) − 0.33 P_delay.
    approx(p.scores.s8.unwrap(), 1.0 - 0.33 * p_delay, 1e-9, "S8");
}

// ---------------------------------------------------------------------------------------------
// Scenario C: as B, but the two ships end on reciprocal courses and pass abeam.
//
// Target 2000 m at bearing 20°, course 215° at 10 m/s; own course 0° at U_o = 10 sin 15°/sin 20°
// = 7.567 m/s, which puts the target on a collision course (w ∥ −ê20: solving
// 10 sin 35° = k sin 20°, k cos 20° − 10 cos 35° = U_o). At t = 0: β = 20°, α = 200° − 215° = −15°,
// CR-GW (|α| > 13°, not head-on). The own ship turns to 35° at once: w = −(10 + U_o) ê35 points
// along 215°; the angle from ŵ to d₀ is −195°, so r_cpa = 2000 sin 15° = 517.6 m, with the target
// at bearing 305°: β_cpa = 305° − 35° − 360° = −90°, α_cpa = 125° − 215° = −90°. Abeam, beyond
// r_pref: S_safety = 1, and S16 = 1 − P_delay.
fn scenario_c(dt: f64) -> (Vec<f64>, Track, Track, f64) {
    let t = times(dt, 200.0);
    let u_o = 10.0 * sind(15.0) / sind(20.0);
    let own = track(&t, [0.0, 0.0], 0.0, u_o, &[(0.0, 35.0, u_o)]);
    let d0 = [2000.0 * cosd(20.0), 2000.0 * sind(20.0)];
    let tgt = track(&t, d0, 215.0, 10.0, &[]);
    // P_delay from the range one sample after the turn.
    let w = [-(10.0 + u_o) * cosd(35.0), -(10.0 + u_o) * sind(35.0)];
    let r_m = norm([d0[0] + dt * w[0], d0[1] + dt * w[1]]);
    let p_delay = (2000.0 - r_m) / (2000.0 - 2000.0 * sind(15.0));
    (t, own, tgt, p_delay)
}

#[test]
fn give_way_ending_on_a_reciprocal_course_passes_abeam_with_s16_one() {
    let (t, own, tgt, p_delay) = scenario_c(0.1);
    let rep = score(&t, &own, &[tgt]);
    let p = &rep.pairs[0];
    assert_eq!(p.situation, Situation::CrossingGiveWay);
    approx(p.r_cpa_m, 2000.0 * sind(15.0), 1e-6, "r_cpa");
    approx(p.beta_cpa_deg, -90.0, 1e-6, "beta_cpa");
    approx(p.alpha_cpa_deg, -90.0, 1e-6, "alpha_cpa");
    approx(p.scores.safety, 1.0, 1e-9, "safety");
    assert!(p_delay < 1.5e-3);
    approx(p.scores.s16.unwrap(), 1.0 - p_delay, 1e-9, "S16");
    assert_eq!(p.scores.s15, p.scores.s16);
    approx(
        rep.overall,
        1.0 - p_delay,
        1e-9,
        "overall = min(S8, S15, S16)",
    );
}

/// The same encounter sampled every 0.1 s and every 0.5 s: the closest approach is identical
/// (straight legs), and only P_delay moves, by its one-sample discretisation.
#[test]
fn scores_do_not_depend_on_the_sample_rate_beyond_one_sample() {
    let (t1, own1, tgt1, pd1) = scenario_c(0.1);
    let (t5, own5, tgt5, pd5) = scenario_c(0.5);
    let a = score(&t1, &own1, &[tgt1]);
    let b = score(&t5, &own5, &[tgt5]);
    let (pa, pb) = (&a.pairs[0], &b.pairs[0]);
    approx(pa.r_cpa_m, pb.r_cpa_m, 1e-9, "r_cpa");
    approx(pa.t_cpa_s, pb.t_cpa_s, 1e-9, "t_cpa");
    approx(pa.alpha_cpa_deg, pb.alpha_cpa_deg, 1e-9, "alpha_cpa");
    approx(pa.scores.safety, pb.scores.safety, 1e-12, "safety");
    approx(pb.scores.s16.unwrap(), 1.0 - pd5, 1e-9, "S16 at 0.5 s");
    approx(
        pa.scores.s16.unwrap() - pb.scores.s16.unwrap(),
        pd5 - pd1,
        1e-9,
        "S16 difference",
    );
}

// ---------------------------------------------------------------------------------------------
// Head-on.

/// Straight head-on pass starboard to starboard. Own: origin, course 0°, 5 m/s; target (2000, 60),
/// course 180°, 5 m/s: at t = 0, β = atan(60/2000) = 1.7° = α, HO; DCPA 60 m at t = 200 s with the
/// target due east: β_cpa = 90°, α_cpa = 270° − 180° = 90°. S14_Θ = ((1 − sin 90°)/2)²(…)² = 0, so
/// S14 = 0; P14_nst = 1 (no starboard turn).
#[test]
fn head_on_passing_starboard_to_starboard_scores_zero() {
    let t = times(0.5, 300.0);
    let own = track(&t, [0.0, 0.0], 0.0, 5.0, &[]);
    let tgt = track(&t, [2000.0, 60.0], 180.0, 5.0, &[]);
    let rep = score(&t, &own, &[tgt]);
    let p = &rep.pairs[0];
    assert_eq!(p.situation, Situation::HeadOn);
    assert_eq!(p.role, Role::GiveWay);
    approx(p.r_cpa_m, 60.0, 1e-9, "r_cpa");
    approx(p.beta_cpa_deg, 90.0, 1e-9, "beta_cpa");
    approx(p.alpha_cpa_deg, 90.0, 1e-9, "alpha_cpa");
    assert_eq!(p.penalties.p14_nst, Some(1.0));
    approx(p.scores.s14.unwrap(), 0.0, 1e-12, "S14");
    assert_eq!(
        (p.scores.s13, p.scores.s15, p.scores.s16),
        (None, None, None)
    );
}

/// Head-on, target dead ahead; the own ship turns 40° the wrong way (to port) at once and passes
/// starboard to starboard. w = 5(ê180 − ê320) points along 160°, |w| = 10 cos 20°; the angle from
/// ŵ to d₀ = 2000 ê0 is −160°: r_cpa = 2000 sin 20° = 684 m, the target at bearing 70°:
/// β_cpa = 70° + 40° = 110°, α_cpa = 250° − 180° = 70°. S14_Θ = ((1 − sin 70°)/2)⁴ = 8.27e-7, and
/// (1 − 0.4 P14_nst − 0.33 P_delay − 0.27 P_Δψ,app) = 0.6 − 0.33 P_delay with P14_nst = 1 (no
/// starboard turn), P_Δψ,app = 0 (40° ≥ 30°): S14 ≈ 5e-7, near 0 despite the apparent turn.
#[test]
fn head_on_port_turn_passing_starboard_to_starboard_is_near_zero() {
    let t = times(0.1, 300.0);
    let own = track(&t, [0.0, 0.0], 0.0, 5.0, &[(0.0, -40.0, 5.0)]);
    let tgt = track(&t, [2000.0, 0.0], 180.0, 5.0, &[]);
    let rep = score(&t, &own, &[tgt]);
    let p = &rep.pairs[0];
    assert_eq!(p.situation, Situation::HeadOn);
    approx(p.r_cpa_m, 2000.0 * sind(20.0), 1e-6, "r_cpa");
    approx(p.beta_cpa_deg, 110.0, 1e-6, "beta_cpa");
    approx(p.alpha_cpa_deg, 70.0, 1e-6, "alpha_cpa");
    assert_eq!(p.penalties.p14_nst, Some(1.0));
    assert_eq!(p.penalties.p_dpsi_app, Some(0.0));
    let theta = ((1.0 - sind(70.0)) / 2.0).powi(4);
    let p_delay = p.penalties.p_delay.unwrap();
    assert!(p_delay < 1e-3);
    let s14 = p.scores.s14.unwrap();
    approx(s14, (0.6 - 0.33 * p_delay) * theta, 1e-12, "S14");
    assert!(s14 < 1e-6);
}

/// Head-on, target exactly dead ahead on a reciprocal course (β = 0°, α = 0°: the third listed
/// defect normalised β = 0 to 360° and lost the head-on). The own ship turns 25° to starboard at
/// once. w = 5(ê180 − ê25) points along 192.5°, |w| = 10 cos 12.5°; the angle from ŵ to d₀ is
/// −192.5°: r_cpa = 2000 sin 12.5° = 432.9 m with the target at bearing −77.5°: β_cpa = −102.5°,
/// α_cpa = 102.5° − 180° = −77.5°. S14_Θ = ((1 + sin 77.5°)/2)⁴ = 0.953421 (port to port);
/// P14_nst = 0 (25° ≥ 20°); P_Δψ,app = (30 − 25)/26; S14 = (1 − 0.33 P_delay − 0.27·5/26) S14_Θ.
#[test]
fn head_on_dead_ahead_with_starboard_turn_is_compliant() {
    let t = times(0.1, 300.0);
    let own = track(&t, [0.0, 0.0], 0.0, 5.0, &[(0.0, 25.0, 5.0)]);
    let tgt = track(&t, [2000.0, 0.0], 180.0, 5.0, &[]);
    let rep = score(&t, &own, &[tgt]);
    let p = &rep.pairs[0];
    assert_eq!(p.situation, Situation::HeadOn);
    approx(p.r_cpa_m, 2000.0 * sind(12.5), 1e-6, "r_cpa");
    approx(p.beta_cpa_deg, -102.5, 1e-6, "beta_cpa");
    approx(p.alpha_cpa_deg, -77.5, 1e-6, "alpha_cpa");
    assert_eq!(p.penalties.p14_nst, Some(0.0));
    approx(
        p.penalties.p_dpsi_app.unwrap(),
        5.0 / 26.0,
        1e-9,
        "P_dpsi_app",
    );
    // One sample of closing at |w| cos 12.5° = 9.53 m/s: P_delay = 0.953/(2000 − 432.9).
    let p_delay = p.penalties.p_delay.unwrap();
    approx(
        p_delay,
        0.1 * 10.0 * cosd(12.5).powi(2) / (2000.0 - 2000.0 * sind(12.5)),
        1e-6,
        "P_delay",
    );
    let theta = ((1.0 + sind(77.5)) / 2.0).powi(4);
    approx(
        p.scores.s14.unwrap(),
        (1.0 - 0.33 * p_delay - 0.27 * 5.0 / 26.0) * theta,
        1e-6,
        "S14",
    );
    // S8 = 1 − 0.33 P_app − 0.33·0 − 0.33 P_delay with P_app = P_Δψ,app · 1.
    approx(
        p.scores.s8.unwrap(),
        1.0 - 0.33 * 5.0 / 26.0 - 0.33 * p_delay,
        1e-6,
        "S8",
    );
}

/// Second listed defect: the head-on non-starboard penalty must be 1 without a starboard turn and 0
/// with one of 20° or more, not the other way round.
#[test]
fn regression_head_on_non_starboard_penalty_is_not_inverted() {
    let t = times(0.5, 300.0);
    let tgt = track(&t, [2000.0, 0.0], 180.0, 5.0, &[]);
    let straight = track(&t, [0.0, 0.0], 0.0, 5.0, &[]);
    let turned = track(&t, [0.0, 0.0], 0.0, 5.0, &[(0.0, 20.5, 5.0)]);
    let a = score(&t, &straight, std::slice::from_ref(&tgt));
    let b = score(&t, &turned, &[tgt]);
    assert_eq!(a.pairs[0].penalties.p14_nst, Some(1.0));
    assert_eq!(b.pairs[0].penalties.p14_nst, Some(0.0));
}

// ---------------------------------------------------------------------------------------------
// Stand-on.

/// Crossing from port; the own ship is stand-on and turns 10° to port at close quarters.
///
/// Own: course 0°, 6 m/s; target course 90°, 8 m/s, so w = (−6, 8), |w| = 10 m/s. Placed so that
/// without a manoeuvre the CPA would be 90 m at t = 200 s with the target at (72, 54) from the own
/// ship; d(t) = (72, 54) + w (t − 200). At t = 0, d = (1272, −1546): β = −50.6°, α = 129.4° − 90°
/// = 39.4°, DCPA 90 < 100: CR-SO. The own ship turns to −10° after t = 135.5 s, where
/// d = (459, −462); the manoeuvre shows at t = 135.6 s at r_m = |d + 0.1 w'| with
/// w' = (0, 8) − 6 ê(−10°). The new CPA is that of d and w'.
#[test]
fn stand_on_turning_to_port_for_a_crossing_target() {
    let t = times(0.1, 300.0);
    let own = track(&t, [0.0, 0.0], 0.0, 6.0, &[(135.5, -10.0, 6.0)]);
    let tgt_at_200 = [1200.0 + 72.0, 54.0];
    let tgt = track(&t, back(tgt_at_200, 200.0, 90.0, 8.0), 90.0, 8.0, &[]);
    let rep = score(&t, &own, &[tgt]);
    let p = &rep.pairs[0];
    assert_eq!(p.situation, Situation::CrossingStandOn);
    assert_eq!(p.role, Role::StandOn);
    approx(p.t_detect_s.unwrap(), 0.0, 0.0, "t_detect");

    let d = [459.0, -462.0];
    let w = [-6.0 * cosd(-10.0), 8.0 - 6.0 * sind(-10.0)];
    let r_m = norm([d[0] + 0.1 * w[0], d[1] + 0.1 * w[1]]);
    approx(p.t_maneuver_s.unwrap(), 135.6, 1e-9, "t_maneuver");
    approx(p.r_maneuver_m.unwrap(), r_m, 1e-6, "r_maneuver");
    let ww = w[0] * w[0] + w[1] * w[1];
    let tau = -(d[0] * w[0] + d[1] * w[1]) / ww;
    let dc = [d[0] + tau * w[0], d[1] + tau * w[1]];
    let r_cpa = norm(dc);
    approx(p.r_cpa_m, r_cpa, 1e-6, "r_cpa"); // 131.50 m
    approx(p.t_cpa_s, 135.5 + tau, 1e-6, "t_cpa"); // 194.55 s
    let bearing = dc[1].atan2(dc[0]).to_degrees(); // 33.16°
    approx(p.beta_cpa_deg, bearing + 10.0, 1e-6, "beta_cpa"); // 43.16°
    approx(p.alpha_cpa_deg, bearing + 180.0 - 90.0, 1e-6, "alpha_cpa"); // 123.16°
    approx(p.dpsi_port_deg.unwrap(), 10.0, 1e-9, "port turn");

    // P17_port = 1 (a 10° ≥ 4° turn to port, crossing stand-on); P17_Δψ = (10 − 4)/26;
    // P17_ΔU = 0 (constant speed); P17_Δ = 1 − ((r_m − 1100)/900)² = 0.7502.
    let pen = &p.penalties;
    assert_eq!(pen.p17_port, Some(1.0));
    approx(pen.p17_dpsi.unwrap(), 6.0 / 26.0, 1e-9, "P17_dpsi");
    assert_eq!(pen.p17_du, Some(0.0));
    let p_delta = 1.0 - ((r_m - 1100.0) / 900.0).powi(2);
    approx(pen.p17_delta.unwrap(), p_delta, 1e-6, "P17_delta");
    assert_eq!((pen.p_delay, pen.p_app, pen.p14_nst), (None, None, None));

    // S_r = 1 − 0.2 (190 − r_cpa)/90 = 0.8700; S_Θ = 0.25·1 (|α| ≥ 90°) + 0.75 (1 − cos β_cpa);
    // S17 = 1 − 0.7 (1 − S_safety) − 0.5 P17_Δ (0.25·0 + 1.5 P17_Δψ) − 0.5·1 = 0.1770.
    let s_r = 1.0 - 0.2 * (190.0 - r_cpa) / 90.0;
    let safety = 0.65 * s_r + 0.35 * (0.25 + 0.75 * (1.0 - cosd(bearing + 10.0)));
    approx(p.scores.safety, safety, 1e-6, "safety");
    let s17 = 1.0 - 0.7 * (1.0 - safety) - 0.5 * p_delta * 1.5 * 6.0 / 26.0 - 0.5;
    approx(p.scores.s17.unwrap(), s17, 1e-6, "S17");
    approx(s17, 0.17698, 1e-4, "S17 by hand");
    assert_eq!(p.scores.s15, p.scores.s17);
    approx(p.scores.s8.unwrap(), s_r, 1e-6, "S8 = S_r for stand-on");
    assert_eq!(
        (p.scores.s13, p.scores.s14, p.scores.s16),
        (None, None, None)
    );
}

/// Fifth listed defect: a faster vessel coming up from astern is overtaking, not head-on. Own:
/// course 0°, 5 m/s; target 500 m astern and 40 m to starboard, same course, 8 m/s: β = 175.4°,
/// α = −4.6°, U_OS < U_TS: OT-SO. The own ship holds on: no manoeuvre, so P17_* = 0 and
/// S17 = 1 − 0.7 (1 − S_safety). The target passes 40 m abeam to starboard (β_cpa = 90°,
/// α_cpa = −90°): S_r(40) = 0.5 − 0.5·10/20 = 0.25, S_Θ = 1, S_safety = 0.65·0.25 + 0.35 = 0.5125,
/// S17 = S13 = 1 − 0.7·0.4875 = 0.65875.
#[test]
fn regression_faster_vessel_from_astern_is_overtaking() {
    let t = times(0.1, 300.0);
    let own = track(&t, [0.0, 0.0], 0.0, 5.0, &[]);
    let tgt = track(&t, [-500.0, 40.0], 0.0, 8.0, &[]);
    let rep = score(&t, &own, &[tgt]);
    let p = &rep.pairs[0];
    assert_eq!(p.situation, Situation::OvertakenStandOn);
    assert_eq!(p.role, Role::StandOn);
    assert_eq!(p.r_maneuver_m, None);
    assert_eq!(p.penalties.p17_port, Some(0.0));
    assert_eq!(p.penalties.p17_delta, Some(0.0));
    approx(p.r_cpa_m, 40.0, 1e-9, "r_cpa");
    approx(p.t_cpa_s, 500.0 / 3.0, 1e-9, "t_cpa");
    approx(p.beta_cpa_deg, 90.0, 1e-6, "beta_cpa");
    approx(p.alpha_cpa_deg, -90.0, 1e-6, "alpha_cpa");
    approx(p.scores.safety, 0.5125, 1e-9, "safety");
    approx(p.scores.s17.unwrap(), 0.65875, 1e-9, "S17");
    assert_eq!(p.scores.s13, p.scores.s17);
    approx(p.scores.s8.unwrap(), 0.25, 1e-9, "S8 = S_r");

    // The mirror image: the own ship is the faster one coming up from astern: OT-GW.
    let own = track(&t, [0.0, 0.0], 0.0, 8.0, &[]);
    let tgt = track(&t, [500.0, 40.0], 0.0, 5.0, &[]);
    let rep = score(&t, &own, &[tgt]);
    assert_eq!(rep.pairs[0].situation, Situation::OvertakingGiveWay);
    assert!(rep.pairs[0].scores.s13.is_some() && rep.pairs[0].scores.s16.is_some());
}

/// First listed defect: the speed penalty must stay in [0, 1]. The own ship overtakes (8 m/s,
/// target 1000 m ahead, 50 m to starboard, 3 m/s, course 0°: β = 2.9°, α₃₆₀ = 182.9°, OT-GW) and
/// slows to 1.6 m/s at once: ΔU = (8 − 1.6)/8 = 0.8 > 0.5, so P_ΔU,app = 0 (the defective form
/// 0.5 (0.5 − 0.8)/0.5 gives −0.3), P_app = 0. The range opens from the detection sample on, so
/// r_cpa = r_detect = √(1000² + 50²) and P_delay = 0 (the manoeuvre came before any closing).
#[test]
fn regression_speed_penalty_is_never_negative() {
    let t = times(0.1, 100.0);
    let own = track(&t, [0.0, 0.0], 0.0, 8.0, &[(0.0, 0.0, 1.6)]);
    let tgt = track(&t, [1000.0, 50.0], 0.0, 3.0, &[]);
    let rep = score(&t, &own, &[tgt]);
    let p = &rep.pairs[0];
    assert_eq!(p.situation, Situation::OvertakingGiveWay);
    approx(p.du_rel.unwrap(), 0.8, 1e-12, "du_rel");
    assert_eq!(p.penalties.p_du_app, Some(0.0));
    assert_eq!(p.penalties.p_dpsi_app, Some(1.0));
    assert_eq!(p.penalties.p_app, Some(0.0));
    assert_eq!(p.penalties.p_delay, Some(0.0));
    approx(p.r_cpa_m, 1000.0f64.hypot(50.0), 1e-9, "r_cpa");
    // Pose at the detection sample: β = atan(50/1000), α = β − 180°: S_Θ = 0.25 + 0.75 (1 − cos β).
    let beta = (50.0f64 / 1000.0).atan().to_degrees();
    let safety = 0.65 + 0.35 * (0.25 + 0.75 * (1.0 - cosd(beta)));
    approx(p.scores.s16.unwrap(), safety, 1e-9, "S16 = S_safety");
    assert_eq!(p.scores.s13, p.scores.s16); // |α_cpa| = 177° ≥ 45°: no deduction
    approx(p.scores.s8.unwrap(), 1.0, 1e-12, "S8");
}

// ---------------------------------------------------------------------------------------------
// Collision, aggregation, choices where the reference is silent.

/// A physical collision sets every score of the episode to 0 (reference §2).
#[test]
fn collision_sets_every_score_to_zero() {
    let t = times(0.5, 450.0);
    let (own, tgt) = scenario_a(&t);
    let far = track(&t, [0.0, 3000.0], 180.0, 5.0, &[]);
    let rep = score_tracks(&t, &own, &[tgt, far], Some(0), &ScoringConfig::default()).unwrap();
    assert!(rep.collision);
    assert_eq!(rep.collision_target, Some(0));
    assert_eq!(rep.overall, 0.0);
    for p in &rep.pairs {
        assert_eq!(p.scores.safety, 0.0);
        for (name, s) in p.scores.rules() {
            assert!(s.is_none() || s == Some(0.0), "{name} = {s:?}");
        }
    }
    let s8 = rep.rules.s8.unwrap();
    assert_eq!((s8.min, s8.mean, s8.n), (0.0, 0.0, 1));
    // The penalties are still those of scenario A.
    assert_eq!(rep.pairs[0].penalties.p_delay, Some(1.0));
}

/// The thesis head-on preset with plain path following: the target is dead ahead (β = α = 0°, HO)
/// and neither ship gives way, so the hulls touch; `score_episode` scores it as a collision.
#[test]
fn simulated_head_on_collision_via_score_episode() {
    let sc = presets::thesis("head_on").unwrap();
    let ep = simulate(&sc, &mut PathFollowing, &CoreFactory).unwrap();
    assert!(ep.collision.is_some());
    let cfg = ScoringConfig::default();
    let rep = score_episode(&ep, &cfg).unwrap();
    let p = &rep.pairs[0];
    assert_eq!(p.situation, Situation::HeadOn);
    approx(p.t_detect_s.unwrap(), 0.0, 0.0, "t_detect");
    assert!(rep.collision && rep.overall == 0.0);
    assert_eq!(p.scores.s14, Some(0.0));
    assert_eq!(p.penalties.p14_nst, Some(1.0));
    // The same as scoring the arrays, and deterministic.
    let again = score_tracks(&ep.t, &ep.own, &ep.targets, Some(0), &cfg).unwrap();
    assert_eq!(rep.to_json(), again.to_json());
}

/// Two pairs on the same own track (straight north at 5 m/s): scenario A (CR-GW, S8 = 0.2146) and
/// the straight starboard-to-starboard head-on at 60 m (S8 = 1 − 0.33 − 0.33 (1 − S_r(60)) − 0.33
/// with S_r(60) = 0.8 − 0.3·40/50 = 0.56: S8 = 0.1948). Per rule: min and mean over the pairs where
/// it applies; overall = min over every applicable rule score = 0 (S16 of A, S14 of the head-on).
#[test]
fn aggregates_over_pairs() {
    let t = times(0.5, 450.0);
    let (own, a) = scenario_a(&t);
    let ho = track(&t, [2000.0, 60.0], 180.0, 5.0, &[]);
    let rep = score(&t, &own, &[a, ho]);
    let s8 = rep.rules.s8.unwrap();
    approx(s8.min, 0.1948, 1e-9, "S8 min");
    approx(s8.mean, (0.2146 + 0.1948) / 2.0, 1e-9, "S8 mean");
    assert_eq!(s8.n, 2);
    assert_eq!(rep.rules.s14.unwrap().n, 1);
    assert_eq!(rep.rules.s15.unwrap().n, 1);
    assert_eq!(rep.rules.s16.unwrap().n, 1);
    assert!(rep.rules.s13.is_none() && rep.rules.s17.is_none());
    approx(rep.min_range_m.unwrap(), 60.0, 1e-9, "min range");
    assert_eq!(rep.overall, 0.0);
}

/// Choice: a target that never poses a risk (DCPA 500 m) is `none`, undetected, with its safety for
/// information only; with no rule applying anywhere, `overall` = 1.
#[test]
fn undetected_target_has_no_rule_scores_and_overall_is_one() {
    let t = times(0.5, 400.0);
    let own = track(&t, [0.0, 0.0], 0.0, 5.0, &[]);
    let tgt = track(&t, [2000.0, 500.0], 180.0, 5.0, &[]);
    let rep = score(&t, &own, &[tgt]);
    let p = &rep.pairs[0];
    assert_eq!((p.situation, p.role), (Situation::None, Role::None));
    assert_eq!(
        (p.t_detect_s, p.r_maneuver_m, p.dpsi_deg),
        (None, None, None)
    );
    assert!(p.scores.rules().iter().all(|(_, s)| s.is_none()));
    assert_eq!(p.penalties, Default::default());
    // Abeam at 500 m: S_safety = 1.
    approx(p.r_cpa_m, 500.0, 1e-9, "r_cpa");
    approx(p.scores.safety, 1.0, 1e-9, "safety");
    assert_eq!(rep.overall, 1.0);
    assert_eq!(rep.rules, Default::default());
    let v: Value = serde_json::from_str(&rep.to_json()).unwrap();
    assert_eq!(v["rules"], serde_json::json!({}));
    assert!(v["pairs"][0].get("t_detect_s").is_none());
    assert_eq!(v["pairs"][0]["situation"], "none");
}

/// Choice: a detected pair whose geometry matches no entry criterion is `none`: detected, but no
/// rule score. Target at bearing 40° on course 225°, so it sees the own ship at α = 220° − 225° =
/// −5° (not < −10°: not CR-GW; β > 0: not CR-SO; |β| ≥ 13°: not HO), 10 m/s; own course 0° at
/// 10 sin 5°/sin 140° = 1.356 m/s, which makes w point along 220°: a collision course.
#[test]
fn detected_pair_without_a_situation_has_no_rule_scores() {
    let t = times(0.5, 300.0);
    let u_o = 10.0 * sind(5.0) / sind(140.0);
    let own = track(&t, [0.0, 0.0], 0.0, u_o, &[]);
    let tgt = track(
        &t,
        [1000.0 * cosd(40.0), 1000.0 * sind(40.0)],
        225.0,
        10.0,
        &[],
    );
    let rep = score(&t, &own, &[tgt]);
    let p = &rep.pairs[0];
    assert_eq!(p.t_detect_s, Some(0.0));
    assert_eq!((p.situation, p.role), (Situation::None, Role::None));
    assert!(p.scores.rules().iter().all(|(_, s)| s.is_none()));
    assert_eq!(rep.overall, 1.0);
}

/// Rule 8(b) wiggle count on an own course χ(t) = A sin(2πt/60 s), sampled every 0.5 s for 180 s
/// (no targets). A = 5°: extremes at t = 15, 45, …, 165 s with swings 5°, 10°, 10°, 10°, 10°, 10°,
/// each reversed by more than 2° before the end: 6 wiggles. A = 20°: swings 20° then 40°: 1.
/// A = 0.8°: never 2° from the start: 0.
#[test]
fn wiggle_count_of_a_zigzag_course() {
    let t = times(0.5, 180.0);
    let zigzag = |amp: f64| -> Vec<[f64; 6]> {
        let mut p = [0.0, 0.0];
        t.iter()
            .enumerate()
            .map(|(k, &tk)| {
                let c = amp * (2.0 * std::f64::consts::PI * tk / 60.0).sin();
                if k > 0 {
                    p = [p[0] + 2.5 * cosd(c), p[1] + 2.5 * sind(c)];
                }
                [p[0], p[1], c.to_radians(), 5.0, 0.0, 0.0]
            })
            .collect()
    };
    let w = |amp: f64| score(&t, &zigzag(amp), &[]).wiggles;
    assert_eq!(w(5.0), 6);
    assert_eq!(w(20.0), 1);
    assert_eq!(w(0.8), 0);
    let rep = score(&t, &zigzag(5.0), &[]);
    assert_eq!((rep.min_range_m, rep.overall), (None, 1.0));
    assert!(rep.pairs.is_empty());
}

// ---------------------------------------------------------------------------------------------
// Report shape, determinism, validation.

#[test]
fn report_json_shape_and_round_trip() {
    let t = times(0.1, 300.0);
    let own = track(&t, [0.0, 0.0], 0.0, 5.0, &[(0.0, 35.0, 5.0)]);
    let tgt = track(
        &t,
        [2000.0 * cosd(45.0), 2000.0 * sind(45.0)],
        270.0,
        5.0,
        &[],
    );
    let rep = score(&t, &own, &[tgt]);
    let json = rep.to_json();
    let v: Value = serde_json::from_str(&json).unwrap();
    for k in [
        "collision",
        "min_range_m",
        "overall",
        "wiggles",
        "rules",
        "pairs",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert!(v.get("collision_target").is_none());
    assert!(v["rules"]["S8"]["min"].is_f64() && v["rules"]["S8"]["mean"].is_f64());
    assert!(v["rules"].get("S14").is_none());
    let p = &v["pairs"][0];
    assert_eq!(p["target"], 0);
    assert_eq!(p["situation"], "CR-GW");
    assert_eq!(p["role"], "give-way");
    for k in [
        "t_detect_s",
        "r_detect_m",
        "r_maneuver_m",
        "r_cpa_m",
        "t_cpa_s",
        "alpha_cpa_deg",
        "beta_cpa_deg",
    ] {
        assert!(p[k].is_f64(), "missing {k}");
    }
    for k in ["P_delay", "P_app", "P_dpsi_app", "P_du_app"] {
        assert!(p["penalties"][k].is_f64(), "missing {k}");
    }
    for k in ["P14_nst", "P17_dpsi", "P17_du", "P17_delta", "P17_port"] {
        assert!(p["penalties"].get(k).is_none(), "{k} should be absent");
    }
    for k in ["safety", "S8", "S15", "S16"] {
        assert!(p["scores"][k].is_f64(), "missing {k}");
    }
    for k in ["S13", "S14", "S17"] {
        assert!(p["scores"].get(k).is_none(), "{k} should be absent");
    }
    assert!(!json.contains("null"));
    // Round trip. serde_json's default float parser may differ from the shortest representation it
    // writes in the last bit, so compare numbers to 1e-15 relative.
    let back: ColregsReport = serde_json::from_str(&json).unwrap();
    same_json(
        &serde_json::from_str(&back.to_json()).unwrap(),
        &v,
        "report",
    );
    // Deterministic: bit-identical on a second run.
    assert_eq!(
        score(
            &t,
            &own,
            &[track(
                &t,
                [2000.0 * cosd(45.0), 2000.0 * sind(45.0)],
                270.0,
                5.0,
                &[]
            )]
        )
        .to_json(),
        json
    );
}

fn same_json(a: &Value, b: &Value, path: &str) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= 1e-15 * x.abs().max(1.0),
                "{path}: {x} vs {y}"
            );
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(x.len(), y.len(), "{path}: keys differ");
            for (k, xv) in x {
                same_json(xv, &y[k], &format!("{path}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}: lengths differ");
            for (i, (xv, yv)) in x.iter().zip(y).enumerate() {
                same_json(xv, yv, &format!("{path}[{i}]"));
            }
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

/// A one-sample record is valid: the closest approach is that sample, nothing moves, nothing
/// reverses. Own at the origin (course 0°, 5 m/s), target 500 m dead ahead on course 180° at 5 m/s:
/// detected at t = 0 (DCPA 0, closing), HO; no manoeuvre, so P_delay = 1 and P14_nst = 1.
#[test]
fn a_single_sample_is_scored() {
    let t = [0.0];
    let own = [[0.0, 0.0, 0.0, 5.0, 0.0, 0.0]];
    let tgt = vec![[500.0, 0.0, std::f64::consts::PI, 5.0, 0.0, 0.0]];
    let rep = score(&t, &own, &[tgt]);
    let p = &rep.pairs[0];
    assert_eq!(p.situation, Situation::HeadOn);
    approx(p.r_cpa_m, 500.0, 0.0, "r_cpa");
    assert_eq!(p.penalties.p_delay, Some(1.0));
    assert_eq!(p.penalties.p14_nst, Some(1.0));
    assert_eq!(p.t_clear_s, None);
    assert_eq!(rep.wiggles, 0);
}

fn field_of(e: EnvError) -> String {
    match e {
        EnvError::InvalidValue { field, .. } => field,
        other => panic!("expected InvalidValue, got {other:?}"),
    }
}

#[test]
fn bad_input_names_the_field() {
    let cfg = ScoringConfig::default();
    let t = times(0.5, 10.0);
    let own = track(&t, [0.0, 0.0], 0.0, 5.0, &[]);
    let tgt = track(&t, [500.0, 0.0], 180.0, 5.0, &[]);
    let err = |t: &[f64], own: &[[f64; 6]], tg: &[Vec<[f64; 6]>], c: Option<usize>| {
        field_of(score_tracks(t, own, tg, c, &cfg).unwrap_err())
    };
    assert_eq!(err(&[], &[], &[], None), "t");
    assert_eq!(err(&t, &own[..5], &[], None), "own");
    assert_eq!(err(&t, &own, &[tgt[..3].to_vec()], None), "targets[0]");
    let mut bad_t = t.clone();
    bad_t[4] = bad_t[3];
    assert_eq!(err(&bad_t, &own, &[], None), "t[4]");
    bad_t[4] = f64::NAN;
    assert_eq!(err(&bad_t, &own, &[], None), "t[4]");
    let mut bad = tgt.clone();
    bad[7][2] = f64::INFINITY;
    assert_eq!(
        err(&t, &own, &[tgt.clone(), bad], None),
        "targets[1][7].psi"
    );
    let mut bad_own = own.clone();
    bad_own[2][4] = f64::NAN;
    assert_eq!(err(&t, &bad_own, &[], None), "own[2].v");
    assert_eq!(
        err(&t, &own, std::slice::from_ref(&tgt), Some(1)),
        "collision"
    );
    assert_eq!(err(&t, &own, &[], Some(0)), "collision");
}

#[test]
fn config_validation_and_json() {
    let mut c = ScoringConfig::default();
    assert!(c.validate().is_ok());
    c.ranges.r_nm_m = 100.0; // R_nm must be < R_min
    assert_eq!(field_of(c.validate().unwrap_err()), "ranges.r_min_m");
    let mut c = ScoringConfig::default();
    c.ranges.l_min_m = 1200.0; // L_min must be < L_max
    assert_eq!(field_of(c.validate().unwrap_err()), "ranges.l_max_m");
    let mut c = ScoringConfig::default();
    c.ranges.r_col_m = f64::NAN;
    assert_eq!(field_of(c.validate().unwrap_err()), "ranges.r_col_m");
    let mut c = ScoringConfig::default();
    c.rule8.wiggle_max_deg = 1.0;
    assert_eq!(field_of(c.validate().unwrap_err()), "rule8.wiggle_max_deg");
    // An invalid config is refused by the scorer too.
    let t = times(0.5, 10.0);
    let own = track(&t, [0.0, 0.0], 0.0, 5.0, &[]);
    assert!(score_tracks(&t, &own, &[], None, &c).is_err());
    // JSON: partial documents take defaults, unknown keys and out-of-range values are refused.
    let c = ScoringConfig::from_json(r#"{"ranges": {"r_pref_m": 250}}"#).unwrap();
    assert_eq!(c.ranges.r_pref_m, 250.0);
    assert_eq!(c.ranges.r_min_m, 100.0);
    assert!(matches!(
        ScoringConfig::from_json(r#"{"ranges": {"r_prf_m": 250}}"#),
        Err(EnvError::Parse { .. })
    ));
    assert!(ScoringConfig::from_json(r#"{"ranges": {"r_pref_m": 90}}"#).is_err());
    let round: ScoringConfig =
        serde_json::from_str(&serde_json::to_string(&ScoringConfig::default()).unwrap()).unwrap();
    assert_eq!(round, ScoringConfig::default());
}

/// Reference §2: "R_col 30 m — scored as a collision". Two ships on reciprocal parallel courses 20 m
/// apart never touch (hull beam 3 m) but pass inside R_col: every score of the pair is 0, although
/// the formulas alone would leave S_safety = 0.35 S_Θ > 0 from the pose part.
#[test]
fn a_pass_inside_r_col_scores_as_a_collision() {
    let dt = 1.0;
    let n = 400;
    let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    // Own ship north at 5 m/s from (-1000, 0); target south at 5 m/s from (1000, 20).
    let own: Vec<[f64; 6]> = t
        .iter()
        .map(|&s| [-1000.0 + 5.0 * s, 0.0, 0.0, 5.0, 0.0, 0.0])
        .collect();
    let tgt: Vec<[f64; 6]> = t
        .iter()
        .map(|&s| [1000.0 - 5.0 * s, 20.0, std::f64::consts::PI, 5.0, 0.0, 0.0])
        .collect();
    let rep =
        colregs_env::scoring::score_tracks(&t, &own, &[tgt], None, &Default::default()).unwrap();
    let p = &rep.pairs[0];
    assert!((p.r_cpa_m - 20.0).abs() < 1e-9);
    assert!(!rep.collision);
    assert_eq!(p.scores.safety, 0.0);
    assert_eq!(rep.overall, 0.0);
}
