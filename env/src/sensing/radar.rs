//! The own ship's radar: one scan at a time.
//!
//! On a scan every target within `max_range_m` whose line of sight from the own ship crosses no land
//! polygon is detected with probability `P_d`, independently of other scans; its range and bearing are
//! measured with Gaussian errors, `r̃ = r + σ_r n₁`, `θ̃ = θ + σ_θ n₂`, `σ_r = max(σ₀, f r)`. Then a
//! Poisson number of false detections (mean `λ` per scan) falls uniformly over the covered disc
//! (`r = R √u₁`, `θ = 2π u₂`). The own ship's position and the bearing's north reference are taken
//! as exact, and the antenna at the own ship's position. A scan is instantaneous.
//!
//! Each detection carries its NED position and the covariance of the standard (linearised) conversion
//! of a polar measurement (Lerro & Bar-Shalom 1993, "Tracking with debiased consistent converted
//! measurements versus EKF", IEEE TAES 29(3); Bar-Shalom, Li & Kirubarajan 2001, *Estimation with
//! Applications to Tracking and Navigation*): with `J = ∂(x, y)/∂(r, θ)` at the measurement,
//! `R = J diag(σ_r², σ_θ²) Jᵀ`, see [`polar_to_ned`].

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Poisson, StandardNormal};

use super::config::RadarConfig;
use crate::frame::{bearing, wrap_pi, Vec2, TAU};
use crate::obstacle::Polygon;

/// A 2×2 covariance `[m²]`.
pub type Cov2 = nalgebra::Matrix2<f64>;

/// One radar detection (a plot), of a target or false.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Detection {
    /// Measured range from the own ship `[m]`.
    pub range: f64,
    /// Measured compass bearing from the own ship `[rad]`, in `(−π, π]`.
    pub bearing: f64,
    /// The measured NED position `[m]`.
    pub position: Vec2,
    /// The covariance of `position` `[m²]`.
    pub covariance: Cov2,
    /// The world id of the target that caused it, `None` for a false alarm: the truth, for tests and
    /// diagnostics only (the tracker never reads it).
    pub source: Option<usize>,
}

/// The NED vector of range `r` and compass bearing `θ`, `[r cos θ, r sin θ]`, and the covariance
/// `J diag(σ_r², σ_θ²) Jᵀ` of its linearised conversion, `J = [[cos θ, −r sin θ], [sin θ, r cos θ]]`
/// (Bar-Shalom, Li & Kirubarajan 2001; the "standard conversion" of Lerro & Bar-Shalom 1993). The
/// same form converts a speed and course into a velocity.
pub fn polar_to_ned(r: f64, theta: f64, var_r: f64, var_theta: f64) -> (Vec2, Cov2) {
    let (s, c) = theta.sin_cos();
    let j = Cov2::new(c, -r * s, s, r * c);
    let cov = j * Cov2::new(var_r, 0.0, 0.0, var_theta) * j.transpose();
    (Vec2::new(r * c, r * s), cov)
}

/// Whether the line of sight from `from` to `to` crosses one of `land` (a target behind an island).
pub fn occluded(land: &[Polygon], from: Vec2, to: Vec2) -> bool {
    let d = to - from;
    let r = d.norm();
    if r <= 0.0 {
        return false;
    }
    let dir = d / r;
    land.iter().any(|p| p.ray_hit(from, dir, r).is_some())
}

fn normal(rng: &mut ChaCha8Rng) -> f64 {
    StandardNormal.sample(rng)
}

/// The radar: its configuration and the time of its next scan.
#[derive(Debug, Clone)]
pub struct Radar {
    config: RadarConfig,
    /// Time of the next scan `[s]`, `None` before the first (which is at the first call).
    next_scan: Option<f64>,
    /// `Poisson(λ)` of the false alarms, `None` when `λ = 0`.
    false_alarms: Option<Poisson<f64>>,
}

impl Radar {
    /// A radar with `config` (validated by [`RadarConfig::validate`]).
    pub fn new(config: RadarConfig) -> Radar {
        Radar {
            config,
            next_scan: None,
            false_alarms: Poisson::new(config.false_alarms_per_scan).ok(),
        }
    }

    pub fn config(&self) -> &RadarConfig {
        &self.config
    }

    /// Whether a scan falls at `t` `[s]` (the first call, then every `scan_period_s`); when it does,
    /// the next is scheduled.
    pub fn due(&mut self, t: f64) -> bool {
        let next = *self.next_scan.get_or_insert(t);
        if t < next {
            return false;
        }
        let p = self.config.scan_period_s;
        // Keep the cadence unless more than a period behind.
        self.next_scan = Some(if t - next < p { next + p } else { t + p });
        true
    }

    /// One scan from `own` `[m]` over `targets` (world id and true NED position `[m]`), with `land`
    /// hiding what lies behind it: the detections replace the contents of `out`.
    pub fn scan(
        &self,
        own: Vec2,
        targets: impl IntoIterator<Item = (usize, Vec2)>,
        land: &[Polygon],
        rng: &mut ChaCha8Rng,
        out: &mut Vec<Detection>,
    ) {
        out.clear();
        let c = &self.config;
        for (id, p) in targets {
            let r = (p - own).norm();
            // Every target in range draws the same numbers, seen or not.
            let detected = rng.gen::<f64>() < c.detection_probability;
            let (n1, n2) = (normal(rng), normal(rng));
            let in_range = r.is_finite() && r <= c.max_range_m;
            if !in_range || !detected || occluded(land, own, p) {
                continue;
            }
            let sigma_r = c.range_std_m.max(c.range_std_fraction * r);
            let range = (r + sigma_r * n1).abs();
            let theta = wrap_pi(bearing(own, p) + c.bearing_std_deg.to_radians() * n2);
            out.push(self.detection(own, range, theta, Some(id)));
        }
        let n = self.false_alarms.map_or(0.0, |d| d.sample(rng)) as usize;
        for _ in 0..n {
            let range = c.max_range_m * rng.gen::<f64>().sqrt();
            let theta = wrap_pi(TAU * rng.gen::<f64>());
            out.push(self.detection(own, range, theta, None));
        }
    }

    /// A detection at measured `range` and `theta` from `own`, its covariance at the measurement.
    fn detection(&self, own: Vec2, range: f64, theta: f64, source: Option<usize>) -> Detection {
        let c = &self.config;
        let sigma_r = c.range_std_m.max(c.range_std_fraction * range);
        let (rel, covariance) = polar_to_ned(
            range,
            theta,
            sigma_r * sigma_r,
            c.bearing_std_deg.to_radians().powi(2),
        );
        Detection {
            range,
            bearing: theta,
            position: own + rel,
            covariance,
            source,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_conversion_covariance_is_range_along_and_bearing_across() {
        // Due east at 1000 m: range error along east, bearing error along north with σ = r σ_θ.
        let (p, cov) = polar_to_ned(1000.0, std::f64::consts::FRAC_PI_2, 900.0, 1e-4);
        assert!((p - Vec2::new(0.0, 1000.0)).norm() < 1e-9);
        assert!((cov[(1, 1)] - 900.0).abs() < 1e-9);
        assert!((cov[(0, 0)] - 1000.0 * 1000.0 * 1e-4).abs() < 1e-9);
        assert!(cov[(0, 1)].abs() < 1e-9);
    }

    #[test]
    fn scans_follow_the_period() {
        let mut r = Radar::new(RadarConfig::default());
        let due: Vec<bool> = (0..60).map(|k| r.due(k as f64 * 0.1)).collect();
        let times: Vec<usize> = (0..60).filter(|&k| due[k]).collect();
        assert_eq!(times, vec![0, 25, 50]);
    }
}
