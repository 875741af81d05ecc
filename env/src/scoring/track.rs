//! What the scoring measures of an encounter beyond its start and end, followed online by the
//! encounter tracker ([`super::tracker`]), sample by sample: the realised closest approach and its
//! geometry, and the own ship's course and speed changes over the encounter window.

use crate::encounter::PairGeometry;
use crate::frame::{wrap_pi, Vec2};
use crate::vessel::VesselState;

/// Speeds below this `[m/s]` count as "at rest": the heading stands in for the direction of motion
/// (here and in the encounter tracker, which reads these tracks).
pub(crate) const EPS_SPEED: f64 = 1e-9;

/// The realised closest approach of the piecewise-linear tracks from a start sample on: between two
/// samples each ship is taken to move in a straight line, so the minimum inside a segment is the CPA
/// of that segment's relative displacement. Exact for straight-line motion, and independent of the
/// sample rate up to the chord error of curved tracks. Ties go to the earliest time.
///
/// Range `r` `[m]` at fraction `s ∈ [0, 1)` of the segment from sample `k` to `k + 1`, with the
/// bounding poses and times kept for the geometry there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closest {
    pub r: f64,
    pub k: usize,
    pub s: f64,
    own: [[f64; 6]; 2],
    tgt: [[f64; 6]; 2],
    t: [f64; 2],
    /// The minimum is at the latest sample fed, whose poses are not copied yet (while a pair closes,
    /// each sample is the new minimum: the copy waits until a sample is not); see
    /// [`Closest::materialise`].
    deferred: bool,
}

/// One sample as the closest-approach search reads it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sample<'a> {
    pub k: usize,
    pub t: f64,
    pub own: &'a [f64; 6],
    pub tgt: &'a [f64; 6],
    /// Target position relative to the own ship `[m]`.
    pub rel: Vec2,
    /// `|rel|` `[m]`.
    pub range: f64,
}

impl Closest {
    /// The search started at `at`.
    pub(crate) fn start(at: &Sample) -> Closest {
        Closest {
            r: at.range,
            k: at.k,
            s: 0.0,
            own: [*at.own; 2],
            tgt: [*at.tgt; 2],
            t: [at.t; 2],
            deferred: false,
        }
    }

    /// Copies the poses of a deferred minimum from `latest`, the sample it was found at.
    #[inline]
    pub(crate) fn materialise(&mut self, latest: &Sample) {
        if self.deferred {
            debug_assert_eq!(latest.k, self.k);
            self.own[0] = *latest.own;
            self.tgt[0] = *latest.tgt;
            self.t[0] = latest.t;
            self.deferred = false;
        }
    }

    /// The segment from `prev` to `cur` (consecutive samples).
    pub(crate) fn update(&mut self, prev: &Sample, cur: &Sample) {
        self.materialise(prev);
        let (d0, d1) = (prev.rel, cur.rel);
        let e = d1 - d0;
        let ee = e.norm_squared();
        if ee > 0.0 {
            let s = -d0.dot(&e) / ee;
            if s > 0.0 && s < 1.0 {
                let r = (d0 + e * s).norm();
                if r < self.r {
                    *self = Closest {
                        r,
                        k: prev.k,
                        s,
                        own: [*prev.own, *cur.own],
                        tgt: [*prev.tgt, *cur.tgt],
                        t: [prev.t, cur.t],
                        deferred: false,
                    };
                }
            }
        }
        if cur.range < self.r {
            self.r = cur.range;
            self.k = cur.k;
            self.s = 0.0;
            self.deferred = true;
        }
    }

    /// Time and relative bearings at the closest approach, the poses interpolated inside the segment
    /// (a deferred minimum must have been materialised).
    pub(crate) fn geometry(&self) -> CpaGeometry {
        debug_assert!(!self.deferred);
        let (o, g, tc) = if self.s == 0.0 {
            (
                VesselState::from_array(self.own[0]),
                VesselState::from_array(self.tgt[0]),
                self.t[0],
            )
        } else {
            (
                lerp_state(&self.own[0], &self.own[1], self.s),
                lerp_state(&self.tgt[0], &self.tgt[1], self.s),
                self.t[0] + self.s * (self.t[1] - self.t[0]),
            )
        };
        let geo = PairGeometry::new(
            o.position(),
            o.psi,
            o.speed(),
            g.position(),
            g.psi,
            g.speed(),
        );
        CpaGeometry {
            t: tc,
            alpha_deg: geo.alpha_deg,
            beta_deg: geo.beta_deg,
        }
    }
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

/// Own-ship course and speed changes over the samples from detection (`χ₀`, `U₀`) through the
/// latest one folded in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Changes {
    /// `|Δψ| = max |χ − χ₀|` `[deg]`.
    pub dpsi_deg: f64,
    /// `Δψ⁺ = max (χ − χ₀)` `[deg]`, ≥ 0.
    pub starboard_deg: f64,
    /// Largest change to port `max (χ₀ − χ)` `[deg]`, ≥ 0.
    pub port_deg: f64,
    /// `U₀` `[m/s]`.
    pub u0: f64,
    /// `ΔU_abs = max |U − U₀|` `[m/s]`.
    pub du_abs: f64,
    /// `min U` `[m/s]`.
    pub u_min: f64,
}

impl Changes {
    pub(crate) fn start(u0: f64) -> Changes {
        Changes {
            dpsi_deg: 0.0,
            starboard_deg: 0.0,
            port_deg: 0.0,
            u0,
            du_abs: 0.0,
            u_min: u0,
        }
    }

    /// Folds in a sample: `dchi_deg = (χ − χ₀)` in degrees, `speed` `U` `[m/s]`.
    #[inline]
    pub(crate) fn push(&mut self, dchi_deg: f64, speed: f64) {
        let du = speed - self.u0;
        self.dpsi_deg = self.dpsi_deg.max(dchi_deg.abs());
        self.starboard_deg = self.starboard_deg.max(dchi_deg);
        self.port_deg = self.port_deg.max(-dchi_deg);
        self.du_abs = self.du_abs.max(du.abs());
        self.u_min = self.u_min.min(speed);
    }

    /// `ΔU = (U₀ − min U)/U₀` in `[0, 1]` (0 when `U₀ = 0`: a still ship cannot slow down).
    pub fn du_rel(&self) -> f64 {
        if self.u0 > EPS_SPEED {
            ((self.u0 - self.u_min) / self.u0).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_finds_the_minimum_inside_a_segment() {
        // Own still at the origin, target moving east along x = 30 from y = −5 to y = 5 in one
        // segment: the minimum is 30 m at the segment's midpoint.
        let own = [0.0; 6];
        let (a, b) = (
            [30.0, -5.0, 0.0, 0.0, 0.0, 0.0],
            [30.0, 5.0, 0.0, 0.0, 0.0, 0.0],
        );
        let sample = |k: usize, tgt: &'static [f64; 6]| Sample {
            k,
            t: k as f64,
            own: &own,
            tgt,
            rel: Vec2::new(tgt[0], tgt[1]),
            range: Vec2::new(tgt[0], tgt[1]).norm(),
        };
        static A: [f64; 6] = [30.0, -5.0, 0.0, 0.0, 0.0, 0.0];
        static B: [f64; 6] = [30.0, 5.0, 0.0, 0.0, 0.0, 0.0];
        assert_eq!((A, B), (a, b));
        let (s0, s1) = (sample(0, &A), sample(1, &B));
        let mut c = Closest::start(&s0);
        c.update(&s0, &s1);
        c.materialise(&s1);
        assert!((c.r - 30.0).abs() < 1e-12 && c.k == 0 && (c.s - 0.5).abs() < 1e-12);
        assert!((c.geometry().t - 0.5).abs() < 1e-12);
    }
}
