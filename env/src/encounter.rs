//! COLREGs encounter classification: the two-angle entry criteria of the scoring reference (the
//! default) and the thesis's single relative-bearing classifier (eq. 3.26, Figure 3.5).
//!
//! Angles (degrees, compass, clockwise positive):
//! * `β`: bearing of the target seen from the own ship minus the own heading, in `(−180°, 180°]`.
//! * `α`: bearing of the own ship seen from the target minus the target heading, likewise.

use serde::{Deserialize, Serialize};

use crate::frame::{bearing, wrap_180, wrap_360, Vec2};

/// The own ship's situation with respect to one target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Situation {
    /// Head-on: both give way (Rule 14).
    #[serde(rename = "HO")]
    HeadOn,
    /// The own ship overtakes the target: give-way (Rules 13, 16).
    #[serde(rename = "OT-GW")]
    OvertakingGiveWay,
    /// The own ship is being overtaken: stand-on (Rules 13, 17).
    #[serde(rename = "OT-SO")]
    OvertakenStandOn,
    /// Crossing with the target on the own ship's starboard side ("crossing from right"): give-way
    /// (Rules 15, 16).
    #[serde(rename = "CR-GW")]
    CrossingGiveWay,
    /// Crossing with the target on the own ship's port side ("crossing from left"): stand-on
    /// (Rules 15, 17).
    #[serde(rename = "CR-SO")]
    CrossingStandOn,
    /// No rule applies.
    #[serde(rename = "none")]
    None,
}

impl Situation {
    pub const ALL: [Situation; 6] = [
        Situation::HeadOn,
        Situation::OvertakingGiveWay,
        Situation::OvertakenStandOn,
        Situation::CrossingGiveWay,
        Situation::CrossingStandOn,
        Situation::None,
    ];

    /// The label used in reports: `HO`, `OT-GW`, `OT-SO`, `CR-GW`, `CR-SO`, `none`.
    pub fn label(self) -> &'static str {
        match self {
            Situation::HeadOn => "HO",
            Situation::OvertakingGiveWay => "OT-GW",
            Situation::OvertakenStandOn => "OT-SO",
            Situation::CrossingGiveWay => "CR-GW",
            Situation::CrossingStandOn => "CR-SO",
            Situation::None => "none",
        }
    }

    pub fn from_label(s: &str) -> Option<Situation> {
        Situation::ALL.into_iter().find(|x| x.label() == s)
    }

    /// A stable integer code (observation feature): none 0, HO 1, OT-GW 2, OT-SO 3, CR-GW 4, CR-SO 5.
    pub fn code(self) -> u8 {
        match self {
            Situation::None => 0,
            Situation::HeadOn => 1,
            Situation::OvertakingGiveWay => 2,
            Situation::OvertakenStandOn => 3,
            Situation::CrossingGiveWay => 4,
            Situation::CrossingStandOn => 5,
        }
    }

    /// Whether the own ship has to keep out of the way (head-on counts: both give way).
    pub fn own_gives_way(self) -> bool {
        matches!(
            self,
            Situation::HeadOn | Situation::OvertakingGiveWay | Situation::CrossingGiveWay
        )
    }

    /// Whether the own ship is the stand-on vessel.
    pub fn own_stands_on(self) -> bool {
        matches!(
            self,
            Situation::OvertakenStandOn | Situation::CrossingStandOn
        )
    }
}

/// Which classifier decides situations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Classifier {
    /// Two-angle entry criteria of `colregs-scoring.md` §1. Default.
    #[default]
    TwoAngle,
    /// The thesis's eq. 3.26 relative bearing with the sectors of its Figure 3.5.
    Thesis,
}

/// The geometry of one own-ship/target pair that a classifier needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairGeometry {
    /// `β` `[deg]` in `(−180, 180]`.
    pub beta_deg: f64,
    /// `α` `[deg]` in `(−180, 180]`.
    pub alpha_deg: f64,
    /// Own speed over ground `[m/s]`.
    pub own_speed: f64,
    /// Target speed over ground `[m/s]`.
    pub target_speed: f64,
}

impl PairGeometry {
    /// From positions `[m]`, headings `[rad]` and speeds `[m/s]`.
    pub fn new(
        own_pos: Vec2,
        own_heading: f64,
        own_speed: f64,
        tgt_pos: Vec2,
        tgt_heading: f64,
        tgt_speed: f64,
    ) -> Self {
        let beta = wrap_180((bearing(own_pos, tgt_pos) - own_heading).to_degrees());
        let alpha = wrap_180((bearing(tgt_pos, own_pos) - tgt_heading).to_degrees());
        PairGeometry {
            beta_deg: beta,
            alpha_deg: alpha,
            own_speed,
            target_speed: tgt_speed,
        }
    }
}

/// Two-angle entry criteria (`colregs-scoring.md` §1), checked in the reference's order.
pub fn classify_two_angle(g: &PairGeometry) -> Situation {
    let (b, a) = (g.beta_deg, g.alpha_deg);
    let (b360, a360) = (wrap_360(b), wrap_360(a));
    if 112.5 < b360 && b360 < 247.5 && a.abs() < 45.0 && g.own_speed < g.target_speed {
        Situation::OvertakenStandOn
    } else if 112.5 < a360 && a360 < 247.5 && b.abs() < 45.0 && g.own_speed > g.target_speed {
        Situation::OvertakingGiveWay
    } else if b.abs() < 13.0 && a.abs() < 13.0 {
        Situation::HeadOn
    } else if 0.0 < b360 && b360 < 112.5 && -112.5 < a && a < -10.0 {
        Situation::CrossingGiveWay
    } else if 0.0 < a360 && a360 < 112.5 && -112.5 < b && b < -10.0 {
        Situation::CrossingStandOn
    } else {
        Situation::None
    }
}

/// Half-width of the thesis's head-on sector `[deg]` (30° in total, Figure 3.5).
pub const THESIS_HEAD_ON_HALF_DEG: f64 = 15.0;
/// The overtaking boundary: 22.5° abaft the beam, `[deg]` from the bow (Rule 13(b)).
pub const THESIS_OVERTAKING_DEG: f64 = 112.5;

/// The thesis's classifier. Its eq. 3.26, `β = atan2(y_asv − y_obs, x_asv − x_obs) − ψ_obs`, is where
/// the own ship (ASV) lies as seen from the obstacle, i.e. the reference's `α`:
/// `|α| ≤ 15°` head-on, `|α| > 112.5°` overtaking (the ASV comes up from abaft the obstacle's beam),
/// `15° < α ≤ 112.5°` the ASV is on the obstacle's starboard side, so the obstacle crosses from the
/// ASV's left (stand-on), and `−112.5° ≤ α < −15°` crossing from the right (give-way).
pub fn classify_thesis(g: &PairGeometry) -> Situation {
    let a = g.alpha_deg;
    if a.abs() <= THESIS_HEAD_ON_HALF_DEG {
        Situation::HeadOn
    } else if a.abs() > THESIS_OVERTAKING_DEG {
        Situation::OvertakingGiveWay
    } else if a > 0.0 {
        Situation::CrossingStandOn
    } else {
        Situation::CrossingGiveWay
    }
}

/// Classifies with the chosen classifier.
pub fn classify(classifier: Classifier, g: &PairGeometry) -> Situation {
    match classifier {
        Classifier::TwoAngle => classify_two_angle(g),
        Classifier::Thesis => classify_thesis(g),
    }
}
