//! The multi-agent environment: every controlled ship is an agent.
//!
//! * [`Fleet`]: a world in which every ship is equal, steered by its agent's set-point or by its
//!   pilot (`los`, `vo`, `sbg`, `sbmpc` through the env's factory); a ship that touches another
//!   (both ships), grounds on the scenario's land or reaches its last waypoint leaves the sea.
//! * [`MultiEnv`]: each agent acts in the single-agent env's action space
//!   ([`crate::gym::action`]), observes from its own body frame with the single-agent layout
//!   ([`crate::gym::obs`]: own features, the K riskiest other ships, sectors) and is rewarded by the
//!   single-agent reward ([`crate::reward`]) from its own encounter tracker, with its own roles
//!   toward every other ship. An agent that collides, grounds or arrives is terminated and stops
//!   acting; the episode ends when no agent acts or the duration runs out (truncation).
//! * [`FleetSource`]: the ring of N ships converging on a centre, random encounters (with the
//!   generator's islands when configured), the Imazu cases and the coastal presets with every ship
//!   an agent, a fixed fleet (its `obstacles` as a scenario's); [`MultiConfig::drivers`] mixes
//!   agents and pilots per ship.
//! * [`MultiBatch`]: N envs stepped in parallel into caller-owned buffers.

mod batch;
mod config;
mod env;
mod fleet;
pub mod scenario;

pub use batch::{MultiBatch, PARALLEL_FROM_WORLDS};
pub use config::{MultiConfig, AGENT};
pub use env::{Finish, MultiBuffers, MultiEnv};
pub use fleet::{Departure, Fleet};
pub use scenario::{
    CoastalFleetSource, Driver, FixedFleetSource, FleetScenario, FleetShip, FleetSource,
    ImazuFleetSource, RandomFleetSource, RingSource, MAX_SHIPS, MIN_START_SEPARATION_LENGTHS,
};
