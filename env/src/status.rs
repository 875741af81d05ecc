//! Navigational status and the own ship's responsibility towards a target: COLREGs Rule 13 first,
//! then Rules 14/15 between power-driven vessels, then Rule 18. This is the one definition; the
//! encounter tracker (`scoring::tracker`, a layer above) and the scripted pilots (VO, SBG, SB-MPC)
//! call it.
//!
//! The own ship is a power-driven vessel underway. With a target's geometric situation
//! ([`Situation`], from the classifier) and its status:
//!
//! | situation | power-driven target | sailing, fishing, restricted, not under command | constrained by draught |
//! |---|---|---|---|
//! | OT-GW (own ship overtakes) | give-way, R13 | give-way, R13 | give-way, R13 |
//! | OT-SO (own ship overtaken) | stand-on, R13 | stand-on, R13 | stand-on, R13 |
//! | HO | give-way, R14 | give-way, R18(a) | give-way, R18(d) |
//! | CR-GW (target to starboard) | give-way, R15 | give-way, R18(a) | give-way, R18(d) |
//! | CR-SO (target to port) | stand-on, R15 | give-way, R18(a) | give-way, R18(d) |
//! | none (risk of collision, no sector) | none | give-way, R18(a) | give-way, R18(d) |
//!
//! Rule 18 opens "except where Rules 9, 10 and 13 otherwise require": an overtaking vessel keeps out
//! of the way of any vessel she overtakes, and a vessel that overtakes the own ship keeps out of the
//! way, whatever their status (Rule 13(a)). Rule 18(a) makes a power-driven vessel keep out of the
//! way of a vessel not under command (i), restricted in her ability to manoeuvre (ii), engaged in
//! fishing (iii) and a sailing vessel (iv). Rule 18(d)(i) asks every vessel other than one not
//! under command or restricted in her ability to manoeuvre to "avoid impeding the safe passage of a
//! vessel constrained by her draught"; the project treats that as give-way (early, substantial
//! action, Rule 8(f)), a simplification: Rule 8(f)(iii) keeps the steering rules in force once risk
//! of collision exists.

use serde::{Deserialize, Serialize};

use crate::encounter::Situation;

/// A vessel's navigational status (COLREGs Rules 3 and 18; the lights and shapes of Rules 23-28).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default, Serialize, Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum NavStatus {
    /// A power-driven vessel underway (Rule 3(b)). Default.
    #[default]
    PowerDriven,
    /// A sailing vessel (Rule 3(c)).
    Sailing,
    /// A vessel engaged in fishing (Rule 3(d)).
    Fishing,
    /// A vessel restricted in her ability to manoeuvre (Rule 3(g)).
    Restricted,
    /// A vessel not under command (Rule 3(f)).
    NotUnderCommand,
    /// A vessel constrained by her draught (Rule 3(h)).
    ConstrainedByDraught,
}

impl NavStatus {
    pub const ALL: [NavStatus; 6] = [
        NavStatus::PowerDriven,
        NavStatus::Sailing,
        NavStatus::Fishing,
        NavStatus::Restricted,
        NavStatus::NotUnderCommand,
        NavStatus::ConstrainedByDraught,
    ];

    /// The name used in scenario documents (`power_driven`, `sailing`, ...).
    pub fn label(self) -> &'static str {
        match self {
            NavStatus::PowerDriven => "power_driven",
            NavStatus::Sailing => "sailing",
            NavStatus::Fishing => "fishing",
            NavStatus::Restricted => "restricted",
            NavStatus::NotUnderCommand => "not_under_command",
            NavStatus::ConstrainedByDraught => "constrained_by_draught",
        }
    }

    /// A stable integer code (observation feature): the order of [`NavStatus::ALL`], 0 power-driven.
    pub fn code(self) -> u8 {
        NavStatus::ALL.iter().position(|s| *s == self).unwrap_or(0) as u8
    }

    pub fn is_power_driven(self) -> bool {
        self == NavStatus::PowerDriven
    }
}

/// The hulls and statuses of an episode's ships, as the encounter tracker needs them
/// (`scoring::tracker::EncounterTracker::set_vessels`, a layer above).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Vessels {
    /// The own ship's hull length `[m]`.
    pub own_length_m: f64,
    /// Per target: its status and hull length `[m]`.
    pub targets: Vec<(NavStatus, f64)>,
}

/// The own ship's duty towards one target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Role {
    /// Keep out of the way (head-on counts: both give way).
    #[serde(rename = "give-way")]
    GiveWay,
    /// Keep course and speed.
    #[serde(rename = "stand-on")]
    StandOn,
    /// No rule applies (situation `none` with a power-driven target, or never detected).
    #[serde(rename = "none")]
    None,
}

impl Role {
    /// The role of the own ship in `situation` towards a power-driven vessel.
    pub fn of(situation: Situation) -> Role {
        responsibility(situation, NavStatus::PowerDriven).0
    }
}

/// The rule that sets the own ship's role.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Responsibility {
    /// Overtaking, Rule 13 (comes before Rule 18).
    #[serde(rename = "R13")]
    Overtaking,
    /// Head-on, Rule 14 (two power-driven vessels).
    #[serde(rename = "R14")]
    HeadOn,
    /// Crossing, Rule 15 (two power-driven vessels).
    #[serde(rename = "R15")]
    Crossing,
    /// Rule 18(a): keep out of the way of a vessel not under command, restricted, fishing or sailing.
    #[serde(rename = "R18(a)")]
    Rule18a,
    /// Rule 18(d): do not impede a vessel constrained by her draught.
    #[serde(rename = "R18(d)")]
    Rule18d,
    /// No rule.
    #[serde(rename = "none")]
    None,
}

impl Responsibility {
    /// The label used in reports: `R13`, `R14`, `R15`, `R18(a)`, `R18(d)`, `none`.
    pub fn label(self) -> &'static str {
        match self {
            Responsibility::Overtaking => "R13",
            Responsibility::HeadOn => "R14",
            Responsibility::Crossing => "R15",
            Responsibility::Rule18a => "R18(a)",
            Responsibility::Rule18d => "R18(d)",
            Responsibility::None => "none",
        }
    }
}

/// The own ship's (a power-driven vessel's) role towards a target of status `status` in geometric
/// situation `situation`, and the rule that sets it (the module's table).
pub fn responsibility(situation: Situation, status: NavStatus) -> (Role, Responsibility) {
    use Situation as S;
    match situation {
        S::OvertakingGiveWay => return (Role::GiveWay, Responsibility::Overtaking),
        S::OvertakenStandOn => return (Role::StandOn, Responsibility::Overtaking),
        _ => {}
    }
    match status {
        NavStatus::PowerDriven => match situation {
            S::HeadOn => (Role::GiveWay, Responsibility::HeadOn),
            S::CrossingGiveWay => (Role::GiveWay, Responsibility::Crossing),
            S::CrossingStandOn => (Role::StandOn, Responsibility::Crossing),
            _ => (Role::None, Responsibility::None),
        },
        NavStatus::ConstrainedByDraught => (Role::GiveWay, Responsibility::Rule18d),
        _ => (Role::GiveWay, Responsibility::Rule18a),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_driven_roles_are_the_situations_roles() {
        for s in Situation::ALL {
            let (role, _) = responsibility(s, NavStatus::PowerDriven);
            assert_eq!(role == Role::GiveWay, s.own_gives_way(), "{s:?}");
            assert_eq!(role == Role::StandOn, s.own_stands_on(), "{s:?}");
        }
    }
}
