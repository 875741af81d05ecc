//! What the scoring reads off the logged tracks: detection, the realised closest approach, the
//! own ship's course and speed changes, past-and-clear, and the wiggle count. Every function is one
//! linear pass over the samples.

use crate::cpa::cpa;
use crate::encounter::{classify_two_angle, PairGeometry, Situation};
use crate::frame::{unit, wrap_pi, Vec2};
use crate::vessel::VesselState;

use super::config::ScoringConfig;

/// Speeds below this `[m/s]` count as "at rest": no relative speed reduction `ΔU`, and the heading
/// stands in for the direction of motion.
const EPS_SPEED: f64 = 1e-9;

#[inline]
fn pos(s: &[f64; 6]) -> Vec2 {
    Vec2::new(s[0], s[1])
}

/// Own-ship signals, computed once per episode.
pub(crate) struct OwnSignals {
    /// Course over ground, unwrapped (each step adds the wrapped difference to the previous
    /// sample, so a turn through ±180° stays continuous) `[rad]`.
    pub course: Vec<f64>,
    /// Speed over ground `[m/s]`.
    pub speed: Vec<f64>,
    /// NED velocity over ground `[m/s]`.
    pub velocity: Vec<Vec2>,
}

impl OwnSignals {
    pub fn new(own: &[[f64; 6]]) -> OwnSignals {
        let mut course = Vec::with_capacity(own.len());
        let mut speed = Vec::with_capacity(own.len());
        let mut velocity = Vec::with_capacity(own.len());
        let mut prev: Option<(f64, f64)> = None; // (wrapped, unwrapped)
        for s in own {
            let st = VesselState::from_array(*s);
            let c = st.course();
            let unwrapped = match prev {
                None => c,
                Some((pw, pu)) => pu + wrap_pi(c - pw),
            };
            prev = Some((c, unwrapped));
            course.push(unwrapped);
            speed.push(st.speed());
            velocity.push(st.velocity());
        }
        OwnSignals {
            course,
            speed,
            velocity,
        }
    }
}

/// The realised closest approach: range `r` `[m]` at fraction `s ∈ [0, 1)` of the segment from
/// sample `k` to `k + 1`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Closest {
    pub r: f64,
    pub k: usize,
    pub s: f64,
}

/// The minimum range over samples `from..n` of the piecewise-linear tracks: between two samples each
/// ship is taken to move in a straight line, so the minimum inside a segment is the CPA of that
/// segment's relative displacement. Exact for straight-line motion, and independent of the sample
/// rate up to the chord error of curved tracks. Ties go to the earliest time.
/// Fills `out` with the NED velocities over ground of `track` (a buffer reused across targets).
pub(crate) fn velocities(track: &[[f64; 6]], out: &mut Vec<Vec2>) {
    out.clear();
    out.extend(track.iter().map(|s| VesselState::from_array(*s).velocity()));
}

/// Unit direction of motion: the velocity's, or the heading's for a ship at rest.
#[inline]
fn direction(state: &[f64; 6], velocity: Vec2) -> Vec2 {
    let n = velocity.norm();
    if n < EPS_SPEED {
        unit(state[2])
    } else {
        velocity / n
    }
}

pub(crate) fn closest(own: &[[f64; 6]], tgt: &[[f64; 6]], from: usize) -> Closest {
    let rel = |k: usize| pos(&tgt[k]) - pos(&own[k]);
    let mut d0 = rel(from);
    let mut best = Closest {
        r: d0.norm(),
        k: from,
        s: 0.0,
    };
    for k in from..own.len().saturating_sub(1) {
        let d1 = rel(k + 1);
        let e = d1 - d0;
        let ee = e.norm_squared();
        if ee > 0.0 {
            let s = -d0.dot(&e) / ee;
            if s > 0.0 && s < 1.0 {
                let r = (d0 + e * s).norm();
                if r < best.r {
                    best = Closest { r, k, s };
                }
            }
        }
        let r1 = d1.norm();
        if r1 < best.r {
            best = Closest {
                r: r1,
                k: k + 1,
                s: 0.0,
            };
        }
        d0 = d1;
    }
    best
}

/// The state at fraction `s` of the way from `a` to `b`: positions and body velocities linear,
/// heading along the shorter arc.
fn lerp_state(a: &[f64; 6], b: &[f64; 6], s: f64) -> VesselState {
    if s == 0.0 {
        return VesselState::from_array(*a);
    }
    let l = |i: usize| a[i] + s * (b[i] - a[i]);
    VesselState {
        x: l(0),
        y: l(1),
        psi: a[2] + s * wrap_pi(b[2] - a[2]),
        u: l(3),
        v: l(4),
        r: l(5),
    }
}

/// Geometry at the realised closest approach.
pub(crate) struct CpaGeometry {
    pub t: f64,
    pub alpha_deg: f64,
    pub beta_deg: f64,
}

pub(crate) fn cpa_geometry(
    t: &[f64],
    own: &[[f64; 6]],
    tgt: &[[f64; 6]],
    c: &Closest,
) -> CpaGeometry {
    let (o, g, tc) = if c.s == 0.0 {
        (
            VesselState::from_array(own[c.k]),
            VesselState::from_array(tgt[c.k]),
            t[c.k],
        )
    } else {
        (
            lerp_state(&own[c.k], &own[c.k + 1], c.s),
            lerp_state(&tgt[c.k], &tgt[c.k + 1], c.s),
            t[c.k] + c.s * (t[c.k + 1] - t[c.k]),
        )
    };
    let geo = geometry(&o, &g);
    CpaGeometry {
        t: tc,
        alpha_deg: geo.alpha_deg,
        beta_deg: geo.beta_deg,
    }
}

fn geometry(o: &VesselState, g: &VesselState) -> PairGeometry {
    PairGeometry::new(
        o.position(),
        o.psi,
        o.speed(),
        g.position(),
        g.psi,
        g.speed(),
    )
}

/// The first sample at which the target is within `r_detect` and the predicted DCPA (both ships
/// holding their current velocity over ground, `cpa::cpa`) is below `R_min` with the CPA still
/// ahead (`t_CPA > 0`). An opening pair has its closest approach behind it and poses no risk.
pub(crate) fn detect(
    own: &[[f64; 6]],
    own_vel: &[Vec2],
    tgt: &[[f64; 6]],
    tgt_vel: &[Vec2],
    cfg: &ScoringConfig,
) -> Option<usize> {
    let r = &cfg.ranges;
    (0..own.len()).find(|&k| {
        let (po, pg) = (pos(&own[k]), pos(&tgt[k]));
        if (pg - po).norm() > r.r_detect_m {
            return false;
        }
        let c = cpa(po, own_vel[k], pg, tgt_vel[k]);
        c.t_cpa > 0.0 && c.d_cpa < r.r_min_m
    })
}

/// The situation at sample `k` by the reference's two-angle entry criteria.
pub(crate) fn situation_at(own: &[[f64; 6]], tgt: &[[f64; 6]], k: usize) -> Situation {
    let o = VesselState::from_array(own[k]);
    let g = VesselState::from_array(tgt[k]);
    classify_two_angle(&geometry(&o, &g))
}

/// Range between the ships at sample `k` `[m]`.
pub(crate) fn range_at(own: &[[f64; 6]], tgt: &[[f64; 6]], k: usize) -> f64 {
    (pos(&tgt[k]) - pos(&own[k])).norm()
}

/// Own-ship course and speed changes over the samples `kd..=kc` (`[t_detect, t_cpa]`), relative to
/// sample `kd`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Changes {
    /// First sample with `|χ − χ₀| ≥` the manoeuvre course threshold or `|U − U₀| ≥` the speed one.
    pub k_maneuver: Option<usize>,
    /// `|Δψ|` `[deg]`.
    pub dpsi_deg: f64,
    /// `Δψ⁺` `[deg]`, ≥ 0.
    pub starboard_deg: f64,
    /// Largest change to port `[deg]`, ≥ 0.
    pub port_deg: f64,
    /// `U₀` `[m/s]`.
    pub u0: f64,
    /// `ΔU` `[-]`.
    pub du_rel: f64,
    /// `ΔU_abs` `[m/s]`.
    pub du_abs: f64,
}

pub(crate) fn changes(sig: &OwnSignals, kd: usize, kc: usize, cfg: &ScoringConfig) -> Changes {
    let e = &cfg.encounter;
    let (chi0, u0) = (sig.course[kd], sig.speed[kd]);
    let mut c = Changes {
        k_maneuver: None,
        dpsi_deg: 0.0,
        starboard_deg: 0.0,
        port_deg: 0.0,
        u0,
        du_rel: 0.0,
        du_abs: 0.0,
    };
    let mut u_min = u0;
    for k in kd..=kc {
        let dchi = (sig.course[k] - chi0).to_degrees();
        let du = sig.speed[k] - u0;
        if c.k_maneuver.is_none()
            && (dchi.abs() >= e.maneuver_course_deg || du.abs() >= e.maneuver_speed_mps)
        {
            c.k_maneuver = Some(k);
        }
        c.dpsi_deg = c.dpsi_deg.max(dchi.abs());
        c.starboard_deg = c.starboard_deg.max(dchi);
        c.port_deg = c.port_deg.max(-dchi);
        c.du_abs = c.du_abs.max(du.abs());
        u_min = u_min.min(sig.speed[k]);
    }
    if u0 > EPS_SPEED {
        c.du_rel = ((u0 - u_min) / u0).clamp(0.0, 1.0);
    }
    c
}

/// The first sample after `kd` at which the pair is past and clear: both velocity vectors (courses
/// over ground; the heading for a ship at rest) point away from the other ship by more than
/// `clear_angle_deg`, or the range is opening (larger than at the previous sample) beyond
/// `r_detect`. "More than θ away from `d`" is tested as `ê·d < cos θ |d|`, which needs no angle.
pub(crate) fn past_and_clear(
    own: &[[f64; 6]],
    own_vel: &[Vec2],
    tgt: &[[f64; 6]],
    tgt_vel: &[Vec2],
    kd: usize,
    cfg: &ScoringConfig,
) -> Option<usize> {
    let cos_limit = cfg.encounter.clear_angle_deg.to_radians().cos();
    let mut r_prev = range_at(own, tgt, kd);
    (kd + 1..own.len()).find(|&k| {
        let d = pos(&tgt[k]) - pos(&own[k]);
        let r = d.norm();
        let opening_beyond = r > r_prev && r > cfg.ranges.r_detect_m;
        r_prev = r;
        let own_away = direction(&own[k], own_vel[k]).dot(&d) < cos_limit * r;
        let tgt_away = direction(&tgt[k], tgt_vel[k]).dot(&(-d)) < cos_limit * r;
        (own_away && tgt_away) || opening_beyond
    })
}

/// The Rule 8(b) wiggle count of a heading signal `[deg]` (continuous, i.e. unwrapped).
///
/// A *reversal* is a turning point of the signal confirmed by hysteresis `h = min_deg`: the detector
/// follows the signal from its first sample; a direction is established once the signal has moved
/// `h` from the last turning point (initially the first sample); while moving in that direction it
/// tracks the running extreme, and once the signal has come back from that extreme by at least `h`
/// the extreme is a reversal and the direction flips. The *swing* of a reversal is the distance from
/// the previous turning point to the extreme. A reversal counts as a wiggle when
/// `min_deg < swing < max_deg`. Ripples smaller than `h` never confirm a turning point, a single turn
/// with a small overshoot correction counts only if the turn itself was small, and the extreme
/// reached at the end of the record is not a reversal (nothing reverses it).
pub(crate) fn count_wiggles(
    signal_deg: impl IntoIterator<Item = f64>,
    min_deg: f64,
    max_deg: f64,
) -> u32 {
    let h = min_deg;
    let mut it = signal_deg.into_iter();
    let Some(first) = it.next() else {
        return 0;
    };
    let (mut pivot, mut extreme, mut dir) = (first, first, 0i8);
    let mut count = 0u32;
    for x in it {
        match dir {
            0 => {
                if x - pivot >= h {
                    dir = 1;
                    extreme = x;
                } else if pivot - x >= h {
                    dir = -1;
                    extreme = x;
                }
            }
            _ => {
                let d = f64::from(dir);
                if d * (x - extreme) > 0.0 {
                    extreme = x;
                } else if d * (extreme - x) >= h {
                    let swing = (extreme - pivot).abs();
                    if swing > min_deg && swing < max_deg {
                        count += 1;
                    }
                    pivot = extreme;
                    extreme = x;
                    dir = -dir;
                }
            }
        }
    }
    count
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wiggles_of_simple_signals() {
        // 0 → 5 → −5 → 5 → 0: reversals at 5 (swing 5), −5 (10), 5 (10); the end is not one.
        let zig = [0.0, 2.5, 5.0, 2.0, -1.0, -5.0, -2.0, 1.0, 5.0, 3.0, 0.0];
        assert_eq!(count_wiggles(zig, 2.0, 30.0), 3);
        // Ripples of ±0.9° never move 2° from a turning point.
        let ripple = (0..200).map(|k| if k % 2 == 0 { 0.9 } else { -0.9 });
        assert_eq!(count_wiggles(ripple, 2.0, 30.0), 0);
        // A 35° turn with a 3° overshoot correction: one reversal, swing 35 ≥ 30, no wiggle.
        assert_eq!(
            count_wiggles([0.0, 10.0, 20.0, 35.0, 33.0, 32.0, 32.0], 2.0, 30.0),
            0
        );
        // Swing exactly 2° is not "larger than 2°"; a return of exactly 2° confirms the reversal.
        assert_eq!(count_wiggles([0.0, 2.0, 0.0, 2.5, 0.0], 2.0, 30.0), 1);
        assert_eq!(count_wiggles(std::iter::empty(), 2.0, 30.0), 0);
    }

    #[test]
    fn closest_finds_the_minimum_inside_a_segment() {
        // Own still at the origin, target moving east along x = 30 from y = −5 to y = 5 in one
        // segment: the minimum is 30 m at the segment's midpoint.
        let own = [[0.0; 6], [0.0; 6]];
        let tgt = [
            [30.0, -5.0, 0.0, 0.0, 0.0, 0.0],
            [30.0, 5.0, 0.0, 0.0, 0.0, 0.0],
        ];
        let c = closest(&own, &tgt, 0);
        assert!((c.r - 30.0).abs() < 1e-12 && c.k == 0 && (c.s - 0.5).abs() < 1e-12);
    }
}
