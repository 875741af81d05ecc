//! Residual actions: the action is a bounded correction of a base planner's set-point, so that the
//! zero action is exactly that planner.
//!
//! With `residual` set in the env config, the decoded action `[a₀, a₁] ∈ [−1, 1]²` (continuous, or
//! a discrete cell in the same coordinates) no longer steers relative to the LOS course at the
//! cruise speed but relative to the set-point `(ψ_b, u_b)` the base planner (`residual.base`, e.g.
//! `sbmpc:improved`) gives at every simulation step, from the world as [`crate::sim::simulate`]
//! shows it to a pilot (the own ship's sensors included):
//! * course (`residual.course = "offset"`, the default): `ψ_d = ψ_b + δ`, `δ` the applied course
//!   offset, which follows the command `a₀ θ_r` (`θ_r = residual.max_course_offset_deg`) at most
//!   `action.max_offset_rate_deg_s` fast (the same first-order rate limit as the plain action's
//!   offset);
//! * course (`residual.course = "scale"`): `ψ_d = ψ_b + (k − 1) Γ(ψ_b − ψ_LOS)`, i.e. the agent
//!   keeps the fraction `k` of the planner's own alteration from the LOS course `ψ_LOS` it decided
//!   on: `k = 1 + a₀` for `a₀ ≤ 0` (`a₀ = −1`: no alteration, path following) and
//!   `k = 1 + a₀ (κ − 1)` above (`κ = residual.max_scale` in [1, 2]: `a₀ = +1` alters `κ` times
//!   as much as the planner; with `κ = 1` the agent can only take back part of a turn). Where the
//!   planner keeps to the path the course cannot be corrected at all, so the agent can only reshape
//!   the planner's avoidance, never add a manoeuvre of its own; and it can trade a turn for a
//!   slow-down, which the stand-on rule costs a sixth as much (the scoring reference, section 6:
//!   `1.5 P17_Δψ` against `0.25 P17_ΔU`). No rate limit: the planner's set-point itself jumps
//!   between its candidates, and the correction follows it;
//! * speed: `u_d = u_b (1 + a₁ σ)`, `σ = residual.max_speed_factor` (a speed factor in
//!   `[1 − σ, 1 + σ]`; the surge controller's actuator limits bound what the hull does).
//!
//!
//! With `residual.mode = "preference"` the action does not touch the set-point at all: the base
//! planner's set-point is applied as it gives it, and the action sets the planner's preferences
//! for its next decisions instead ([`Pilot::set_preference`]): each component `a_j` becomes a
//! factor `w_j = hi_j^{a_j}` for `a_j ≥ 0` and `lo_j^{−a_j}` below, so `w_j ∈ [lo_j, hi_j]` and
//! `w_j = 1` at `a_j = 0` (`[lo₀, hi₀] = residual.course_preference`, default `[1/4, 16]`;
//! `[lo₁, hi₁] = residual.speed_preference`, default `[1/4, 4]`), which multiplies the weights of
//! the planner's own cost that it documents as its first and second group (SB-MPC: `w₀` its
//! course weights `K_χ`, `K_Δχ`, `w₁` its slow-down weight `K_P`; `colregs_baselines::sbmpc`).
//! The planner still
//! assesses the collision risk of every candidate, so the agent chooses among what the planner
//! deems safe: a smaller turn (`a₀ > 0` makes turning dearer), or a slow-down instead of a turn
//! (`a₁ < 0` makes slowing down cheaper). A factor applies from the planner's next decision on
//! (SB-MPC decides every 5 s). At a reset the factors are 1 again. A base without preferences is
//! refused when the env is built.
//!
//! So `a = 0` (with the offset at 0) passes the base set-point through bit for bit (in the
//! `"preference"` mode a zero component is the factor 1, and a weight times 1 is that weight), and an episode
//! of zero actions is the base planner's own episode (`simulate(scenario, base)`). The planner
//! keeps its own decision period (SB-MPC decides every 5 s and holds its choice between; between
//! decisions a call costs only its encounter bookkeeping).
//!
//! The base planner is built by the env's pilot factory (the binding's knows every baseline), so the
//! core does not depend on the baselines crate. It decides at the present state after every
//! simulation step (and at the reset), and the set-point it gives is the one applied in the next
//! simulation step: the same calls, in the same order, as `simulate` makes, and the observation's
//! opt-in `base_*` features ([`crate::agent::obs`]) show the agent the set-point its zero action
//! would apply next.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::agent::action::check_course_offset;
use crate::agent::{ActionConfig, ActionKind, ObsConfig};
use crate::control::SetPoint;
use crate::error::{check, EnvError, Result};
use crate::frame::wrap_pi;
use crate::pilot::{Observed, Pilot, PilotFactory, PilotInput};
use crate::world::World;

/// How the course command corrects the base planner's course (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ResidualCourse {
    /// `ψ_d = ψ_b + δ`, `δ` following `a₀ θ_r` under the action's rate limit.
    #[default]
    Offset,
    /// `ψ_d = ψ_b + (k − 1) Γ(ψ_b − ψ_LOS)`: a fraction `k` of the planner's own alteration.
    Scale,
}

/// What the residual's action acts on (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ResidualMode {
    /// The action corrects the base's set-point (`course`, `max_*` apply).
    #[default]
    Setpoint,
    /// The action sets the base planner's cost preferences `ρ^a` and its set-point is applied as
    /// it gives it (`course_preference`, `speed_preference` apply).
    Preference,
}

/// `{"base": "sbmpc:improved", "params": null, "mode": "setpoint", "course": "offset",
/// "max_course_offset_deg": 30, "max_scale": 2, "max_speed_factor": 0.5,
/// "course_preference": [0.25, 16], "speed_preference": [0.25, 4]}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ResidualConfig {
    /// The base planner: a policy name the env's pilot factory knows (through Python: `los`, `vo`,
    /// `sbg`, `sbmpc` and their presets). Default `sbmpc:improved`.
    pub base: String,
    /// Parameter overrides of the base planner (as a scenario's policy target takes them), or null.
    /// Default null.
    pub params: Value,
    /// What the action acts on: `"setpoint"` (a correction of the base's set-point) or
    /// `"preference"` (the base planner's cost preferences; the base must have them, e.g.
    /// `sbmpc`). Default `"setpoint"`.
    pub mode: ResidualMode,
    /// How `a₀` corrects the course: `"offset"` (by `a₀ θ_r`) or `"scale"` (by `a₀` times the
    /// planner's alteration from the LOS course; `max_course_offset_deg` then does not apply).
    /// Default `"offset"`.
    pub course: ResidualCourse,
    /// `θ_r`, the course correction of `a₀ = ±1` `[deg]`, in (0, 180]. Default 30 (a correction
    /// that Rule 8(b) calls readily apparent when the agent uses it all, small beside the planner's
    /// own alterations of up to 90°).
    pub max_course_offset_deg: f64,
    /// `κ`, the largest fraction of the planner's alteration that `a₀ = +1` keeps in the `"scale"`
    /// course mode, in [1, 2] (1: the agent can only reduce the planner's turns). Default 2.
    pub max_scale: f64,
    /// `σ`, the speed correction of `a₁ = ±1` as a fraction of the base speed, in [0, 1]. Default 0.5
    /// (half to one and a half times the planner's speed).
    pub max_speed_factor: f64,
    /// `[lo₀, hi₀]`, the factors on the planner's first weight group (SB-MPC: its course weights)
    /// at `a₀ = −1` and `+1` in the `"preference"` mode: `lo₀` in [0.01, 1], `hi₀` in [1, 100].
    /// Default `[0.25, 16]`: the range of SB-MPC's course-weight scales whose per-episode best
    /// choice on random 200 met the cross-track and arrival targets with the COLREGs score above
    /// SB-MPC's (a hindsight oracle over constant settings, docs/results.md "Session 13").
    pub course_preference: [f64; 2],
    /// `[lo₁, hi₁]`, the same for the second group (SB-MPC: its slow-down weight `K_P`) and `a₁`.
    /// Default `[0.25, 4]` (the same oracle's range).
    pub speed_preference: [f64; 2],
}

impl Default for ResidualConfig {
    fn default() -> Self {
        ResidualConfig {
            base: "sbmpc:improved".into(),
            params: Value::Null,
            mode: ResidualMode::Setpoint,
            course: ResidualCourse::Offset,
            max_course_offset_deg: 30.0,
            max_scale: 2.0,
            max_speed_factor: 0.5,
            course_preference: [0.25, 16.0],
            speed_preference: [0.25, 4.0],
        }
    }
}

impl ResidualConfig {
    /// Checks the bounds (the base's name and parameters are checked by [`ResidualConfig::build`]).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let f = |n: &str| format!("{prefix}.{n}");
        check_course_offset(&f("max_course_offset_deg"), self.max_course_offset_deg)?;
        check::in_range(&f("max_speed_factor"), self.max_speed_factor, 0.0, 1.0)?;
        check::in_range(&f("max_scale"), self.max_scale, 1.0, 2.0)?;
        for (name, [lo, hi]) in [
            ("course_preference", self.course_preference),
            ("speed_preference", self.speed_preference),
        ] {
            check::in_range(&format!("{prefix}.{name}[0]"), lo, 0.01, 1.0)?;
            check::in_range(&format!("{prefix}.{name}[1]"), hi, 1.0, 100.0)?;
        }
        if !(self.params.is_null() || self.params.is_object()) {
            return Err(EnvError::invalid(
                f("params"),
                &self.params,
                "null or an object of the base planner's parameter overrides",
            ));
        }
        Ok(())
    }

    /// The base planner, built by `factory`; an unknown name or parameter is an error that says it
    /// is the residual's.
    /// In the `"preference"` mode a base that has no preferences is refused here, by its name.
    pub fn build(&self, factory: &dyn PilotFactory, prefix: &str) -> Result<Box<dyn Pilot>> {
        let mut pilot = factory
            .make(&self.base, &self.params)
            .map_err(|e| match e {
                EnvError::Unknown { kind, name, known } => EnvError::Unknown {
                    kind: format!("{kind} ({prefix}.base / {prefix}.params)"),
                    name,
                    known,
                },
                other => other.within(prefix),
            })?;
        if self.mode == ResidualMode::Preference {
            pilot.set_preference(&[1.0; PREFERENCES]).map_err(|_| {
                EnvError::invalid(
                    format!("{prefix}.base"),
                    format!("`{}` with {prefix}.mode = \"preference\"", self.base),
                    format!(
                        "a base planner whose cost has {PREFERENCES} preference weight groups \
                             (`sbmpc` and its presets), or {prefix}.mode = \"setpoint\""
                    ),
                )
            })?;
        }
        Ok(pilot)
    }
}

/// The number of preference factors the `"preference"` mode sets: one per action component.
pub const PREFERENCES: usize = 2;

/// Checks an env config's `residual` against its action and observation sections (the single-agent
/// and the fleet env's alike): its bounds, no set-point action kind with it, no base features
/// without it.
pub fn validate_sections(
    residual: Option<&ResidualConfig>,
    action: &ActionConfig,
    observation: &ObsConfig,
) -> Result<()> {
    match residual {
        Some(r) => {
            r.validate("residual")?;
            if action.kind == ActionKind::Setpoint {
                return Err(EnvError::invalid(
                    "action.kind",
                    "setpoint",
                    "continuous or discrete with `residual` (a residual corrects the base \
                     planner's set-point; leave `residual` null to pass set-points)",
                ));
            }
            Ok(())
        }
        None if observation.base_setpoint => Err(EnvError::invalid(
            "observation.base_setpoint",
            true,
            "false without `residual` (the features are the residual's base set-point; set \
             `residual` too)",
        )),
        None => Ok(()),
    }
}

/// The residual's state in an episode: the base planner and the set-point it gave at the present
/// state (module doc).
#[derive(Clone)]
pub struct Residual {
    /// `θ_r` `[rad]`.
    max_offset: f64,
    /// `σ`.
    speed_factor: f64,
    /// `κ − 1`, the gain of a positive `a₀` in the `"scale"` mode.
    scale_up: f64,
    /// The course mode.
    course: ResidualCourse,
    /// What the action acts on.
    mode: ResidualMode,
    /// `[lo, hi]` per action component of the `"preference"` mode.
    preference: [[f64; 2]; PREFERENCES],
    /// `Γ(ψ_b − ψ_LOS)` of the last decision: the planner's alteration from the LOS course `[rad]`.
    base_alteration: f64,
    pilot: Box<dyn Pilot>,
    /// The base set-point for the next simulation step.
    next: SetPoint,
    observed: Vec<Observed>,
}

impl Residual {
    /// A residual over `pilot` with the bounds of `cfg`.
    pub fn new(cfg: &ResidualConfig, pilot: Box<dyn Pilot>) -> Residual {
        Residual {
            max_offset: cfg.max_course_offset_deg.to_radians(),
            speed_factor: cfg.max_speed_factor,
            scale_up: cfg.max_scale - 1.0,
            course: cfg.course,
            mode: cfg.mode,
            preference: [cfg.course_preference, cfg.speed_preference],
            base_alteration: 0.0,
            pilot,
            next: SetPoint::new(0.0, 0.0),
            observed: Vec::new(),
        }
    }

    /// Starts an episode: the planner forgets its state (then [`Residual::decide`] at the first
    /// state).
    pub fn reset(&mut self) {
        self.pilot.reset();
        if self.mode == ResidualMode::Preference {
            // The zero action's factors; the base accepted them when it was built.
            let _ = self.pilot.set_preference(&[1.0; PREFERENCES]);
        }
    }

    /// Whether the action sets the base planner's preferences (`mode = "preference"`) rather than
    /// correcting its set-point.
    #[inline]
    pub fn prefers(&self) -> bool {
        self.mode == ResidualMode::Preference
    }

    /// The preference factors of the decoded action `a`: `hi^a` for `a > 0`, `lo^(−a)` for
    /// `a < 0`, exactly 1 for a zero component (module doc).
    #[inline]
    pub fn preference_factors(&self, a: [f64; 2]) -> [f64; PREFERENCES] {
        let w = |a: f64, [lo, hi]: [f64; 2]| {
            if a > 0.0 {
                hi.powf(a)
            } else if a < 0.0 {
                lo.powf(-a)
            } else {
                1.0
            }
        };
        [w(a[0], self.preference[0]), w(a[1], self.preference[1])]
    }

    /// Starts a decision step with the decoded action `a`: in the `"preference"` mode the base
    /// planner's preferences for its next decisions (module doc); nothing otherwise.
    pub fn prefer(&mut self, a: [f64; 2]) -> Result<()> {
        if self.prefers() {
            let f = self.preference_factors(a);
            self.pilot
                .set_preference(&f)
                .map_err(|e| e.within("residual"))?;
        }
        Ok(())
    }

    /// The planner decides at the present state of `world`, for its own ship (at the reset and
    /// after every simulation step).
    pub fn decide(&mut self, world: &World) {
        let mut observed = std::mem::take(&mut self.observed);
        world.fill_target_observations(&mut observed);
        self.decide_input(&world.own_input(&observed));
        self.observed = observed;
    }

    /// The planner decides on `input` (a fleet ship's, as the fleet's own pilots see it).
    pub fn decide_input(&mut self, input: &PilotInput) {
        self.next = self.pilot.decide(input);
        self.base_alteration = if self.next.psi_d.is_finite() && input.los.psi_d.is_finite() {
            wrap_pi(self.next.psi_d - input.los.psi_d)
        } else {
            0.0
        };
    }

    /// The observation buffer, lent out to build a [`PilotInput`] (give it back with
    /// [`Residual::give_back`]).
    pub fn take_buffer(&mut self) -> Vec<Observed> {
        std::mem::take(&mut self.observed)
    }

    /// Returns the buffer of [`Residual::take_buffer`].
    pub fn give_back(&mut self, buf: Vec<Observed>) {
        self.observed = buf;
    }

    /// The base set-point for the next simulation step.
    pub fn base(&self) -> SetPoint {
        self.next
    }

    /// The base planner's name.
    pub fn name(&self) -> String {
        self.pilot.name()
    }

    /// The course correction of the command `a₀` `[rad]`: `a₀ θ_r` (`"offset"`) or
    /// `(k − 1) Γ(ψ_b − ψ_LOS)` (`"scale"`).
    #[inline]
    pub fn course_offset(&self, a0: f64) -> f64 {
        match self.course {
            ResidualCourse::Offset => a0 * self.max_offset,
            ResidualCourse::Scale if a0 > 0.0 => a0 * self.scale_up * self.base_alteration,
            ResidualCourse::Scale => a0 * self.base_alteration,
        }
    }

    /// Whether the applied course offset follows the command under the action's rate limit (only
    /// in the `"offset"` mode).
    #[inline]
    pub fn rate_limited(&self) -> bool {
        self.course == ResidualCourse::Offset
    }

    /// The set-point of the base's next set-point corrected by the applied course offset `offset`
    /// `[rad]` and the speed command `a1` (module doc). A zero correction returns the base
    /// set-point's values unchanged (bit for bit).
    #[inline]
    pub fn setpoint(&self, offset: f64, a1: f64) -> SetPoint {
        let b = self.next;
        let psi_d = if offset == 0.0 {
            b.psi_d
        } else {
            b.psi_d + offset
        };
        let u_d = if a1 == 0.0 {
            b.u_d
        } else {
            b.u_d * (1.0 + a1 * self.speed_factor)
        };
        SetPoint::new(u_d, psi_d)
    }

    /// The command `[a₀, a₁] ∈ [−1, 1]²` closest to set-point `sp` on the base's next set-point:
    /// the inverse of [`Residual::setpoint`] without a rate limit, clipped to the box (0 for a
    /// non-finite part, or for the speed when the base speed or `σ` is 0).
    pub fn continuous_from_setpoint(&self, sp: SetPoint) -> [f64; 2] {
        let b = self.next;
        let scale = match self.course {
            ResidualCourse::Offset => self.max_offset,
            ResidualCourse::Scale => self.base_alteration,
        };
        let a0 = if sp.psi_d.is_finite() && b.psi_d.is_finite() && scale.abs() > 1e-9 {
            let r = wrap_pi(sp.psi_d - b.psi_d) / scale;
            match self.course {
                ResidualCourse::Scale if r > 0.0 && self.scale_up > 0.0 => r / self.scale_up,
                ResidualCourse::Scale if r > 0.0 => 0.0,
                _ => r,
            }
            .clamp(-1.0, 1.0)
        } else {
            0.0
        };
        let a1 = if sp.u_d.is_finite() && b.u_d > 0.0 && self.speed_factor > 0.0 {
            ((sp.u_d / b.u_d - 1.0) / self.speed_factor).clamp(-1.0, 1.0)
        } else {
            0.0
        };
        [a0, a1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pilot::CoreFactory;

    #[test]
    fn bad_fields_are_refused_by_name() {
        let bad = ResidualConfig {
            max_course_offset_deg: 0.0,
            ..Default::default()
        };
        let e = bad.validate("residual").unwrap_err().to_string();
        assert!(e.contains("residual.max_course_offset_deg"), "{e}");
        let bad = ResidualConfig {
            max_speed_factor: 1.5,
            ..Default::default()
        };
        let e = bad.validate("residual").unwrap_err().to_string();
        assert!(e.contains("residual.max_speed_factor"), "{e}");
        let bad = ResidualConfig {
            max_scale: 0.5,
            ..Default::default()
        };
        let e = bad.validate("residual").unwrap_err().to_string();
        assert!(e.contains("residual.max_scale"), "{e}");
        let bad = ResidualConfig {
            params: Value::from(3),
            ..Default::default()
        };
        let e = bad.validate("residual").unwrap_err().to_string();
        assert!(e.contains("residual.params"), "{e}");
        // The core's factory knows only `los`: the default base is unknown to it, and the error
        // says where the name came from.
        let e = ResidualConfig::default()
            .build(&CoreFactory, "residual")
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains("residual.base") && e.contains("sbmpc:improved"),
            "{e}"
        );
    }

    #[test]
    fn the_preference_factors_span_the_ranges_and_are_one_at_zero() {
        let cfg = ResidualConfig {
            base: "los".into(),
            mode: ResidualMode::Preference,
            ..Default::default()
        };
        // The core's `los` has no preferences: refused by the residual's field, naming the base.
        let e = cfg
            .build(&CoreFactory, "residual")
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains("residual.base") && e.contains("`los`") && e.contains("preference"),
            "{e}"
        );
        let r = Residual::new(&cfg, CoreFactory.make("los", &Value::Null).unwrap());
        assert!(r.prefers());
        // Zero is 1 exactly (also −0); ±1 the range's ends; ½ the square root of the upper end,
        // −½ of the lower (defaults: course [1/4, 16], speed [1/4, 4]).
        for z in [0.0, -0.0] {
            let f = r.preference_factors([z, z]);
            assert_eq!(f[0].to_bits(), 1f64.to_bits());
            assert_eq!(f[1].to_bits(), 1f64.to_bits());
        }
        assert_eq!(r.preference_factors([1.0, -1.0]), [16.0, 0.25]);
        assert_eq!(r.preference_factors([-1.0, 1.0]), [0.25, 4.0]);
        let h = r.preference_factors([0.5, -0.5]);
        assert!(
            (h[0] - 4.0).abs() < 1e-15 && (h[1] - 0.5).abs() < 1e-15,
            "{h:?}"
        );
        for (bad, field) in [
            (
                ResidualConfig {
                    course_preference: [0.25, 101.0],
                    ..cfg.clone()
                },
                "residual.course_preference[1]",
            ),
            (
                ResidualConfig {
                    speed_preference: [2.0, 4.0],
                    ..cfg.clone()
                },
                "residual.speed_preference[0]",
            ),
        ] {
            let e = bad.validate("residual").unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }

    #[test]
    fn the_correction_is_bounded_and_zero_passes_the_base_through() {
        let cfg = ResidualConfig {
            base: "los".into(),
            ..Default::default()
        };
        let mut r = Residual::new(&cfg, CoreFactory.make("los", &Value::Null).unwrap());
        r.next = SetPoint::new(6.0, -0.0);
        // Zero: the base's own values, the sign of a zero course included.
        let sp = r.setpoint(0.0, 0.0);
        assert_eq!(sp.u_d.to_bits(), 6.0f64.to_bits());
        assert_eq!(sp.psi_d.to_bits(), (-0.0f64).to_bits());
        // Full corrections: 30° and 1.5 / 0.5 times the base speed.
        assert!((r.course_offset(1.0) - 30f64.to_radians()).abs() < 1e-15);
        assert_eq!(r.setpoint(0.0, 1.0).u_d, 9.0);
        assert_eq!(r.setpoint(0.0, -1.0).u_d, 3.0);
        assert_eq!(r.setpoint(0.25, 0.0).psi_d, 0.25);
    }

    #[test]
    fn the_scale_mode_keeps_a_fraction_of_the_planners_alteration() {
        let cfg = ResidualConfig {
            base: "los".into(),
            course: ResidualCourse::Scale,
            ..Default::default()
        };
        let mut r = Residual::new(&cfg, CoreFactory.make("los", &Value::Null).unwrap());
        // The planner 40° to starboard of a LOS course of 350° (across the wrap).
        let los = 350f64.to_radians();
        r.next = SetPoint::new(6.0, 30f64.to_radians());
        r.base_alteration = wrap_pi(r.next.psi_d - los);
        assert!((r.base_alteration - 40f64.to_radians()).abs() < 1e-12);
        // −1 cancels the alteration (the LOS course), −0.5 halves it, +1 doubles it.
        let course =
            |a0: f64| wrap_pi(r.setpoint(r.course_offset(a0), 0.0).psi_d - los).to_degrees();
        assert!(course(-1.0).abs() < 1e-9);
        assert!((course(-0.5) - 20.0).abs() < 1e-9);
        assert!((course(1.0) - 80.0).abs() < 1e-9);
        // Zero passes the base through bit for bit, also for a port alteration (−0.0 offset).
        r.base_alteration = -0.3;
        let sp = r.setpoint(r.course_offset(0.0), 0.0);
        assert_eq!(sp.psi_d.to_bits(), r.next.psi_d.to_bits());
        assert!(!r.rate_limited());
        // The inverse: the LOS course is a₀ = −1; with no alteration there is nothing to scale.
        r.base_alteration = 40f64.to_radians();
        let a = r.continuous_from_setpoint(SetPoint::new(6.0, los));
        assert!((a[0] + 1.0).abs() < 1e-9, "{a:?}");
        r.base_alteration = 0.0;
        assert_eq!(r.continuous_from_setpoint(SetPoint::new(6.0, los))[0], 0.0);
        assert_eq!(r.course_offset(1.0), 0.0);
        // κ = 1.5: +1 keeps 1.5 times the alteration; κ = 1: a positive command changes nothing.
        let mut r = Residual::new(
            &ResidualConfig {
                max_scale: 1.5,
                ..cfg.clone()
            },
            CoreFactory.make("los", &Value::Null).unwrap(),
        );
        r.base_alteration = 40f64.to_radians();
        assert!((r.course_offset(1.0) - 20f64.to_radians()).abs() < 1e-12);
        assert!((r.course_offset(-1.0) + 40f64.to_radians()).abs() < 1e-12);
        r.next = SetPoint::new(6.0, 0.0);
        let a = r.continuous_from_setpoint(SetPoint::new(6.0, 10f64.to_radians()));
        assert!((a[0] - 0.5).abs() < 1e-9, "{a:?}");
        r.scale_up = 0.0;
        assert_eq!(r.course_offset(1.0), 0.0);
        assert_eq!(r.continuous_from_setpoint(SetPoint::new(6.0, 0.3))[0], 0.0);
    }
}
