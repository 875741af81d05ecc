//! N multi-agent envs ("worlds") of M agent slots each, stepped in parallel into caller-owned
//! buffers of N·M rows (world-major: row `w·M + k` is slot `k` of world `w`): the one batch
//! ([`crate::batch`]) with a [`MultiEnv`] per member, always [`Autoreset::SameStep`].
//!
//! Rows follow "black death" semantics: a row whose agent has finished (or is not in the episode)
//! gets a zero observation, zero reward and zero terms, with both flags false, until its world
//! resets. A world resets in the same step as its last agent finishes (or time runs out): every row
//! of that world then holds the new episode's first observation; the rows that finished in that step
//! keep their final observation in [`MultiBatch::final_observations`] (the final mask set), and
//! the rows that had finished before are reported truncated, with a zero final observation, so
//! that their black-death run ends with the world. World `w` is seeded `seed + w` (wrapping) at a
//! seeded reset.

use super::env::{MultiBuffers, MultiEnv};
use super::MultiConfig;
use crate::batch::{Autoreset, Batch, BatchBuffers, BatchMember, RowEvents, Shape};
use crate::error::Result;
use crate::pilot::SharedFactory;

/// N multi-agent worlds stepped together.
pub type MultiBatch = Batch<MultiEnv>;

/// Batches of fewer worlds are stepped on the calling thread. A world of M agents costs about M
/// single-agent env steps (and its pairs), so the pool pays off from far fewer worlds than
/// [`crate::gym::PARALLEL_FROM`] single envs. The result is the same either way.
pub const PARALLEL_FROM_WORLDS: usize = 4;

impl BatchMember for MultiEnv {
    const PARALLEL_FROM: usize = PARALLEL_FROM_WORLDS;
    const MIN_PER_TASK: usize = 1;
    const NAME: &'static str = "world";

    fn reset_obs(&mut self, seed: Option<u64>, obs: &mut [f32]) -> Result<()> {
        MultiEnv::reset_obs(self, seed, None, obs)
    }

    fn not_running(&self) -> Option<String> {
        (!self.running()).then(|| "not running".to_string())
    }

    fn acting(&self, row: usize) -> bool {
        self.is_active(row)
    }

    fn check_action(&self, row: usize, action: &[f64]) -> Result<()> {
        MultiEnv::check_action(self, row, action)
    }

    fn step_into(
        &mut self,
        actions: &[f64],
        out: BatchBuffers<'_>,
        events: &mut [RowEvents],
    ) -> Result<()> {
        self.step(actions, out)?;
        events.copy_from_slice(self.events());
        Ok(())
    }

    fn episode_ended(&self) -> bool {
        !self.running()
    }
}

impl Batch<MultiEnv> {
    /// `n` worlds (1..=65536) of `config`.
    pub fn new(config: MultiConfig, n: usize, factory: SharedFactory) -> Result<MultiBatch> {
        let first = MultiEnv::new(config, factory)?;
        let shape = Shape {
            rows: first.n_agents(),
            obs_dim: first.obs_dim(),
            action_dim: first.action_dim(),
        };
        Batch::replicate(first, shape, n, Autoreset::SameStep, MultiEnv::set_rng_seed)
    }

    pub fn num_worlds(&self) -> usize {
        self.len()
    }

    /// Agent slots per world (M).
    pub fn slots(&self) -> usize {
        self.rows_per_member()
    }

    pub fn worlds(&self) -> &[MultiEnv] {
        self.members()
    }

    /// Resets every world (world `w` with `seed + w` when `seed` is given) into the buffers (zero
    /// rewards, flags and terms); every world reads reset in [`MultiBatch::reset_mask`].
    pub fn reset(&mut self, seed: Option<u64>, mut out: MultiBuffers) -> Result<()> {
        out.check(self.rows(), self.obs_dim())?;
        out.clear_step();
        self.reset_all(seed, out.obs, true)
    }
}
