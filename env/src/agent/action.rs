//! The env's action space and its map to a low-level set-point.
//!
//! Continuous (default): `a = [a₀, a₁] ∈ [−1, 1]²`, held for the decision period.
//! * Course: `ψ_d = ψ_LOS + a₀ θ_max` (positive to starboard), `ψ_LOS` the LOS heading (eq. 5.1)
//!   recomputed at every simulation step, `θ_max = max_course_offset_deg`.
//! * Speed, piecewise linear through the cruise speed `U_c`:
//!   `u_d = U_c + a₁ (U_c − u_lo)` for `a₁ < 0`, `u_d = U_c + a₁ (u_hi − U_c)` for `a₁ ≥ 0`, with
//!   `u_lo = min(min_speed_mps, U_c)` and `u_hi = max(min(max_speed_mps, U_top), U_c)`, `U_top` the
//!   vessel's top steady speed. So `a = 0` is pure path following at cruise speed (even when a preset
//!   asks for a cruise speed above `U_top`, as the thesis's 10 m/s does).
//!
//! Values outside `[−1, 1]` are clipped; NaN or infinite values are an error.
//!
//! Set-point: `a = [ψ_d, u_d]`, a course `[rad]` and a speed `[m/s]` passed to the low-level
//! controllers as they are (the heading controller wraps `Γ(ψ_d − ψ)` itself), with `u_d` clipped
//! to `[0, u_hi]`. For scripted pilots and planners that choose any course (VO's chosen heading
//! may lie beyond `±θ_max` of the LOS course): a baseline measured through the env is then not
//! distorted by the action space. Its box is `[−π, π] × [0, u_hi]`; a finite course outside `±π` is
//! accepted unchanged.
//!
//! Discrete: `course_cells × speed_cells` cells (both odd), the grid of VO's candidate velocities
//! (thesis §5.2.4) in the continuous coordinates: cell `k` has course index `i = k mod course_cells`
//! and speed index `j = k div course_cells`, and stands for `a₀ = −1 + 2i/(course_cells − 1)`,
//! `a₁ = −1 + 2j/(speed_cells − 1)`. The zero cell (path following at cruise) is
//! `(speed_cells div 2) · course_cells + course_cells div 2`.

use serde::{Deserialize, Serialize};

use crate::control::SetPoint;
use crate::error::{check, EnvError, Result};
use crate::frame::wrap_pi;

/// Continuous box or discrete grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActionKind {
    /// `Box([−1, −1], [1, 1])`, float32. Default.
    #[default]
    Continuous,
    /// `Discrete(course_cells · speed_cells)`; the index is passed as a float.
    Discrete,
    /// `Box([−π, 0], [π, u_hi])`: a course `[rad]` and speed `[m/s]` set-point, held for the
    /// decision period (for scripted pilots: see the module doc).
    Setpoint,
}

impl ActionKind {
    /// The kind's name in the config (its serde name): `continuous`, `discrete` or `setpoint`.
    pub fn name(self) -> &'static str {
        match self {
            ActionKind::Continuous => "continuous",
            ActionKind::Discrete => "discrete",
            ActionKind::Setpoint => "setpoint",
        }
    }
}

/// Action settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ActionConfig {
    /// Continuous or discrete. Default continuous.
    pub kind: ActionKind,
    /// `θ_max`, the course offset of `a₀ = ±1` `[deg]`, in (0, 180]. Default 90: with the LOS
    /// lookahead Δ = 40 m an offset θ < 90° holds the ship at most Δ·tan θ off the path (69 m at
    /// 60°, less than the scoring's 100 m `R_min`); 90° leaves the offset unbounded.
    pub max_course_offset_deg: f64,
    /// Speed of `a₁ = −1` `[m/s]` (capped at the cruise speed). Default 0 (stop).
    pub min_speed_mps: f64,
    /// Speed of `a₁ = +1` `[m/s]` (capped at the vessel's top speed, raised to the cruise speed);
    /// null: the vessel's top steady speed. Default null.
    pub max_speed_mps: Option<f64>,
    /// Discrete: number of course offsets, odd, evenly spaced over `±θ_max`. Default 13.
    pub course_cells: usize,
    /// Discrete: number of speeds, odd, evenly spaced in `a₁`. Default 5.
    pub speed_cells: usize,
    /// Largest rate of change of the applied course offset `[deg/s]` (continuous and discrete
    /// kinds), or null for none: the commanded offset `a₀ θ_max` is followed at most this fast, a
    /// first-order rate limit as an autopilot's reference model has (Fossen 2021, §12.1), so a
    /// decision-to-decision jitter of the command does not reach the rudder. The zero command
    /// still reaches pure LOS (the offset returns to 0 and then passes the LOS heading through).
    /// Default 5 (a 30° alteration in 6 s: readily apparent, and the rudder of a trained agent
    /// stops chattering; docs/results.md); null: no limit.
    pub max_offset_rate_deg_s: Option<f64>,
}

impl Default for ActionConfig {
    fn default() -> Self {
        ActionConfig {
            kind: ActionKind::Continuous,
            max_course_offset_deg: 90.0,
            min_speed_mps: 0.0,
            max_speed_mps: None,
            course_cells: 13,
            speed_cells: 5,
            max_offset_rate_deg_s: Some(5.0),
        }
    }
}

/// A largest course offset `[deg]`: a number in (0, 180] (the action's and the residual's).
pub(crate) fn check_course_offset(field: &str, m: f64) -> Result<()> {
    if m.is_finite() && m > 0.0 && m <= 180.0 {
        Ok(())
    } else {
        Err(EnvError::invalid(field, m, "a number in (0, 180]"))
    }
}

fn check_odd(field: &str, n: usize, max: usize) -> Result<()> {
    if n >= 1 && n <= max && n % 2 == 1 {
        Ok(())
    } else {
        Err(EnvError::invalid(
            field,
            n,
            format!("an odd number in 1..={max}"),
        ))
    }
}

impl ActionConfig {
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let f = |n: &str| format!("{prefix}.{n}");
        check_course_offset(&f("max_course_offset_deg"), self.max_course_offset_deg)?;
        check::non_negative(&f("min_speed_mps"), self.min_speed_mps)?;
        if let Some(v) = self.max_speed_mps {
            check::in_range(&f("max_speed_mps"), v, self.min_speed_mps, 1e3)?;
        }
        if let Some(r) = self.max_offset_rate_deg_s {
            check::in_range(&f("max_offset_rate_deg_s"), r, 1e-3, 1e4)?;
        }
        check_odd(&f("course_cells"), self.course_cells, 361)?;
        check_odd(&f("speed_cells"), self.speed_cells, 101)?;
        Ok(())
    }

    /// Length of an action vector: 2 (continuous) or 1 (discrete index).
    pub fn dim(&self) -> usize {
        match self.kind {
            ActionKind::Continuous | ActionKind::Setpoint => 2,
            ActionKind::Discrete => 1,
        }
    }

    /// Number of discrete actions (`course_cells · speed_cells`), `None` for continuous.
    pub fn n_discrete(&self) -> Option<usize> {
        match self.kind {
            ActionKind::Continuous | ActionKind::Setpoint => None,
            ActionKind::Discrete => Some(self.course_cells * self.speed_cells),
        }
    }

    /// The discrete cell of the zero action (path following at cruise speed).
    pub fn zero_cell(&self) -> usize {
        (self.speed_cells / 2) * self.course_cells + self.course_cells / 2
    }
}

/// `a` of grid index `i` of `n`: `−1 + 2i/(n − 1)` (0 when `n = 1`).
#[inline]
fn grid(i: usize, n: usize) -> f64 {
    if n <= 1 {
        0.0
    } else {
        -1.0 + 2.0 * i as f64 / (n - 1) as f64
    }
}

/// Nearest grid index of `a ∈ [−1, 1]`.
#[inline]
fn nearest(a: f64, n: usize) -> usize {
    if n <= 1 {
        0
    } else {
        (((a.clamp(-1.0, 1.0) + 1.0) * 0.5 * (n - 1) as f64).round() as usize).min(n - 1)
    }
}

/// The per-episode action map: the config with the episode's cruise and top speeds resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActionMap {
    pub cfg: ActionConfig,
    /// `θ_max` `[rad]`.
    pub max_offset: f64,
    /// Cruise speed `U_c` `[m/s]`.
    pub cruise: f64,
    /// Speed of `a₁ = −1` `[m/s]`.
    pub u_lo: f64,
    /// Speed of `a₁ = +1` `[m/s]`.
    pub u_hi: f64,
}

impl ActionMap {
    /// `cruise` and `top_speed` `[m/s]` of the episode's own ship.
    pub fn new(cfg: &ActionConfig, cruise: f64, top_speed: f64) -> ActionMap {
        let top = cfg.max_speed_mps.map_or(top_speed, |v| v.min(top_speed));
        ActionMap {
            cfg: *cfg,
            max_offset: cfg.max_course_offset_deg.to_radians(),
            cruise,
            u_lo: cfg.min_speed_mps.min(cruise),
            u_hi: top.max(cruise),
        }
    }

    /// Validates `action` and returns the command it holds: for the continuous and discrete kinds
    /// its continuous equivalent `[a₀, a₁]`, clipped to `[−1, 1]`; for the set-point kind
    /// `[ψ_d, u_d]` with `u_d` clipped to `[0, u_hi]`.
    pub fn normalise(&self, action: &[f64]) -> Result<[f64; 2]> {
        let dim = self.cfg.dim();
        if action.len() != dim {
            return Err(EnvError::invalid(
                "action",
                format!("{} value(s)", action.len()),
                format!("{dim} value(s)"),
            ));
        }
        let finite = |i: usize, allowed: &str| -> Result<f64> {
            let a = action[i];
            if a.is_finite() {
                Ok(a)
            } else {
                Err(EnvError::invalid(format!("action[{i}]"), a, allowed))
            }
        };
        match self.cfg.kind {
            ActionKind::Continuous => {
                let allowed = "a finite number (values outside [-1, 1] are clipped)";
                Ok([
                    finite(0, allowed)?.clamp(-1.0, 1.0),
                    finite(1, allowed)?.clamp(-1.0, 1.0),
                ])
            }
            ActionKind::Setpoint => Ok([
                finite(0, "a finite course [rad]")?,
                finite(1, "a finite speed [m/s] (clipped to [0, u_hi])")?.clamp(0.0, self.u_hi),
            ]),
            ActionKind::Discrete => {
                let n = self.cfg.course_cells * self.cfg.speed_cells;
                let a = action[0];
                if !(a.is_finite() && a >= 0.0 && a.fract() == 0.0 && (a as usize) < n) {
                    return Err(EnvError::invalid(
                        "action[0]",
                        a,
                        format!("an integer cell index in 0..{n}"),
                    ));
                }
                let k = a as usize;
                Ok([
                    grid(k % self.cfg.course_cells, self.cfg.course_cells),
                    grid(k / self.cfg.course_cells, self.cfg.speed_cells),
                ])
            }
        }
    }

    /// The change between two normalised actions ([`ActionMap::normalise`]) in `[0, 1]`:
    /// `(|Δa₀| + |Δa₁|) / 4` for the continuous and discrete kinds; for the set-point kind
    /// `(|Γ(Δψ_d)| / π + |Δu_d| / u_hi) / 2`.
    pub fn change(&self, prev: [f64; 2], next: [f64; 2]) -> f64 {
        let c = match self.cfg.kind {
            ActionKind::Continuous | ActionKind::Discrete => {
                ((next[0] - prev[0]).abs() + (next[1] - prev[1]).abs()) / 4.0
            }
            ActionKind::Setpoint => {
                let du = if self.u_hi > 0.0 {
                    (next[1] - prev[1]).abs() / self.u_hi
                } else {
                    0.0
                };
                (wrap_pi(next[0] - prev[0]).abs() / std::f64::consts::PI + du) / 2.0
            }
        };
        c.clamp(0.0, 1.0)
    }

    /// The action box `(low, high)`: `[−1, 1]²` for the continuous kind, `[−π, π] × [0, u_hi]` for
    /// the set-point kind, `[0, n − 1]` for the discrete one.
    pub fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        match self.cfg.kind {
            ActionKind::Continuous => (vec![-1.0, -1.0], vec![1.0, 1.0]),
            ActionKind::Setpoint => (
                vec![-std::f64::consts::PI, 0.0],
                vec![std::f64::consts::PI, self.u_hi],
            ),
            ActionKind::Discrete => (
                vec![0.0],
                vec![(self.cfg.course_cells * self.cfg.speed_cells - 1) as f64],
            ),
        }
    }

    /// Course offset `a₀ θ_max` `[rad]`.
    #[inline]
    pub fn course_offset(&self, a0: f64) -> f64 {
        a0 * self.max_offset
    }

    /// Desired surge speed `u_d` `[m/s]` of `a₁`.
    #[inline]
    pub fn speed(&self, a1: f64) -> f64 {
        if a1 < 0.0 {
            self.cruise + a1 * (self.cruise - self.u_lo)
        } else {
            self.cruise + a1 * (self.u_hi - self.cruise)
        }
    }

    /// The set-point of the held command `[a₀, a₁]` for LOS heading `psi_los` `[rad]`: `u_d` from
    /// `a₁`, `ψ_d = ψ_LOS + offset` (not wrapped: the heading controller wraps the error
    /// `Γ(ψ_d − ψ)` itself, eq. 5.3, and the zero offset passes the LOS heading through bit for
    /// bit), with the applied course offset `offset` `[rad]` (the env's state) first moved toward
    /// the command `a₀ θ_max` by at most `max_offset_rate_deg_s · dt` (`dt` `[s]`; without a rate
    /// limit it is the command's). The set-point kind passes `[ψ_d, u_d]` through.
    #[inline]
    pub fn setpoint_limited(
        &self,
        a: [f64; 2],
        psi_los: f64,
        offset: &mut f64,
        dt: f64,
    ) -> SetPoint {
        if self.cfg.kind == ActionKind::Setpoint {
            return SetPoint::new(a[1], a[0]);
        }
        self.limit_offset(self.course_offset(a[0]), offset, dt);
        SetPoint::new(self.speed(a[1]), psi_los + *offset)
    }

    /// Moves the applied course offset `offset` `[rad]` toward `target` `[rad]` by at most
    /// `max_offset_rate_deg_s · dt` (`dt` `[s]`), or sets it to `target` without a rate limit.
    #[inline]
    pub fn limit_offset(&self, target: f64, offset: &mut f64, dt: f64) {
        *offset = match self.cfg.max_offset_rate_deg_s {
            Some(rate) => {
                let step = rate.to_radians() * dt;
                *offset + (target - *offset).clamp(-step, step)
            }
            None => target,
        };
    }

    /// The continuous action `[a₀, a₁] ∈ [−1, 1]²` closest to set-point `sp` for LOS heading
    /// `psi_los`: the inverse of [`ActionMap::setpoint_limited`] without a rate limit, clipped to
    /// the box.
    pub fn continuous_from_setpoint(&self, sp: SetPoint, psi_los: f64) -> [f64; 2] {
        let a0 = if sp.psi_d.is_finite() {
            (wrap_pi(sp.psi_d - psi_los) / self.max_offset).clamp(-1.0, 1.0)
        } else {
            0.0
        };
        let u = sp.u_d;
        let a1 = if !u.is_finite() {
            0.0
        } else if u < self.cruise {
            if self.cruise > self.u_lo {
                (u - self.cruise) / (self.cruise - self.u_lo)
            } else {
                0.0
            }
        } else if self.u_hi > self.cruise {
            (u - self.cruise) / (self.u_hi - self.cruise)
        } else {
            0.0
        };
        [a0, a1.clamp(-1.0, 1.0)]
    }

    /// Writes the env action nearest to `sp` into `out` (length [`ActionConfig::dim`]): the
    /// continuous inverse, for the discrete grid the nearest cell in `(a₀, a₁)` coordinates, for
    /// the set-point kind `[ψ_d, u_d]` itself (non-finite parts replaced by the LOS heading and the
    /// cruise speed, as the world does).
    pub fn action_from_setpoint(&self, sp: SetPoint, psi_los: f64, out: &mut [f64]) -> Result<()> {
        let dim = self.cfg.dim();
        if out.len() != dim {
            return Err(EnvError::invalid(
                "action",
                format!("a buffer of {} value(s)", out.len()),
                format!("{dim} value(s)"),
            ));
        }
        if self.cfg.kind == ActionKind::Setpoint {
            out[0] = if sp.psi_d.is_finite() {
                sp.psi_d
            } else {
                psi_los
            };
            out[1] = if sp.u_d.is_finite() {
                sp.u_d
            } else {
                self.cruise
            };
            return Ok(());
        }
        self.write_continuous(self.continuous_from_setpoint(sp, psi_los), out)
    }

    /// Writes the env action of the continuous command `[a₀, a₁] ∈ [−1, 1]²` into `out` (length
    /// [`ActionConfig::dim`]): itself, rounded to float32, or the nearest discrete cell. The
    /// set-point kind has no such command (an error).
    pub fn write_continuous(&self, [a0, a1]: [f64; 2], out: &mut [f64]) -> Result<()> {
        let dim = self.cfg.dim();
        if out.len() != dim || self.cfg.kind == ActionKind::Setpoint {
            return Err(EnvError::invalid(
                "action",
                format!(
                    "a buffer of {} value(s) of kind {}",
                    out.len(),
                    self.cfg.kind.name()
                ),
                format!("{dim} value(s) of kind continuous or discrete"),
            ));
        }
        match self.cfg.kind {
            ActionKind::Continuous | ActionKind::Setpoint => {
                // Rounded to the float32 of the learning action space.
                out[0] = f64::from(a0 as f32);
                out[1] = f64::from(a1 as f32);
            }
            ActionKind::Discrete => {
                let i = nearest(a0, self.cfg.course_cells);
                let j = nearest(a1, self.cfg.speed_cells);
                out[0] = (j * self.cfg.course_cells + i) as f64;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_kind_is_named_as_serde_names_it() {
        for kind in [
            ActionKind::Continuous,
            ActionKind::Discrete,
            ActionKind::Setpoint,
        ] {
            assert_eq!(serde_json::to_value(kind).unwrap(), kind.name());
        }
    }

    #[test]
    fn the_offset_rate_limit_follows_the_command_at_the_rate() {
        // 10°/s at dt = 0.1 s: 1° per simulation step toward the 90° of a₀ = 1, then back to the
        // zero command's pure LOS heading (bit for bit, once the offset is 0 again).
        let cfg = ActionConfig {
            max_offset_rate_deg_s: Some(10.0),
            ..Default::default()
        };
        let m = ActionMap::new(&cfg, 8.0, 9.0);
        let mut off = 0.0;
        for j in 1..=5 {
            let sp = m.setpoint_limited([1.0, 0.0], 0.2, &mut off, 0.1);
            assert!((sp.psi_d - (0.2 + (j as f64).to_radians())).abs() < 1e-12);
        }
        for _ in 0..5 {
            m.setpoint_limited([0.0, 0.0], 0.2, &mut off, 0.1);
        }
        assert!(off.abs() < 1e-12, "{off}");
        off = 0.0;
        assert_eq!(
            m.setpoint_limited([0.0, 0.0], 0.2, &mut off, 0.1).psi_d,
            0.2
        );
        // Without a limit the offset is the command's.
        let free = ActionMap::new(
            &ActionConfig {
                max_offset_rate_deg_s: None,
                ..Default::default()
            },
            8.0,
            9.0,
        );
        let mut off = 0.0;
        let sp = free.setpoint_limited([0.5, 0.0], 0.2, &mut off, 0.1);
        assert!((sp.psi_d - (0.2 + 45f64.to_radians())).abs() < 1e-12);
        // A rate of 0 is refused by name.
        let bad = ActionConfig {
            max_offset_rate_deg_s: Some(0.0),
            ..Default::default()
        };
        let e = bad.validate("action").unwrap_err().to_string();
        assert!(e.contains("action.max_offset_rate_deg_s"), "{e}");
    }

    #[test]
    fn zero_action_is_cruise_on_the_los_heading() {
        let m = ActionMap::new(&ActionConfig::default(), 8.0, 9.67);
        let sp = m.setpoint_limited([0.0, 0.0], -0.3, &mut 0.0, 0.1);
        assert_eq!(sp, SetPoint::new(8.0, -0.3));
        // Full ahead is the top speed, full astern the configured minimum.
        assert_eq!(m.speed(1.0), 9.67);
        assert_eq!(m.speed(-1.0), 0.0);
        assert_eq!(m.speed(-0.5), 4.0);
        // A cruise speed above the top speed (thesis presets) stays the zero action.
        let t = ActionMap::new(&ActionConfig::default(), 10.0, 9.67);
        assert_eq!(t.speed(0.0), 10.0);
        assert_eq!(t.speed(1.0), 10.0);
    }

    #[test]
    fn discrete_zero_cell_and_inverse() {
        let cfg = ActionConfig {
            kind: ActionKind::Discrete,
            ..Default::default()
        };
        let m = ActionMap::new(&cfg, 8.0, 9.67);
        let z = cfg.zero_cell();
        assert_eq!(z, 2 * 13 + 6);
        assert_eq!(m.normalise(&[z as f64]).unwrap(), [0.0, 0.0]);
        let mut out = [0.0f64];
        m.action_from_setpoint(SetPoint::new(8.0, 0.1), 0.1, &mut out)
            .unwrap();
        assert_eq!(out[0] as usize, z);
        // 15° to starboard of LOS (one course cell of 180°/12) at top speed: cell (7, 4).
        m.action_from_setpoint(SetPoint::new(9.67, 0.1 + 15f64.to_radians()), 0.1, &mut out)
            .unwrap();
        assert_eq!(out[0] as usize, 4 * 13 + 7);
        assert!(m.normalise(&[65.0]).is_err());
        assert!(m.normalise(&[1.5]).is_err());
    }
}
