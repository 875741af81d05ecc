//! A recorded, time-stamped track (an AIS vessel's fixes) and its interpolation: what a
//! `"type": "track"` target replays.
//!
//! The fixes are `(tᵢ, pᵢ)` with `tᵢ` strictly increasing from `t₀ = 0` (the scenario's start), and
//! optionally a velocity over ground `vᵢ` at each fix (from AIS SOG and COG). Between two fixes
//! `tₖ ≤ t ≤ tₖ₊₁`, with `Δ = tₖ₊₁ − tₖ` and `s = (t − tₖ)/Δ`:
//!
//! * without velocities, **linear** in position, the velocity that of the segment:
//!   `p(t) = pₖ + s (pₖ₊₁ − pₖ)`, `ṗ = (pₖ₊₁ − pₖ)/Δ`;
//! * with velocities, the **cubic Hermite** spline through the fixes with those tangents
//!   (e.g. Fritsch & Carlson 1980; de Boor, *A Practical Guide to Splines*, ch. IV):
//!   `p(t) = h₀₀(s) pₖ + h₁₀(s) Δ vₖ + h₀₁(s) pₖ₊₁ + h₁₁(s) Δ vₖ₊₁` with
//!   `h₀₀ = 2s³ − 3s² + 1`, `h₁₀ = s³ − 2s² + s`, `h₀₁ = −2s³ + 3s²`, `h₁₁ = s³ − s²`,
//!   and its first and second derivatives for the velocity and the turn rate.
//!
//! After the last fix the ship dead-reckons at the last velocity (the last segment's, linear; the
//! last fix's, Hermite). The replayed state has no sideslip: heading `ψ = χ = atan2(ṗ_E, ṗ_N)` (the
//! course over ground; held from the last moving instant while the ship is stopped), surge
//! `u = |ṗ|`, `v = 0`, and `r = χ̇ = (ṗ_N p̈_E − ṗ_E p̈_N)/|ṗ|²` (zero on a linear segment).

use crate::error::{EnvError, Result};
use crate::frame::{wrap_pi, Vec2};
use crate::vessel::VesselState;

/// The most fixes a track may hold (a guard against accidental huge documents): a day at 1 s.
pub const MAX_FIXES: usize = 86_400;

/// Below this speed `[m/s]` the course is undefined and the heading is held.
pub const STOPPED_MPS: f64 = 1e-6;

/// A validated track, ready to be sampled.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    times: Vec<f64>,
    positions: Vec<Vec2>,
    velocities: Option<Vec<Vec2>>,
}

impl Track {
    /// Builds a track from its fixes; `field` names the behaviour in errors
    /// (`targets[0].behaviour`). `times_s` must be finite, strictly increasing and start at 0;
    /// `positions_m` (and `velocities_mps` when given) one per time, finite.
    pub fn new(
        field: &str,
        times_s: &[f64],
        positions_m: &[[f64; 2]],
        velocities_mps: Option<&[[f64; 2]]>,
    ) -> Result<Track> {
        let n = times_s.len();
        if !(2..=MAX_FIXES).contains(&n) {
            return Err(EnvError::invalid(
                format!("{field}.times_s"),
                format!("{n} fix(es)"),
                format!("2 to {MAX_FIXES} fixes"),
            ));
        }
        let lengths = [
            ("positions_m", Some(positions_m.len())),
            ("velocities_mps", velocities_mps.map(<[_]>::len)),
        ];
        for (name, len) in lengths {
            if let Some(len) = len {
                if len != n {
                    return Err(EnvError::invalid(
                        format!("{field}.{name}"),
                        format!("{len} entries"),
                        format!("one per time of times_s ({n})"),
                    ));
                }
            }
        }
        if times_s[0] != 0.0 {
            return Err(EnvError::invalid(
                format!("{field}.times_s[0]"),
                times_s[0],
                "0 (the scenario's start): shift the times so the first fix is at 0 s",
            ));
        }
        for i in 1..n {
            if !(times_s[i].is_finite() && times_s[i] > times_s[i - 1]) {
                return Err(EnvError::invalid(
                    format!("{field}.times_s[{i}]"),
                    times_s[i],
                    format!(
                        "a finite time after times_s[{}] = {} (strictly increasing; drop duplicate fixes)",
                        i - 1,
                        times_s[i - 1]
                    ),
                ));
            }
        }
        let points = |name: &str, pts: &[[f64; 2]]| -> Result<Vec<Vec2>> {
            pts.iter()
                .enumerate()
                .map(|(i, p)| {
                    if p[0].is_finite() && p[1].is_finite() {
                        Ok(Vec2::new(p[0], p[1]))
                    } else {
                        Err(EnvError::invalid(
                            format!("{field}.{name}[{i}]"),
                            format!("[{}, {}]", p[0], p[1]),
                            "finite numbers",
                        ))
                    }
                })
                .collect()
        };
        Ok(Track {
            times: times_s.to_vec(),
            positions: points("positions_m", positions_m)?,
            velocities: velocities_mps
                .map(|v| points("velocities_mps", v))
                .transpose()?,
        })
    }

    /// Time of the last fix `[s]`.
    pub fn end(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// Whether the track is interpolated by cubic Hermite (it has velocities) rather than linearly.
    pub fn is_hermite(&self) -> bool {
        self.velocities.is_some()
    }

    /// Position `[m]`, velocity `[m/s]` and acceleration `[m/s²]` over ground at time `t` `[s]`
    /// (`t ≥ 0`; after the last fix, dead reckoning at the last velocity).
    pub fn sample(&self, t: f64) -> (Vec2, Vec2, Vec2) {
        let n = self.times.len();
        let last = n - 1;
        if t >= self.times[last] {
            let v = match &self.velocities {
                Some(v) => v[last],
                None => {
                    let dt = self.times[last] - self.times[last - 1];
                    (self.positions[last] - self.positions[last - 1]) / dt
                }
            };
            let p = self.positions[last] + v * (t - self.times[last]);
            return (p, v, Vec2::zeros());
        }
        // The segment k with times[k] <= t < times[k + 1] (t before 0 takes the first).
        let k = self.times.partition_point(|&ti| ti <= t).clamp(1, last) - 1;
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let (p0, p1) = (self.positions[k], self.positions[k + 1]);
        let d = t1 - t0;
        let s = (t - t0) / d;
        match &self.velocities {
            None => {
                let v = (p1 - p0) / d;
                (p0 + (p1 - p0) * s, v, Vec2::zeros())
            }
            Some(vel) => {
                let (m0, m1) = (vel[k] * d, vel[k + 1] * d);
                let (s2, s3) = (s * s, s * s * s);
                let p = p0 * (2.0 * s3 - 3.0 * s2 + 1.0)
                    + m0 * (s3 - 2.0 * s2 + s)
                    + p1 * (-2.0 * s3 + 3.0 * s2)
                    + m1 * (s3 - s2);
                let dp = p0 * (6.0 * s2 - 6.0 * s)
                    + m0 * (3.0 * s2 - 4.0 * s + 1.0)
                    + p1 * (-6.0 * s2 + 6.0 * s)
                    + m1 * (3.0 * s2 - 2.0 * s);
                let ddp = p0 * (12.0 * s - 6.0)
                    + m0 * (6.0 * s - 4.0)
                    + p1 * (-12.0 * s + 6.0)
                    + m1 * (6.0 * s - 2.0);
                (p, dp / d, ddp / (d * d))
            }
        }
    }

    /// The replayed vessel state at `t` `[s]`: position, heading = course over ground (or
    /// `psi_hold` `[rad]` while stopped), surge = speed over ground, no sway, turn rate = χ̇.
    pub fn state(&self, t: f64, psi_hold: f64) -> VesselState {
        let (p, v, a) = self.sample(t);
        let speed2 = v.norm_squared();
        let (psi, r) = if speed2.sqrt() > STOPPED_MPS {
            (wrap_pi(v.y.atan2(v.x)), (v.x * a.y - v.y * a.x) / speed2)
        } else {
            (psi_hold, 0.0)
        };
        VesselState {
            x: p.x,
            y: p.y,
            psi,
            u: speed2.sqrt(),
            v: 0.0,
            r,
        }
    }
}
