//! The closed-form scores and penalties of `colregs-scoring.md` §§3-6, one method per formula.
//! Angles are in degrees, ranges in metres, speeds in m/s. Every result lies in `[0, 1]` for finite
//! input and none divides by a quantity that can vanish.

use crate::frame::wrap_180;

use super::config::ScoringConfig;

impl ScoringConfig {
    /// Range part of the safety score, `S_r` (reference §3), in three bands:
    /// ```text
    /// S_r = 1                                                      r ≥ r_pref
    ///     = 1 − γ_min (r_pref − r)/(r_pref − R_min)                R_min ≤ r < r_pref
    ///     = 1 − γ_min − γ_nm (R_min − r)/(R_min − R_nm)            R_nm ≤ r < R_min
    ///     = 1 − γ_min − γ_nm − γ_col (R_nm − r)/(R_nm − R_col)     R_col ≤ r < R_nm
    ///     = 0                                                      r < R_col
    /// ```
    pub fn range_score(&self, r_cpa_m: f64) -> f64 {
        let g = &self.ranges;
        let s = &self.safety;
        let r = r_cpa_m;
        let v = if r >= g.r_pref_m {
            1.0
        } else if r >= g.r_min_m {
            1.0 - s.gamma_min * (g.r_pref_m - r) / (g.r_pref_m - g.r_min_m)
        } else if r >= g.r_nm_m {
            1.0 - s.gamma_min - s.gamma_nm * (g.r_min_m - r) / (g.r_min_m - g.r_nm_m)
        } else if r >= g.r_col_m {
            1.0 - s.gamma_min - s.gamma_nm - s.gamma_col * (g.r_nm_m - r) / (g.r_nm_m - g.r_col_m)
        } else {
            0.0
        };
        v.clamp(0.0, 1.0)
    }

    /// One pose term, `S_Θα = 1 − cos α` if `|α| < 90°`, else 1 (reference §3). The angle is wrapped to
    /// `(−180°, 180°]` before the cut-off, so a port-side bearing given as 315° is penalised as −45°.
    pub fn pose_term(&self, angle_deg: f64) -> f64 {
        let a = wrap_180(angle_deg);
        if a.abs() < self.safety.pose_cutoff_deg {
            (1.0 - a.to_radians().cos()).clamp(0.0, 1.0)
        } else {
            1.0
        }
    }

    /// Pose part of the safety score, `S_Θ = 0.25 S_Θα + 0.75 S_Θβ` (reference §3).
    pub fn pose_score(&self, alpha_cpa_deg: f64, beta_cpa_deg: f64) -> f64 {
        let s = &self.safety;
        s.w_pose_alpha * self.pose_term(alpha_cpa_deg)
            + s.w_pose_beta * self.pose_term(beta_cpa_deg)
    }

    /// `S_safety = clip(0.65 S_r + 0.35 S_Θ, 0, 1)` (reference §3).
    pub fn safety_score(&self, r_cpa_m: f64, alpha_cpa_deg: f64, beta_cpa_deg: f64) -> f64 {
        let s = &self.safety;
        (s.w_range * self.range_score(r_cpa_m)
            + s.w_pose * self.pose_score(alpha_cpa_deg, beta_cpa_deg))
        .clamp(0.0, 1.0)
    }

    /// `P_delay = clip((r_detect − r_maneuver)/(r_detect − r_cpa), 0, 1)`, 1 without a manoeuvre
    /// (reference §4). `r_detect_m` is the range at `t_detect`. When the range never closed after
    /// detection (`r_detect ≤ r_cpa`), the ratio is undefined: 1 if the manoeuvre came at a smaller
    /// range than detection, else 0.
    pub fn p_delay(&self, r_detect_m: f64, r_maneuver_m: Option<f64>, r_cpa_m: f64) -> f64 {
        let Some(r_m) = r_maneuver_m else {
            return 1.0;
        };
        let num = r_detect_m - r_m;
        let den = r_detect_m - r_cpa_m;
        if den > 0.0 {
            (num / den).clamp(0.0, 1.0)
        } else if num > 0.0 {
            1.0
        } else {
            0.0
        }
    }

    /// `P_Δψ,app`: 0 if `|Δψ| ≥ 30°`, 1 if `|Δψ| ≤ 4°`, `(30° − |Δψ|)/(30° − 4°)` between
    /// (reference §4).
    pub fn p_course_app(&self, dpsi_deg: f64) -> f64 {
        let c = &self.rule8;
        let d = dpsi_deg.abs();
        if d >= c.app_course_max_deg {
            0.0
        } else if d <= c.app_course_min_deg {
            1.0
        } else {
            (c.app_course_max_deg - d) / (c.app_course_max_deg - c.app_course_min_deg)
        }
    }

    /// `P_ΔU,app`: 0 if `ΔU ≥ 0.5`, `(0.5 − ΔU)/0.5` otherwise (reference §4), with `ΔU` the relative
    /// speed reduction. Monotone and never negative (the first listed defect); an increase of speed
    /// (`ΔU < 0`) is no apparent action and gives 1.
    pub fn p_speed_app(&self, du_rel: f64) -> f64 {
        let c = &self.rule8;
        if du_rel >= c.app_speed_rel {
            0.0
        } else {
            ((c.app_speed_rel - du_rel) / c.app_speed_rel).clamp(0.0, 1.0)
        }
    }

    /// `P14_nst = 1 − min(1, Δψ⁺/20°)⁴`: 1 with no starboard turn, 0 with 20° or more (reference §5;
    /// the second listed defect had this inverted). A negative argument counts as no starboard turn.
    pub fn p14_nst(&self, dpsi_starboard_deg: f64) -> f64 {
        let h = &self.head_on;
        let x = (dpsi_starboard_deg.max(0.0) / h.starboard_deg).min(1.0);
        1.0 - x.powf(h.nst_exponent)
    }

    /// `S14_Θ = ((1 − sin α_cpa)/2)² ((1 − sin β_cpa)/2)²`: 1 when each ship sees the other exactly to
    /// port (α = β = −90°) at CPA, 0 when either sees the other exactly to starboard (reference §5).
    pub fn s14_pose(&self, alpha_cpa_deg: f64, beta_cpa_deg: f64) -> f64 {
        let f = |deg: f64| {
            let h = 0.5 * (1.0 - deg.to_radians().sin());
            h * h
        };
        (f(alpha_cpa_deg) * f(beta_cpa_deg)).clamp(0.0, 1.0)
    }

    /// `P17_Δψ`: 0 if `|Δψ| < 4°`, `(|Δψ| − 4°)/(30° − 4°)` for `4° ≤ |Δψ| ≤ 30°`, 1 above
    /// (reference §6).
    pub fn p17_course(&self, dpsi_deg: f64) -> f64 {
        let c = &self.stand_on;
        let d = dpsi_deg.abs();
        if d < c.course_min_deg {
            0.0
        } else if d <= c.course_max_deg {
            (d - c.course_min_deg) / (c.course_max_deg - c.course_min_deg)
        } else {
            1.0
        }
    }

    /// `P17_ΔU`: 0 if `|ΔU_abs| < 0.2 m/s`, `(|ΔU_abs| − 0.2)/(0.5 U₀ − 0.2)` between, 1 from
    /// `0.5 U₀` up (reference §6). When `0.5 U₀ ≤ 0.2 m/s` the middle band is empty and the
    /// penalty steps from 0 to 1 at 0.2 m/s.
    pub fn p17_speed(&self, du_abs_mps: f64, u0_mps: f64) -> f64 {
        let c = &self.stand_on;
        let d = du_abs_mps.abs();
        let hi = c.speed_rel * u0_mps.abs();
        if d < c.speed_min_mps {
            0.0
        } else if d >= hi {
            1.0
        } else {
            ((d - c.speed_min_mps) / (hi - c.speed_min_mps)).clamp(0.0, 1.0)
        }
    }

    /// `P17_Δ`, the timing of a stand-on manoeuvre (reference §6): 0 if `r_maneuver < L_min`,
    /// `1 − ((r_maneuver − L_max)/(L_max − L_min))²` for `L_min ≤ r_maneuver ≤ L_max`, 1 above.
    /// Without a manoeuvre there is nothing to time: 0.
    pub fn p17_timing(&self, r_maneuver_m: Option<f64>) -> f64 {
        let g = &self.ranges;
        match r_maneuver_m {
            None => 0.0,
            Some(r) if r < g.l_min_m => 0.0,
            Some(r) if r <= g.l_max_m => {
                let x = (r - g.l_max_m) / (g.l_max_m - g.l_min_m);
                (1.0 - x * x).clamp(0.0, 1.0)
            }
            Some(_) => 1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }

    /// Each band of `S_r` at its boundaries, from the reference's formula with the defaults
    /// (γ = 0.2, 0.3, 0.5; r_pref 190, R_min 100, R_nm 50, R_col 30).
    #[test]
    fn range_score_bands() {
        let c = ScoringConfig::default();
        close(c.range_score(190.0), 1.0); // r ≥ r_pref
        close(c.range_score(1e6), 1.0);
        close(c.range_score(145.0), 1.0 - 0.2 * 45.0 / 90.0); // mid band 1: 0.9
        close(c.range_score(100.0), 0.8); // = 1 − γ_min at R_min
        close(c.range_score(75.0), 0.8 - 0.3 * 25.0 / 50.0); // 0.65
        close(c.range_score(50.0), 0.5); // = 1 − γ_min − γ_nm at R_nm
        close(c.range_score(40.0), 0.5 - 0.5 * 10.0 / 20.0); // 0.25
        close(c.range_score(30.0), 0.0); // = 1 − γ_min − γ_nm − γ_col at R_col
        close(c.range_score(29.9), 0.0);
        close(c.range_score(0.0), 0.0);
        // Continuity from below at each band edge.
        for (r, v) in [(190.0, 1.0), (100.0, 0.8), (50.0, 0.5)] {
            assert!((c.range_score(r - 1e-9) - v).abs() < 1e-9);
        }
    }

    /// `S_Θ` bands: bow-on (0°) scores 0, the 90° cut-off and beyond score 1, −60° scores
    /// 1 − cos 60° = 0.5, and a port bearing given as 300° is wrapped to −60° first.
    #[test]
    fn pose_bands_and_wrap() {
        let c = ScoringConfig::default();
        close(c.pose_term(0.0), 0.0);
        close(c.pose_term(-60.0), 0.5);
        close(c.pose_term(300.0), 0.5);
        close(c.pose_term(90.0), 1.0);
        close(c.pose_term(-90.0), 1.0);
        close(c.pose_term(180.0), 1.0);
        // Just inside the cut-off: 1 − cos(89.9°) = 1 − 0.0017453 (continuous with the outer band).
        assert!((c.pose_term(89.9) - (1.0 - 0.1_f64.to_radians().sin())).abs() < 1e-12);
        close(c.pose_score(0.0, 0.0), 0.0);
        close(c.pose_score(180.0, 0.0), 0.25);
        close(c.pose_score(0.0, 90.0), 0.75);
        close(c.safety_score(190.0, 90.0, -90.0), 1.0);
        close(c.safety_score(29.0, 0.0, 0.0), 0.0);
    }

    #[test]
    fn rule8_penalty_bands() {
        let c = ScoringConfig::default();
        close(c.p_course_app(30.0), 0.0);
        close(c.p_course_app(-35.0), 0.0);
        close(c.p_course_app(4.0), 1.0);
        close(c.p_course_app(17.0), 13.0 / 26.0);
        close(c.p_speed_app(0.0), 1.0);
        close(c.p_speed_app(0.25), 0.5);
        close(c.p_speed_app(0.5), 0.0);
        // First listed defect: 0.5 (0.5 − d)/0.5 at d = 0.8 would be −0.3.
        close(c.p_speed_app(0.8), 0.0);
        close(c.p_speed_app(-0.3), 1.0);
        close(c.p_delay(2000.0, None, 100.0), 1.0);
        close(c.p_delay(2000.0, Some(2000.0), 100.0), 0.0);
        close(c.p_delay(2000.0, Some(1050.0), 100.0), 0.5);
        close(c.p_delay(2000.0, Some(100.0), 100.0), 1.0);
        close(c.p_delay(500.0, Some(500.0), 500.0), 0.0);
    }

    #[test]
    fn rule14_terms() {
        let c = ScoringConfig::default();
        // Second listed defect: no starboard turn must give the full penalty.
        close(c.p14_nst(0.0), 1.0);
        close(c.p14_nst(10.0), 1.0 - 0.5_f64.powi(4));
        close(c.p14_nst(20.0), 0.0);
        close(c.p14_nst(45.0), 0.0);
        close(c.s14_pose(-90.0, -90.0), 1.0);
        close(c.s14_pose(90.0, -90.0), 0.0);
        close(c.s14_pose(0.0, 0.0), 1.0 / 16.0);
    }

    #[test]
    fn rule17_terms() {
        let c = ScoringConfig::default();
        close(c.p17_course(3.9), 0.0);
        close(c.p17_course(4.0), 0.0);
        close(c.p17_course(17.0), 0.5);
        close(c.p17_course(30.0), 1.0);
        close(c.p17_course(-31.0), 1.0);
        // U₀ = 5 m/s: band (0.2, 2.5) m/s.
        close(c.p17_speed(0.19, 5.0), 0.0);
        close(c.p17_speed(1.35, 5.0), 0.5);
        close(c.p17_speed(-2.5, 5.0), 1.0);
        // U₀ = 0.3 m/s: 0.5 U₀ = 0.15 < 0.2, the step case.
        close(c.p17_speed(0.1, 0.3), 0.0);
        close(c.p17_speed(0.2, 0.3), 1.0);
        close(c.p17_timing(None), 0.0);
        close(c.p17_timing(Some(199.0)), 0.0);
        close(c.p17_timing(Some(200.0)), 0.0);
        close(c.p17_timing(Some(650.0)), 0.75);
        close(c.p17_timing(Some(1100.0)), 1.0);
        close(c.p17_timing(Some(2000.0)), 1.0);
    }
}
