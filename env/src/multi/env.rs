//! [`MultiEnv`]: one fleet episode at a time, every agent ship acting, observing and rewarded as the
//! single-agent env's own ship is.

use std::sync::Arc;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::config::MultiConfig;
use super::fleet::{Departure, Fleet};
use super::scenario::{Driver, FleetScenario, MAX_SHIPS};
use crate::agent::{ActionMap, Agent, HasAgentSections, Residual, StepEvents};
use crate::batch::{check_len, BatchBuffers, RowEvents};
use crate::control::SetPoint;
use crate::error::{EnvError, Result};
use crate::frame::Vec2;
use crate::pilot::SharedFactory;
use crate::reward::{RewardState, RewardTerms, TargetAssessment, N_TERMS};
use crate::scoring::{self, ColregsReport};

/// The caller-owned output buffers of one [`MultiEnv`] step or reset: the single-agent batch's
/// [`BatchBuffers`] with one row per agent slot (the order of [`MultiEnv::agent_ships`]; a zero
/// observation for a slot not in the episode; terminated: collision, grounding or arrival,
/// truncated: the duration ran out).
pub type MultiBuffers<'a> = BatchBuffers<'a>;

/// How an agent's part of the episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Finish {
    /// Its hull touched ship `with` (fleet index).
    Collision { with: usize },
    /// It reached its last waypoint.
    Arrival,
    /// Its hull touched land: obstacle `obstacle` of the scenario.
    Grounding { obstacle: usize },
    /// The duration ran out.
    Timeout,
}

/// One agent slot: its ship, where it is in the episode, and its [`Agent`].
#[derive(Clone)]
struct Slot {
    /// Its fleet index (the `N` of `ship_N`).
    ship: usize,
    /// In the episode and not finished.
    active: bool,
    /// In the present episode at all (a source's episodes may have fewer ships than slots).
    in_episode: bool,
    finish: Option<Finish>,
    agent: Agent,
    /// Its residual base planner (`residual` in the config), if any.
    residual: Option<Residual>,
}

impl Slot {
    /// Its residual base planner decides for its ship in `fleet`'s present state.
    fn base_decides(&mut self, fleet: &Fleet) {
        if let Some(r) = &mut self.residual {
            let mut buf = r.take_buffer();
            fleet.fill_observed(self.ship, &mut buf);
            r.decide_input(&fleet.pilot_input(self.ship, &buf));
            r.give_back(buf);
        }
    }
}

/// A multi-agent env (see the module doc of [`super`]).
#[derive(Clone)]
pub struct MultiEnv {
    config: Arc<MultiConfig>,
    factory: SharedFactory,
    rng: ChaCha8Rng,
    scenario: FleetScenario,
    fleet: Fleet,
    agents: Vec<Slot>,
    /// The drivers of ships `0..max_ships`.
    drivers: Vec<Driver>,
    /// The encounter tracker of every pilot-driven ship of the episode (fleet index, its state), for
    /// its COLREGs report ([`MultiEnv::ship_report`]).
    pilots: Vec<(usize, RewardState)>,
    running: bool,
    ever_reset: bool,
    setpoints: Vec<SetPoint>,
    /// Scratch: the ships an agent sees ([`Fleet::present_when_left`]).
    mask: Vec<bool>,
    /// Per agent slot: what ended its episode in the last step.
    events: Vec<RowEvents>,
    /// Trails of every ship (positions at each decision step) for rendering.
    trails: Vec<Vec<Vec2>>,
}

impl MultiEnv {
    /// A new env with `factory` for the pilot-driven ships. It starts un-reset, its RNG seeded
    /// with 0.
    pub fn new(config: MultiConfig, factory: SharedFactory) -> Result<MultiEnv> {
        config.validate()?;
        let drivers = config.drivers()?;
        // Every named pilot is built once now, so a bad name is refused here by name.
        for (i, d) in drivers.iter().enumerate() {
            if let Driver::Pilot { name, params } = d {
                factory.make(name, params).map_err(|e| match e {
                    EnvError::Unknown { kind, name, known } => EnvError::Unknown {
                        kind: format!("{kind} (drivers[{i}])"),
                        name,
                        known,
                    },
                    e => e.within(&format!("drivers[{i}]")),
                })?;
            }
        }
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let scenario = draw(&config, &mut rng.clone(), None)?;
        let scenario = apply_drivers(scenario, &drivers);
        let fleet = Fleet::from_scenario(&scenario, &*factory)?;
        rng = ChaCha8Rng::seed_from_u64(0);
        let agent_ships: Vec<usize> = drivers
            .iter()
            .enumerate()
            .filter(|(_, d)| matches!(d, Driver::Agent))
            .map(|(i, _)| i)
            .collect();
        let map = ActionMap::new(&config.action, 1.0, scenario.vessel.max_surge_speed());
        let agent = Agent::new(&config.agent_sections(), map);
        let residual = match &config.residual {
            Some(r) => Some(Residual::new(r, r.build(&*factory, "residual")?)),
            None => None,
        };
        let agents: Vec<Slot> = agent_ships
            .iter()
            .map(|&ship| Slot {
                ship,
                active: false,
                in_episode: false,
                finish: None,
                agent: agent.clone(),
                residual: residual.clone(),
            })
            .collect();
        let n = drivers.len();
        let n_agents = agents.len();
        Ok(MultiEnv {
            config: Arc::new(config),
            factory,
            rng,
            scenario,
            fleet,
            agents,
            drivers,
            pilots: Vec::new(),
            running: false,
            ever_reset: false,
            setpoints: vec![SetPoint::new(0.0, 0.0); n],
            mask: Vec::with_capacity(n),
            events: vec![RowEvents::default(); n_agents],
            trails: vec![Vec::new(); n],
        })
    }

    pub fn config(&self) -> &MultiConfig {
        &self.config
    }

    /// The fleet index of every agent slot, in slot order (agent `k` is `ship_{agent_ships[k]}`).
    pub fn agent_ships(&self) -> Vec<usize> {
        self.agents.iter().map(|a| a.ship).collect()
    }

    /// Number of agent slots.
    pub fn n_agents(&self) -> usize {
        self.agents.len()
    }

    /// The most ships an episode can have.
    pub fn max_ships(&self) -> usize {
        self.drivers.len()
    }

    pub fn obs_dim(&self) -> usize {
        self.config.observation.dim()
    }

    pub fn action_dim(&self) -> usize {
        self.config.action.dim()
    }

    /// Whether each agent slot is still acting (in the episode and not finished).
    pub fn active(&self) -> Vec<bool> {
        self.agents.iter().map(|a| a.active).collect()
    }

    /// Whether agent slot `slot` is acting.
    pub fn is_active(&self, slot: usize) -> bool {
        self.agents[slot].active
    }

    /// Writes the active mask into `out` (length [`MultiEnv::n_agents`]).
    pub fn write_active(&self, out: &mut [bool]) {
        for (o, a) in out.iter_mut().zip(&self.agents) {
            *o = a.active;
        }
    }

    /// Whether an episode is under way (some agent still acting).
    pub fn running(&self) -> bool {
        self.running
    }

    /// Per agent slot: what ended its episode in the last step (collision, arrival at its goal;
    /// all false for a slot that did not end then, or ended by time).
    pub fn events(&self) -> &[RowEvents] {
        &self.events
    }

    /// How each agent slot's episode ended, once it has.
    pub fn finish(&self, slot: usize) -> Option<Finish> {
        self.agents[slot].finish
    }

    /// Whether agent slot `slot` is in the present episode.
    pub fn in_episode(&self, slot: usize) -> bool {
        self.agents[slot].in_episode
    }

    pub fn fleet(&self) -> &Fleet {
        &self.fleet
    }

    pub fn scenario(&self) -> &FleetScenario {
        &self.scenario
    }

    /// The positions of every ship at each decision step of the episode so far.
    pub fn trails(&self) -> &[Vec<Vec2>] {
        &self.trails
    }

    /// The assessments of the other ships by agent slot `slot` (fleet order without itself).
    pub fn assessments(&self, slot: usize) -> &[TargetAssessment] {
        self.agents[slot].agent.assessments()
    }

    /// Re-seeds the RNG stream; the next reset without a seed draws from it.
    pub fn set_rng_seed(&mut self, seed: u64) {
        self.rng = ChaCha8Rng::seed_from_u64(seed);
    }

    /// Checks agent slot `slot`'s action row as [`MultiEnv::step`] would decode it.
    pub fn check_action(&self, slot: usize, action: &[f64]) -> Result<()> {
        self.agents[slot].agent.decode(action).map(|_| ())
    }

    fn check_buffers(&self, b: &MultiBuffers) -> Result<()> {
        b.check(self.agents.len(), self.obs_dim())
    }

    /// Starts an episode: `seed` re-seeds the RNG (`ChaCha8Rng::seed_from_u64`), otherwise its
    /// stream continues; `case` forces an Imazu case. Writes every slot's first observation (zero
    /// for slots not in the episode) and zero rewards, flags and terms. On an error the env is
    /// unchanged.
    pub fn reset(
        &mut self,
        seed: Option<u64>,
        case: Option<usize>,
        mut out: MultiBuffers,
    ) -> Result<()> {
        self.check_buffers(&out)?;
        self.reset_obs(seed, case, out.obs)?;
        out.clear_step();
        Ok(())
    }

    /// [`MultiEnv::reset`] writing only the observations (`agents × obs_dim`).
    pub fn reset_obs(
        &mut self,
        seed: Option<u64>,
        case: Option<usize>,
        obs: &mut [f32],
    ) -> Result<()> {
        check_len("obs", obs.len(), self.agents.len() * self.obs_dim())?;
        if let Some(c) = case {
            if !matches!(self.config.source, super::scenario::FleetSource::Imazu(_)) {
                return Err(EnvError::invalid(
                    "case",
                    c,
                    "no case for a ring, random, coastal or fixed source (only imazu 1..=22)",
                ));
            }
            crate::error::check::in_range(
                "case",
                c as f64,
                1.0,
                crate::presets::IMAZU_CASES as f64,
            )?;
        }
        let mut rng = match seed {
            Some(s) => ChaCha8Rng::seed_from_u64(s),
            None => self.rng.clone(),
        };
        let scenario = apply_drivers(draw(&self.config, &mut rng, case)?, &self.drivers);
        let fleet = Fleet::from_scenario(&scenario, &*self.factory)?;
        self.rng = rng;
        self.scenario = scenario;
        self.fleet = fleet;
        let c = &self.config;
        let sections = c.agent_sections();
        let n_ships = self.fleet.len();
        for a in &mut self.agents {
            a.in_episode = a.ship < n_ships;
            a.active = a.in_episode;
            a.finish = None;
            if a.in_episode {
                let sh = &self.scenario.ships[a.ship];
                // The speed range of the ship's own model.
                let map = ActionMap::new(
                    &c.action,
                    sh.cruise_speed_mps,
                    self.fleet.configs[a.ship].vessel.max_surge_speed(),
                );
                a.agent.reset(&sections, map, &self.fleet.view(a.ship));
                if let Some(r) = &mut a.residual {
                    r.reset();
                }
                a.base_decides(&self.fleet);
            }
        }
        self.pilots.clear();
        for i in 0..n_ships {
            if !self.fleet.is_agent(i) {
                let mut r = RewardState::new();
                r.reset(&self.fleet.view(i), &c.scoring, c.classifier, &c.risk);
                self.pilots.push((i, r));
            }
        }
        self.running =
            self.agents.iter().any(|a| a.active) || (self.agents.is_empty() && n_ships > 0);
        self.ever_reset = true;
        for (i, t) in self.trails.iter_mut().enumerate() {
            t.clear();
            if i < n_ships {
                t.push(self.fleet.ships[i].state.position());
            }
        }
        self.events.fill(RowEvents::default());
        self.write_obs(obs, &[true; MAX_SHIPS][..self.agents.len()]);
        Ok(())
    }

    /// Advances one decision step. `actions` holds `agents × action_dim` values (slot order); the
    /// rows of slots that are not acting are ignored. Every acting agent's action is decoded
    /// first, so a bad action (its field names the slot) leaves the env untouched.
    ///
    /// 1. decode every acting agent's action into its held command;
    /// 2. for each of `decision_steps` simulation steps, while an agent is acting and time is
    ///    left: each agent's set-point from its command and its LOS heading (with `residual`: its
    ///    base planner's set-point corrected), the pilots decide,
    ///    every ship at sea is integrated, LOS bookkeeping, contacts, groundings and arrivals
    ///    ([`Fleet::step`]); every agent that was at sea feeds its encounter tracker (so the ships
    ///    that have just left are seen once more), then the departed leave the sea, and each
    ///    agent's residual base (if any) decides at the new state;
    /// 3. per agent: termination (it touched a ship or land, or arrived) and truncation (time ran
    ///    out);
    /// 4. per agent: the COLREGs assessment and the reward terms ([`RewardState::step`]);
    /// 5. every agent that acted observes; those that finished stop acting.
    ///
    /// A ship whose state stops being finite in 2. (the integration diverged) is an error naming
    /// it ([`Fleet::check_finite`]), raised before any reward or observation is made of it: the
    /// buffers are left as they were, the episode has ended and `step` is refused until `reset`.
    pub fn step(&mut self, actions: &[f64], out: MultiBuffers) -> Result<()> {
        self.check_buffers(&out)?;
        if !self.running {
            return Err(EnvError::invalid(
                "step",
                if self.ever_reset {
                    "after the episode ended"
                } else {
                    "before the first reset"
                },
                "call reset to start an episode",
            ));
        }
        let ad = self.action_dim();
        check_len("actions", actions.len(), self.agents.len() * ad)?;
        // 1. Decode (on the stack: at most MAX_SHIPS agents, so the step does not allocate).
        let n_agents = self.agents.len();
        let mut decoded = [[0.0; 2]; MAX_SHIPS];
        for (k, a) in self.agents.iter().enumerate() {
            if a.active {
                let row = &actions[k * ad..(k + 1) * ad];
                decoded[k] = a
                    .agent
                    .decode(row)
                    .map_err(|e| e.within(&format!("actions[{k}]")))?;
            }
        }
        // With `residual.mode = "preference"`, each agent's planner preferences for its next
        // decisions (all set before any agent's step begins, so a refusal changes no step).
        for (k, a) in self.agents.iter_mut().enumerate() {
            if let (true, Some(r)) = (a.active, &mut a.residual) {
                r.prefer(decoded[k])?;
            }
        }
        let mut acting = [false; MAX_SHIPS];
        for (k, a) in self.agents.iter_mut().enumerate() {
            acting[k] = a.active;
            if a.active {
                a.agent.begin(decoded[k]);
            }
        }
        let acting = &acting[..n_agents];

        // 2. Simulation steps.
        let n_steps = self.scenario.n_steps();
        let dt = self.fleet.config.dt;
        let mut ran = 0;
        // Without agents (a fleet of pilots, for their reports) the episode runs while a ship is at sea.
        let no_agents = self.agents.is_empty();
        while ran < self.config.decision_steps
            && self.fleet.step_count < n_steps
            && (self
                .agents
                .iter()
                .any(|a| a.active && self.fleet.present[a.ship])
                || (no_agents && self.fleet.present.iter().any(|&p| p)))
        {
            for a in &mut self.agents {
                if a.active && self.fleet.present[a.ship] {
                    self.setpoints[a.ship] = match &a.residual {
                        Some(r) => a.agent.residual_setpoint(r, dt),
                        None => {
                            let psi_los = self.fleet.guides[a.ship].los_out.psi_d;
                            a.agent.setpoint(psi_los, dt)
                        }
                    };
                }
            }
            self.fleet.step(&self.setpoints);
            if let Err(e) = self.fleet.check_finite() {
                // A diverged integration ends the episode before anything reads the states.
                self.running = false;
                for a in &mut self.agents {
                    a.active = false;
                }
                return Err(e);
            }
            for a in &mut self.agents {
                if a.active && self.fleet.present[a.ship] {
                    a.agent.observe(&self.fleet.view(a.ship));
                }
            }
            for (i, r) in &mut self.pilots {
                if self.fleet.present[*i] {
                    r.observe(&self.fleet.view(*i));
                }
            }
            self.fleet.remove_departed();
            // Each residual base decides at the new state, as the fleet's pilots will at the next
            // step's start.
            for a in &mut self.agents {
                if a.active && a.residual.is_some() && self.fleet.present[a.ship] {
                    a.base_decides(&self.fleet);
                }
            }
            ran += 1;
        }
        for (i, t) in self.trails.iter_mut().enumerate() {
            if i < self.fleet.len() && (self.fleet.present[i] || ran > 0) {
                let p = self.fleet.ships[i].state.position();
                if t.last() != Some(&p) {
                    t.push(p);
                }
            }
        }

        // 3-4. Per agent: ends, then the reward.
        let time_up = self.fleet.step_count >= n_steps;
        let c = Arc::clone(&self.config);
        let sections = c.agent_sections();
        out.rewards.fill(0.0);
        out.terminated.fill(false);
        out.truncated.fill(false);
        out.terms.fill(0.0);
        self.events.fill(RowEvents::default());
        for (k, a) in self.agents.iter_mut().enumerate() {
            if !acting[k] {
                continue;
            }
            let dep = self.fleet.departures[a.ship];
            let collided = matches!(dep, Some(Departure::Contact { .. }));
            let goal = matches!(dep, Some(Departure::Arrival { .. }));
            let grounded = matches!(dep, Some(Departure::Grounding { .. }));
            let terminated = collided || goal || grounded;
            let truncated = !terminated && time_up;
            // An agent that has left is assessed in the sea it left (with the ship it touched).
            self.fleet.present_when_left(a.ship, &mut self.mask);
            let events = StepEvents {
                collided,
                goal,
                grounded,
                timed_out: truncated,
            };
            let terms: RewardTerms =
                a.agent
                    .end(&sections, &self.fleet.view_with(a.ship, &self.mask), events);
            out.rewards[k] = terms.total();
            out.terms[k * N_TERMS..(k + 1) * N_TERMS].copy_from_slice(&terms.to_array());
            out.terminated[k] = terminated;
            out.truncated[k] = truncated;
            self.events[k] = RowEvents {
                collision: collided,
                goal,
                grounding: grounded,
            };
            if terminated || truncated {
                a.active = false;
                a.finish = Some(match dep {
                    Some(Departure::Contact { with, .. }) => Finish::Collision { with },
                    Some(Departure::Arrival { .. }) => Finish::Arrival,
                    Some(Departure::Grounding { obstacle, .. }) => Finish::Grounding { obstacle },
                    None => Finish::Timeout,
                });
            }
        }
        // An agent whose ship left without it acting cannot happen (it acted the step it left);
        // the episode ends when no agent acts.
        self.running = if no_agents {
            self.fleet.step_count < n_steps && self.fleet.present.iter().any(|&p| p)
        } else {
            self.agents.iter().any(|a| a.active)
        };

        // 5. Observations of every agent that acted.
        self.write_obs(out.obs, acting);
        Ok(())
    }

    /// Writes the observation of every slot in `which` (others zero) into `obs`.
    fn write_obs(&mut self, obs_out: &mut [f32], which: &[bool]) {
        let d = self.obs_dim();
        let sections = self.config.agent_sections();
        for (k, a) in self.agents.iter_mut().enumerate() {
            let row = &mut obs_out[k * d..(k + 1) * d];
            if !(which[k] && a.in_episode) {
                row.fill(0.0);
                continue;
            }
            self.fleet.present_when_left(a.ship, &mut self.mask);
            let view = self.fleet.view_with(a.ship, &self.mask);
            let base = a.residual.as_ref().map(Residual::base);
            a.agent
                .write_obs(&sections, &view, self.scenario.duration_s, base, row);
        }
    }

    /// Agent slot `slot`'s COLREGs report so far (the online encounter tracker's, pairs in fleet
    /// order without itself), with its contact if it collided.
    pub fn colregs_report(&self, slot: usize) -> Result<ColregsReport> {
        let a = self
            .agents
            .get(slot)
            .ok_or_else(|| EnvError::invalid("agent", slot, format!("0..{}", self.agents.len())))?;
        if !a.in_episode {
            return Err(EnvError::invalid(
                "agent",
                slot,
                "an agent in the present episode",
            ));
        }
        let contact = match a.finish {
            Some(Finish::Collision { with }) => Some(if with < a.ship { with } else { with - 1 }),
            _ => None,
        };
        scoring::report(a.agent.reward().tracker(), contact)
    }
}

impl MultiEnv {
    /// Ship `ship`'s COLREGs report so far (fleet index; an agent's or a pilot-driven ship's), pairs
    /// in fleet order without itself, with its contact if it touched a ship.
    pub fn ship_report(&self, ship: usize) -> Result<ColregsReport> {
        if let Some(k) = self
            .agents
            .iter()
            .position(|a| a.ship == ship && a.in_episode)
        {
            return self.colregs_report(k);
        }
        let (_, r) = self
            .pilots
            .iter()
            .find(|(i, _)| *i == ship)
            .ok_or_else(|| EnvError::invalid("ship", ship, format!("0..{}", self.fleet.len())))?;
        let contact = match self.fleet.departures[ship] {
            Some(Departure::Contact { with, .. }) => {
                Some(if with < ship { with } else { with - 1 })
            }
            _ => None,
        };
        scoring::report(r.tracker(), contact)
    }
}

/// Draws the fleet scenario of an episode from `rng`, with the config's `sensors` if it has them
/// and then a `sensors_seed` of the episode's own (as the single-agent env's).
fn draw(config: &MultiConfig, rng: &mut ChaCha8Rng, case: Option<usize>) -> Result<FleetScenario> {
    let seed = crate::sensing::episode_seed(rng);
    let mut s = config.source.draw(rng, case)?;
    if let Some(sensors) = config.sensors {
        s.sensors = sensors;
        if !sensors.is_perfect() {
            s.sensors_seed = seed;
        }
    }
    Ok(s)
}

/// The scenario with the config's drivers (ship `i` takes `drivers[i]`).
fn apply_drivers(mut s: FleetScenario, drivers: &[Driver]) -> FleetScenario {
    for (sh, d) in s.ships.iter_mut().zip(drivers) {
        sh.driver = d.clone();
    }
    s
}
