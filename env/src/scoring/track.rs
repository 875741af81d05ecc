//! What the scoring measures on the logged tracks beyond the encounter tracker
//! ([`super::tracker`]): the realised closest approach and its geometry, and the own ship's course
//! and speed changes over the encounter window. Every function is one linear pass over the samples.

use crate::encounter::PairGeometry;
use crate::frame::{wrap_pi, Vec2};
use crate::vessel::VesselState;

use super::tracker::{unwrap_course, EPS_SPEED};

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
}

impl OwnSignals {
    pub fn new(own: &[[f64; 6]]) -> OwnSignals {
        let mut course = Vec::with_capacity(own.len());
        let mut speed = Vec::with_capacity(own.len());
        let mut prev: Option<(f64, f64)> = None; // (wrapped, unwrapped)
        for s in own {
            let st = VesselState::from_array(*s);
            let c = st.course();
            let unwrapped = unwrap_course(prev, c);
            prev = Some((c, unwrapped));
            course.push(unwrapped);
            speed.push(st.speed());
        }
        OwnSignals { course, speed }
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

/// Own-ship course and speed changes over the samples `kd..=kc` (`[t_detect, t_cpa]`), relative to
/// sample `kd`; `k_maneuver` is the tracker's manoeuvre onset when it lies in that window.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Changes {
    /// The manoeuvre onset ([`super::tracker::PairTrack::maneuver`]) if it lies in `kd..=kc`.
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

pub(crate) fn changes(sig: &OwnSignals, kd: usize, kc: usize, onset: Option<usize>) -> Changes {
    let (chi0, u0) = (sig.course[kd], sig.speed[kd]);
    let mut c = Changes {
        k_maneuver: onset.filter(|&k| k <= kc),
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

#[cfg(test)]
mod tests {
    use super::*;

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
