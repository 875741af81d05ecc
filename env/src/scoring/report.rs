//! The COLREGs report: per pair, every measure, penalty and score that applies; per episode, the
//! aggregates. A score or penalty whose rule does not apply is absent from the JSON (not null, not 0).

use serde::{Deserialize, Serialize};

use crate::encounter::Situation;

pub use crate::status::{NavStatus, Responsibility, Role};

fn is_power_driven(s: &NavStatus) -> bool {
    s.is_power_driven()
}

/// The penalties of one pair (all in `[0, 1]`); only those of the pair's role are present.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Penalties {
    /// Late action, Rule 8/16 (give-way).
    #[serde(rename = "P_delay", default, skip_serializing_if = "Option::is_none")]
    pub p_delay: Option<f64>,
    /// Action not readily apparent, `P_Δψ,app · P_ΔU,app` (give-way).
    #[serde(rename = "P_app", default, skip_serializing_if = "Option::is_none")]
    pub p_app: Option<f64>,
    /// Course change not apparent, `P_Δψ,app` (give-way).
    #[serde(
        rename = "P_dpsi_app",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub p_dpsi_app: Option<f64>,
    /// Speed change not apparent, `P_ΔU,app` (give-way).
    #[serde(rename = "P_du_app", default, skip_serializing_if = "Option::is_none")]
    pub p_du_app: Option<f64>,
    /// No starboard turn in a head-on situation (HO).
    #[serde(rename = "P14_nst", default, skip_serializing_if = "Option::is_none")]
    pub p14_nst: Option<f64>,
    /// Course change of the stand-on ship (stand-on).
    #[serde(rename = "P17_dpsi", default, skip_serializing_if = "Option::is_none")]
    pub p17_dpsi: Option<f64>,
    /// Speed change of the stand-on ship (stand-on).
    #[serde(rename = "P17_du", default, skip_serializing_if = "Option::is_none")]
    pub p17_du: Option<f64>,
    /// Timing of the stand-on manoeuvre (stand-on).
    #[serde(rename = "P17_delta", default, skip_serializing_if = "Option::is_none")]
    pub p17_delta: Option<f64>,
    /// Turn to port in a crossing stand-on case, R17(c) (stand-on; always 0 in OT-SO).
    #[serde(rename = "P17_port", default, skip_serializing_if = "Option::is_none")]
    pub p17_port: Option<f64>,
}

/// The scores of one pair (all in `[0, 1]`, 1 fully compliant). `safety` is always present; the
/// rule scores only where the rule applies to the role.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Scores {
    /// `S_safety` (every pair, detected or not).
    pub safety: f64,
    /// Rule 8 (every role).
    #[serde(rename = "S8", default, skip_serializing_if = "Option::is_none")]
    pub s8: Option<f64>,
    /// Rule 13 (OT-GW, OT-SO).
    #[serde(rename = "S13", default, skip_serializing_if = "Option::is_none")]
    pub s13: Option<f64>,
    /// Rule 14 (HO).
    #[serde(rename = "S14", default, skip_serializing_if = "Option::is_none")]
    pub s14: Option<f64>,
    /// Rule 15 (CR-GW, CR-SO).
    #[serde(rename = "S15", default, skip_serializing_if = "Option::is_none")]
    pub s15: Option<f64>,
    /// Rule 16 (OT-GW, CR-GW).
    #[serde(rename = "S16", default, skip_serializing_if = "Option::is_none")]
    pub s16: Option<f64>,
    /// Rule 17 (OT-SO, CR-SO).
    #[serde(rename = "S17", default, skip_serializing_if = "Option::is_none")]
    pub s17: Option<f64>,
}

/// The names of the rule scores, in report order: Rules 8 and 13-17 (`colregs-scoring.md` §§4-6).
pub const RULE_NAMES: [&str; 6] = ["S8", "S13", "S14", "S15", "S16", "S17"];

impl Scores {
    /// The rule scores (S8, S13-S17, without `safety`), with their names ([`RULE_NAMES`]).
    pub fn rules(&self) -> [(&'static str, Option<f64>); 6] {
        let s = [self.s8, self.s13, self.s14, self.s15, self.s16, self.s17];
        std::array::from_fn(|i| (RULE_NAMES[i], s[i]))
    }

    /// Sets every present score, `safety` included, to 0 (physical collision).
    pub(crate) fn zero(&mut self) {
        self.safety = 0.0;
        for s in [
            &mut self.s8,
            &mut self.s13,
            &mut self.s14,
            &mut self.s15,
            &mut self.s16,
            &mut self.s17,
        ] {
            if s.is_some() {
                *s = Some(0.0);
            }
        }
    }
}

/// One (own ship, target) pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairReport {
    /// Target index.
    pub target: usize,
    /// Situation at `t_detect` (`none` if never detected).
    pub situation: Situation,
    /// Own-ship role, frozen from `t_detect` (Rules 13-18, [`crate::status::responsibility`]).
    pub role: Role,
    /// The target's navigational status; absent for a power-driven target.
    #[serde(default, skip_serializing_if = "is_power_driven")]
    pub status: NavStatus,
    /// The rule that set the role (`R13`, `R14`, `R15`, `R18(a)`, `R18(d)`, `none`); absent for a
    /// power-driven target, where the situation says it (OT R13, HO R14, CR R15).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub responsibility: Option<Responsibility>,
    /// The pair's range scale factor ([`super::RangeConfig::length_scale`]); absent when it is 1
    /// (the longer hull of the pair is `reference_length_m` long, e.g. two Viknes 830).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range_scale: Option<f64>,
    /// Detection time `[s]`; absent if the target never posed a risk.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t_detect_s: Option<f64>,
    /// Range at `t_detect` `[m]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r_detect_m: Option<f64>,
    /// Time of the first manoeuvre in `[t_detect, t_cpa]` (through the first sample after `t_cpa`)
    /// `[s]`; absent without one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t_maneuver_s: Option<f64>,
    /// Range at `t_maneuver` `[m]`; absent without a manoeuvre.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r_maneuver_m: Option<f64>,
    /// Realised minimum range `[m]` (from `t_detect` on; over the whole episode if never detected).
    pub r_cpa_m: f64,
    /// Time of the realised minimum range `[s]`.
    pub t_cpa_s: f64,
    /// `α` at `t_cpa` `[deg]` in `(−180, 180]`.
    pub alpha_cpa_deg: f64,
    /// `β` at `t_cpa` `[deg]` in `(−180, 180]`.
    pub beta_cpa_deg: f64,
    /// First time after `t_detect` the pair is past and clear `[s]`; absent if never.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t_clear_s: Option<f64>,
    /// `|Δψ|`, the largest course change from the course at `t_detect` over `[t_detect, t_cpa]` `[deg]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dpsi_deg: Option<f64>,
    /// `Δψ⁺`, the largest change to starboard over the same window `[deg]` (≥ 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dpsi_starboard_deg: Option<f64>,
    /// The largest change to port over the same window `[deg]` (≥ 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dpsi_port_deg: Option<f64>,
    /// `U₀ = U(t_detect)`, own speed over ground at detection `[m/s]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u0_mps: Option<f64>,
    /// `ΔU = (U₀ − min U)/U₀` over the window `[-]` (0 when `U₀ = 0`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub du_rel: Option<f64>,
    /// `ΔU_abs = max |U − U₀|` over the window `[m/s]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub du_abs_mps: Option<f64>,
    pub penalties: Penalties,
    pub scores: Scores,
}

/// Minimum and mean of one rule score over the pairs where it applies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MinMean {
    pub min: f64,
    pub mean: f64,
    /// Number of pairs where the rule applies.
    pub n: usize,
}

/// Per-rule aggregates over pairs; a rule that applies to no pair is absent.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RuleSummary {
    #[serde(rename = "S8", default, skip_serializing_if = "Option::is_none")]
    pub s8: Option<MinMean>,
    #[serde(rename = "S13", default, skip_serializing_if = "Option::is_none")]
    pub s13: Option<MinMean>,
    #[serde(rename = "S14", default, skip_serializing_if = "Option::is_none")]
    pub s14: Option<MinMean>,
    #[serde(rename = "S15", default, skip_serializing_if = "Option::is_none")]
    pub s15: Option<MinMean>,
    #[serde(rename = "S16", default, skip_serializing_if = "Option::is_none")]
    pub s16: Option<MinMean>,
    #[serde(rename = "S17", default, skip_serializing_if = "Option::is_none")]
    pub s17: Option<MinMean>,
}

impl RuleSummary {
    /// Aggregates the rule scores of `pairs`.
    pub(crate) fn of(pairs: &[PairReport]) -> RuleSummary {
        let agg = |pick: fn(&Scores) -> Option<f64>| {
            let (mut min, mut sum, mut n) = (f64::INFINITY, 0.0, 0usize);
            for v in pairs.iter().filter_map(|p| pick(&p.scores)) {
                min = min.min(v);
                sum += v;
                n += 1;
            }
            (n > 0).then(|| MinMean {
                min,
                mean: sum / n as f64,
                n,
            })
        };
        RuleSummary {
            s8: agg(|s| s.s8),
            s13: agg(|s| s.s13),
            s14: agg(|s| s.s14),
            s15: agg(|s| s.s15),
            s16: agg(|s| s.s16),
            s17: agg(|s| s.s17),
        }
    }
}

/// The COLREGs compliance report of one episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ColregsReport {
    /// A physical (hull) collision happened; every score of the episode is then 0.
    pub collision: bool,
    /// The target of the hull contact.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub collision_target: Option<usize>,
    /// Minimum range to any target over the whole episode `[m]`; absent without targets.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_range_m: Option<f64>,
    /// Minimum of the applicable rule scores over all pairs; 1 when no rule applies; 0 on collision.
    pub overall: f64,
    /// Rule 8(b) wiggle count: own-ship heading reversals with a swing in (2°, 30°).
    pub wiggles: u32,
    /// Per-rule minimum and mean over pairs.
    pub rules: RuleSummary,
    /// One entry per target, in target order.
    pub pairs: Vec<PairReport>,
}

impl ColregsReport {
    /// Compact JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a COLREGs report always serialises")
    }

    /// Indented JSON.
    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(self).expect("a COLREGs report always serialises")
    }
}
