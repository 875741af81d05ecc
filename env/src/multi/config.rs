//! The multi-agent env's configuration.
//!
//! ```json
//! {"source": {"type": "ring", "ships": 8, "radius_m": 1000},
//!  "drivers": ["agent", "agent", "vo", "sbg", "agent", "agent", "sbmpc", "los"],
//!  "decision_steps": 5,
//!  "observation": {"max_targets": 4}}
//! ```
//! Every section and field is optional; unknown keys are rejected.

use serde::{Deserialize, Serialize};

use super::scenario::{Driver, FleetSource};
use crate::agent::{agent_sections, ActionConfig, HasAgentSections, ObsConfig, ResidualConfig};
use crate::encounter::Classifier;
use crate::error::{EnvError, Result};
use crate::reward::{RewardConfig, RiskParams};
use crate::scoring::ScoringConfig;
use crate::sensing::SensorsConfig;

/// The name that makes a ship an agent in [`MultiConfig::drivers`].
pub const AGENT: &str = "agent";

/// The complete multi-agent env configuration. The decision period and the action, observation,
/// risk, reward, scoring and classifier sections are every agent's ([`crate::agent::AgentSections`],
/// as in the single-agent [`crate::gym::EnvConfig`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MultiConfig {
    /// Where episodes come from. Default the ring of 4 ships.
    pub source: FleetSource,
    /// Who steers each ship, by fleet index: `agent`, or a pilot name of the env's factory (`los`,
    /// `vo`, `sbg`, `sbmpc`, optionally with `:preset`). Empty: every ship an agent (a fixed
    /// scenario keeps its own drivers). Otherwise exactly one entry per ship of the source's
    /// largest episode. Default empty.
    pub drivers: Vec<String>,
    /// Simulation steps per env step, 1..=10000. Default 5 (0.5 s at dt = 0.1 s).
    pub decision_steps: usize,
    pub action: ActionConfig,
    pub observation: ObsConfig,
    pub risk: RiskParams,
    pub reward: RewardConfig,
    pub scoring: ScoringConfig,
    /// Default `two_angle`.
    pub classifier: Classifier,
    /// What every ship senses of the others, for every episode: replaces the drawn fleet
    /// scenario's `sensors` ([`crate::sensing::SensorsConfig`]; every ship, agent or pilot, with
    /// sensors and a tracker of its own: [`super::Fleet`]), with a `sensors_seed` of the episode's
    /// own ([`crate::sensing::episode_seed`]). Default none: the scenario's own (`"perfect"`
    /// unless a fixed scenario says otherwise).
    pub sensors: Option<SensorsConfig>,
    /// The residual action mode for every agent ship ([`crate::agent::residual`]; as the
    /// single-agent env's `residual`): each agent's base planner sees the other ships at sea as the
    /// fleet's pilots do. Default none (null).
    pub residual: Option<ResidualConfig>,
}

impl Default for MultiConfig {
    fn default() -> Self {
        MultiConfig {
            source: FleetSource::default(),
            drivers: Vec::new(),
            decision_steps: 5,
            action: ActionConfig::default(),
            observation: ObsConfig::default(),
            risk: RiskParams::default(),
            reward: RewardConfig::default(),
            scoring: ScoringConfig::default(),
            classifier: Classifier::default(),
            sensors: None,
            residual: None,
        }
    }
}

agent_sections!(MultiConfig);

impl MultiConfig {
    /// Checks every field; the error names the first offending one. Pilot names are checked when
    /// the env builds them (its factory knows them).
    pub fn validate(&self) -> Result<()> {
        self.source.validate()?;
        self.agent_sections().validate()?;
        if let Some(s) = &self.sensors {
            s.validate("sensors")?;
        }
        crate::agent::residual::validate_sections(
            self.residual.as_ref(),
            &self.action,
            &self.observation,
        )?;
        self.drivers()?;
        Ok(())
    }

    /// The driver of each ship `0..max_ships` (see [`MultiConfig::drivers`]).
    pub fn drivers(&self) -> Result<Vec<Driver>> {
        let n = self.source.max_ships();
        if self.drivers.is_empty() {
            return Ok(match &self.source {
                FleetSource::Fixed(f) => {
                    f.scenario.ships.iter().map(|s| s.driver.clone()).collect()
                }
                _ => vec![Driver::Agent; n],
            });
        }
        if self.drivers.len() != n {
            return Err(EnvError::invalid(
                "drivers",
                format!("{} entries", self.drivers.len()),
                format!("one entry per ship: {n} (or none: every ship an agent)"),
            ));
        }
        self.drivers
            .iter()
            .enumerate()
            .map(|(i, d)| match d.as_str() {
                AGENT => Ok(Driver::Agent),
                "" => Err(EnvError::invalid(
                    format!("drivers[{i}]"),
                    "\"\"",
                    "agent, or a pilot name such as los, vo, sbg, sbmpc",
                )),
                name => Ok(Driver::Pilot {
                    name: name.to_string(),
                    params: serde_json::Value::Null,
                }),
            })
            .collect()
    }

    /// Parses and validates a JSON config (unknown keys are errors).
    pub fn from_json(text: &str) -> Result<MultiConfig> {
        let c: MultiConfig = crate::error::parse_json("multi-agent env config", text)?;
        c.validate()?;
        Ok(c)
    }
}
