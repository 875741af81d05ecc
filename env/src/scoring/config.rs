//! Every constant of `colregs-scoring.md`, as a typed, validated configuration. The defaults are the
//! reference's (a small, fast craft of about 8-10 m); the sections follow the reference's sections.

use serde::{Deserialize, Serialize};

use crate::error::{check, EnvError, Result};

/// The scoring configuration: one section per part of the reference.
///
/// The encounter classifier itself is [`crate::encounter::classify_two_angle`], whose sector angles
/// (112.5°, 45°, 13°, 10°) are fixed there; everything else is configurable here.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct ScoringConfig {
    /// Passing distances and range stages (reference §2).
    pub ranges: RangeConfig,
    /// Manoeuvre detection and "past and clear" (reference, Notation and §1).
    pub encounter: EncounterConfig,
    /// Safety score (reference §3).
    pub safety: SafetyConfig,
    /// Rule 8 (reference §4) and the Rule 8(b) wiggle count.
    pub rule8: Rule8Config,
    /// Give-way penalties of S13 and S15 (reference §5).
    pub give_way: GiveWayConfig,
    /// Head-on, Rule 14 (reference §5).
    pub head_on: HeadOnConfig,
    /// Stand-on, Rule 17 (reference §6).
    pub stand_on: StandOnConfig,
}

/// Passing distances and range stages (reference §2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RangeConfig {
    /// Preferred passing distance `r_pref` `[m]`. Default 190.
    pub r_pref_m: f64,
    /// Minimum acceptable passing distance `R_min` `[m]`; also the predicted-DCPA threshold of
    /// detection. Default 100.
    pub r_min_m: f64,
    /// Near miss `R_nm` `[m]`. Default 50.
    pub r_nm_m: f64,
    /// Range scored as a collision `R_col` `[m]` (`S_r = 0` below it). Default 30.
    pub r_col_m: f64,
    /// Stage 2, `r_detect` `[m]`: the rules apply inside this range. Default 2500.
    pub r_detect_m: f64,
    /// Stage 3, `L_max` `[m]`: close quarters, the stand-on vessel may act (R17(a)(ii)). Default 1100.
    pub l_max_m: f64,
    /// Stage 4, `L_min` `[m]`: immediate danger (R17(b)). Default 200.
    pub l_min_m: f64,
    /// The hull length the ranges above are for `[m]` (the reference's "small, fast craft of about
    /// 8-10 m": the Viknes 830). Default 8.5. The ranges of a pair are scaled linearly with the
    /// pair's length, [`RangeConfig::for_pair`].
    pub reference_length_m: f64,
    /// The largest scale factor applied to the ranges `[-]`. Default 4 (pairs with a hull longer
    /// than 34 m keep the ranges of 34 m: `R_min` 400 m, `r_detect` 10 km).
    pub max_length_scale: f64,
}

impl Default for RangeConfig {
    fn default() -> Self {
        RangeConfig {
            r_pref_m: 190.0,
            r_min_m: 100.0,
            r_nm_m: 50.0,
            r_col_m: 30.0,
            r_detect_m: 2500.0,
            l_max_m: 1100.0,
            l_min_m: 200.0,
            reference_length_m: crate::models::REFERENCE_LENGTH_M,
            max_length_scale: crate::models::MAX_LENGTH_SCALE,
        }
    }
}

impl RangeConfig {
    /// The scale factor of a pair of hulls of lengths `own_m` and `target_m` `[m]`:
    /// `k = min(max(L_own, L_target) / reference_length_m, max_length_scale)` (the reference says
    /// the ranges "scale linearly with hull length"; the longer hull of the pair sets the sea room
    /// both need). Two Viknes 830 hulls give exactly 1.
    pub fn length_scale(&self, own_m: f64, target_m: f64) -> f64 {
        crate::models::length_scale(
            own_m,
            target_m,
            self.reference_length_m,
            self.max_length_scale,
        )
    }

    /// The ranges of a pair of hulls of lengths `own_m` and `target_m` `[m]`: every range times
    /// [`RangeConfig::length_scale`]; the ranges themselves when the factor is 1.
    pub fn for_pair(&self, own_m: f64, target_m: f64) -> RangeConfig {
        let k = self.length_scale(own_m, target_m);
        if k == 1.0 {
            return *self;
        }
        RangeConfig {
            r_pref_m: self.r_pref_m * k,
            r_min_m: self.r_min_m * k,
            r_nm_m: self.r_nm_m * k,
            r_col_m: self.r_col_m * k,
            r_detect_m: self.r_detect_m * k,
            l_max_m: self.l_max_m * k,
            l_min_m: self.l_min_m * k,
            ..*self
        }
    }
}

/// Manoeuvre detection and the end of an encounter (reference, Notation and §1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EncounterConfig {
    /// A course change of at least this much from the course at `t_detect` is a manoeuvre `[deg]`.
    /// Default 3.
    pub maneuver_course_deg: f64,
    /// A speed change of at least this much from the speed at `t_detect` is a manoeuvre `[m/s]`.
    /// Default 1.
    pub maneuver_speed_mps: f64,
    /// Past and clear: both velocity vectors point away from the other ship by more than this
    /// `[deg]`. Default 112.5.
    pub clear_angle_deg: f64,
}

impl Default for EncounterConfig {
    fn default() -> Self {
        EncounterConfig {
            maneuver_course_deg: 3.0,
            maneuver_speed_mps: 1.0,
            clear_angle_deg: 112.5,
        }
    }
}

/// Safety score `S_safety = clip(w_r S_r + w_Θ S_Θ, 0, 1)` (reference §3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SafetyConfig {
    /// `γ_min`, weight of the band `[R_min, r_pref)` `[-]`. Default 0.2.
    pub gamma_min: f64,
    /// `γ_nm`, weight of the band `[R_nm, R_min)` `[-]`. Default 0.3.
    pub gamma_nm: f64,
    /// `γ_col`, weight of the band `[R_col, R_nm)` `[-]`. Default 0.5.
    pub gamma_col: f64,
    /// Pose cut-off: `S_Θα = 1 − cos α` for `|α|` below it, else 1 `[deg]`. Default 90.
    pub pose_cutoff_deg: f64,
    /// Weight of `S_Θα` in `S_Θ` `[-]`. Default 0.25.
    pub w_pose_alpha: f64,
    /// Weight of `S_Θβ` in `S_Θ` `[-]`. Default 0.75.
    pub w_pose_beta: f64,
    /// Weight of `S_r` in `S_safety` `[-]`. Default 0.65.
    pub w_range: f64,
    /// Weight of `S_Θ` in `S_safety` `[-]`. Default 0.35.
    pub w_pose: f64,
}

impl Default for SafetyConfig {
    fn default() -> Self {
        SafetyConfig {
            gamma_min: 0.2,
            gamma_nm: 0.3,
            gamma_col: 0.5,
            pose_cutoff_deg: 90.0,
            w_pose_alpha: 0.25,
            w_pose_beta: 0.75,
            w_range: 0.65,
            w_pose: 0.35,
        }
    }
}

/// Rule 8: ample time, readily apparent action (reference §4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Rule8Config {
    /// `P_Δψ,app = 1` for `|Δψ|` at or below this `[deg]`. Default 4.
    pub app_course_min_deg: f64,
    /// `P_Δψ,app = 0` for `|Δψ|` at or above this `[deg]`. Default 30.
    pub app_course_max_deg: f64,
    /// `P_ΔU,app = 0` for a relative speed reduction `ΔU` at or above this `[-]`. Default 0.5.
    pub app_speed_rel: f64,
    /// Weight of `P_app` in S8 `[-]`. Default 0.33.
    pub w_app: f64,
    /// Weight of `1 − S_r` in S8 `[-]`. Default 0.33.
    pub w_range: f64,
    /// Weight of `P_delay` in S8 `[-]`. Default 0.33.
    pub w_delay: f64,
    /// Wiggle count: a heading reversal counts when its swing is larger than this; also the
    /// hysteresis of the reversal detector `[deg]`. Default 2.
    pub wiggle_min_deg: f64,
    /// Wiggle count: a heading reversal counts when its swing is smaller than this `[deg]`.
    /// Default 30.
    pub wiggle_max_deg: f64,
}

impl Default for Rule8Config {
    fn default() -> Self {
        Rule8Config {
            app_course_min_deg: 4.0,
            app_course_max_deg: 30.0,
            app_speed_rel: 0.5,
            w_app: 0.33,
            w_range: 0.33,
            w_delay: 0.33,
            wiggle_min_deg: 2.0,
            wiggle_max_deg: 30.0,
        }
    }
}

/// The give-way deductions of S13 (OT-GW) and S15 (CR-GW) (reference §5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GiveWayConfig {
    /// S13 deduction for passing close ahead of the overtaken ship `[-]`. Default 0.3.
    pub s13_ahead_penalty: f64,
    /// S13 deduction applies when `|α_cpa|` is below this `[deg]`. Default 45.
    pub s13_ahead_alpha_deg: f64,
    /// S15 deduction for crossing ahead of the stand-on ship `[-]`. Default 0.5.
    pub s15_ahead_penalty: f64,
    /// S15 deduction applies when `α_cpa` lies strictly above this … `[deg]`. Default −25.
    pub s15_alpha_min_deg: f64,
    /// … and strictly below this `[deg]`. Default 165.
    pub s15_alpha_max_deg: f64,
}

impl Default for GiveWayConfig {
    fn default() -> Self {
        GiveWayConfig {
            s13_ahead_penalty: 0.3,
            s13_ahead_alpha_deg: 45.0,
            s15_ahead_penalty: 0.5,
            s15_alpha_min_deg: -25.0,
            s15_alpha_max_deg: 165.0,
        }
    }
}

/// Head-on, Rule 14 (reference §5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HeadOnConfig {
    /// `P14_nst = 0` once the starboard turn `Δψ⁺` reaches this `[deg]`. Default 20.
    pub starboard_deg: f64,
    /// Exponent of `P14_nst = 1 − min(1, Δψ⁺/20°)^4` `[-]`. Default 4.
    pub nst_exponent: f64,
    /// Weight of `P14_nst` in S14 `[-]`. Default 0.4.
    pub w_nst: f64,
    /// Weight of `P_delay` in S14 `[-]`. Default 0.33.
    pub w_delay: f64,
    /// Weight of `P_Δψ,app` in S14 `[-]`. Default 0.27.
    pub w_course_app: f64,
}

impl Default for HeadOnConfig {
    fn default() -> Self {
        HeadOnConfig {
            starboard_deg: 20.0,
            nst_exponent: 4.0,
            w_nst: 0.4,
            w_delay: 0.33,
            w_course_app: 0.27,
        }
    }
}

/// Stand-on, Rule 17 (reference §6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StandOnConfig {
    /// `P17_Δψ = 0` for `|Δψ|` below this `[deg]`. Default 4.
    pub course_min_deg: f64,
    /// `P17_Δψ = 1` for `|Δψ|` above this `[deg]`. Default 30.
    pub course_max_deg: f64,
    /// `P17_ΔU = 0` for `|ΔU_abs|` below this `[m/s]`. Default 0.2.
    pub speed_min_mps: f64,
    /// `P17_ΔU = 1` for `|ΔU_abs|` above this fraction of `U₀ = U(t_detect)` `[-]`. Default 0.5.
    pub speed_rel: f64,
    /// `P17_port = 1` for a turn to port of at least this in a crossing stand-on case `[deg]`.
    /// Default 4.
    pub port_deg: f64,
    /// Weight of `1 − S_safety` in S17 `[-]`. Default 0.7.
    pub w_safety: f64,
    /// Weight of the timing term `P17_Δ (…)` in S17 `[-]`. Default 0.5.
    pub w_timing: f64,
    /// Weight of `P17_ΔU` inside the timing term `[-]`. Default 0.25.
    pub w_speed: f64,
    /// Weight of `P17_Δψ` inside the timing term `[-]`. Default 1.5.
    pub w_course: f64,
    /// Weight of `P17_port` in S17 `[-]`. Default 0.5.
    pub w_port: f64,
}

impl Default for StandOnConfig {
    fn default() -> Self {
        StandOnConfig {
            course_min_deg: 4.0,
            course_max_deg: 30.0,
            speed_min_mps: 0.2,
            speed_rel: 0.5,
            port_deg: 4.0,
            w_safety: 0.7,
            w_timing: 0.5,
            w_speed: 0.25,
            w_course: 1.5,
            w_port: 0.5,
        }
    }
}

/// `lo < hi`, both already known finite; the error names `hi_field`.
fn ordered(lo_field: &str, lo: f64, hi_field: &str, hi: f64) -> Result<()> {
    if lo < hi {
        Ok(())
    } else {
        Err(EnvError::invalid(
            hi_field,
            hi,
            format!("a number > {lo_field} = {lo}"),
        ))
    }
}

impl ScoringConfig {
    /// Parses a JSON document (unknown keys are errors; missing keys take their defaults) and
    /// validates it.
    pub fn from_json(text: &str) -> Result<ScoringConfig> {
        let c: ScoringConfig = crate::error::parse_json("scoring config", text)?;
        c.validate()?;
        Ok(c)
    }

    /// Checks every field; the error names the first offending one. Required orderings:
    /// `0 < R_col < R_nm < R_min < r_pref < r_detect` and `0 < L_min < L_max ≤ r_detect`;
    /// every threshold pair `min < max`; weights finite and `≥ 0`; `γ_min + γ_nm + γ_col ≤ 1`.
    pub fn validate(&self) -> Result<()> {
        let r = &self.ranges;
        check::positive("ranges.r_col_m", r.r_col_m)?;
        check::positive("ranges.r_nm_m", r.r_nm_m)?;
        check::positive("ranges.r_min_m", r.r_min_m)?;
        check::positive("ranges.r_pref_m", r.r_pref_m)?;
        check::positive("ranges.r_detect_m", r.r_detect_m)?;
        check::positive("ranges.l_min_m", r.l_min_m)?;
        check::positive("ranges.l_max_m", r.l_max_m)?;
        ordered("ranges.r_col_m", r.r_col_m, "ranges.r_nm_m", r.r_nm_m)?;
        ordered("ranges.r_nm_m", r.r_nm_m, "ranges.r_min_m", r.r_min_m)?;
        ordered("ranges.r_min_m", r.r_min_m, "ranges.r_pref_m", r.r_pref_m)?;
        ordered(
            "ranges.r_pref_m",
            r.r_pref_m,
            "ranges.r_detect_m",
            r.r_detect_m,
        )?;
        ordered("ranges.l_min_m", r.l_min_m, "ranges.l_max_m", r.l_max_m)?;
        check::in_range("ranges.l_max_m", r.l_max_m, r.l_min_m, r.r_detect_m)?;
        check::positive("ranges.reference_length_m", r.reference_length_m)?;
        check::positive("ranges.max_length_scale", r.max_length_scale)?;

        let e = &self.encounter;
        check::positive("encounter.maneuver_course_deg", e.maneuver_course_deg)?;
        check::in_range(
            "encounter.maneuver_course_deg",
            e.maneuver_course_deg,
            0.0,
            180.0,
        )?;
        check::positive("encounter.maneuver_speed_mps", e.maneuver_speed_mps)?;
        check::in_range("encounter.clear_angle_deg", e.clear_angle_deg, 0.0, 180.0)?;

        let s = &self.safety;
        for (name, v) in [
            ("safety.gamma_min", s.gamma_min),
            ("safety.gamma_nm", s.gamma_nm),
            ("safety.gamma_col", s.gamma_col),
            ("safety.w_pose_alpha", s.w_pose_alpha),
            ("safety.w_pose_beta", s.w_pose_beta),
            ("safety.w_range", s.w_range),
            ("safety.w_pose", s.w_pose),
        ] {
            check::non_negative(name, v)?;
        }
        let gamma_sum = s.gamma_min + s.gamma_nm + s.gamma_col;
        if gamma_sum > 1.0 + 1e-12 {
            return Err(EnvError::invalid(
                "safety.gamma_col",
                s.gamma_col,
                format!(
                    "a weight with gamma_min + gamma_nm + gamma_col <= 1 (the sum is {gamma_sum})"
                ),
            ));
        }
        check::positive("safety.pose_cutoff_deg", s.pose_cutoff_deg)?;
        check::in_range("safety.pose_cutoff_deg", s.pose_cutoff_deg, 0.0, 180.0)?;

        let a = &self.rule8;
        check::non_negative("rule8.app_course_min_deg", a.app_course_min_deg)?;
        ordered(
            "rule8.app_course_min_deg",
            a.app_course_min_deg,
            "rule8.app_course_max_deg",
            a.app_course_max_deg,
        )?;
        check::in_range("rule8.app_course_max_deg", a.app_course_max_deg, 0.0, 180.0)?;
        check::positive("rule8.app_speed_rel", a.app_speed_rel)?;
        check::in_range("rule8.app_speed_rel", a.app_speed_rel, 0.0, 1.0)?;
        check::non_negative("rule8.w_app", a.w_app)?;
        check::non_negative("rule8.w_range", a.w_range)?;
        check::non_negative("rule8.w_delay", a.w_delay)?;
        check::positive("rule8.wiggle_min_deg", a.wiggle_min_deg)?;
        ordered(
            "rule8.wiggle_min_deg",
            a.wiggle_min_deg,
            "rule8.wiggle_max_deg",
            a.wiggle_max_deg,
        )?;

        let g = &self.give_way;
        check::non_negative("give_way.s13_ahead_penalty", g.s13_ahead_penalty)?;
        check::in_range(
            "give_way.s13_ahead_alpha_deg",
            g.s13_ahead_alpha_deg,
            0.0,
            180.0,
        )?;
        check::non_negative("give_way.s15_ahead_penalty", g.s15_ahead_penalty)?;
        check::in_range(
            "give_way.s15_alpha_min_deg",
            g.s15_alpha_min_deg,
            -180.0,
            180.0,
        )?;
        check::in_range(
            "give_way.s15_alpha_max_deg",
            g.s15_alpha_max_deg,
            -180.0,
            180.0,
        )?;
        ordered(
            "give_way.s15_alpha_min_deg",
            g.s15_alpha_min_deg,
            "give_way.s15_alpha_max_deg",
            g.s15_alpha_max_deg,
        )?;

        let h = &self.head_on;
        check::positive("head_on.starboard_deg", h.starboard_deg)?;
        check::in_range("head_on.starboard_deg", h.starboard_deg, 0.0, 180.0)?;
        check::positive("head_on.nst_exponent", h.nst_exponent)?;
        check::non_negative("head_on.w_nst", h.w_nst)?;
        check::non_negative("head_on.w_delay", h.w_delay)?;
        check::non_negative("head_on.w_course_app", h.w_course_app)?;

        let o = &self.stand_on;
        check::non_negative("stand_on.course_min_deg", o.course_min_deg)?;
        ordered(
            "stand_on.course_min_deg",
            o.course_min_deg,
            "stand_on.course_max_deg",
            o.course_max_deg,
        )?;
        check::in_range("stand_on.course_max_deg", o.course_max_deg, 0.0, 180.0)?;
        check::non_negative("stand_on.speed_min_mps", o.speed_min_mps)?;
        check::positive("stand_on.speed_rel", o.speed_rel)?;
        check::in_range("stand_on.speed_rel", o.speed_rel, 0.0, 1.0)?;
        check::positive("stand_on.port_deg", o.port_deg)?;
        check::in_range("stand_on.port_deg", o.port_deg, 0.0, 180.0)?;
        for (name, v) in [
            ("stand_on.w_safety", o.w_safety),
            ("stand_on.w_timing", o.w_timing),
            ("stand_on.w_speed", o.w_speed),
            ("stand_on.w_course", o.w_course),
            ("stand_on.w_port", o.w_port),
        ] {
            check::non_negative(name, v)?;
        }
        Ok(())
    }
}
