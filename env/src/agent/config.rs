//! The config sections every agent reads, in the single-agent env's config
//! ([`crate::gym::EnvConfig`]) and the fleet env's ([`crate::multi::MultiConfig`]) alike, and their
//! one validation.

use super::action::ActionConfig;
use super::obs::ObsConfig;
use crate::encounter::Classifier;
use crate::error::{EnvError, Result};
use crate::reward::{RewardConfig, RiskParams};
use crate::scoring::ScoringConfig;

/// The agent's sections of an env config, borrowed (the fields keep their places in the config's
/// JSON: serde's `flatten` does not combine with `deny_unknown_fields`).
#[derive(Debug, Clone, Copy)]
pub struct AgentSections<'a> {
    /// Simulation steps per decision step, 1..=10000.
    pub decision_steps: usize,
    pub action: &'a ActionConfig,
    pub observation: &'a ObsConfig,
    pub risk: &'a RiskParams,
    pub reward: &'a RewardConfig,
    pub scoring: &'a ScoringConfig,
    pub classifier: Classifier,
}

impl AgentSections<'_> {
    /// Checks every section; the error names the first offending field.
    pub fn validate(&self) -> Result<()> {
        if self.decision_steps < 1 || self.decision_steps > 10_000 {
            return Err(EnvError::invalid(
                "decision_steps",
                self.decision_steps,
                "an integer in 1..=10000",
            ));
        }
        self.action.validate("action")?;
        self.observation.validate("observation")?;
        self.risk.validate("risk")?;
        self.reward.validate("reward")?;
        self.scoring.validate().map_err(|e| e.within("scoring"))
    }
}

/// An env config with the agent's sections.
pub trait HasAgentSections {
    fn agent_sections(&self) -> AgentSections<'_>;
}

/// Implements [`HasAgentSections`] for a config struct whose fields carry the sections' names.
macro_rules! agent_sections {
    ($config:ty) => {
        impl $crate::agent::HasAgentSections for $config {
            fn agent_sections(&self) -> $crate::agent::AgentSections<'_> {
                $crate::agent::AgentSections {
                    decision_steps: self.decision_steps,
                    action: &self.action,
                    observation: &self.observation,
                    risk: &self.risk,
                    reward: &self.reward,
                    scoring: &self.scoring,
                    classifier: self.classifier,
                }
            }
        }
    };
}
pub(crate) use agent_sections;
