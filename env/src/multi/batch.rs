//! N multi-agent envs ("worlds") of M agent slots each, stepped in parallel (rayon) into
//! caller-owned buffers of N·M rows (world-major: row `w·M + k` is slot `k` of world `w`).
//!
//! Rows follow "black death" semantics: a row whose agent has finished (or is not in the episode)
//! gets a zero observation, zero reward and zero terms, with both flags false, until its world
//! resets. A world resets in the same step as its last agent finishes (or time runs out): every row
//! of that world then holds the new episode's first observation; the rows that finished in that step
//! keep their final observation in [`MultiBatch::final_observations`] (the final mask set), and
//! the rows that had finished before are reported truncated, with a zero final observation, so
//! that their black-death run ends with the world. World `w` is seeded `seed + w` (wrapping) at a
//! seeded reset; each world's computation depends only on its own state, so results are
//! bit-identical to N single envs and independent of the thread count.

use rayon::prelude::*;

use super::env::{MultiBuffers, MultiEnv};
use super::MultiConfig;
use crate::error::{EnvError, Result};
use crate::gym::batch::{check_count, check_len, replicate};
use crate::gym::SharedFactory;
use crate::reward::N_TERMS;

/// Batches of fewer worlds are stepped on the calling thread. A world of M agents costs about M
/// single-agent env steps (and its pairs), so the pool pays off from far fewer worlds than
/// [`crate::gym::PARALLEL_FROM`] single envs. The result is the same either way.
pub const PARALLEL_FROM_WORLDS: usize = 4;

/// N multi-agent worlds stepped together.
#[derive(Clone)]
pub struct MultiBatch {
    worlds: Vec<MultiEnv>,
    /// Per row: the agent acted in the last step or was reset by it.
    final_obs: Vec<f32>,
    final_mask: Vec<bool>,
    /// Per world: reset by the last step.
    reset_mask: Vec<bool>,
    /// Per row, scratch: acting before the step.
    acting: Vec<bool>,
    /// Scratch: the actions as float64.
    wide: Vec<f64>,
    slots: usize,
    obs_dim: usize,
    action_dim: usize,
}

impl MultiBatch {
    /// `n` worlds (1..=65536) of `config`.
    pub fn new(config: MultiConfig, n: usize, factory: SharedFactory) -> Result<MultiBatch> {
        check_count(n)?;
        let first = MultiEnv::new(config, factory)?;
        let slots = first.n_agents();
        let obs_dim = first.obs_dim();
        let action_dim = first.action_dim();
        let worlds = replicate(first, n, MultiEnv::set_rng_seed);
        let rows = n * slots;
        Ok(MultiBatch {
            worlds,
            final_obs: vec![0.0; rows * obs_dim],
            final_mask: vec![false; rows],
            reset_mask: vec![false; n],
            acting: vec![false; rows],
            wide: vec![0.0; rows * action_dim],
            slots,
            obs_dim,
            action_dim,
        })
    }

    pub fn num_worlds(&self) -> usize {
        self.worlds.len()
    }

    /// Agent slots per world (M).
    pub fn slots(&self) -> usize {
        self.slots
    }

    /// Rows: worlds × slots.
    pub fn rows(&self) -> usize {
        self.worlds.len() * self.slots
    }

    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    pub fn action_dim(&self) -> usize {
        self.action_dim
    }

    pub fn worlds(&self) -> &[MultiEnv] {
        &self.worlds
    }

    /// Resets every world (world `w` with `seed + w` when `seed` is given) into the buffers.
    pub fn reset(&mut self, seed: Option<u64>, out: MultiBuffers) -> Result<()> {
        out.check(self.rows(), self.obs_dim)?;
        let (m, d) = (self.slots, self.obs_dim);
        self.final_mask.fill(false);
        self.reset_mask.fill(true);
        let rows = split(out, m, d);
        self.worlds
            .par_iter_mut()
            .zip(rows)
            .enumerate()
            .try_for_each(|(w, (env, b))| {
                env.reset(seed.map(|s| s.wrapping_add(w as u64)), None, b)
            })
    }

    /// Steps every world with its M action rows (`rows × action_dim`, finished rows ignored),
    /// resetting the worlds whose episode ended (module doc). Every action of an acting row is
    /// validated first: on an error nothing has been stepped.
    pub fn step(&mut self, actions: &[f32], out: MultiBuffers) -> Result<()> {
        out.check(self.rows(), self.obs_dim)?;
        check_len("actions", actions.len(), self.rows() * self.action_dim)?;
        let mut wide = std::mem::take(&mut self.wide);
        wide.resize(actions.len(), 0.0);
        for (o, &a) in wide.iter_mut().zip(actions) {
            *o = f64::from(a);
        }
        let result = self.step_wide(&wide, out);
        self.wide = wide;
        result
    }

    fn step_wide(&mut self, wide: &[f64], out: MultiBuffers) -> Result<()> {
        let (m, d, ad) = (self.slots, self.obs_dim, self.action_dim);
        for (w, env) in self.worlds.iter().enumerate() {
            if !env.running() {
                return Err(EnvError::invalid(
                    format!("world {w}"),
                    "not running",
                    "a running episode (call reset first)",
                ));
            }
            for k in 0..m {
                if env.is_active(k) {
                    let r = w * m + k;
                    env_map_check(env, k, &wide[r * ad..(r + 1) * ad])
                        .map_err(|e| e.within(&format!("actions[{r}]")))?;
                }
            }
        }
        let n = self.worlds.len();
        let rows = split(out, m, d);
        let work: Vec<_> = self
            .worlds
            .iter_mut()
            .zip(rows)
            .zip(wide.chunks(m * ad))
            .zip(self.final_obs.chunks_mut(m * d))
            .zip(self.final_mask.chunks_mut(m))
            .zip(self.reset_mask.iter_mut())
            .zip(self.acting.chunks_mut(m))
            .collect();
        let run =
            |((((((env, b), a), fo), fm), rm), ac): WorldRow| step_world(env, b, a, fo, fm, rm, ac);
        if n < PARALLEL_FROM_WORLDS {
            work.into_iter().try_for_each(run)
        } else {
            work.into_par_iter().try_for_each(run)
        }
    }

    /// `rows × obs_dim` final observations of the rows whose agent finished in the last step
    /// ([`MultiBatch::final_mask`]; other rows hold stale data).
    pub fn final_observations(&self) -> &[f32] {
        &self.final_obs
    }

    /// Which rows ended (terminated or truncated) in the last step.
    pub fn final_mask(&self) -> &[bool] {
        &self.final_mask
    }

    /// Which worlds were reset by the last step.
    pub fn reset_mask(&self) -> &[bool] {
        &self.reset_mask
    }
}

fn env_map_check(env: &MultiEnv, slot: usize, action: &[f64]) -> Result<()> {
    env.check_action(slot, action)
}

/// One world's share of a batch step.
type WorldRow<'a> = (
    (
        (
            (
                ((&'a mut MultiEnv, MultiBuffers<'a>), &'a [f64]),
                &'a mut [f32],
            ),
            &'a mut [bool],
        ),
        &'a mut bool,
    ),
    &'a mut [bool],
);

/// The buffers cut into one [`MultiBuffers`] per world.
fn split(out: MultiBuffers<'_>, m: usize, d: usize) -> Vec<MultiBuffers<'_>> {
    out.obs
        .chunks_mut(m * d)
        .zip(out.rewards.chunks_mut(m))
        .zip(out.terminated.chunks_mut(m))
        .zip(out.truncated.chunks_mut(m))
        .zip(out.terms.chunks_mut(m * N_TERMS))
        .map(
            |((((obs, rewards), terminated), truncated), terms)| MultiBuffers {
                obs,
                rewards,
                terminated,
                truncated,
                terms,
            },
        )
        .collect()
}

/// Steps one world into its rows (module doc).
fn step_world(
    env: &mut MultiEnv,
    mut b: MultiBuffers,
    actions: &[f64],
    final_obs: &mut [f32],
    final_mask: &mut [bool],
    reset: &mut bool,
    acting: &mut [bool],
) -> Result<()> {
    env.write_active(acting);
    env.step(actions, b.reborrow())?;
    let d = env.obs_dim();
    for (k, fm) in final_mask.iter_mut().enumerate() {
        *fm = acting[k] && (b.terminated[k] || b.truncated[k]);
        if *fm {
            final_obs[k * d..(k + 1) * d].copy_from_slice(&b.obs[k * d..(k + 1) * d]);
            // Black death from here on.
            b.obs[k * d..(k + 1) * d].fill(0.0);
        }
    }
    *reset = !env.running();
    if *reset {
        let m = acting.len();
        let mut rewards = vec![0.0; m];
        let mut term = vec![false; m];
        let mut trunc = vec![false; m];
        let mut terms = vec![0.0; m * N_TERMS];
        env.reset(
            None,
            None,
            MultiBuffers {
                obs: &mut *b.obs,
                rewards: &mut rewards,
                terminated: &mut term,
                truncated: &mut trunc,
                terms: &mut terms,
            },
        )?;
        for k in 0..m {
            if !acting[k] {
                // A black-death run ends with its world.
                b.truncated[k] = true;
                final_mask[k] = true;
                final_obs[k * d..(k + 1) * d].fill(0.0);
            }
        }
    }
    Ok(())
}
