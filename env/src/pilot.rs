//! The interface between the world and whatever steers a vessel: a [`Pilot`] sees the vessel's own
//! state and path and the other vessels' observed states, and returns a [`SetPoint`] for the
//! low-level controller. Path following, VO, SBG and RL policies are all pilots.

use crate::control::{ControllerParams, SetPoint};
use crate::error::{EnvError, Result};
use crate::frame::Vec2;
use crate::guidance::{LosOutput, LosParams, Path};
use crate::obstacle::Polygon;
use crate::status::NavStatus;
use crate::vessel::{VesselParams, VesselState};

/// What a vessel observes of another vessel (the thesis's assumption 2: position, course, speed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observed {
    /// World index of the vessel: 0 is the own ship, `i + 1` is target `i`.
    pub id: usize,
    pub position: Vec2,
    /// Velocity over ground `[m/s]`.
    pub velocity: Vec2,
    /// Heading `[rad]`.
    pub heading: f64,
    /// Course over ground `[rad]`.
    pub course: f64,
    /// Speed over ground `[m/s]`.
    pub speed: f64,
    /// Hull length `[m]`.
    pub length: f64,
    /// Hull beam `[m]`.
    pub beam: f64,
    /// Navigational status (power-driven unless the scenario says otherwise; with Rule 18 it sets
    /// the observer's role, [`crate::status::responsibility`]).
    pub status: NavStatus,
}

impl Observed {
    /// The same observation with navigational status `status`.
    #[inline]
    pub fn with_status(mut self, status: NavStatus) -> Observed {
        self.status = status;
        self
    }
}

/// The observation of a vessel state.
#[inline]
pub fn observed(id: usize, s: &VesselState, v: &VesselParams) -> Observed {
    let velocity = s.velocity();
    let speed = velocity.norm();
    Observed {
        id,
        position: s.position(),
        velocity,
        heading: s.psi,
        course: if speed < 1e-9 {
            s.psi
        } else {
            velocity.y.atan2(velocity.x)
        },
        speed,
        length: v.length,
        beam: v.beam,
        status: NavStatus::PowerDriven,
    }
}

/// Everything a pilot is given each step.
#[derive(Debug, Clone, Copy)]
pub struct PilotInput<'a> {
    /// Simulation time `[s]`.
    pub t: f64,
    /// Step length `[s]`.
    pub dt: f64,
    /// The steered vessel's state.
    pub state: &'a VesselState,
    /// Its model parameters.
    pub vessel: &'a VesselParams,
    /// The gains of its low-level speed and heading controllers (the scenario's `controller`), so a
    /// pilot that predicts its own motion predicts the controller that will execute its set-points.
    pub controller: &'a ControllerParams,
    /// Its nominal path.
    pub path: &'a Path,
    /// The LOS parameters in force.
    pub los_params: &'a LosParams,
    /// Path-following guidance output for the current position along `path`.
    pub los: LosOutput,
    /// Its cruise speed `u_d` `[m/s]`.
    pub cruise_speed: f64,
    /// Every other vessel.
    pub others: &'a [Observed],
    /// The scenario's land and static obstacles (empty in open sea).
    pub land: &'a [Polygon],
}

/// A steering policy. Called once per simulation step; a pilot that decides less often keeps its
/// last set-point itself.
pub trait Pilot: Send + Sync {
    /// A short name, e.g. `los`, `vo:thesis`.
    fn name(&self) -> String;
    /// The set-point for this step.
    fn decide(&mut self, input: &PilotInput) -> SetPoint;
    /// Forget any internal state (called at episode start).
    fn reset(&mut self) {}
    /// A copy with the same parameters and state.
    fn clone_box(&self) -> Box<dyn Pilot>;
    /// Optional internal state for plots and debugging (VO cones, SBG waypoints...), as JSON.
    fn debug_state(&self) -> serde_json::Value {
        serde_json::Value::Null
    }
    /// The parameters in force (a preset with its overrides), as JSON; an empty object for a pilot
    /// without parameters.
    fn params(&self) -> serde_json::Value {
        serde_json::Value::Object(serde_json::Map::new())
    }
    /// Sets the pilot's preferences for its next decisions: `factors[j]` (finite, > 0) multiplies
    /// the `j`-th group of weights of the pilot's own cost, which the pilot documents; all factors
    /// 1 is its own cost, bit for bit. The residual's `"preference"` mode (the env's
    /// `agent/residual.rs`, a layer above this one) sets them from the agent's action, so the
    /// pilot keeps its own safety assessment and the agent only moves what it prefers among its
    /// candidates. A pilot without such weights refuses (the default), naming itself; so does one
    /// given the wrong number of factors or a factor that is not finite and positive.
    fn set_preference(&mut self, factors: &[f64]) -> Result<()> {
        let _ = factors;
        Err(EnvError::invalid(
            "preference",
            format!("pilot `{}`", self.name()),
            "a pilot whose cost has preference weights (the baselines' `sbmpc` and its presets)",
        ))
    }
}

impl Clone for Box<dyn Pilot> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// Pure LOS path following at cruise speed: the reference method.
#[derive(Debug, Clone, Default)]
pub struct PathFollowing;

impl Pilot for PathFollowing {
    fn name(&self) -> String {
        "los".into()
    }

    fn decide(&mut self, input: &PilotInput) -> SetPoint {
        SetPoint::new(input.cruise_speed, input.los.psi_d)
    }

    fn clone_box(&self) -> Box<dyn Pilot> {
        Box::new(self.clone())
    }
}

/// Builds pilots by name (for reactive targets in scenarios and for the front ends).
pub trait PilotFactory: Sync {
    /// `name` such as `los`, `vo`, `vo:improved`; `params` a JSON object of overrides (or null).
    fn make(&self, name: &str, params: &serde_json::Value) -> Result<Box<dyn Pilot>>;
    /// The names this factory knows, for error messages.
    fn known(&self) -> Vec<String>;
}

/// A pilot factory that can be shared across threads.
pub type SharedFactory = std::sync::Arc<dyn PilotFactory + Send + Sync>;

/// The core's own factory: knows only `los`.
#[derive(Debug, Clone, Copy, Default)]
pub struct CoreFactory;

impl PilotFactory for CoreFactory {
    fn make(&self, name: &str, params: &serde_json::Value) -> Result<Box<dyn Pilot>> {
        match name {
            "los" => {
                if !(params.is_null() || params.as_object().is_some_and(|o| o.is_empty())) {
                    return Err(EnvError::invalid(
                        "policy.params",
                        params,
                        "no parameters for `los`",
                    ));
                }
                Ok(Box::new(PathFollowing))
            }
            _ => Err(EnvError::Unknown {
                kind: "policy".into(),
                name: name.into(),
                known: self.known().join(", "),
            }),
        }
    }

    fn known(&self) -> Vec<String> {
        vec!["los".into()]
    }
}
