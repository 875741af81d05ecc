//! Which penalties and scores apply to a pair, by its role and the rule that set it at `t_detect`
//! (reference §§4-6): give-way under Rule 14 scores S8 and S14, under Rule 13 S8, S16 and S13,
//! under Rule 15 S8, S16 and S15, and under Rule 18 (the target is not power-driven; Rules 14 and
//! 15 apply only between power-driven vessels) S8 and S16; stand-on (Rules 13 and 15) S8 = S_r,
//! S17 and S13 or S15.

use crate::encounter::Situation;
use crate::status::{Responsibility, Role};

use super::config::ScoringConfig;
use super::report::{Penalties, Scores};
use super::track::Changes;

/// Everything the rule scores of one detected pair depend on.
pub(crate) struct Inputs {
    pub situation: Situation,
    pub role: Role,
    pub responsibility: Responsibility,
    /// Range at `t_detect` `[m]`.
    pub r_detect: f64,
    /// Range at the first manoeuvre `[m]`, if any.
    pub r_maneuver: Option<f64>,
    pub r_cpa: f64,
    pub alpha_cpa: f64,
    pub beta_cpa: f64,
    pub changes: Changes,
}

/// The penalties and rule scores of a detected pair; `safety` is the pair's `S_safety`.
pub(crate) fn score(cfg: &ScoringConfig, x: &Inputs, safety: f64) -> (Penalties, Scores) {
    let mut p = Penalties::default();
    let mut s = Scores {
        safety,
        ..Scores::default()
    };
    let s_r = cfg.range_score(x.r_cpa);
    let ch = &x.changes;
    match x.role {
        Role::GiveWay => {
            // Reference §4.
            let p_delay = cfg.p_delay(x.r_detect, x.r_maneuver, x.r_cpa);
            let p_dpsi = cfg.p_course_app(ch.dpsi_deg);
            let p_du = cfg.p_speed_app(ch.du_rel());
            let p_app = p_dpsi * p_du;
            let r8 = &cfg.rule8;
            s.s8 = Some(
                (1.0 - r8.w_app * p_app - r8.w_range * (1.0 - s_r) - r8.w_delay * p_delay).max(0.0),
            );
            p.p_delay = Some(p_delay);
            p.p_dpsi_app = Some(p_dpsi);
            p.p_du_app = Some(p_du);
            p.p_app = Some(p_app);
            let gw = &cfg.give_way;
            match x.responsibility {
                Responsibility::HeadOn => {
                    // Reference §5, Rule 14.
                    let nst = cfg.p14_nst(ch.starboard_deg);
                    let h = &cfg.head_on;
                    let theta = cfg.s14_pose(x.alpha_cpa, x.beta_cpa);
                    s.s14 = Some(
                        ((1.0 - h.w_nst * nst - h.w_delay * p_delay - h.w_course_app * p_dpsi)
                            * theta)
                            .max(0.0),
                    );
                    p.p14_nst = Some(nst);
                }
                Responsibility::Overtaking => {
                    let s16 = safety * (1.0 - p_delay) * (1.0 - p_app);
                    let ahead = x.alpha_cpa.abs() < gw.s13_ahead_alpha_deg;
                    s.s16 = Some(s16);
                    s.s13 = Some((s16 - if ahead { gw.s13_ahead_penalty } else { 0.0 }).max(0.0));
                }
                Responsibility::Crossing => {
                    let s16 = safety * (1.0 - p_delay) * (1.0 - p_app);
                    let ahead =
                        gw.s15_alpha_min_deg < x.alpha_cpa && x.alpha_cpa < gw.s15_alpha_max_deg;
                    s.s16 = Some(s16);
                    s.s15 = Some((s16 - if ahead { gw.s15_ahead_penalty } else { 0.0 }).max(0.0));
                }
                // Rule 18: keep out of the way (Rule 16), with no Rule 14/15 geometry.
                _ => s.s16 = Some(safety * (1.0 - p_delay) * (1.0 - p_app)),
            }
        }
        Role::StandOn => {
            // Reference §6.
            let so = &cfg.stand_on;
            let p_dpsi = cfg.p17_course(ch.dpsi_deg);
            let p_du = cfg.p17_speed(ch.du_abs, ch.u0);
            let p_delta = cfg.p17_timing(x.r_maneuver);
            let port = x.situation == Situation::CrossingStandOn && ch.port_deg >= so.port_deg;
            let p_port = if port { 1.0 } else { 0.0 };
            let s17 = (1.0
                - so.w_safety * (1.0 - safety)
                - so.w_timing * p_delta * (so.w_speed * p_du + so.w_course * p_dpsi)
                - so.w_port * p_port)
                .max(0.0);
            p.p17_dpsi = Some(p_dpsi);
            p.p17_du = Some(p_du);
            p.p17_delta = Some(p_delta);
            p.p17_port = Some(p_port);
            s.s8 = Some(s_r);
            s.s17 = Some(s17);
            if x.responsibility == Responsibility::Overtaking {
                s.s13 = Some(s17);
            } else {
                s.s15 = Some(s17);
            }
        }
        Role::None => {}
    }
    (p, s)
}
