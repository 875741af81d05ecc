//! N [`GymEnv`]s stepped in parallel (rayon) into caller-owned contiguous buffers.
//!
//! Env `i` is seeded `seed + i` (wrapping) at a seeded [`BatchEnv::reset`]; a batch never seeded
//! behaves as one seeded with 0. Each env's computation depends only on its own state, so results
//! are bit-identical to N single envs and independent of the rayon thread count.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{GymEnv, SharedFactory, Status};
use crate::error::{EnvError, Result};
use crate::gym::EnvConfig;
use crate::reward::N_TERMS;

/// When an env whose episode ended is reset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Autoreset {
    /// Gymnasium 1.x default: the step after the episode ended resets the env, ignores its action,
    /// and returns the reset observation with reward 0, zero terms and both flags false.
    #[default]
    NextStep,
    /// The ending step resets the env at once and returns the reset observation; the final
    /// observation is kept in [`BatchEnv::final_observations`] with [`BatchEnv::final_mask`] set.
    SameStep,
}

/// The caller-owned output buffers of one batch step (row-major): one row per env of a
/// [`BatchEnv`], per agent slot of a [`crate::multi::MultiEnv`], per world and slot of a
/// [`crate::multi::MultiBatch`].
pub struct BatchBuffers<'a> {
    /// `rows × obs_dim` observations.
    pub obs: &'a mut [f32],
    /// `rows` rewards.
    pub rewards: &'a mut [f64],
    /// `rows` terminated flags.
    pub terminated: &'a mut [bool],
    /// `rows` truncated flags.
    pub truncated: &'a mut [bool],
    /// `rows × N_TERMS` weighted reward terms (order of `reward::TERM_NAMES`).
    pub terms: &'a mut [f64],
}

impl BatchBuffers<'_> {
    /// Checks that every buffer holds `rows` rows (`obs_dim` observations each); the error names
    /// the first buffer of the wrong length.
    pub fn check(&self, rows: usize, obs_dim: usize) -> Result<()> {
        check_len("obs", self.obs.len(), rows * obs_dim)?;
        check_len("rewards", self.rewards.len(), rows)?;
        check_len("terminated", self.terminated.len(), rows)?;
        check_len("truncated", self.truncated.len(), rows)?;
        check_len("terms", self.terms.len(), rows * N_TERMS)
    }

    /// The same buffers, borrowed again for a call that takes them by value.
    pub fn reborrow(&mut self) -> BatchBuffers<'_> {
        BatchBuffers {
            obs: &mut *self.obs,
            rewards: &mut *self.rewards,
            terminated: &mut *self.terminated,
            truncated: &mut *self.truncated,
            terms: &mut *self.terms,
        }
    }

    /// The number of rows whose episode ended (terminated or truncated) in the step written.
    pub fn ended(&self) -> usize {
        self.terminated
            .iter()
            .zip(self.truncated.iter())
            .filter(|(&te, &tr)| te || tr)
            .count()
    }
}

/// Per-env flags of the last batch step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct Slot {
    /// NEXT_STEP: the episode ended on the last step; the next step resets.
    pending_reset: bool,
    /// This step reset the env (either mode).
    reset: bool,
    /// SAME_STEP: this step ended an episode; its final observation is in `final_obs`.
    final_obs: bool,
    /// Hull contact in this step's episode.
    collision: bool,
    /// Goal reached in this step's episode.
    goal: bool,
    /// Grounding in this step's episode.
    grounding: bool,
}

/// N envs stepped together.
#[derive(Clone)]
pub struct BatchEnv {
    envs: Vec<GymEnv>,
    autoreset: Autoreset,
    slots: Vec<Slot>,
    final_obs: Vec<f32>,
    final_mask: Vec<bool>,
    reset_mask: Vec<bool>,
    collision: Vec<bool>,
    goal: Vec<bool>,
    grounding: Vec<bool>,
    obs_dim: usize,
    action_dim: usize,
}

/// `Ok` when a buffer `field` holds `want` values, else an error naming it.
pub(crate) fn check_len(field: &str, got: usize, want: usize) -> Result<()> {
    if got == want {
        Ok(())
    } else {
        Err(EnvError::invalid(
            field,
            format!("a buffer of {got} value(s)"),
            format!("{want} value(s)"),
        ))
    }
}

/// `Ok` for a batch of 1..=65536 envs or worlds, else an error naming `num_envs`.
pub(crate) fn check_count(n: usize) -> Result<()> {
    if n == 0 || n > 65_536 {
        return Err(EnvError::invalid("num_envs", n, "an integer in 1..=65536"));
    }
    Ok(())
}

/// `n` copies of `first`, copy `i` re-seeded with `i` by `seed` (a batch's envs or worlds).
pub(crate) fn replicate<T: Clone>(first: T, n: usize, seed: impl Fn(&mut T, u64)) -> Vec<T> {
    let mut v = vec![first; n];
    for (i, e) in v.iter_mut().enumerate() {
        seed(e, i as u64);
    }
    v
}

/// Envs per rayon task: enough work per task to amortise scheduling at small batch sizes.
const MIN_ENVS_PER_TASK: usize = 4;

/// Batches smaller than this are stepped on the calling thread: waking the rayon pool (tens of µs on
/// a loaded VM) costs more than stepping them (about 1 µs per env). The result is the same either
/// way; only the speed differs.
pub const PARALLEL_FROM: usize = 64;

impl BatchEnv {
    /// `n` envs (1..=65536) of `config`, with policy-driven targets built by `factory`.
    pub fn new(
        config: EnvConfig,
        n: usize,
        factory: SharedFactory,
        autoreset: Autoreset,
    ) -> Result<BatchEnv> {
        check_count(n)?;
        let first = GymEnv::with_factory(config, factory)?;
        let obs_dim = first.obs_dim();
        let action_dim = first.action_dim();
        let envs = replicate(first, n, GymEnv::set_rng_seed);
        Ok(BatchEnv {
            envs,
            autoreset,
            slots: vec![Slot::default(); n],
            final_obs: vec![0.0; n * obs_dim],
            final_mask: vec![false; n],
            reset_mask: vec![false; n],
            collision: vec![false; n],
            grounding: vec![false; n],
            goal: vec![false; n],
            obs_dim,
            action_dim,
        })
    }

    pub fn num_envs(&self) -> usize {
        self.envs.len()
    }

    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    pub fn action_dim(&self) -> usize {
        self.action_dim
    }

    pub fn autoreset(&self) -> Autoreset {
        self.autoreset
    }

    pub fn envs(&self) -> &[GymEnv] {
        &self.envs
    }

    pub fn env(&self, i: usize) -> Option<&GymEnv> {
        self.envs.get(i)
    }

    pub fn env_mut(&mut self, i: usize) -> Option<&mut GymEnv> {
        self.envs.get_mut(i)
    }

    /// Resets every env (env `i` with `seed + i` when `seed` is given) and writes the `N × obs_dim`
    /// observations into `obs`.
    pub fn reset(&mut self, seed: Option<u64>, obs: &mut [f32]) -> Result<()> {
        let n = self.envs.len();
        check_len("obs", obs.len(), n * self.obs_dim)?;
        let d = self.obs_dim;
        let result = (
            self.envs.par_iter_mut(),
            obs.par_chunks_mut(d),
            self.slots.par_iter_mut(),
        )
            .into_par_iter()
            .enumerate()
            .try_for_each(|(i, (env, o, slot))| {
                *slot = Slot::default();
                env.reset(seed.map(|s| s.wrapping_add(i as u64)), None, o)
            });
        self.refresh_masks();
        result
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
        let n = self.envs.len();
        let env = self
            .envs
            .get_mut(i)
            .ok_or_else(|| EnvError::invalid("env index", i, format!("0..{n}")))?;
        env.reset(seed, case, obs)?;
        self.slots[i] = Slot::default();
        self.refresh_masks();
        Ok(())
    }

    /// Steps every env with its row of `actions` (`N × action_dim`), autoresetting as configured.
    /// Every action is validated first: on an error nothing has been stepped.
    pub fn step(&mut self, actions: &[f32], out: BatchBuffers<'_>) -> Result<()> {
        let n = self.envs.len();
        let (d, ad) = (self.obs_dim, self.action_dim);
        check_len("actions", actions.len(), n * ad)?;
        out.check(n, d)?;
        let next_step = self.autoreset == Autoreset::NextStep;
        for (i, (env, slot)) in self.envs.iter().zip(&self.slots).enumerate() {
            let pending = next_step && slot.pending_reset;
            if pending {
                continue;
            }
            if env.status() != Status::Running {
                return Err(EnvError::invalid(
                    format!("env {i}"),
                    format!("{:?}", env.status()),
                    "a running episode (call reset first)",
                ));
            }
            env.action_map()
                .normalise(widen(&actions[i * ad..(i + 1) * ad]).as_slice())
                .map_err(|e| e.within(&format!("actions[{i}]")))?;
        }
        let mode = self.autoreset;
        let result = if n < PARALLEL_FROM {
            // Waking the pool costs more than stepping a few envs here.
            (0..n).try_for_each(|i| {
                step_row(
                    mode,
                    (
                        &mut self.envs[i],
                        &mut self.slots[i],
                        &actions[i * ad..(i + 1) * ad],
                        &mut out.obs[i * d..(i + 1) * d],
                        &mut out.rewards[i],
                        &mut out.terminated[i],
                        &mut out.truncated[i],
                        &mut out.terms[i * N_TERMS..(i + 1) * N_TERMS],
                        &mut self.final_obs[i * d..(i + 1) * d],
                    ),
                )
            })
        } else {
            (
                self.envs.par_iter_mut(),
                self.slots.par_iter_mut(),
                actions.par_chunks(ad),
                out.obs.par_chunks_mut(d),
                out.rewards.par_iter_mut(),
                out.terminated.par_iter_mut(),
                out.truncated.par_iter_mut(),
                out.terms.par_chunks_mut(N_TERMS),
                self.final_obs.par_chunks_mut(d),
            )
                .into_par_iter()
                .with_min_len(MIN_ENVS_PER_TASK)
                .try_for_each(|row| step_row(mode, row))
        };
        self.refresh_masks();
        result
    }

    fn refresh_masks(&mut self) {
        for (i, s) in self.slots.iter().enumerate() {
            self.final_mask[i] = s.final_obs;
            self.reset_mask[i] = s.reset;
            self.collision[i] = s.collision;
            self.goal[i] = s.goal;
            self.grounding[i] = s.grounding;
        }
    }

    /// SAME_STEP: `N × obs_dim` final observations of the episodes that ended in the last step
    /// (rows where [`BatchEnv::final_mask`] is set; other rows hold stale data).
    pub fn final_observations(&self) -> &[f32] {
        &self.final_obs
    }

    /// SAME_STEP: which envs ended an episode in the last step.
    pub fn final_mask(&self) -> &[bool] {
        &self.final_mask
    }

    /// Which envs were reset by the last step (NEXT_STEP: the rows that hold a reset observation;
    /// SAME_STEP: the rows whose episode ended and restarted).
    pub fn reset_mask(&self) -> &[bool] {
        &self.reset_mask
    }

    /// Hull contact in each env's last step (false for a NEXT_STEP reset row).
    pub fn collisions(&self) -> &[bool] {
        &self.collision
    }

    /// Goal reached in each env's last step (false for a NEXT_STEP reset row).
    pub fn goals(&self) -> &[bool] {
        &self.goal
    }

    /// Grounding (hull contact with land) in each env's last step (false for a NEXT_STEP reset row).
    pub fn groundings(&self) -> &[bool] {
        &self.grounding
    }
}

/// A float32 action row (at most 2 values) as float64, exactly.
#[derive(Debug, Clone, Copy)]
struct Wide {
    v: [f64; 2],
    n: usize,
}

impl Wide {
    fn as_slice(&self) -> &[f64] {
        &self.v[..self.n]
    }
}

#[inline]
fn widen(a: &[f32]) -> Wide {
    let mut v = [0.0; 2];
    for (o, &x) in v.iter_mut().zip(a) {
        *o = f64::from(x);
    }
    Wide {
        v,
        n: a.len().min(2),
    }
}

/// One env's row of a batch step: (env, slot, action, obs, reward, terminated, truncated, terms,
/// final_obs).
type Row<'a> = (
    &'a mut GymEnv,
    &'a mut Slot,
    &'a [f32],
    &'a mut [f32],
    &'a mut f64,
    &'a mut bool,
    &'a mut bool,
    &'a mut [f64],
    &'a mut [f32],
);

/// Steps one env of a batch (or resets it, for a pending NEXT_STEP reset) into its row.
fn step_row(mode: Autoreset, row: Row<'_>) -> Result<()> {
    let (env, slot, action, obs, reward, terminated, truncated, terms, final_obs) = row;
    if mode == Autoreset::NextStep && slot.pending_reset {
        env.reset(None, None, obs)?;
        *slot = Slot {
            reset: true,
            ..Slot::default()
        };
        *reward = 0.0;
        *terminated = false;
        *truncated = false;
        terms.fill(0.0);
        return Ok(());
    }
    let o = env.step(widen(action).as_slice(), obs)?;
    *reward = o.reward;
    *terminated = o.terminated;
    *truncated = o.truncated;
    for (t, v) in terms.iter_mut().zip(o.terms.to_array()) {
        *t = v;
    }
    let done = o.terminated || o.truncated;
    *slot = Slot {
        collision: o.collision,
        goal: o.goal,
        grounding: o.grounding,
        ..Slot::default()
    };
    if done {
        match mode {
            Autoreset::NextStep => slot.pending_reset = true,
            Autoreset::SameStep => {
                final_obs.copy_from_slice(obs);
                slot.final_obs = true;
                slot.reset = true;
                env.reset(None, None, obs)?;
            }
        }
    }
    Ok(())
}
