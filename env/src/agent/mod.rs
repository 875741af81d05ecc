//! One learning agent: the state and logic of a ship steered by a policy, shared by the
//! single-agent env ([`crate::gym::GymEnv`], its own ship) and the fleet env
//! ([`crate::multi::MultiEnv`], every agent ship), so that a feature of the agent reaches both.
//!
//! * [`action`]: the action space and its map to a set-point ([`ActionMap`]).
//! * [`obs`]: the observation layout and its writer.
//! * [`sensed`]: the targets as the agent's sensors see them (its confirmed tracks), for the
//!   observation when its ship senses.
//! * [`residual`]: the residual action mode (a bounded correction of a base planner's set-point).
//! * [`AgentSections`]: the config sections every agent reads (decision period, action,
//!   observation, risk, reward, scoring, classifier) and their one validation.
//! * [`Agent`]: one agent's episode state: its action map, the decision step's accumulators, its
//!   reward state (with its encounter tracker) and its observation scratch.
//!
//! A decision step of an agent is, whichever world it sails in: [`Agent::begin`] with the decoded
//! action; at each simulation step [`Agent::setpoint`] before the world steps and
//! [`Agent::observe`] after; [`Agent::end`] for the reward terms; [`Agent::write_obs`].

pub mod action;
mod config;
pub mod obs;
pub mod residual;
pub mod sensed;

pub use action::{ActionConfig, ActionKind, ActionMap};
pub(crate) use config::agent_sections;
pub use config::{AgentSections, HasAgentSections};
pub use obs::ObsConfig;
pub use residual::{Residual, ResidualConfig, ResidualCourse, ResidualMode};

use crate::control::SetPoint;
use crate::error::Result;
use crate::frame::Vec2;
use crate::reward::{RewardState, RewardTerms, TargetAssessment};
use crate::sim::force_share;
use crate::world::ShipView;

/// What happened to an agent's ship in a decision step, as the reward reads it (each true only in
/// the step in which it first happened, except `timed_out`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StepEvents {
    /// Its hull first touched another ship's.
    pub collided: bool,
    /// It first reached its last waypoint.
    pub goal: bool,
    /// Its hull first touched land.
    pub grounded: bool,
    /// The step ends its episode by truncation.
    pub timed_out: bool,
}

/// One agent (module doc).
#[derive(Clone)]
pub struct Agent {
    map: ActionMap,
    reward: RewardState,
    /// The continuous equivalent of the last decision step's action (zeros after a reset).
    last_action: [f64; 2],
    /// The applied course offset `[rad]` (the action's rate limit: `action.max_offset_rate_deg_s`).
    offset: f64,
    /// Decision steps taken in the episode.
    steps: usize,
    /// The decision step's decoded action.
    a: [f64; 2],
    /// The decision step's action change from the previous one (0 at the first).
    change: f64,
    /// Simulation steps run in the decision step.
    ran: usize,
    /// Sum of `|F_y| / F_y,max` over them.
    rudder: f64,
    /// Scratch: the ranking of the other ships in the observation.
    order: Vec<usize>,
    /// Body-frame unit vectors of the observation's sector edges.
    sector_edges: Vec<Vec2>,
    /// Scratch: the targets as the sensors see them, and their tracks' quality (when sensing).
    seen: Vec<TargetAssessment>,
    quality: Vec<sensed::TrackQuality>,
}

impl Agent {
    /// A new agent of `s` with action map `map` (its ship's cruise speed resolved).
    pub fn new(s: &AgentSections, map: ActionMap) -> Agent {
        Agent {
            map,
            reward: RewardState::new(),
            last_action: [0.0; 2],
            offset: 0.0,
            steps: 0,
            a: [0.0; 2],
            change: 0.0,
            ran: 0,
            rudder: 0.0,
            order: Vec::new(),
            sector_edges: obs::sector_edges(s.observation.sectors),
            seen: Vec::new(),
            quality: Vec::new(),
        }
    }

    /// Starts an episode for the ship of `view`, with action map `map`.
    pub fn reset(&mut self, s: &AgentSections, map: ActionMap, view: &ShipView) {
        self.map = map;
        self.reward.reset(view, s.scoring, s.classifier, s.risk);
        self.last_action = [0.0; 2];
        self.offset = 0.0;
        self.steps = 0;
        self.order.clear();
        self.order.reserve(view.others.len());
    }

    /// The action map of the episode.
    pub fn map(&self) -> &ActionMap {
        &self.map
    }

    /// The reward state (encounter tracker, assessments).
    pub fn reward(&self) -> &RewardState {
        &self.reward
    }

    /// The reward state, mutably (to swap its tracker out at a reset).
    pub fn reward_mut(&mut self) -> &mut RewardState {
        &mut self.reward
    }

    /// The per-target assessments after the last reset or step.
    pub fn assessments(&self) -> &[TargetAssessment] {
        self.reward.assessments()
    }

    /// Decision steps taken in the episode.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Decodes (validates, clips) an action row into its continuous equivalent.
    pub fn decode(&self, action: &[f64]) -> Result<[f64; 2]> {
        self.map.normalise(action)
    }

    /// Starts a decision step with the decoded action `a`.
    pub fn begin(&mut self, a: [f64; 2]) {
        // The first decision step of an episode has no previous action to change from.
        self.change = if self.steps == 0 {
            0.0
        } else {
            self.map.change(self.last_action, a)
        };
        self.a = a;
        self.ran = 0;
        self.rudder = 0.0;
    }

    /// The set-point of the held action for LOS heading `psi_los` `[rad]`, rate-limited over `dt`.
    #[inline]
    pub fn setpoint(&mut self, psi_los: f64, dt: f64) -> SetPoint {
        self.map
            .setpoint_limited(self.a, psi_los, &mut self.offset, dt)
    }

    /// The set-point of the held action as a correction of the base planner's next set-point
    /// ([`residual`]), its course offset rate-limited over `dt` `[s]` in the `"offset"` course
    /// mode (applied as commanded in `"scale"`). In the `"preference"` mode the action has set the
    /// planner's preferences ([`Residual::prefer`]) and the base set-point is applied as it is.
    #[inline]
    pub fn residual_setpoint(&mut self, r: &Residual, dt: f64) -> SetPoint {
        if r.prefers() {
            return r.base();
        }
        let target = r.course_offset(self.a[0]);
        if r.rate_limited() {
            self.map.limit_offset(target, &mut self.offset, dt);
        } else {
            self.offset = target;
        }
        r.setpoint(self.offset, self.a[1])
    }

    /// Feeds one simulation step of the ship of `view` (just stepped): the rudder share and the
    /// encounter tracker.
    #[inline]
    pub fn observe(&mut self, view: &ShipView) {
        let lim = &view.config.vessel.actuator;
        self.rudder += force_share(view.own.tau[1], lim.fy_min, lim.fy_max);
        self.ran += 1;
        self.reward.observe(view);
    }

    /// Ends the decision step: the COLREGs assessment and the reward terms
    /// ([`RewardState::step`]) for the ship of `view` after the `events`.
    pub fn end(&mut self, s: &AgentSections, view: &ShipView, events: StepEvents) -> RewardTerms {
        let rudder = if self.ran > 0 {
            self.rudder / self.ran as f64
        } else {
            0.0
        };
        let terms = self.reward.step(
            view,
            s.reward,
            s.risk,
            self.ran,
            s.decision_steps,
            events.collided,
            events.goal,
            self.change,
            rudder,
            events.timed_out,
            events.grounded,
        );
        self.last_action = self.a;
        self.steps += 1;
        terms
    }

    /// Writes the observation of the ship of `view` into `out` (length [`obs::ObsConfig::dim`]);
    /// `duration` is the scenario's `[s]`. Its target slots hold the other ships as they are, or,
    /// when the ship senses ([`ShipView::sensing`]), its confirmed tracks ([`sensed`]); `base` the
    /// residual's next base set-point, if the agent has one (the observation's `base_*` features).
    pub fn write_obs(
        &mut self,
        s: &AgentSections,
        view: &ShipView,
        duration: f64,
        base: Option<SetPoint>,
        out: &mut [f32],
    ) {
        let inp = obs::ObsInputs {
            cfg: s.observation,
            base,
            last_action: self.last_action,
            duration,
            route_due: self.reward.route_due(),
            sector_edges: &self.sector_edges,
        };
        match view.sensing {
            None => obs::write(
                out,
                view,
                self.reward.assessments(),
                &[],
                &mut self.order,
                &inp,
            ),
            Some(sensing) => {
                sensed::assess_tracks(
                    view,
                    sensing,
                    self.reward.assessments(),
                    s.risk,
                    s.classifier,
                    &mut self.seen,
                    &mut self.quality,
                );
                obs::write(out, view, &self.seen, &self.quality, &mut self.order, &inp);
            }
        }
    }

    /// The targets of the last observation as the sensors saw them (one per confirmed track; empty
    /// under perfect sensing, whose targets are [`Agent::assessments`]).
    pub fn seen(&self) -> &[TargetAssessment] {
        &self.seen
    }
}
