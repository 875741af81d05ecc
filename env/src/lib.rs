//! # colregs-env
//!
//! The pure-Rust simulation core of colregs-gym, after the master's thesis "Velocity Obstacle and
//! Set-Based Guidance for COLREGs-compliant collision avoidance" (Viknes 830 ASV):
//!
//! * [`frame`]: the NED frame and angle conventions, defined once.
//! * [`vessel`]: the 3-DOF Fossen model (thesis §3.2) and its RK4/Euler integration.
//! * [`control`]: the low-level speed and heading controllers (eqs. 5.2-5.3).
//! * [`guidance`]: LOS path following (eqs. 3.22-3.25).
//! * [`cpa`], [`encounter`]: CPA/TCPA (eqs. 3.27-3.28) and COLREGs situation classifiers.
//! * [`collision`]: hull contact between oriented hull rectangles.
//! * [`disturbance`]: ocean current (constant or Gauss-Markov) and wind loads, off by default.
//! * [`obstacle`]: land and static obstacles (polygons), their contact and range geometry.
//! * [`scenario`], [`presets`], [`coastal`]: scenario documents and the built-in scenarios (coastal:
//!   among land, and the random generator's islands).
//! * [`track`]: recorded tracks (AIS) and their interpolation, replayed by `"track"` targets.
//! * [`world`], [`sim`], [`pilot`]: the multi-vessel world, episodes, and the steering interface.
//! * [`scoring`], [`reward`]: the rules of the road, the per-step reward.
//! * [`agent`]: one learning agent (action map, decision step, reward state, observation), shared
//!   by [`gym`] (the single-agent env and its batch) and [`multi`] (the fleet env and its batch);
//!   [`batch`]: the one batch (N envs of either kind stepped in parallel into caller buffers).
//! * [`sensing`]: AIS, radar and a multi-target tracker: what a ship observes of the others (not yet
//!   wired into the world).

pub mod agent;
pub mod ais_types;
pub mod batch;
pub mod coastal;
pub mod collision;
pub mod control;
pub mod cpa;
pub mod disturbance;
pub mod encounter;
pub mod error;
pub mod frame;
pub mod guidance;
pub mod gym;
pub mod models;
pub mod multi;
pub mod obstacle;
pub mod pilot;
pub mod presets;
pub mod render;
pub mod reward;
pub mod scenario;
pub mod scoring;
pub mod sensing;
pub mod sim;
pub mod status;
pub mod track;
pub mod vessel;
pub mod world;

pub use control::{ControllerParams, SetPoint};
pub use encounter::{Classifier, Situation};
pub use error::{EnvError, Result};
pub use frame::Vec2;
pub use pilot::{CoreFactory, Observed, PathFollowing, Pilot, PilotFactory, PilotInput};
pub use scenario::{Behaviour, Scenario};
pub use sim::{simulate, Episode, Outcome};
pub use vessel::{Integrator, VesselParams, VesselState};
pub use world::World;
