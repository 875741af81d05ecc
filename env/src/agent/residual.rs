//! Residual actions: the action is a bounded correction of a base planner's set-point, so that the
//! zero action is exactly that planner.
//!
//! With `residual` set in the env config, the decoded action `[a₀, a₁] ∈ [−1, 1]²` (continuous, or
//! a discrete cell in the same coordinates) no longer steers relative to the LOS course at the
//! cruise speed but relative to the set-point `(ψ_b, u_b)` the base planner (`residual.base`, e.g.
//! `sbmpc:improved`) gives at every simulation step, from the world as [`crate::sim::simulate`]
//! shows it to a pilot (the own ship's sensors included):
//! * course: `ψ_d = ψ_b + δ`, `δ` the applied course offset, which follows the command
//!   `a₀ θ_r` (`θ_r = residual.max_course_offset_deg`) at most `action.max_offset_rate_deg_s` fast
//!   (the same first-order rate limit as the plain action's offset);
//! * speed: `u_d = u_b (1 + a₁ σ)`, `σ = residual.max_speed_factor` (a speed factor in
//!   `[1 − σ, 1 + σ]`; the surge controller's actuator limits bound what the hull does).
//!
//! So `a = 0` (with the offset at 0) passes the base set-point through bit for bit, and an episode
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

/// `{"base": "sbmpc:improved", "params": null, "max_course_offset_deg": 30, "max_speed_factor": 0.5}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ResidualConfig {
    /// The base planner: a policy name the env's pilot factory knows (through Python: `los`, `vo`,
    /// `sbg`, `sbmpc` and their presets). Default `sbmpc:improved`.
    pub base: String,
    /// Parameter overrides of the base planner (as a scenario's policy target takes them), or null.
    /// Default null.
    pub params: Value,
    /// `θ_r`, the course correction of `a₀ = ±1` `[deg]`, in (0, 180]. Default 30 (a correction
    /// that Rule 8(b) calls readily apparent when the agent uses it all, small beside the planner's
    /// own alterations of up to 90°).
    pub max_course_offset_deg: f64,
    /// `σ`, the speed correction of `a₁ = ±1` as a fraction of the base speed, in [0, 1]. Default 0.5
    /// (half to one and a half times the planner's speed).
    pub max_speed_factor: f64,
}

impl Default for ResidualConfig {
    fn default() -> Self {
        ResidualConfig {
            base: "sbmpc:improved".into(),
            params: Value::Null,
            max_course_offset_deg: 30.0,
            max_speed_factor: 0.5,
        }
    }
}

impl ResidualConfig {
    /// Checks the bounds (the base's name and parameters are checked by [`ResidualConfig::build`]).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let f = |n: &str| format!("{prefix}.{n}");
        check_course_offset(&f("max_course_offset_deg"), self.max_course_offset_deg)?;
        check::in_range(&f("max_speed_factor"), self.max_speed_factor, 0.0, 1.0)?;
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
    pub fn build(&self, factory: &dyn PilotFactory, prefix: &str) -> Result<Box<dyn Pilot>> {
        factory.make(&self.base, &self.params).map_err(|e| match e {
            EnvError::Unknown { kind, name, known } => EnvError::Unknown {
                kind: format!("{kind} ({prefix}.base / {prefix}.params)"),
                name,
                known,
            },
            other => other.within(prefix),
        })
    }
}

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
            pilot,
            next: SetPoint::new(0.0, 0.0),
            observed: Vec::new(),
        }
    }

    /// Starts an episode: the planner forgets its state (then [`Residual::decide`] at the first
    /// state).
    pub fn reset(&mut self) {
        self.pilot.reset();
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

    /// The course correction `a₀ θ_r` of the command `a₀` `[rad]`.
    #[inline]
    pub fn course_offset(&self, a0: f64) -> f64 {
        a0 * self.max_offset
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
        let a0 = if sp.psi_d.is_finite() && b.psi_d.is_finite() {
            (wrap_pi(sp.psi_d - b.psi_d) / self.max_offset).clamp(-1.0, 1.0)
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
}
