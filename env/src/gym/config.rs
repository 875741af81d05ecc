//! The env's configuration: where episodes come from, the decision period, and the action,
//! observation, risk and reward settings.
//!
//! ```json
//! {"source": {"type": "imazu", "case": null, "own_speed_mps": 8, "meeting_time_s": 150},
//!  "decision_steps": 5,
//!  "action": {"kind": "continuous", "max_course_offset_deg": 90},
//!  "observation": {"max_targets": 4, "sectors": 0},
//!  "reward": {"weights": {"collision": 10}},
//!  "classifier": "two_angle",
//!  "residual": null}
//! ```
//! Every section and field is optional; unknown keys are rejected.

use serde::{Deserialize, Serialize};

use crate::agent::{agent_sections, ActionConfig, HasAgentSections, ObsConfig, ResidualConfig};
use crate::encounter::Classifier;
use crate::error::{check, EnvError, Result};
use crate::presets::{
    RandomConfig, IMAZU_CASES, IMAZU_MEETING_TIME_S, IMAZU_OWN_SPEED_MPS, THESIS_NAMES,
};
use crate::reward::{RewardConfig, RiskParams};
use crate::scenario::Scenario;
use crate::scoring::ScoringConfig;
use crate::sensing::SensorsConfig;

/// Where each episode's scenario comes from (`"type"`-tagged).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
#[allow(clippy::large_enum_variant)] // a config value, built once per env
pub enum SourceConfig {
    /// `presets::random` with these settings and a seed drawn from the env's RNG. Default.
    Random(RandomConfig),
    /// A rescaled Imazu case (`presets::imazu`).
    Imazu(ImazuSource),
    /// One of the thesis's situations (`presets::thesis`).
    Thesis(ThesisSource),
    /// The same scenario every episode.
    Fixed(FixedSource),
    /// One of a list of scenarios at every reset (e.g. a stress run's failures, a folder of
    /// extracted encounters), or with `random_share` a random encounter instead.
    List(ListSource),
}

impl Default for SourceConfig {
    fn default() -> Self {
        SourceConfig::Random(RandomConfig::default())
    }
}

/// `{"type": "imazu", ...}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImazuSource {
    /// The case, 1..=22; null draws one uniformly at every reset. Default null.
    pub case: Option<usize>,
    /// Own speed `[m/s]`, in [0.5, 9.5]. Default 8.
    pub own_speed_mps: f64,
    /// Time from the start to the common meeting point `[s]`. Default 150.
    pub meeting_time_s: f64,
}

impl Default for ImazuSource {
    fn default() -> Self {
        ImazuSource {
            case: None,
            own_speed_mps: IMAZU_OWN_SPEED_MPS,
            meeting_time_s: IMAZU_MEETING_TIME_S,
        }
    }
}

/// `{"type": "thesis", "name": ...}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ThesisSource {
    /// `head_on`, `overtaking`, `crossing_left`, `crossing_right` or `combined`; null draws one
    /// uniformly at every reset. Default `head_on`.
    pub name: Option<String>,
}

impl Default for ThesisSource {
    fn default() -> Self {
        ThesisSource {
            name: Some("head_on".into()),
        }
    }
}

/// `{"type": "fixed", "scenario": {...}}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixedSource {
    /// The scenario (the `Scenario` JSON schema).
    pub scenario: Scenario,
}

/// `{"type": "list", "scenarios": [{...}, ...], "random_share": 0, "random": {...}}`: every reset
/// draws one of `scenarios` uniformly (or the reset's `case`, 1-based), except that with
/// probability `random_share` it draws an encounter of the random generator with the `random`
/// settings instead (a curriculum: the share of random encounters beside the listed hard cases).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ListSource {
    /// The scenarios (the `Scenario` JSON schema), at least one.
    pub scenarios: Vec<Scenario>,
    /// The probability of a random encounter instead, in [0, 1]. Default 0.
    #[serde(default)]
    pub random_share: f64,
    /// The random generator's settings for those. Default its defaults.
    #[serde(default)]
    pub random: RandomConfig,
}

impl SourceConfig {
    pub fn validate(&self) -> Result<()> {
        match self {
            SourceConfig::Random(r) => r.validate().map_err(|e| e.within("source")),
            SourceConfig::Imazu(i) => {
                if let Some(c) = i.case {
                    check::in_range("source.case", c as f64, 1.0, IMAZU_CASES as f64)?;
                }
                check::in_range("source.own_speed_mps", i.own_speed_mps, 0.5, 9.5)?;
                check::in_range("source.meeting_time_s", i.meeting_time_s, 1.0, 3600.0)?;
                Ok(())
            }
            SourceConfig::Thesis(t) => match &t.name {
                Some(n) if !THESIS_NAMES.contains(&n.as_str()) => Err(EnvError::Unknown {
                    kind: "thesis scenario (source.name)".into(),
                    name: n.clone(),
                    known: THESIS_NAMES.join(", "),
                }),
                _ => Ok(()),
            },
            SourceConfig::Fixed(f) => f
                .scenario
                .validate()
                .map_err(|e| e.within("source.scenario")),
            SourceConfig::List(l) => {
                if l.scenarios.is_empty() {
                    return Err(EnvError::invalid(
                        "source.scenarios",
                        "[]",
                        "at least one scenario",
                    ));
                }
                for (i, s) in l.scenarios.iter().enumerate() {
                    s.validate()
                        .map_err(|e| e.within(&format!("source.scenarios[{i}]")))?;
                }
                check::in_range("source.random_share", l.random_share, 0.0, 1.0)?;
                l.random.validate().map_err(|e| e.within("source.random"))
            }
        }
    }
}

/// The complete env configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EnvConfig {
    /// Where episodes come from. Default `{"type": "random"}` with the `RandomConfig` defaults.
    pub source: SourceConfig,
    /// Simulation steps per env step, 1..=10000 (the action is held over them). Default 5, i.e.
    /// 0.5 s at the presets' dt = 0.1 s.
    pub decision_steps: usize,
    /// Action space and its map to set-points.
    pub action: ActionConfig,
    /// Observation layout.
    pub observation: ObsConfig,
    /// The collision-risk measure (target ranking and the `risk` reward term).
    pub risk: RiskParams,
    /// Reward terms and weights.
    pub reward: RewardConfig,
    /// The rules of the road: the COLREGs scoring constants (`shared/reference/colregs-scoring.md`),
    /// read by the encounter tracker that the reward and the observation use, and by the episode's
    /// COLREGs report. Default: the reference's.
    pub scoring: ScoringConfig,
    /// Encounter classifier that freezes the roles of the reward and the observation. Default
    /// `two_angle` (the scoring reference's; the COLREGs report always uses it).
    pub classifier: Classifier,
    /// Record the episode ([`crate::sim::Episode`]: states, set-points, forces, cross-track and
    /// progress, for scoring and rendering); off, only the actions, the effort and the contact are
    /// kept. Default true.
    pub record_tracks: bool,
    /// Simulation steps between recorded samples, 1..=10000 (the final sample is always kept).
    /// Default 1: the record has the resolution of `sim::simulate`'s, and the COLREGs report is
    /// the one `simulate` gives for the same trajectory. `decision_steps` records at the decision
    /// rate (less memory; the report then sees a coarser track).
    pub record_every: usize,
    /// What the own ship senses of the targets, for every episode: replaces the drawn scenario's
    /// `sensors` ([`crate::sensing::SensorsConfig`]: `"perfect"`, `"ais"`, `"radar"`,
    /// `"ais+radar"` or an object). Default none: each scenario's own (`"perfect"` unless it says
    /// otherwise; written as `null`).
    pub sensors: Option<SensorsConfig>,
    /// The residual action mode ([`crate::agent::residual`]): the action (continuous or discrete)
    /// is a bounded correction of this base planner's set-point (or, with `mode` `"preference"`,
    /// sets the planner's cost preferences), so the zero action is the planner itself;
    /// `{"base": "sbmpc:improved", "params": null, "mode": "setpoint", "course": "offset",
    /// "max_course_offset_deg": 30, "max_scale": 2, "max_speed_factor": 0.5,
    /// "course_preference": [0.25, 16], "speed_preference": [0.25, 4]}`. The plain action's
    /// `max_course_offset_deg`, `min_speed_mps` and `max_speed_mps` then go unused; its `kind`,
    /// cells and `max_offset_rate_deg_s` apply (the rate limit only in the `"offset"` course
    /// mode). Default none (null): the action corrects the LOS course at the cruise speed.
    pub residual: Option<ResidualConfig>,
}

impl Default for EnvConfig {
    fn default() -> Self {
        EnvConfig {
            source: SourceConfig::default(),
            decision_steps: 5,
            action: ActionConfig::default(),
            observation: ObsConfig::default(),
            risk: RiskParams::default(),
            reward: RewardConfig::default(),
            scoring: ScoringConfig::default(),
            classifier: Classifier::default(),
            record_tracks: true,
            record_every: 1,
            sensors: None,
            residual: None,
        }
    }
}

agent_sections!(EnvConfig);

impl EnvConfig {
    /// Checks every field; the error names the first offending one.
    pub fn validate(&self) -> Result<()> {
        self.source.validate()?;
        self.agent_sections().validate()?;
        if let Some(s) = &self.sensors {
            s.validate("sensors")?;
            if matches!(&self.source, SourceConfig::Random(r) if r.sensor_ranges.is_some()) {
                return Err(EnvError::invalid(
                    "sensors",
                    "given with source.sensor_ranges",
                    "one of them: `sensors` senses every episode alike, `source.sensor_ranges` \
                     draws each episode's sensors",
                ));
            }
        }
        crate::agent::residual::validate_sections(
            self.residual.as_ref(),
            &self.action,
            &self.observation,
        )?;
        if self.record_every < 1 || self.record_every > 10_000 {
            return Err(EnvError::invalid(
                "record_every",
                self.record_every,
                "an integer in 1..=10000",
            ));
        }
        Ok(())
    }

    /// Parses and validates a JSON config (unknown keys are errors).
    pub fn from_json(text: &str) -> Result<EnvConfig> {
        let c: EnvConfig = crate::error::parse_json("env config", text)?;
        c.validate()?;
        Ok(c)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("an env config always serialises")
    }
}
