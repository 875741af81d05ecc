//! N envs ("members") stepped in parallel (rayon) into caller-owned contiguous buffers, written once
//! for the single-agent env ([`crate::gym::BatchEnv`] = `Batch<GymEnv>`, one row per env) and the
//! fleet env ([`crate::multi::MultiBatch`] = `Batch<MultiEnv>`, one row per agent slot): a member is
//! a [`BatchMember`], and its rows are consecutive (member-major: row `w·M + k` is row `k` of
//! member `w`).
//!
//! Member `w` is seeded `seed + w` (wrapping) at a seeded reset; a batch never seeded behaves as
//! one seeded with 0. Each member's computation depends only on its own state, so results are
//! bit-identical to N single envs and independent of the rayon thread count.
//!
//! A batch step, per member:
//! 1. [`Autoreset::NextStep`], a member whose episode ended in the last step: it is reset instead,
//!    its action ignored; its rows hold the reset observation with reward 0, zero terms and both
//!    flags false.
//! 2. Otherwise it steps its acting rows ([`BatchMember::step_into`]).
//! 3. [`Autoreset::SameStep`]: a row that acted and ended keeps its final observation in
//!    [`Batch::final_observations`] (the final mask set) and then reads zeros ("black death")
//!    until its member resets; the member resets in the same step as its episode ends, every row
//!    then holding the new episode's first observation, and the rows that had ended before are
//!    reported truncated, with a zero final observation, so that their runs end with the episode.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{EnvError, Result};
use crate::reward::N_TERMS;

/// When a member whose episode ended is reset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Autoreset {
    /// Gymnasium 1.x default: the step after the episode ended resets the env, ignores its action,
    /// and returns the reset observation with reward 0, zero terms and both flags false.
    #[default]
    NextStep,
    /// The ending step resets the env at once and returns the reset observation; the final
    /// observation is kept in [`Batch::final_observations`] with [`Batch::final_mask`] set.
    SameStep,
}

/// The caller-owned output buffers of one step (row-major): one row per env of a
/// [`crate::gym::BatchEnv`], per agent slot of a [`crate::multi::MultiEnv`], per world and slot of a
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

    /// Zero rewards, flags and terms (a reset's).
    pub fn clear_step(&mut self) {
        self.rewards.fill(0.0);
        self.terminated.fill(false);
        self.truncated.fill(false);
        self.terms.fill(0.0);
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

/// What has happened to a row's ship by the end of a step (all false for a row that did not act,
/// and for a row reset by a NEXT_STEP autoreset).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RowEvents {
    /// Its hull has touched another ship's.
    pub collision: bool,
    /// It has reached its goal (its last waypoint).
    pub goal: bool,
    /// Its hull has touched land.
    pub grounding: bool,
}

/// An env that a [`Batch`] steps: a fixed number of rows (agent slots), each with its observation,
/// action, reward, flags and terms.
pub trait BatchMember: Clone + Send {
    /// Members in a batch smaller than this are stepped on the calling thread (waking the rayon
    /// pool costs more than stepping them); the result is the same either way.
    const PARALLEL_FROM: usize;
    /// Members per rayon task, at least.
    const MIN_PER_TASK: usize;
    /// What a member is called in errors (`env`, `world`).
    const NAME: &'static str;
    /// Starts an episode (`seed` as the member's own reset), writing every row's first observation
    /// into `obs` (`rows × obs_dim`).
    fn reset_obs(&mut self, seed: Option<u64>, obs: &mut [f32]) -> Result<()>;
    /// `None` when the member can step (it is in an episode); else what it is instead, for the
    /// error.
    fn not_running(&self) -> Option<String>;
    /// Whether row `k` acts in the next step.
    fn acting(&self, k: usize) -> bool;
    /// Checks row `k`'s action as the step would decode it.
    fn check_action(&self, k: usize, action: &[f64]) -> Result<()>;
    /// Steps with `actions` (`rows × action_dim`; rows that do not act are ignored) into `out`,
    /// and what ended each row that ended into `events`.
    fn step_into(
        &mut self,
        actions: &[f64],
        out: BatchBuffers<'_>,
        events: &mut [RowEvents],
    ) -> Result<()>;
    /// Whether the member's episode has ended (no row acts any more).
    fn episode_ended(&self) -> bool;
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

/// Per-member flags of the last batch step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct MemberFlags {
    /// NEXT_STEP: the episode ended on the last step; the next step resets.
    pending_reset: bool,
    /// This step reset the member.
    reset: bool,
}

/// N members stepped together (module doc).
#[derive(Clone)]
pub struct Batch<E> {
    members: Vec<E>,
    autoreset: Autoreset,
    flags: Vec<MemberFlags>,
    /// Per row: what ended its episode in the last step.
    events: Vec<RowEvents>,
    final_obs: Vec<f32>,
    final_mask: Vec<bool>,
    reset_mask: Vec<bool>,
    collision: Vec<bool>,
    goal: Vec<bool>,
    grounding: Vec<bool>,
    /// Scratch, per row: acting before the step.
    acting: Vec<bool>,
    /// Scratch: the actions as float64.
    wide: Vec<f64>,
    rows_per: usize,
    obs_dim: usize,
    action_dim: usize,
}

/// The shape of a batch member: its rows, and the length of a row's observation and action.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Shape {
    pub rows: usize,
    pub obs_dim: usize,
    pub action_dim: usize,
}

impl<E: BatchMember> Batch<E> {
    /// `n` copies (1..=65536) of `first` (of `shape`), copy `i` re-seeded with `i` by `seed`.
    pub(crate) fn replicate(
        first: E,
        shape: Shape,
        n: usize,
        autoreset: Autoreset,
        seed: fn(&mut E, u64),
    ) -> Result<Batch<E>> {
        if n == 0 || n > 65_536 {
            return Err(EnvError::invalid("num_envs", n, "an integer in 1..=65536"));
        }
        let (rows_per, obs_dim, action_dim) = (shape.rows, shape.obs_dim, shape.action_dim);
        let mut members = vec![first; n];
        for (i, e) in members.iter_mut().enumerate() {
            seed(e, i as u64);
        }
        let rows = n * rows_per;
        Ok(Batch {
            members,
            autoreset,
            flags: vec![MemberFlags::default(); n],
            events: vec![RowEvents::default(); rows],
            final_obs: vec![0.0; rows * obs_dim],
            final_mask: vec![false; rows],
            reset_mask: vec![false; n],
            collision: vec![false; rows],
            goal: vec![false; rows],
            grounding: vec![false; rows],
            acting: vec![false; rows],
            wide: vec![0.0; rows * action_dim],
            rows_per,
            obs_dim,
            action_dim,
        })
    }

    /// Number of members.
    pub fn len(&self) -> usize {
        self.members.len()
    }

    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }

    /// Rows: members × rows per member.
    pub fn rows(&self) -> usize {
        self.members.len() * self.rows_per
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

    /// Rows per member.
    pub fn rows_per_member(&self) -> usize {
        self.rows_per
    }

    pub fn members(&self) -> &[E] {
        &self.members
    }

    /// Resets every member (member `w` with `seed + w` when `seed` is given) and writes the
    /// `rows × obs_dim` observations into `obs`; every mask reads `reset_mask` afterwards.
    pub(crate) fn reset_all(
        &mut self,
        seed: Option<u64>,
        obs: &mut [f32],
        reset_mask: bool,
    ) -> Result<()> {
        check_len("obs", obs.len(), self.rows() * self.obs_dim)?;
        let d = self.rows_per * self.obs_dim;
        let result = (
            self.members.par_iter_mut(),
            obs.par_chunks_mut(d),
            self.flags.par_iter_mut(),
        )
            .into_par_iter()
            .enumerate()
            .try_for_each(|(w, (m, o, flags))| {
                *flags = MemberFlags::default();
                m.reset_obs(seed.map(|s| s.wrapping_add(w as u64)), o)
            });
        self.events.fill(RowEvents::default());
        self.final_mask.fill(false);
        self.refresh_masks();
        self.reset_mask.fill(reset_mask);
        result
    }

    /// Resets member `w` alone with `reset` into its rows `obs`; its masks are cleared.
    pub(crate) fn reset_member(
        &mut self,
        w: usize,
        reset: impl FnOnce(&mut E) -> Result<()>,
    ) -> Result<()> {
        let n = self.members.len();
        let m = self
            .members
            .get_mut(w)
            .ok_or_else(|| EnvError::invalid("env index", w, format!("0..{n}")))?;
        reset(m)?;
        self.flags[w] = MemberFlags::default();
        let rows = w * self.rows_per..(w + 1) * self.rows_per;
        self.events[rows.clone()].fill(RowEvents::default());
        self.final_mask[rows].fill(false);
        self.refresh_masks();
        Ok(())
    }

    pub(crate) fn member_mut(&mut self, w: usize) -> Option<&mut E> {
        self.members.get_mut(w)
    }

    /// Steps every member with its rows of `actions` (`rows × action_dim`), autoresetting as
    /// configured (module doc). Every action of an acting row is validated first: on an error
    /// nothing has been stepped.
    pub fn step(&mut self, actions: &[f32], out: BatchBuffers<'_>) -> Result<()> {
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

    fn step_wide(&mut self, wide: &[f64], out: BatchBuffers<'_>) -> Result<()> {
        let (m, d, ad) = (self.rows_per, self.obs_dim, self.action_dim);
        let next_step = self.autoreset == Autoreset::NextStep;
        for (w, (e, flags)) in self.members.iter().zip(&self.flags).enumerate() {
            if next_step && flags.pending_reset {
                continue;
            }
            if let Some(state) = e.not_running() {
                return Err(EnvError::invalid(
                    format!("{} {w}", E::NAME),
                    state,
                    "a running episode (call reset first)",
                ));
            }
            for k in 0..m {
                if e.acting(k) {
                    let r = w * m + k;
                    e.check_action(k, &wide[r * ad..(r + 1) * ad])
                        .map_err(|err| err.within(&format!("actions[{r}]")))?;
                }
            }
        }
        let mode = (self.autoreset, d);
        let n = self.members.len();
        let result = if n < E::PARALLEL_FROM {
            // Waking the pool costs more than stepping a few members here.
            (0..n).try_for_each(|w| {
                let (rm, rd) = (w * m..(w + 1) * m, w * m * d..(w + 1) * m * d);
                let terms = w * m * N_TERMS..(w + 1) * m * N_TERMS;
                step_member(
                    mode,
                    (
                        &mut self.members[w],
                        &mut self.flags[w],
                        &wide[w * m * ad..(w + 1) * m * ad],
                        &mut out.obs[rd.clone()],
                        &mut out.rewards[rm.clone()],
                        &mut out.terminated[rm.clone()],
                        &mut out.truncated[rm.clone()],
                        &mut out.terms[terms],
                        &mut self.final_obs[rd],
                        &mut self.final_mask[rm.clone()],
                        &mut self.events[rm.clone()],
                        &mut self.acting[rm],
                    ),
                )
                .map_err(|err| err.within(&format!("{} {w}", E::NAME)))
            })
        } else {
            (
                self.members.par_iter_mut(),
                self.flags.par_iter_mut(),
                wide.par_chunks(m * ad),
                out.obs.par_chunks_mut(m * d),
                out.rewards.par_chunks_mut(m),
                out.terminated.par_chunks_mut(m),
                out.truncated.par_chunks_mut(m),
                out.terms.par_chunks_mut(m * N_TERMS),
                self.final_obs.par_chunks_mut(m * d),
                self.final_mask.par_chunks_mut(m),
                self.events.par_chunks_mut(m),
                self.acting.par_chunks_mut(m),
            )
                .into_par_iter()
                .enumerate()
                .with_min_len(E::MIN_PER_TASK)
                .try_for_each(|(w, row)| {
                    step_member(mode, row).map_err(|err| err.within(&format!("{} {w}", E::NAME)))
                })
        };
        self.refresh_masks();
        result
    }

    fn refresh_masks(&mut self) {
        for (r, e) in self.events.iter().enumerate() {
            self.collision[r] = e.collision;
            self.goal[r] = e.goal;
            self.grounding[r] = e.grounding;
        }
        for (w, f) in self.flags.iter().enumerate() {
            self.reset_mask[w] = f.reset;
        }
    }

    /// `rows × obs_dim` final observations of the rows that ended in the last step (rows where
    /// [`Batch::final_mask`] is set; other rows hold stale data).
    pub fn final_observations(&self) -> &[f32] {
        &self.final_obs
    }

    /// Which rows ended an episode in the last step (SAME_STEP).
    pub fn final_mask(&self) -> &[bool] {
        &self.final_mask
    }

    /// Which members were reset by the last step (NEXT_STEP: the members whose rows hold a reset
    /// observation; SAME_STEP: those whose episode ended and restarted).
    pub fn reset_mask(&self) -> &[bool] {
        &self.reset_mask
    }

    /// Per row: what has happened to its ship by the last step.
    pub fn events(&self) -> &[RowEvents] {
        &self.events
    }

    /// Per row: hull contact with a ship by the last step ([`RowEvents`]).
    pub fn collisions(&self) -> &[bool] {
        &self.collision
    }

    /// Per row: the goal reached by the last step ([`RowEvents`]).
    pub fn goals(&self) -> &[bool] {
        &self.goal
    }

    /// Per row: grounding (hull contact with land) by the last step ([`RowEvents`]).
    pub fn groundings(&self) -> &[bool] {
        &self.grounding
    }
}

/// One member's share of a batch step: (member, flags, actions, obs, rewards, terminated,
/// truncated, terms, final_obs, final_mask, events, acting).
type MemberRow<'a, E> = (
    &'a mut E,
    &'a mut MemberFlags,
    &'a [f64],
    &'a mut [f32],
    &'a mut [f64],
    &'a mut [bool],
    &'a mut [bool],
    &'a mut [f64],
    &'a mut [f32],
    &'a mut [bool],
    &'a mut [RowEvents],
    &'a mut [bool],
);

/// Steps one member of a batch (or resets it, for a pending NEXT_STEP reset) into its rows.
fn step_member<E: BatchMember>((mode, d): (Autoreset, usize), row: MemberRow<'_, E>) -> Result<()> {
    let (
        e,
        flags,
        actions,
        obs,
        rewards,
        terminated,
        truncated,
        terms,
        final_obs,
        final_mask,
        events,
        acting,
    ) = row;
    let mut b = BatchBuffers {
        obs,
        rewards,
        terminated,
        truncated,
        terms,
    };
    events.fill(RowEvents::default());
    final_mask.fill(false);
    if mode == Autoreset::NextStep && flags.pending_reset {
        e.reset_obs(None, b.obs)?;
        b.clear_step();
        *flags = MemberFlags {
            reset: true,
            ..MemberFlags::default()
        };
        return Ok(());
    }
    for (k, a) in acting.iter_mut().enumerate() {
        *a = e.acting(k);
    }
    e.step_into(actions, b.reborrow(), events)?;
    let ended = e.episode_ended();
    *flags = MemberFlags::default();
    match mode {
        Autoreset::NextStep => flags.pending_reset = ended,
        Autoreset::SameStep => {
            for (k, fm) in final_mask.iter_mut().enumerate() {
                *fm = acting[k] && (b.terminated[k] || b.truncated[k]);
                if *fm {
                    final_obs[k * d..(k + 1) * d].copy_from_slice(&b.obs[k * d..(k + 1) * d]);
                    // Black death from here on.
                    b.obs[k * d..(k + 1) * d].fill(0.0);
                }
            }
            if ended {
                flags.reset = true;
                e.reset_obs(None, b.obs)?;
                for (k, fm) in final_mask.iter_mut().enumerate() {
                    if !acting[k] {
                        // A black-death run ends with its episode.
                        b.truncated[k] = true;
                        *fm = true;
                        final_obs[k * d..(k + 1) * d].fill(0.0);
                    }
                }
            }
        }
    }
    Ok(())
}
