//! N [`GymEnv`]s stepped in parallel into caller-owned contiguous buffers: the one batch
//! ([`crate::batch`]) with a `GymEnv` (one row) per member. Env `i` is seeded `seed + i`
//! (wrapping) at a seeded [`BatchEnv::reset`].

use super::{GymEnv, SharedFactory, Status};
use crate::batch::{Autoreset, Batch, BatchBuffers, BatchMember, RowEvents, Shape};
use crate::error::Result;
use crate::gym::EnvConfig;

/// N envs stepped together.
pub type BatchEnv = Batch<GymEnv>;

/// Batches smaller than this are stepped on the calling thread: waking the rayon pool (tens of µs on
/// a loaded VM) costs more than stepping them (about 1 µs per env). The result is the same either
/// way; only the speed differs.
pub const PARALLEL_FROM: usize = 64;

impl BatchMember for GymEnv {
    const PARALLEL_FROM: usize = PARALLEL_FROM;
    /// Enough work per task to amortise scheduling at small batch sizes.
    const MIN_PER_TASK: usize = 4;
    const NAME: &'static str = "env";

    fn reset_obs(&mut self, seed: Option<u64>, obs: &mut [f32]) -> Result<()> {
        self.reset(seed, None, obs)
    }

    fn not_running(&self) -> Option<String> {
        (self.status() != Status::Running).then(|| format!("{:?}", self.status()))
    }

    fn acting(&self, _row: usize) -> bool {
        self.status() == Status::Running
    }

    fn check_action(&self, _row: usize, action: &[f64]) -> Result<()> {
        self.action_map().normalise(action).map(|_| ())
    }

    fn step_into(
        &mut self,
        actions: &[f64],
        out: BatchBuffers<'_>,
        events: &mut [RowEvents],
    ) -> Result<()> {
        let o = self.step(actions, out.obs)?;
        out.rewards[0] = o.reward;
        out.terminated[0] = o.terminated;
        out.truncated[0] = o.truncated;
        out.terms.copy_from_slice(&o.terms.to_array());
        events[0] = RowEvents {
            collision: o.collision,
            goal: o.goal,
            grounding: o.grounding,
        };
        Ok(())
    }

    fn episode_ended(&self) -> bool {
        self.status() == Status::Done
    }
}

impl Batch<GymEnv> {
    /// `n` envs (1..=65536) of `config`, with policy-driven targets built by `factory`.
    pub fn new(
        config: EnvConfig,
        n: usize,
        factory: SharedFactory,
        autoreset: Autoreset,
    ) -> Result<BatchEnv> {
        let first = GymEnv::with_factory(config, factory)?;
        let shape = Shape {
            rows: 1,
            obs_dim: first.obs_dim(),
            action_dim: first.action_dim(),
        };
        Batch::replicate(first, shape, n, autoreset, GymEnv::set_rng_seed)
    }

    pub fn num_envs(&self) -> usize {
        self.len()
    }

    pub fn envs(&self) -> &[GymEnv] {
        self.members()
    }

    pub fn env(&self, i: usize) -> Option<&GymEnv> {
        self.members().get(i)
    }

    pub fn env_mut(&mut self, i: usize) -> Option<&mut GymEnv> {
        self.member_mut(i)
    }

    /// Resets every env (env `i` with `seed + i` when `seed` is given) and writes the `N × obs_dim`
    /// observations into `obs`.
    pub fn reset(&mut self, seed: Option<u64>, obs: &mut [f32]) -> Result<()> {
        self.reset_all(seed, obs, false)
    }

    /// Resets env `i` alone (`seed`, `case` as in [`GymEnv::reset`]) into its row `obs`
    /// (length `obs_dim`).
    pub fn reset_env(
        &mut self,
        i: usize,
        seed: Option<u64>,
        case: Option<usize>,
        obs: &mut [f32],
    ) -> Result<()> {
        self.reset_member(i, |e| e.reset(seed, case, obs))
    }
}
