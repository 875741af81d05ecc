//! Running a scenario to the end with a pilot on the own ship, and the recorded episode.

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::pilot::{Pilot, PilotFactory};
use crate::scenario::Scenario;
use crate::world::{Contact, World};

/// How an episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Hull contact between the own ship and a target.
    Collision,
    /// The own ship reached its last waypoint.
    Goal,
    /// The scenario's duration ran out.
    TimeLimit,
}

/// A recorded episode: `n` samples at `t = 0, dt, 2 dt, ...`.
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    pub scenario: String,
    pub policy: String,
    pub dt: f64,
    /// `(n,)` times `[s]`.
    pub t: Vec<f64>,
    /// `(n, 6)` own-ship states `[x, y, ψ, u, v, r]`.
    pub own: Vec<[f64; 6]>,
    /// `(k, n, 6)` target states.
    pub targets: Vec<Vec<[f64; 6]>>,
    /// `(n, 3)` own-ship force vector applied from each sample to the next; the last row is what the
    /// controller would apply at the final sample.
    pub tau: Vec<[f64; 3]>,
    /// `(n, 2)` own-ship set-points `[u_d, ψ_d]` chosen at each sample.
    pub setpoint: Vec<[f64; 2]>,
    /// `(n,)` LOS cross-track error `[m]` along the nominal path.
    pub cross_track: Vec<f64>,
    /// `(n,)` progress along the nominal path `[m]`.
    pub progress: Vec<f64>,
    /// The first hull contact.
    pub collision: Option<Contact>,
    pub outcome: Outcome,
}

impl Episode {
    pub fn len(&self) -> usize {
        self.t.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// Runs `scenario` with `pilot` on the own ship until collision, goal (if `stop_at_goal`) or the
/// duration. Policy-driven targets are built by `factory`.
pub fn simulate(
    scenario: &Scenario,
    pilot: &mut dyn Pilot,
    factory: &dyn PilotFactory,
) -> Result<Episode> {
    simulate_observed(scenario, pilot, factory, &mut |_, _| {})
}

/// [`simulate`], calling `observe(world, pilot)` at every sample right after the pilot decided
/// (e.g. to record the pilot's `debug_state` for plots).
pub fn simulate_observed(
    scenario: &Scenario,
    pilot: &mut dyn Pilot,
    factory: &dyn PilotFactory,
    observe: &mut dyn FnMut(&World, &dyn Pilot),
) -> Result<Episode> {
    let mut world = World::from_scenario(scenario, factory)?;
    pilot.reset();
    let n_steps = scenario.n_steps();
    let k = world.targets.len();
    let mut ep = Episode {
        scenario: scenario.name.clone(),
        policy: pilot.name(),
        dt: scenario.dt_s,
        t: Vec::with_capacity(n_steps + 1),
        own: Vec::with_capacity(n_steps + 1),
        targets: vec![Vec::with_capacity(n_steps + 1); k],
        tau: Vec::with_capacity(n_steps + 1),
        setpoint: Vec::with_capacity(n_steps + 1),
        cross_track: Vec::with_capacity(n_steps + 1),
        progress: Vec::with_capacity(n_steps + 1),
        collision: None,
        outcome: Outcome::TimeLimit,
    };
    let mut obs = Vec::with_capacity(k);
    loop {
        ep.t.push(world.t);
        ep.own.push(world.own.state.as_array());
        for (i, tgt) in world.targets.iter().enumerate() {
            ep.targets[i].push(tgt.ship.state.as_array());
        }
        ep.cross_track.push(world.own_guide.los_out.cross_track);
        ep.progress.push(world.own_guide.los_out.progress);

        world.fill_target_observations(&mut obs);
        let sp = pilot.decide(&world.own_input(&obs));
        observe(&world, &*pilot);
        ep.setpoint.push([sp.u_d, sp.psi_d]);
        let outcome = if world.contact.is_some() {
            Some(Outcome::Collision)
        } else if scenario.stop_at_goal && world.goal_reached() {
            Some(Outcome::Goal)
        } else if world.step_count >= n_steps {
            Some(Outcome::TimeLimit)
        } else {
            None
        };
        if let Some(o) = outcome {
            ep.tau.push(world.own_tau_for(sp));
            ep.outcome = o;
            break;
        }
        world.step(sp);
        ep.tau.push(world.own.tau);
    }
    ep.collision = world.contact;
    Ok(ep)
}
