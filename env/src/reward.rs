//! The per-step reward of the Gymnasium environment: a documented weighted sum of named terms, and
//! the COLREGs assessment (CPA, collision risk, frozen encounter roles) it shares with the observation.
//!
//! `r = Σ_k w_k x_k` over the terms of [`TERM_NAMES`], in that order. The raw values `x_k` are:
//!
//! | term | raw value `x_k` per decision step | default `w_k` |
//! |---|---|---|
//! | `progress` | `min(Δs, U_ref n dt) / (U_ref N dt)`: path progress `Δs` `[m]` over the nominal distance of a decision step, capped at cruise speed (so going faster than cruise earns nothing extra); `U_ref = max(cruise, 1 m/s)`, `n` the simulation steps run, `N` the decision period | 0.05 |
//! | `cross_track` | `−min(\|e\| / e_s, 1)`, `e` the LOS cross-track error (eq. 3.25); times `cross_track_in_encounter` (default 1) while any target's role is frozen | 0.02 |
//! | `risk` | `−max_i ρ_i`, the largest [`collision_risk`] over the targets | 0.1 |
//! | `colregs` | `−max_i c_i`, the largest role-aware COLREGs penalty in `[0, 1]` (below) | 0.1 |
//! | `rule8` | `−1` on a step that completes a Rule 8(b) "wiggle" (a heading reversal after a swing between 2° and 30°), else 0 | 0.2 |
//! | `collision` | `−1` on the step of the first hull contact | 10 |
//! | `goal` | `+1` on the step the last waypoint is reached without contact | 10 |
//! | `time` | `−n / N` | 0.01 |
//!
//! COLREGs penalty `c_i` for a target whose role is frozen (see [`TargetAssessment::role`]), with
//! `Δψ = Γ(ψ − ψ_ref)` the own heading change since the role was frozen (positive to starboard) and
//! `ramp(x) = clip((x − 4°)/(30° − 4°), 0, 1)` (the thresholds of `colregs-scoring.md` §4, §6):
//! * HO (Rule 14) and CR-GW (Rule 15): turning to port, `ramp(−Δψ)`;
//! * CR-GW (Rule 15) and OT-GW (Rule 13): crossing ahead of the stand-on vessel,
//!   `(1 − d_CPA/d_s)₊ min(1, d_CPA/L)` (`L` the hull length: the side is undefined on a dead
//!   collision course) when the predicted CPA (0 ≤ t_CPA ≤ T) puts the own ship ahead of the target
//!   (`−25° < α_CPA < 165°` for CR-GW, `|α_CPA| < 45°` for OT-GW, scoring §5);
//! * CR-SO and OT-SO (Rule 17): manoeuvring when not needed,
//!   `P17_Δ(r) (1.5 ramp(|Δψ|) + 0.25 ramp_U(|ΔU|))` with `P17_Δ` of scoring §6 (1 beyond close
//!   quarters `L_max`, falling to 0 at `L_min`); for CR-SO also a port turn `ramp(−Δψ)` (Rule 17(c)).
//!
//! Each `c_i` is clipped to `[0, 1]`.
//!
//! The defaults make a nominal per-step reward of order 0.01-0.1 and terminal rewards of ±10; in an
//! empty sea, pure path following at cruise speed has the highest return (tests/reward.rs).

use serde::{Deserialize, Serialize};

use crate::cpa::{cpa, Cpa};
use crate::encounter::{classify, Classifier, PairGeometry, Situation};
use crate::error::{check, EnvError, Result};
use crate::frame::{bearing, ned_to_body, unit, wrap_180, wrap_pi, Vec2};
use crate::world::{Motion, World};

/// Parameters of the collision-risk measure [`collision_risk`], shared by the observation (target
/// ranking) and the reward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RiskParams {
    /// Safe passing distance `d_s` `[m]`: a predicted DCPA at or beyond it, or a range beyond it with
    /// no approach inside the horizon, carries no risk. Default 190 (`r_pref`, scoring §2).
    pub safe_distance_m: f64,
    /// Range at which the range risk reaches 1 `[m]`. Default 30 (`R_col`, scoring §2).
    pub collision_range_m: f64,
    /// Look-ahead horizon `T` `[s]`: closest approaches further ahead carry no CPA risk. Default 300.
    pub horizon_s: f64,
}

impl Default for RiskParams {
    fn default() -> Self {
        RiskParams {
            safe_distance_m: 190.0,
            collision_range_m: 30.0,
            horizon_s: 300.0,
        }
    }
}

impl RiskParams {
    pub fn validate(&self, prefix: &str) -> Result<()> {
        check::non_negative(
            &format!("{prefix}.collision_range_m"),
            self.collision_range_m,
        )?;
        if !(self.safe_distance_m.is_finite() && self.safe_distance_m > self.collision_range_m) {
            return Err(EnvError::invalid(
                format!("{prefix}.safe_distance_m"),
                self.safe_distance_m,
                format!(
                    "a finite number > collision_range_m ({})",
                    self.collision_range_m
                ),
            ));
        }
        check::positive(&format!("{prefix}.horizon_s"), self.horizon_s)?;
        Ok(())
    }
}

/// Collision risk `ρ ∈ [0, 1]` of a target at range `r` `[m]` with closest point of approach `c`:
///
/// `ρ = max(ρ_CPA, ρ_r)`, `ρ_CPA = (1 − d_CPA/d_s)₊ (1 − t_CPA/T)` when `0 ≤ t_CPA ≤ T` (else 0),
/// `ρ_r = clip((d_s − r)/(d_s − r_col), 0, 1)`: a CPA-based risk (thesis eq. 3.34's threat test made
/// graded) with a range fallback for targets that are already close.
#[inline]
pub fn collision_risk(range: f64, c: &Cpa, p: &RiskParams) -> f64 {
    let range_risk =
        ((p.safe_distance_m - range) / (p.safe_distance_m - p.collision_range_m)).clamp(0.0, 1.0);
    let cpa_risk = if c.t_cpa >= 0.0 && c.t_cpa <= p.horizon_s {
        (1.0 - c.d_cpa / p.safe_distance_m).max(0.0) * (1.0 - c.t_cpa / p.horizon_s)
    } else {
        0.0
    };
    let r = range_risk.max(cpa_risk);
    if r.is_nan() {
        0.0
    } else {
        r
    }
}

/// The largest allowed reward weight: every raw term is at most 1 in magnitude, so a step's reward stays
/// far inside float32's range.
pub const MAX_WEIGHT: f64 = 1e6;

/// The reward weights `w_k`; the field names are [`TERM_NAMES`], each in `[0, MAX_WEIGHT]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RewardWeights {
    /// Path progress `[1]`. Default 0.05.
    pub progress: f64,
    /// Cross-track error `[1]`. Default 0.02.
    pub cross_track: f64,
    /// Collision risk (closeness to targets) `[1]`. Default 0.1.
    pub risk: f64,
    /// Role-aware COLREGs penalty `[1]`. Default 0.1.
    pub colregs: f64,
    /// Rule 8(b) wiggle penalty `[1]`. Default 0.2.
    pub rule8: f64,
    /// Terminal collision penalty `[1]`. Default 10.
    pub collision: f64,
    /// Reaching the goal `[1]`. Default 10.
    pub goal: f64,
    /// Time penalty per decision step `[1]`. Default 0.01.
    pub time: f64,
}

impl Default for RewardWeights {
    fn default() -> Self {
        RewardWeights {
            progress: 0.05,
            cross_track: 0.02,
            risk: 0.1,
            colregs: 0.1,
            rule8: 0.2,
            collision: 10.0,
            goal: 10.0,
            time: 0.01,
        }
    }
}

impl RewardWeights {
    /// The weights in the order of [`TERM_NAMES`].
    pub fn to_array(&self) -> [f64; N_TERMS] {
        [
            self.progress,
            self.cross_track,
            self.risk,
            self.colregs,
            self.rule8,
            self.collision,
            self.goal,
            self.time,
        ]
    }
}

/// Reward settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RewardConfig {
    /// The term weights.
    pub weights: RewardWeights,
    /// Cross-track error at which the `cross_track` term saturates `[m]`. Default 100 (`R_min`).
    pub cross_track_scale_m: f64,
    /// Factor on the `cross_track` term while any target's role is frozen (an encounter is under
    /// way), in `[0, 1]`: 0 leaves the own ship free to stand off its path for an encounter and asks
    /// only for the return once every target is past and clear `[1]`. Default 1 (always the same).
    pub cross_track_in_encounter: f64,
    /// A target's role is frozen when it comes within this range `[m]` with a predicted DCPA below
    /// `detect_dcpa_m` while closing. Default 2500 (`r_detect`, scoring §2).
    pub detect_range_m: f64,
    /// Predicted DCPA below which a target engages `[m]`. Default 100 (`R_min`, scoring §2).
    pub detect_dcpa_m: f64,
    /// `L_max`, close quarters `[m]`: beyond it a stand-on manoeuvre is not needed. Default 1100.
    pub close_quarters_m: f64,
    /// `L_min`, immediate danger `[m]`: inside it a stand-on manoeuvre is free. Default 200.
    pub immediate_danger_m: f64,
    /// Heading change below which no manoeuvre is counted `[deg]`. Default 4 (scoring §4, §6).
    pub course_tolerance_deg: f64,
    /// Heading change at which a COLREGs penalty saturates `[deg]`. Default 30 (scoring §4, §6).
    pub course_full_deg: f64,
    /// Smallest heading swing counted as a Rule 8(b) wiggle `[deg]`. Default 2 (scoring §4).
    pub wiggle_min_deg: f64,
    /// Largest heading swing counted as a Rule 8(b) wiggle `[deg]`. Default 30 (scoring §4).
    pub wiggle_max_deg: f64,
}

impl Default for RewardConfig {
    fn default() -> Self {
        RewardConfig {
            weights: RewardWeights::default(),
            cross_track_scale_m: 100.0,
            cross_track_in_encounter: 1.0,
            detect_range_m: 2500.0,
            detect_dcpa_m: 100.0,
            close_quarters_m: 1100.0,
            immediate_danger_m: 200.0,
            course_tolerance_deg: 4.0,
            course_full_deg: 30.0,
            wiggle_min_deg: 2.0,
            wiggle_max_deg: 30.0,
        }
    }
}

impl RewardConfig {
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let f = |n: &str| format!("{prefix}.{n}");
        for (name, w) in TERM_NAMES.iter().zip(self.weights.to_array()) {
            // Bounded so that every reward stays finite in float32 (SB3 stores rewards as f32).
            check::in_range(&f(&format!("weights.{name}")), w, 0.0, MAX_WEIGHT)?;
        }
        check::positive(&f("cross_track_scale_m"), self.cross_track_scale_m)?;
        check::in_range(
            &f("cross_track_in_encounter"),
            self.cross_track_in_encounter,
            0.0,
            1.0,
        )?;
        check::positive(&f("detect_range_m"), self.detect_range_m)?;
        check::positive(&f("detect_dcpa_m"), self.detect_dcpa_m)?;
        check::non_negative(&f("immediate_danger_m"), self.immediate_danger_m)?;
        if !(self.close_quarters_m.is_finite() && self.close_quarters_m > self.immediate_danger_m) {
            return Err(EnvError::invalid(
                f("close_quarters_m"),
                self.close_quarters_m,
                format!(
                    "a finite number > immediate_danger_m ({})",
                    self.immediate_danger_m
                ),
            ));
        }
        check::in_range(
            &f("course_tolerance_deg"),
            self.course_tolerance_deg,
            0.0,
            180.0,
        )?;
        if !(self.course_full_deg.is_finite()
            && self.course_full_deg > self.course_tolerance_deg
            && self.course_full_deg <= 180.0)
        {
            return Err(EnvError::invalid(
                f("course_full_deg"),
                self.course_full_deg,
                format!(
                    "a number in ({}, 180] (above course_tolerance_deg)",
                    self.course_tolerance_deg
                ),
            ));
        }
        check::in_range(&f("wiggle_min_deg"), self.wiggle_min_deg, 0.0, 180.0)?;
        check::in_range(
            &f("wiggle_max_deg"),
            self.wiggle_max_deg,
            self.wiggle_min_deg,
            360.0,
        )?;
        Ok(())
    }
}

/// Number of reward terms.
pub const N_TERMS: usize = 8;

/// The reward terms, in the order of [`RewardTerms::to_array`] and of the batch's term buffer.
pub const TERM_NAMES: [&str; N_TERMS] = [
    "progress",
    "cross_track",
    "risk",
    "colregs",
    "rule8",
    "collision",
    "goal",
    "time",
];

/// One step's weighted reward contributions `w_k x_k`; the reward is their sum in this order.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RewardTerms {
    pub progress: f64,
    pub cross_track: f64,
    pub risk: f64,
    pub colregs: f64,
    pub rule8: f64,
    pub collision: f64,
    pub goal: f64,
    pub time: f64,
}

impl RewardTerms {
    /// The contributions in the order of [`TERM_NAMES`].
    pub fn to_array(&self) -> [f64; N_TERMS] {
        [
            self.progress,
            self.cross_track,
            self.risk,
            self.colregs,
            self.rule8,
            self.collision,
            self.goal,
            self.time,
        ]
    }

    /// The reward: the sum of the contributions in the order of [`TERM_NAMES`].
    pub fn total(&self) -> f64 {
        self.to_array().iter().sum()
    }

    /// The contribution named `name`, if it is one of [`TERM_NAMES`].
    pub fn get(&self, name: &str) -> Option<f64> {
        TERM_NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| self.to_array()[i])
    }

    /// Weighted contributions from raw values (order of [`TERM_NAMES`]).
    fn weighted(w: &RewardWeights, raw: [f64; N_TERMS]) -> RewardTerms {
        let w = w.to_array();
        let c = |i: usize| w[i] * raw[i];
        RewardTerms {
            progress: c(0),
            cross_track: c(1),
            risk: c(2),
            colregs: c(3),
            rule8: c(4),
            collision: c(5),
            goal: c(6),
            time: c(7),
        }
    }
}

/// The COLREGs view of one target after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetAssessment {
    /// Range `[m]`.
    pub range: f64,
    /// Target position relative to the own ship, own body frame (forward, starboard) `[m]`.
    pub rel_pos_body: Vec2,
    /// Target velocity relative to the own ship, own body frame `[m/s]`.
    pub rel_vel_body: Vec2,
    /// CPA of the own ship (A) and the target (B), eqs. 3.27-3.28.
    pub cpa: Cpa,
    /// [`collision_risk`].
    pub risk: f64,
    /// The classifier's situation: evaluated at every step while no role is frozen; while one is,
    /// it keeps the value it had when the role froze.
    pub situation: Situation,
    /// The frozen situation: set when the target engages (within `detect_range_m`, predicted DCPA
    /// below `detect_dcpa_m`, closing), kept until the pair is past and clear (both velocities point
    /// away from the other ship by more than 112.5°, or the range opens beyond `detect_range_m`).
    pub role: Option<Situation>,
    /// Own heading when the role was frozen `[rad]`.
    pub heading_ref: f64,
    /// Own speed over ground when the role was frozen `[m/s]`.
    pub speed_ref: f64,
    /// `α` at the predicted CPA `[deg]` (the own ship's bearing from the target, relative to the
    /// target's heading), for a frozen CR-GW or OT-GW role when the CPA lies ahead within the risk
    /// horizon and is not a hit; `None` otherwise.
    pub alpha_cpa_deg: Option<f64>,
    /// This step's COLREGs penalty `c_i ∈ [0, 1]`.
    pub colregs_penalty: f64,
}

impl TargetAssessment {
    fn empty() -> TargetAssessment {
        TargetAssessment {
            range: 0.0,
            rel_pos_body: Vec2::zeros(),
            rel_vel_body: Vec2::zeros(),
            cpa: Cpa {
                t_cpa: 0.0,
                d_cpa: 0.0,
            },
            risk: 0.0,
            situation: Situation::None,
            role: None,
            heading_ref: 0.0,
            speed_ref: 0.0,
            alpha_cpa_deg: None,
            colregs_penalty: 0.0,
        }
    }
}

/// Tracks heading reversals for Rule 8(b): the signed heading change accumulated since the last
/// reversal (unwrapped, so a swing beyond 180° is not mistaken for a small one) and the turning
/// direction.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Wiggle {
    swing: f64,
    dir: i8,
}

/// Heading changes per decision step below this `[rad]` do not count as turning.
const TURN_EPS_RAD: f64 = 1e-4;
/// Past and clear: both velocities point away from the other ship by more than this `[deg]`.
const CLEAR_ANGLE_DEG: f64 = 112.5;

/// What the assessment needs of a vessel: position `[m]`, velocity over ground `[m/s]`, heading
/// `[rad]`, speed `[m/s]`, and the unit direction of motion (the heading's when still).
#[derive(Debug, Clone, Copy)]
struct Kinematics {
    position: Vec2,
    velocity: Vec2,
    heading: f64,
    speed: f64,
    direction: Vec2,
}

/// Kinematics of world vessel `id` (0 own ship, `i + 1` target `i`); a constant-velocity target's
/// velocity is read from its motion rather than recomputed from its state.
#[inline]
fn kinematics(world: &World, id: usize) -> Kinematics {
    let (state, velocity) = if id == 0 {
        (&world.own.state, world.own.state.velocity())
    } else {
        let t = &world.targets[id - 1];
        let v = match &t.motion {
            Motion::Constant { velocity } => *velocity,
            Motion::Guided { .. } => t.ship.state.velocity(),
        };
        (&t.ship.state, v)
    };
    let speed = velocity.norm();
    let direction = if speed > 1e-9 {
        velocity / speed
    } else {
        unit(state.psi)
    };
    Kinematics {
        position: state.position(),
        velocity,
        heading: state.psi,
        speed,
        direction,
    }
}

impl Wiggle {
    fn reset(&mut self) {
        *self = Wiggle::default();
    }

    /// Feeds the heading after a step; true when this step reverses the turn after a swing in
    /// `(lo, hi)` `[rad]`. Changes below `TURN_EPS_RAD` are ignored.
    fn update(&mut self, prev_psi: f64, psi: f64, lo: f64, hi: f64) -> bool {
        let d = wrap_pi(psi - prev_psi);
        if d.abs() < TURN_EPS_RAD {
            return false;
        }
        let s: i8 = if d > 0.0 { 1 } else { -1 };
        if self.dir == 0 || s == self.dir {
            self.dir = s;
            self.swing += d;
            false
        } else {
            let swing = self.swing.abs();
            self.swing = d;
            self.dir = s;
            swing > lo && swing < hi
        }
    }
}

/// The reward's memory across steps: per-target assessments and frozen roles, the Rule 8(b)
/// tracker, and the previous progress and heading. Buffers are sized at [`RewardState::reset`] and
/// reused, so a step does not allocate.
#[derive(Debug, Clone, Default)]
pub struct RewardState {
    targets: Vec<TargetAssessment>,
    wiggle: Wiggle,
    prev_progress: f64,
    prev_psi: f64,
}

/// `clip((x − a)/(b − a), 0, 1)`.
#[inline]
fn ramp(x: f64, a: f64, b: f64) -> f64 {
    ((x - a) / (b - a)).clamp(0.0, 1.0)
}

impl RewardState {
    pub fn new() -> RewardState {
        RewardState::default()
    }

    /// The assessments of the last [`RewardState::reset`] or [`RewardState::step`], one per target.
    pub fn assessments(&self) -> &[TargetAssessment] {
        &self.targets
    }

    /// Starts an episode on `world` (sizes the buffers and assesses the initial geometry).
    pub fn reset(
        &mut self,
        world: &World,
        cfg: &RewardConfig,
        risk: &RiskParams,
        classifier: Classifier,
    ) {
        self.targets.clear();
        self.targets
            .resize(world.targets.len(), TargetAssessment::empty());
        self.wiggle.reset();
        self.prev_progress = world.own_guide.los_out.progress;
        self.prev_psi = world.own.state.psi;
        self.assess(world, cfg, risk, classifier);
    }

    /// COLREGs assessment of every target in the present world: CPA, risk, situation, role freezing
    /// and release, and each target's COLREGs penalty.
    pub fn assess(
        &mut self,
        world: &World,
        cfg: &RewardConfig,
        risk: &RiskParams,
        classifier: Classifier,
    ) {
        let own = kinematics(world, 0);
        let psi = own.heading;
        let tol = cfg.course_tolerance_deg.to_radians();
        let full = cfg.course_full_deg.to_radians();
        let cos_clear = CLEAR_ANGLE_DEG.to_radians().cos();
        for (i, a) in self.targets.iter_mut().enumerate() {
            let t = kinematics(world, i + 1);
            let d = t.position - own.position;
            let range = d.norm();
            let c = cpa(own.position, own.velocity, t.position, t.velocity);
            a.range = range;
            a.rel_pos_body = ned_to_body(psi, d);
            a.rel_vel_body = ned_to_body(psi, t.velocity - own.velocity);
            a.cpa = c;
            a.risk = collision_risk(range, &c, risk);

            // Release a frozen role once past and clear: each velocity makes more than 112.5° with
            // the line of sight to the other ship (cos < cos 112.5°), or the range opens beyond
            // detection.
            if a.role.is_some() {
                let clear = (range > 0.0
                    && own.direction.dot(&d) < cos_clear * range
                    && t.direction.dot(&-d) < cos_clear * range)
                    || (range > cfg.detect_range_m && c.t_cpa < 0.0);
                if clear {
                    a.role = None;
                }
            }
            // Without a frozen role: classify now, and freeze the role on engagement.
            if a.role.is_none() {
                let g = PairGeometry::new(
                    own.position,
                    own.heading,
                    own.speed,
                    t.position,
                    t.heading,
                    t.speed,
                );
                a.situation = classify(classifier, &g);
                if range <= cfg.detect_range_m && c.d_cpa < cfg.detect_dcpa_m && c.t_cpa > 0.0 {
                    a.role = Some(a.situation);
                    a.heading_ref = psi;
                    a.speed_ref = own.speed;
                }
            }

            // α at the predicted CPA (scoring §5's α_cpa, predicted instead of realised); only the
            // give-way crossing and overtaking penalties use it.
            a.alpha_cpa_deg = None;
            let needs_alpha = matches!(
                a.role,
                Some(Situation::CrossingGiveWay | Situation::OvertakingGiveWay)
            );
            if needs_alpha && c.t_cpa >= 0.0 && c.t_cpa <= risk.horizon_s {
                let po = own.position + own.velocity * c.t_cpa;
                let pt = t.position + t.velocity * c.t_cpa;
                if (po - pt).norm() > 1e-6 {
                    a.alpha_cpa_deg = Some(wrap_180((bearing(pt, po) - t.heading).to_degrees()));
                }
            }

            a.colregs_penalty = match a.role {
                None => 0.0,
                Some(role) => {
                    let dpsi = wrap_pi(psi - a.heading_ref);
                    let port = ramp(-dpsi, tol, full);
                    // Which side the own ship passes on is only defined away from a hit: the
                    // factor min(1, d_CPA/L) fades the crossing-ahead penalty out on a dead
                    // collision course (the risk term covers that case).
                    let side = (c.d_cpa / world.config.vessel.length).min(1.0);
                    let closeness = (1.0 - c.d_cpa / risk.safe_distance_m).max(0.0) * side;
                    let ahead = |lo: f64, hi: f64| match a.alpha_cpa_deg {
                        Some(al) if lo < al && al < hi => closeness,
                        _ => 0.0,
                    };
                    let need = if range > cfg.close_quarters_m {
                        1.0
                    } else if range >= cfg.immediate_danger_m {
                        let x = (range - cfg.close_quarters_m)
                            / (cfg.close_quarters_m - cfg.immediate_danger_m);
                        1.0 - x * x
                    } else {
                        0.0
                    };
                    // Speed ramp of scoring §6: 0.2 m/s to half the reference speed.
                    let u_hi = (0.5 * a.speed_ref).max(0.3);
                    let stand_on = need
                        * (1.5 * ramp(dpsi.abs(), tol, full)
                            + 0.25 * ramp((own.speed - a.speed_ref).abs(), 0.2, u_hi));
                    let p = match role {
                        Situation::HeadOn => port,
                        Situation::CrossingGiveWay => port + ahead(-25.0, 165.0),
                        Situation::OvertakingGiveWay => ahead(-45.0, 45.0),
                        Situation::CrossingStandOn => stand_on + port,
                        Situation::OvertakenStandOn => stand_on,
                        Situation::None => 0.0,
                    };
                    p.clamp(0.0, 1.0)
                }
            };
        }
    }

    /// The terms of the decision step that has just been run on `world`: assesses the new geometry,
    /// then forms the weighted contributions. `ran` simulation steps of the `decision_steps` were
    /// run; `collided` and `goal` say whether this step made first contact / first reached the goal.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        world: &World,
        cfg: &RewardConfig,
        risk: &RiskParams,
        classifier: Classifier,
        ran: usize,
        decision_steps: usize,
        collided: bool,
        goal: bool,
    ) -> RewardTerms {
        self.assess(world, cfg, risk, classifier);
        let los = &world.own_guide.los_out;
        let psi = world.own.state.psi;
        let dt = world.config.dt;
        let u_ref = world.own_guide.cruise_speed.max(1.0);
        let nominal = u_ref * decision_steps as f64 * dt;
        let ds = los.progress - self.prev_progress;
        let progress = ds.min(u_ref * ran as f64 * dt) / nominal;
        let in_encounter = self.targets.iter().any(|a| a.role.is_some());
        let cross_track = -(los.cross_track.abs() / cfg.cross_track_scale_m).min(1.0)
            * if in_encounter {
                cfg.cross_track_in_encounter
            } else {
                1.0
            };
        let max_risk = self.targets.iter().fold(0.0_f64, |m, a| m.max(a.risk));
        let max_colregs = self
            .targets
            .iter()
            .fold(0.0_f64, |m, a| m.max(a.colregs_penalty));
        let wiggle = self.wiggle.update(
            self.prev_psi,
            psi,
            cfg.wiggle_min_deg.to_radians(),
            cfg.wiggle_max_deg.to_radians(),
        );
        self.prev_progress = los.progress;
        self.prev_psi = psi;
        let raw = [
            progress,
            cross_track,
            -max_risk,
            -max_colregs,
            if wiggle { -1.0 } else { 0.0 },
            if collided { -1.0 } else { 0.0 },
            if goal && !collided { 1.0 } else { 0.0 },
            -(ran as f64) / decision_steps as f64,
        ];
        RewardTerms::weighted(&cfg.weights, raw)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn risk_is_one_at_contact_range_and_graded_by_cpa() {
        let p = RiskParams::default();
        let far = Cpa {
            t_cpa: -10.0,
            d_cpa: 500.0,
        };
        assert_eq!(collision_risk(30.0, &far, &p), 1.0);
        assert_eq!(collision_risk(190.0, &far, &p), 0.0);
        // Range 110 m, halfway between 190 and 30: 0.5.
        assert!((collision_risk(110.0, &far, &p) - 0.5).abs() < 1e-12);
        // A hit (DCPA 0) 150 s ahead, half the horizon, far away: 0.5.
        let hit = Cpa {
            t_cpa: 150.0,
            d_cpa: 0.0,
        };
        assert!((collision_risk(2000.0, &hit, &p) - 0.5).abs() < 1e-12);
        // DCPA 95 m (half of d_s) at t = 0: 0.5.
        let near = Cpa {
            t_cpa: 0.0,
            d_cpa: 95.0,
        };
        assert!((collision_risk(2000.0, &near, &p) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn wiggle_counts_small_reversals_only() {
        let (lo, hi) = (2f64.to_radians(), 30f64.to_radians());
        let mut w = Wiggle::default();
        // Turn 10° to starboard, then back: the reversal completes a 10° swing.
        assert!(!w.update(0.0, 5f64.to_radians(), lo, hi));
        assert!(!w.update(5f64.to_radians(), 10f64.to_radians(), lo, hi));
        assert!(w.update(10f64.to_radians(), 8f64.to_radians(), lo, hi));
        // Continue to port 40° past the start, then reverse: a 50° swing is not a wiggle.
        assert!(!w.update(8f64.to_radians(), (-40f64).to_radians(), lo, hi));
        assert!(!w.update((-40f64).to_radians(), (-39f64).to_radians(), lo, hi));
        // A 350° turn to starboard in 10° steps, then a reversal: not a 10° wiggle.
        let mut w = Wiggle::default();
        for k in 0..35 {
            let (a, b) = ((k * 10) as f64, ((k + 1) * 10) as f64);
            assert!(!w.update(a.to_radians(), b.to_radians(), lo, hi));
        }
        assert!(!w.update(350f64.to_radians(), 349f64.to_radians(), lo, hi));
    }

    #[test]
    fn weights_serialise_under_the_term_names() {
        let v = serde_json::to_value(RewardWeights::default()).unwrap();
        let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        let mut names = TERM_NAMES.to_vec();
        let mut keys_sorted = keys.clone();
        names.sort();
        keys_sorted.sort();
        assert_eq!(names, keys_sorted);
        let t = serde_json::to_value(RewardTerms::default()).unwrap();
        let mut tk: Vec<&str> = t.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        tk.sort();
        assert_eq!(names, tk);
    }
}
