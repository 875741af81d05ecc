//! COLREGs compliance scoring of an episode, after `shared/reference/colregs-scoring.md` (the
//! protocol-evaluation line of Woerner 2016/2019, Minne 2017, with the listed defects corrected).
//! A pure function of the logged tracks: [`score_tracks`], or [`score_episode`] for a
//! [`crate::sim::Episode`].
//!
//! States are `[x, y, ψ, u, v, r]` in NED ([`crate::frame`]). Speed over ground is `U = √(u² + v²)`
//! and the course over ground `χ` is the direction of the NED velocity
//! ([`crate::vessel::VesselState::course`]).
//! The reference's relative bearings `α`, `β` use the headings `ψ` (they describe aspect, as the
//! lights do); its "course change" `Δψ` and the manoeuvre test use the course over ground `χ`, which
//! is what another vessel observes by eye or radar.
//!
//! # The pipeline, per (own ship, target) pair
//! Steps 1, 2 and the onset of step 4 are the [`tracker::EncounterTracker`]'s, replayed over the
//! record (the same tracker the environment steps online for its reward and observation).
//!
//! 1. **Detection** (`t_detect`, `r_detect`): the first sample at which the target is within
//!    `ranges.r_detect_m` and the predicted DCPA ([`crate::cpa::cpa`] with both ships holding their
//!    current NED velocities) is below `R_min` with the CPA still ahead (`t_CPA > 0`); the first
//!    sample if that already holds there. `r_detect` is the range at that sample.
//! 2. **Situation and role** at `t_detect` by [`crate::encounter::classify_two_angle`]
//!    (reference §1). The role is frozen: it is never re-classified for this pair. `t_clear_s`
//!    reports when the pair is first past and clear (both velocity vectors point away from the
//!    other ship by more than 112.5°, or the range is opening beyond `r_detect`).
//! 3. **Realised closest approach** (`r_cpa`, `t_cpa`, `α_cpa`, `β_cpa`): the minimum range of the
//!    piecewise-linear tracks from `t_detect` on (over the whole episode for an undetected pair),
//!    refined inside the segment between samples, with the poses interpolated there. Starting at
//!    `t_detect` keeps `t_cpa ≥ t_detect`. It differs from the episode minimum only if the ships
//!    were closer before the risk was first detected, i.e. after an earlier pass that was never
//!    predicted inside `R_min`.
//! 4. **Manoeuvre and changes** over `[t_detect, t_cpa]`, relative to `t_detect`: the samples
//!    from `t_detect` through the first sample after `t_cpa` (a sampled manoeuvre that turns the
//!    range from closing to opening first shows there; without it, a give-way ship whose turn or
//!    slow-down opens the range at once would have an empty window). Later changes are not avoiding
//!    action and are ignored. `t_maneuver` is the first sample with `|χ − χ₀| ≥ 3°` or
//!    `|U − U₀| ≥ 1 m/s`, `r_maneuver` the range there.
//!    `Δψ = max |χ − χ₀|`, `Δψ⁺ = max (χ − χ₀)` (starboard is clockwise, positive), the port change
//!    `max (χ₀ − χ)`; `χ` is unwrapped so a turn through south stays continuous.
//!    `ΔU = (U₀ − min U)/U₀` (0 when `U₀ = 0`: a still ship cannot slow down) and
//!    `ΔU_abs = max |U − U₀|` (a speed-up also breaks "keep her speed").
//! 5. **Penalties and scores** by role (reference §§3-6, [`ScoringConfig`]'s methods):
//!    `S_safety` for every pair; give-way (HO, OT-GW, CR-GW): `P_delay`, `P_Δψ,app`, `P_ΔU,app`,
//!    `P_app`, S8; HO adds `P14_nst`, S14; OT-GW S16, S13; CR-GW S16, S15; stand-on (OT-SO, CR-SO):
//!    `P17_Δψ`, `P17_ΔU`, `P17_Δ`, `P17_port` (0 in OT-SO), S17, `S8 = S_r`, and S13 or S15 = S17;
//!    `none`: no rule score.
//!
//! # Per episode
//! 6. **Collision**: a hull contact (`collision = Some(target)`) sets every present score of the
//!    episode, `safety` included, to 0; a pair whose realised `r_cpa` is below `R_col` is "scored as
//!    a collision" (reference §2): its present scores are 0. Penalties and geometry are still
//!    reported.
//! 7. **Aggregates**: per rule (S8, S13-S17) the minimum and mean over the pairs where it applies;
//!    `overall` = the minimum of all applicable rule scores over all pairs, 0 on collision.
//! 8. **Rule 8(b) wiggle count** over the own ship's whole course record (see
//!    [`tracker::WiggleDetector`] for the precise definition of a reversal); `min_range_m` over all targets and the whole episode.
//!
//! # Choices where the reference is silent
//! * A target that is never detected is reported with situation `none`, role `none`, no detection,
//!   manoeuvre, penalty or rule fields, its realised closest approach over the whole episode, and its
//!   `safety` score for information; it enters neither the rule aggregates nor `overall`.
//! * A detected pair in situation `none` likewise has only `safety` and the measures of step 4.
//! * `overall` is 1 when no rule applies to any pair (the minimum over an empty set of scores in
//!   `[0, 1]`: nothing was required of the own ship); `safety`, not being a rule score, does not
//!   enter it.
//! * Without a manoeuvre `r_maneuver_m`/`t_maneuver_s` are absent, `P_delay = 1` (reference) and
//!   `P17_Δ = 0` (nothing to time; `P17_Δψ` is then 0 and a speed drift below the 1 m/s manoeuvre
//!   threshold is not penalised).
//! * `P_delay` uses the pair's own `r_detect` (the range at `t_detect`), so a target already inside
//!   the detection range at the start is not held against the own ship.
//! * One encounter per target: a pair is scored from its first detection; a second approach to the
//!   same target later in the episode is not scored as a separate encounter.
//! * `min_range_m` is absent when there are no targets.
//!
//! Sample rate: detection and the manoeuvre are resolved to one sample; `r_cpa` is exact for
//! straight-line motion between samples. Cost: a few linear passes over the samples per target and
//! three own-ship buffers and one target buffer per episode.

mod config;
mod formulas;
mod report;
mod rules;
mod track;
pub mod tracker;

pub use config::{
    EncounterConfig, GiveWayConfig, HeadOnConfig, RangeConfig, Rule8Config, SafetyConfig,
    ScoringConfig, StandOnConfig,
};
pub use report::{
    ColregsReport, MinMean, NavStatus, PairReport, Penalties, Responsibility, Role, RuleSummary,
    Scores, RULE_NAMES,
};

use crate::encounter::{Classifier, Situation};
use crate::error::{EnvError, Result};
use crate::sim::Episode;

pub use crate::status::Vessels;
pub use track::{Changes, Closest};
pub use tracker::{
    count_wiggles, reversals, EncounterTracker, PairTrack, Reversal, RoleMemory, WiggleDetector,
};

/// Largest magnitude accepted for a time `[s]` or a state component (`[m]`, `[rad]`, `[m/s]`,
/// `[rad/s]`), so that differences and squares stay finite.
pub const MAX_ABS_INPUT: f64 = 1e9;

const STATE_NAMES: [&str; 6] = ["x", "y", "psi", "u", "v", "r"];

fn check_track(name: &str, track: &[[f64; 6]], n: usize) -> Result<()> {
    if track.len() != n {
        return Err(EnvError::invalid(
            name,
            format!("{} samples", track.len()),
            format!("{n} samples, one per entry of t"),
        ));
    }
    for (k, s) in track.iter().enumerate() {
        for (j, v) in s.iter().enumerate() {
            if !(v.is_finite() && v.abs() <= MAX_ABS_INPUT) {
                return Err(EnvError::invalid(
                    format!("{name}[{k}].{}", STATE_NAMES[j]),
                    v,
                    format!("a finite number with magnitude <= {MAX_ABS_INPUT}"),
                ));
            }
        }
    }
    Ok(())
}

/// The checks of [`score_tracks`]' tracks ([`report`] checks that there is a sample and the
/// collision index).
fn check_inputs(t: &[f64], own: &[[f64; 6]], targets: &[Vec<[f64; 6]>]) -> Result<()> {
    let n = t.len();
    for (k, &v) in t.iter().enumerate() {
        if !(v.is_finite() && v.abs() <= MAX_ABS_INPUT) {
            return Err(EnvError::invalid(
                format!("t[{k}]"),
                v,
                format!("a finite time with magnitude <= {MAX_ABS_INPUT}"),
            ));
        }
        if k > 0 && v <= t[k - 1] {
            return Err(EnvError::invalid(
                format!("t[{k}]"),
                v,
                format!("a time > t[{}] = {} (strictly increasing)", k - 1, t[k - 1]),
            ));
        }
    }
    check_track("own", own, n)?;
    for (i, tr) in targets.iter().enumerate() {
        check_track(&format!("targets[{i}]"), tr, n)?;
    }
    Ok(())
}

/// Scores one pair from its tracker state; the second value is the pair's minimum range over the
/// whole episode `[m]`. `last` is the index of the last sample.
fn score_pair(
    target: usize,
    tracker: &EncounterTracker,
    last: usize,
    base: &ScoringConfig,
) -> (PairReport, f64) {
    let track = &tracker.pairs()[target];
    let pair_cfg = tracker.pair_config(target);
    let cfg = &pair_cfg;
    let scale = cfg.ranges.r_detect_m / base.ranges.r_detect_m;
    let det = track.detection;
    let (whole, from_detection) = tracker.closest(target);
    let whole = whole.expect("the tracker has seen at least one sample");
    let closest = from_detection.unwrap_or(whole);
    let episode_min = whole.r;
    let geo = closest.geometry();
    let safety = cfg.safety_score(closest.r, geo.alpha_deg, geo.beta_deg);
    let mut pair = PairReport {
        target,
        situation: Situation::None,
        role: Role::None,
        status: track.status,
        responsibility: None,
        range_scale: (scale != 1.0).then_some(scale),
        t_detect_s: None,
        r_detect_m: None,
        t_maneuver_s: None,
        r_maneuver_m: None,
        r_cpa_m: closest.r,
        t_cpa_s: geo.t,
        alpha_cpa_deg: geo.alpha_deg,
        beta_cpa_deg: geo.beta_deg,
        t_clear_s: None,
        dpsi_deg: None,
        dpsi_starboard_deg: None,
        dpsi_port_deg: None,
        u0_mps: None,
        du_rel: None,
        du_abs_mps: None,
        penalties: Penalties::default(),
        scores: Scores {
            safety,
            ..Scores::default()
        },
    };
    let (Some(det), Some(ch)) = (det, track.changes()) else {
        return (pair, episode_min);
    };
    let situation = det.situation;
    // The closest approach lies in [t_k, t_k+1): the window runs through sample k + 1.
    let kc = (closest.k + 1).min(last);
    let k_maneuver = track.maneuver.filter(|&k| k <= kc);
    let r_maneuver = k_maneuver.and(track.maneuver_range);
    pair.situation = situation;
    pair.role = det.role;
    pair.responsibility = (!track.status.is_power_driven()).then_some(det.responsibility);
    pair.t_detect_s = Some(det.t);
    pair.r_detect_m = Some(det.range);
    pair.t_maneuver_s = k_maneuver.and(track.maneuver_t);
    pair.r_maneuver_m = r_maneuver;
    pair.t_clear_s = track.cleared_t;
    pair.dpsi_deg = Some(ch.dpsi_deg);
    pair.dpsi_starboard_deg = Some(ch.starboard_deg);
    pair.dpsi_port_deg = Some(ch.port_deg);
    pair.u0_mps = Some(ch.u0);
    pair.du_rel = Some(ch.du_rel());
    pair.du_abs_mps = Some(ch.du_abs);
    let inputs = rules::Inputs {
        situation,
        role: det.role,
        responsibility: det.responsibility,
        r_detect: det.range,
        r_maneuver,
        r_cpa: closest.r,
        alpha_cpa: geo.alpha_deg,
        beta_cpa: geo.beta_deg,
        changes: ch,
    };
    let (penalties, scores) = rules::score(cfg, &inputs, safety);
    pair.penalties = penalties;
    pair.scores = scores;
    (pair, episode_min)
}

/// Pair `i`'s overall COLREGs score as the report would give it now, once its scoring window has
/// closed ([`tracker::PairTrack::scoring_window_closed`]; `None` before): the minimum of the pair's
/// applicable rule scores, 0 for a pass inside `R_col`. Hull contact is not included (the report
/// zeroes every pair of an episode with contact).
pub fn pair_overall(tracker: &EncounterTracker, i: usize) -> Option<f64> {
    let track = tracker.pairs().get(i)?;
    if !track.scoring_window_closed() || tracker.samples() == 0 {
        return None;
    }
    let cfg = tracker.config();
    let (pair, _) = score_pair(i, tracker, tracker.samples() - 1, cfg);
    if pair.r_cpa_m < tracker.pairs()[i].ranges.r_col_m {
        return Some(0.0);
    }
    Some(
        pair.scores
            .rules()
            .iter()
            .filter_map(|(_, s)| *s)
            .fold(1.0_f64, f64::min),
    )
}

/// The COLREGs report of the samples a tracker has seen (at least one), with hull contact with
/// target `collision` if any. This is the reference's report when the tracker classifies with
/// [`Classifier::TwoAngle`] (as [`score_tracks`]'s does).
pub fn report(tracker: &EncounterTracker, collision: Option<usize>) -> Result<ColregsReport> {
    let cfg = tracker.config();
    let n = tracker.samples();
    if n == 0 {
        return Err(EnvError::invalid(
            "t",
            "[] (no samples)",
            "at least one sample",
        ));
    }
    if let Some(i) = collision {
        if i >= tracker.pairs().len() {
            return Err(EnvError::invalid(
                "collision",
                i,
                if tracker.pairs().is_empty() {
                    "none: there are no targets".to_string()
                } else {
                    format!("a target index in 0..{}", tracker.pairs().len())
                },
            ));
        }
    }
    let mut pairs = Vec::with_capacity(tracker.pairs().len());
    let mut min_range: Option<f64> = None;
    for i in 0..tracker.pairs().len() {
        let (pair, r_min) = score_pair(i, tracker, n - 1, cfg);
        min_range = Some(min_range.map_or(r_min, |m: f64| m.min(r_min)));
        pairs.push(pair);
    }
    for (p, track) in pairs.iter_mut().zip(tracker.pairs()) {
        // Reference §2: a pass inside R_col "is scored as a collision" (the pair's scores are 0);
        // hull contact zeroes every pair of the episode.
        if collision.is_some() || p.r_cpa_m < track.ranges.r_col_m {
            p.scores.zero();
        }
    }
    let overall = if collision.is_some() {
        0.0
    } else {
        pairs
            .iter()
            .flat_map(|p| p.scores.rules())
            .filter_map(|(_, s)| s)
            .fold(1.0_f64, f64::min)
    };
    Ok(ColregsReport {
        collision: collision.is_some(),
        collision_target: collision,
        min_range_m: min_range,
        overall,
        wiggles: tracker.wiggles(),
        rules: RuleSummary::of(&pairs),
        pairs,
    })
}

/// Scores an episode from its logged tracks.
///
/// * `t`: `(n,)` sample times `[s]`, strictly increasing, `n ≥ 1` (any spacing).
/// * `own`: `(n, 6)` own-ship states `[x, y, ψ, u, v, r]`.
/// * `targets`: `(k, n, 6)` target states, same layout (`k` may be 0).
/// * `collision`: the target index of the hull contact, if any.
///
/// Errors name the offending field: a length that differs from `t`'s, a non-finite (or
/// `|·| > 1e9`) value, a time that does not increase, a collision index out of range, or an invalid
/// `cfg`. Deterministic: the same inputs give bit-identical reports.
pub fn score_tracks(
    t: &[f64],
    own: &[[f64; 6]],
    targets: &[Vec<[f64; 6]>],
    collision: Option<usize>,
    cfg: &ScoringConfig,
) -> Result<ColregsReport> {
    score_tracks_of(t, own, targets, collision, cfg, None)
}

/// [`score_tracks`] for ships of the given hulls and statuses ([`Vessels`]; `None`: power-driven
/// Viknes 830 hulls): each pair's ranges are scaled by its hull lengths and its role follows Rule 18.
pub fn score_tracks_of(
    t: &[f64],
    own: &[[f64; 6]],
    targets: &[Vec<[f64; 6]>],
    collision: Option<usize>,
    cfg: &ScoringConfig,
    vessels: Option<&Vessels>,
) -> Result<ColregsReport> {
    cfg.validate()?;
    check_inputs(t, own, targets)?;
    if let Some(v) = vessels {
        if v.targets.len() != targets.len() {
            return Err(EnvError::invalid(
                "vessels.targets",
                format!("{} entries", v.targets.len()),
                format!("{} entries, one per target", targets.len()),
            ));
        }
        check_length("vessels.own_length_m", v.own_length_m)?;
        for (i, (_, l)) in v.targets.iter().enumerate() {
            check_length(&format!("vessels.targets[{i}].length_m"), *l)?;
        }
    }
    let tracker = EncounterTracker::replay(cfg, Classifier::TwoAngle, t, own, targets, vessels);
    report(&tracker, collision)
}

fn check_length(field: &str, l: f64) -> Result<()> {
    crate::error::check::positive(field, l)
}

/// Scores a recorded episode: [`score_tracks`] on its arrays, with the first hull contact as the
/// collision.
pub fn score_episode(ep: &Episode, cfg: &ScoringConfig) -> Result<ColregsReport> {
    score_tracks_of(
        &ep.t,
        &ep.own,
        &ep.targets,
        ep.collision.map(|c| c.target),
        cfg,
        ep.vessels.as_ref(),
    )
}
