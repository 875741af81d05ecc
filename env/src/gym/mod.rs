//! The Rust core of the Gymnasium environment: [`GymEnv`] (one episode at a time) and
//! [`BatchEnv`] (N envs stepped in parallel into caller-owned buffers: [`crate::batch`]).
//!
//! * [`EnvConfig`] (serde): the episode source, the decision period, and the action, observation,
//!   risk and reward settings.
//! * Actions ([`action`]): a course offset on the LOS heading and a speed command in `[−1, 1]²`, or
//!   a discrete grid; the zero action is pure path following at cruise speed. With `residual`
//!   ([`crate::agent::residual`]) the same action corrects a base planner's set-point instead, and
//!   the zero action is that planner.
//! * Observations ([`obs`]): a flat `f32` vector with a name and bounds for every index.
//! * Reward: [`crate::reward`].
//!
//! The own ship is an [`Agent`] ([`crate::agent`]: action map, decision step, reward state,
//! observation), as every agent ship of the fleet env is.

pub(crate) mod batch;
pub mod config;

pub use crate::agent::{action, obs};

use std::sync::Arc;

use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

pub use crate::batch::{Autoreset, BatchBuffers};
pub use crate::pilot::SharedFactory;
pub use action::{ActionConfig, ActionKind, ActionMap};
pub use batch::{BatchEnv, PARALLEL_FROM};
pub use config::{EnvConfig, FixedSource, ImazuSource, ListSource, SourceConfig, ThesisSource};
pub use obs::{
    Feature, ObsConfig, OWN_DIM, OWN_FEATURES, SECTOR_FEATURE, TARGET_DIM, TARGET_FEATURES,
};

use crate::agent::{Agent, HasAgentSections, Residual, StepEvents};
use crate::control::SetPoint;
use crate::encounter::Classifier;
use crate::error::{EnvError, Result};
use crate::pilot::{CoreFactory, Observed, Pilot, PilotFactory};
use crate::presets::{self, IMAZU_CASES, THESIS_NAMES};
use crate::reward::{RewardTerms, TargetAssessment};
use crate::scenario::Scenario;
use crate::scoring::{self, ColregsReport, EncounterTracker};
use crate::sim::{Episode, RecordConfig, Runner};
use crate::world::{Contact, World};

/// The result of one [`GymEnv::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutcome {
    /// The reward, `terms.total()`.
    pub reward: f64,
    /// Its weighted terms.
    pub terms: RewardTerms,
    /// The episode ended on collision, grounding or goal (Gymnasium `terminated`).
    pub terminated: bool,
    /// The scenario's duration ran out first (Gymnasium `truncated`).
    pub truncated: bool,
    /// Hull contact with a target happened (this step or before).
    pub collision: bool,
    /// The own ship has reached its last waypoint.
    pub goal: bool,
    /// The own hull touched land (this step or before).
    pub grounding: bool,
}

/// Where the env is in its episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Never reset: `step` is refused.
    NeedsReset,
    /// In an episode.
    Running,
    /// The episode ended (terminated or truncated): `step` is refused until `reset`.
    Done,
}

/// The RNG's full state: its seed and its position in the stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct RngState {
    pub seed: [u8; 32],
    /// The word position, as `[high, low]` 64-bit halves.
    pub word_pos: [u64; 2],
}

impl RngState {
    fn of(rng: &ChaCha8Rng) -> RngState {
        let p = rng.get_word_pos();
        RngState {
            seed: rng.get_seed(),
            word_pos: [(p >> 64) as u64, p as u64],
        }
    }

    fn rng(&self) -> ChaCha8Rng {
        let mut r = ChaCha8Rng::from_seed(self.seed);
        r.set_word_pos((u128::from(self.word_pos[0]) << 64) | u128::from(self.word_pos[1]));
        r
    }
}

/// A serialisable image of a [`GymEnv`], restored by replay: the config, the RNG as it was before
/// the last reset drew its scenario, that reset's forced case, the actions since, and the RNG now.
/// [`GymEnv::restore`] replays them and is bit-identical to the original. The previous episode's
/// record ([`GymEnv::last_episode`]) is not part of it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvSnapshot {
    pub config: EnvConfig,
    pub status: Status,
    pub rng_before_reset: RngState,
    pub forced_case: Option<usize>,
    pub actions: Vec<[f64; 2]>,
    pub rng_now: RngState,
}

impl EnvSnapshot {
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a snapshot always serialises")
    }

    pub fn from_json(text: &str) -> Result<EnvSnapshot> {
        serde_json::from_str(text).map_err(|e| EnvError::Parse {
            what: "env snapshot".into(),
            message: e.to_string(),
        })
    }
}

/// The prebuilt scenarios of the imazu and thesis sources.
#[derive(Debug, Default)]
struct Presets {
    imazu: Vec<Scenario>,
    thesis: Vec<Scenario>,
}

/// One Gymnasium environment.
///
/// An episode is run by the project's one [`Runner`] (the same that [`crate::sim::simulate`]
/// uses), so its record is a [`crate::sim::Episode`].
///
/// [`GymEnv::step`] runs this pipeline:
/// 1. decode the action (validate, clip) into a held command: course offset and speed, or a
///    set-point;
/// 2. for each of `decision_steps` simulation steps, stopping early on contact, goal or the time
///    limit: the set-point (`u_d`, `ψ_LOS + offset`, the LOS heading of the current position; with
///    `residual`, the base planner's set-point corrected) and `Runner::step`, in which 3. the
///    targets act and every vessel's controller gives τ and is integrated, then 4. LOS
///    bookkeeping, the contact check, the check that every state is finite (an error ends the
///    episode: see [`GymEnv::step`]) and the record; with `residual`, the base planner then
///    decides at the new state (the set-point of the next simulation step);
/// 5. COLREGs assessment: the encounter tracker has seen every simulation step; CPA, risk and the
///    roles' penalties from it ([`RewardState::step`]);
/// 6. reward terms;
/// 7. termination (collision, grounding, or goal when the scenario stops there) and truncation (duration),
///    decided before 6. reads them (the `timeout` term);
/// 8. the history sample and the observation.
#[derive(Clone)]
pub struct GymEnv {
    config: Arc<EnvConfig>,
    factory: SharedFactory,
    presets: Arc<Presets>,
    rng: ChaCha8Rng,
    rng_before_reset: RngState,
    forced_case: Option<usize>,
    scenario: Scenario,
    run: Runner,
    /// The own ship's agent.
    agent: Agent,
    /// The residual action mode's base planner (`residual` in the config), if any.
    residual: Option<Residual>,
    status: Status,
    /// The actions of the present episode, as given (validated, before clipping).
    actions: Vec<[f64; 2]>,
    last_episode: Episode,
    last_actions: Vec<[f64; 2]>,
    /// The encounter tracker of the episode before the last reset (for its report).
    last_tracker: EncounterTracker,
    observed: Vec<Observed>,
}

impl GymEnv {
    /// A new env with the core's pilot factory (policy-driven targets: `los` only). It starts
    /// un-reset, with its RNG seeded with 0.
    pub fn new(config: EnvConfig) -> Result<GymEnv> {
        GymEnv::with_factory(config, Arc::new(CoreFactory))
    }

    /// A new env whose policy-driven targets (and the residual's base planner) are built by
    /// `factory`.
    pub fn with_factory(config: EnvConfig, factory: SharedFactory) -> Result<GymEnv> {
        config.validate()?;
        let residual = match &config.residual {
            Some(r) => Some(Residual::new(r, r.build(&*factory, "residual")?)),
            None => None,
        };
        let presets = Arc::new(build_presets(&config)?);
        let config = Arc::new(config);
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let rng_before_reset = RngState::of(&rng);
        let scenario = draw(&config, &presets, &mut rng, None)?;
        let run = runner(&config, &scenario, &*factory, &mut Episode::default())?;
        let map = action_map(&config, &scenario, &run.world().config.vessel);
        let agent = Agent::new(&config.agent_sections(), map);
        let last_episode = run.episode().clone();
        let last_tracker = EncounterTracker::new(&config.scoring, config.classifier, 0);
        let mut env = GymEnv {
            config,
            factory,
            presets,
            rng: rng_before_reset.rng(),
            rng_before_reset,
            forced_case: None,
            scenario,
            run,
            agent,
            residual,
            status: Status::NeedsReset,
            actions: Vec::new(),
            last_episode,
            last_actions: Vec::new(),
            last_tracker,
            observed: Vec::new(),
        };
        env.begin_episode();
        env.status = Status::NeedsReset;
        Ok(env)
    }

    /// Re-seeds the RNG stream; the next reset without a seed draws from it.
    pub fn set_rng_seed(&mut self, seed: u64) {
        self.rng = ChaCha8Rng::seed_from_u64(seed);
    }

    pub fn config(&self) -> &EnvConfig {
        &self.config
    }

    /// Length of the observation vector.
    pub fn obs_dim(&self) -> usize {
        self.config.observation.dim()
    }

    /// Length of the action vector (2 continuous, 1 discrete).
    pub fn action_dim(&self) -> usize {
        self.config.action.dim()
    }

    /// The name of every observation index.
    pub fn obs_names(&self) -> Vec<String> {
        obs::names(&self.config.observation)
    }

    /// Observation lower bounds.
    pub fn obs_low(&self) -> Vec<f32> {
        obs::low(&self.config.observation)
    }

    /// Observation upper bounds.
    pub fn obs_high(&self) -> Vec<f32> {
        obs::high(&self.config.observation)
    }

    /// Starts an episode. `seed` re-seeds the RNG (`ChaCha8Rng::seed_from_u64`); without one the
    /// RNG's stream continues. The scenario is drawn from it; `case` forces an Imazu case (1..=22)
    /// or a thesis situation (1..=5, in the order of `presets::THESIS_NAMES`). Writes the first
    /// observation into `obs`. The finished episode's record moves to [`GymEnv::last_episode`].
    /// On an error the env is unchanged.
    pub fn reset(&mut self, seed: Option<u64>, case: Option<usize>, obs: &mut [f32]) -> Result<()> {
        self.check_obs_len(obs)?;
        check_case(&self.config, case)?;
        let mut rng = match seed {
            Some(s) => ChaCha8Rng::seed_from_u64(s),
            None => self.rng.clone(),
        };
        let before = RngState::of(&rng);
        let scenario = draw(&self.config, &self.presets, &mut rng, case)?;
        // The new record reuses the memory of the record before last (the last stays readable).
        let recycled = if self.status != Status::NeedsReset {
            &mut self.last_episode
        } else {
            &mut Episode::default()
        };
        let run = runner(&self.config, &scenario, &*self.factory, recycled)?;
        self.rng = rng;
        self.rng_before_reset = before;
        self.forced_case = case;
        self.scenario = scenario;
        let mut old = std::mem::replace(&mut self.run, run);
        if self.status != Status::NeedsReset {
            old.finish();
            self.last_episode = old.into_episode();
            std::mem::swap(&mut self.actions, &mut self.last_actions);
            self.agent.reward_mut().swap_tracker(&mut self.last_tracker);
        }
        self.begin_episode();
        self.write_obs(obs);
        Ok(())
    }

    /// Resets the episode state for the freshly built `self.run`.
    fn begin_episode(&mut self) {
        let map = action_map(
            &self.config,
            &self.scenario,
            &self.run.world().config.vessel,
        );
        let c = &self.config;
        let world = self.run.world();
        self.agent.reset(&c.agent_sections(), map, &world.view());
        if let Some(r) = &mut self.residual {
            r.reset();
            r.decide(world);
        }
        let k = world.targets.len();
        self.actions.clear();
        self.actions
            .reserve(self.run.n_steps() / c.decision_steps + 2);
        self.observed.clear();
        self.observed.reserve(k);
        self.status = Status::Running;
    }

    /// Advances one decision step (the pipeline in the type's doc) and writes the observation into
    /// `obs`. A non-finite action, a wrong length, or a step outside a running episode is an error
    /// and leaves the env untouched. A state that stops being finite (the integration diverged:
    /// extreme parameters or a `dt_s` too long for them) is an error naming the ship, the time and
    /// the state ([`World::check_finite`]), raised before any reward or observation is made of
    /// it: `obs` is left as it was, the episode has ended (its record stops at the last finite
    /// sample) and `step` is refused until `reset`.
    pub fn step(&mut self, action: &[f64], obs: &mut [f32]) -> Result<StepOutcome> {
        self.check_obs_len(obs)?;
        match self.status {
            Status::Running => {}
            Status::NeedsReset => {
                return Err(EnvError::invalid(
                    "step",
                    "before the first reset",
                    "call reset first",
                ))
            }
            Status::Done => {
                return Err(EnvError::invalid(
                    "step",
                    "after the episode ended",
                    "call reset to start a new episode",
                ))
            }
        }
        // 1. Decode the action.
        let a = self.agent.decode(action)?;
        let raw = [action[0], action.get(1).copied().unwrap_or(0.0)];
        let stop_at_goal = self.scenario.stop_at_goal;
        let had_contact = self.run.world().contact.is_some();
        let had_grounding = self.run.world().grounding.is_some();
        let had_goal = self.run.world().goal_reached();
        if let Some(r) = &mut self.residual {
            // With `residual.mode = "preference"`, the planner's preferences for its next decisions.
            r.prefer(a)?;
        }
        self.agent.begin(a);

        // 2-4. Simulation steps with the command held.
        let decision_steps = self.config.decision_steps;
        let mut ran = 0;
        let dt = self.run.world().config.dt;
        while ran < decision_steps && self.run.outcome().is_none() {
            let sp = match &self.residual {
                Some(r) => self.agent.residual_setpoint(r, dt),
                None => {
                    let psi_los = self.run.world().own_guide.los_out.psi_d;
                    self.agent.setpoint(psi_los, dt)
                }
            };
            if let Err(e) = self.run.step(sp) {
                // A diverged integration ends the episode here, before anything reads the state:
                // no reward or observation is made of it, and `step` is refused until `reset`.
                self.status = Status::Done;
                return Err(e);
            }
            if let Some(r) = &mut self.residual {
                // The base decides at the new state, as `simulate` asks a pilot before each step.
                r.decide(self.run.world());
            }
            self.agent.observe(&self.run.world().view());
            ran += 1;
        }
        let world = self.run.world();
        let collision = world.contact.is_some();
        let grounding = world.grounding.is_some();
        let goal = world.goal_reached();

        // 7. Termination and truncation, decided first: the reward's `timeout` term reads them.
        let terminated = collision || grounding || (stop_at_goal && goal);
        let truncated = !terminated && world.step_count >= self.run.n_steps();

        // 5-6. COLREGs assessment and reward terms.
        let events = StepEvents {
            collided: collision && !had_contact,
            goal: goal && !had_goal,
            grounded: grounding && !had_grounding,
            timed_out: truncated,
        };
        let terms = self
            .agent
            .end(&self.config.agent_sections(), &world.view(), events);

        // 7. (continued) An ended episode refuses further steps until reset.
        if terminated || truncated {
            self.status = Status::Done;
            self.run.finish();
        }

        // 8. History and observation.
        self.actions.push(raw);
        self.write_obs(obs);
        Ok(StepOutcome {
            reward: terms.total(),
            terms,
            terminated,
            truncated,
            collision,
            goal,
            grounding,
        })
    }

    fn check_obs_len(&self, obs: &[f32]) -> Result<()> {
        let d = self.obs_dim();
        if obs.len() == d {
            Ok(())
        } else {
            Err(EnvError::invalid(
                "obs",
                format!("a buffer of {} value(s)", obs.len()),
                format!("{d} value(s)"),
            ))
        }
    }

    fn write_obs(&mut self, out: &mut [f32]) {
        self.agent.write_obs(
            &self.config.agent_sections(),
            &self.run.world().view(),
            self.scenario.duration_s,
            self.base_setpoint(),
            out,
        );
    }

    /// The residual base planner's set-point for the next simulation step (the one the zero action
    /// applies), or `None` without `residual`.
    pub fn base_setpoint(&self) -> Option<SetPoint> {
        self.residual.as_ref().map(Residual::base)
    }

    /// Writes the current observation into `obs` without stepping.
    pub fn observe(&mut self, obs: &mut [f32]) -> Result<()> {
        self.check_obs_len(obs)?;
        self.write_obs(obs);
        Ok(())
    }

    /// The env action nearest to set-point `sp` in the present state (see
    /// [`ActionMap::action_from_setpoint`]), written into `action` (length [`GymEnv::action_dim`]).
    /// With `residual`, the command is the correction of the base's next set-point toward `sp`;
    /// in the `"preference"` mode there is none (the action sets the planner's preferences, not a
    /// set-point), and this is an error.
    pub fn action_from_setpoint(&self, sp: SetPoint, action: &mut [f64]) -> Result<()> {
        let map = self.agent.map();
        match &self.residual {
            Some(r) if r.prefers() => Err(EnvError::invalid(
                "residual.mode",
                "\"preference\"",
                "\"setpoint\" to turn a set-point (a pilot's or a demonstration's) into an action: \
                 a preference action sets the base planner's cost weights, and no set-point has \
                 one inverse",
            )),
            Some(r) => map.write_continuous(r.continuous_from_setpoint(sp), action),
            None => map.action_from_setpoint(sp, self.run.world().own_guide.los_out.psi_d, action),
        }
    }

    /// Asks `pilot` for its set-point in the present world (as `sim::simulate` would) and writes the
    /// nearest env action into `action`. The caller resets the pilot at each episode start.
    pub fn pilot_action(&mut self, pilot: &mut dyn Pilot, action: &mut [f64]) -> Result<()> {
        let world = self.run.world();
        world.fill_target_observations(&mut self.observed);
        let sp = pilot.decide(&world.own_input(&self.observed));
        self.action_from_setpoint(sp, action)
    }

    pub fn status(&self) -> Status {
        self.status
    }

    /// The world of the present episode.
    pub fn world(&self) -> &World {
        self.run.world()
    }

    /// The scenario of the present episode.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The per-target COLREGs assessments after the last reset or step.
    pub fn assessments(&self) -> &[TargetAssessment] {
        self.agent.assessments()
    }

    /// Whether the route is due after the last reset or step (the `route_due` observation
    /// feature: no target engaged and closing; [`crate::reward`]'s module doc).
    pub fn route_due(&self) -> bool {
        self.agent.reward().route_due()
    }

    /// The action map of the present episode (speeds resolved).
    pub fn action_map(&self) -> &ActionMap {
        self.agent.map()
    }

    /// The present episode's record (closed once the episode has ended).
    pub fn history(&self) -> &Episode {
        self.run.episode()
    }

    /// The actions taken in the present episode.
    pub fn history_actions(&self) -> &[[f64; 2]] {
        &self.actions
    }

    /// The record of the episode before the last reset (empty before the second reset); with
    /// same-step autoreset this is the episode that has just ended.
    pub fn last_episode(&self) -> &Episode {
        &self.last_episode
    }

    /// The actions of [`GymEnv::last_episode`].
    pub fn last_actions(&self) -> &[[f64; 2]] {
        &self.last_actions
    }

    /// The first hull contact of the present episode.
    pub fn contact(&self) -> Option<Contact> {
        self.run.world().contact
    }

    /// The COLREGs report of the present episode so far (`last`: of the episode before the last
    /// reset), under the env's `scoring` config. With the reference's classifier (`two_angle`, the
    /// default) it is the online encounter tracker's, which has seen every simulation step, so no
    /// record is needed; with the thesis classifier the record is scored (`record_tracks` needed).
    /// Either way it equals [`crate::scoring::score_episode`] on a full record.
    pub fn colregs_report(&self, last: bool) -> Result<ColregsReport> {
        let (tracker, ep) = if last {
            (&self.last_tracker, &self.last_episode)
        } else {
            (self.agent.reward().tracker(), self.run.episode())
        };
        let contact = ep.collision.map(|c| c.target);
        if self.config.classifier == Classifier::TwoAngle {
            scoring::report(tracker, contact)
        } else if self.config.record_tracks && !ep.is_empty() {
            scoring::score_episode(ep, &self.config.scoring)
        } else {
            Err(EnvError::invalid(
                "record_tracks",
                false,
                "true, to score an episode whose roles are frozen by the thesis classifier \
                 (the report uses the reference's two-angle classifier)",
            ))
        }
    }

    /// A serialisable image of the env (see [`EnvSnapshot`]).
    pub fn snapshot(&self) -> EnvSnapshot {
        EnvSnapshot {
            config: (*self.config).clone(),
            status: self.status,
            rng_before_reset: self.rng_before_reset,
            forced_case: self.forced_case,
            actions: self.actions.clone(),
            rng_now: RngState::of(&self.rng),
        }
    }

    /// Rebuilds an env from a snapshot by replaying its reset and actions; bit-identical to the env
    /// it was taken from.
    pub fn restore(snap: &EnvSnapshot, factory: SharedFactory) -> Result<GymEnv> {
        let mut env = GymEnv::with_factory(snap.config.clone(), factory)?;
        if snap.status != Status::NeedsReset {
            let mut obs = vec![0.0; env.obs_dim()];
            env.rng = snap.rng_before_reset.rng();
            env.reset(None, snap.forced_case, &mut obs)?;
            for (i, a) in snap.actions.iter().enumerate() {
                let a = &a[..env.action_dim()];
                env.step(a, &mut obs).map_err(|e| EnvError::InvalidValue {
                    field: format!("snapshot.actions[{i}]"),
                    value: format!("{a:?}"),
                    allowed: format!("an action the replayed episode accepts ({e})"),
                })?;
            }
            if env.status != snap.status {
                return Err(EnvError::invalid(
                    "snapshot.status",
                    format!("{:?}", snap.status),
                    format!("the status of the replay ({:?})", env.status),
                ));
            }
        }
        env.rng = snap.rng_now.rng();
        Ok(env)
    }

    /// The snapshot as JSON (for pickling).
    pub fn snapshot_json(&self) -> String {
        self.snapshot().to_json()
    }

    /// Restores from [`GymEnv::snapshot_json`] text.
    pub fn restore_json(text: &str, factory: SharedFactory) -> Result<GymEnv> {
        GymEnv::restore(&EnvSnapshot::from_json(text)?, factory)
    }
}

/// The runner of an episode of `s` under `config`'s record settings, recording into `buffers`'
/// memory (see [`Runner::reusing`]).
fn runner(
    config: &EnvConfig,
    s: &Scenario,
    factory: &dyn PilotFactory,
    buffers: &mut Episode,
) -> Result<Runner> {
    let record = RecordConfig {
        tracks: config.record_tracks,
        every: config.record_every,
    };
    Runner::reusing(s, factory, "env".into(), record, buffers)
}

/// The action map for scenario `s` with own hull `own` (the world's, resolved from `s`).
fn action_map(config: &EnvConfig, s: &Scenario, own: &crate::vessel::VesselParams) -> ActionMap {
    ActionMap::new(
        &config.action,
        s.own_ship.cruise_speed_mps,
        own.max_surge_speed(),
    )
}

fn build_presets(config: &EnvConfig) -> Result<Presets> {
    let mut p = Presets::default();
    match &config.source {
        SourceConfig::Imazu(i) => {
            for case in 1..=IMAZU_CASES {
                p.imazu
                    .push(presets::imazu(case, i.own_speed_mps, i.meeting_time_s)?);
            }
        }
        SourceConfig::Thesis(_) => {
            for name in THESIS_NAMES {
                p.thesis.push(presets::thesis(name)?);
            }
        }
        SourceConfig::Random(_) | SourceConfig::Fixed(_) | SourceConfig::List(_) => {}
    }
    Ok(p)
}

fn check_case(config: &EnvConfig, case: Option<usize>) -> Result<()> {
    let Some(c) = case else { return Ok(()) };
    let n = match &config.source {
        SourceConfig::Imazu(_) => IMAZU_CASES,
        SourceConfig::Thesis(_) => THESIS_NAMES.len(),
        SourceConfig::List(l) => l.scenarios.len(),
        SourceConfig::Random(_) | SourceConfig::Fixed(_) => {
            return Err(EnvError::invalid(
                "case",
                c,
                "no case for a random or fixed source (only imazu 1..=22, thesis 1..=5, list 1..=its length)",
            ))
        }
    };
    if c < 1 || c > n {
        return Err(EnvError::invalid("case", c, format!("1..={n}")));
    }
    Ok(())
}

/// Draws the scenario of an episode from `rng`, with the config's `sensors` if it has them; their
/// `sensors_seed` is the episode's own ([`crate::sensing::episode_seed`] of `rng` before the draw,
/// which does not advance it), so each episode's sensor noise is its own and the same for the same
/// reset seed.
fn draw(
    config: &EnvConfig,
    presets: &Presets,
    rng: &mut ChaCha8Rng,
    case: Option<usize>,
) -> Result<Scenario> {
    let seed = crate::sensing::episode_seed(rng);
    let mut s = draw_source(config, presets, rng, case)?;
    if let Some(sensors) = config.sensors {
        s.sensors = sensors;
        if !sensors.is_perfect() {
            s.sensors_seed = seed;
        }
    }
    Ok(s)
}

/// The scenario of the config's source.
fn draw_source(
    config: &EnvConfig,
    presets: &Presets,
    rng: &mut ChaCha8Rng,
    case: Option<usize>,
) -> Result<Scenario> {
    match &config.source {
        SourceConfig::Random(r) => presets::random(rng.next_u64(), r),
        SourceConfig::Imazu(i) => {
            let c = match case.or(i.case) {
                Some(c) => c,
                None => rng.gen_range(1..=IMAZU_CASES),
            };
            Ok(presets.imazu[c - 1].clone())
        }
        SourceConfig::Thesis(t) => {
            let idx = match (case, &t.name) {
                (Some(c), _) => c - 1,
                (None, Some(n)) => THESIS_NAMES
                    .iter()
                    .position(|x| x == n)
                    .ok_or_else(|| EnvError::invalid("source.name", n, THESIS_NAMES.join(", ")))?,
                (None, None) => rng.gen_range(0..THESIS_NAMES.len()),
            };
            Ok(presets.thesis[idx].clone())
        }
        SourceConfig::Fixed(f) => Ok(f.scenario.clone()),
        SourceConfig::List(l) => {
            if let Some(c) = case {
                return Ok(l.scenarios[c - 1].clone());
            }
            // The share's draw only when it is in play, so a list without it draws as a plain one.
            if l.random_share > 0.0 && rng.gen::<f64>() < l.random_share {
                return presets::random(rng.next_u64(), &l.random);
            }
            Ok(l.scenarios[rng.gen_range(0..l.scenarios.len())].clone())
        }
    }
}
