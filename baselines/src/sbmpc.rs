//! Scenario-based model predictive control (SB-MPC) after Johansen, Perez and Cristofaro (2016),
//! "Ship collision avoidance and COLREGS compliance using simulation-based control behavior selection
//! with predictive hazard assessment", IEEE T-ITS 17(12), with the transitional costs of Hagen,
//! Kufoalor, Brekke and Johansen (2018), "MPC-based collision avoidance strategy for existing marine
//! vessel guidance systems", ICRA.
//!
//! # The method
//! Every decision (every `decision_period_s`, 5 s as in Hagen et al. 2018; the behaviour is held in
//! between) the pilot:
//! 1. forms a finite set of **control behaviours** `k = (course, P)`: the nominal guidance (LOS path
//!    following) and the held courses `χ_p + χ_ca` for every offset `χ_ca` of `course_offsets_deg`
//!    (−90°…90° in 15° steps, Johansen et al. 2016 §V), each at every propulsion factor `P` of
//!    `speed_factors` (`u_d = P u_cruise`; {1, ½, 0}, the paper's set without full reverse);
//! 2. **simulates** the own ship under each behaviour over the horizon `T` with this project's own
//!    model ([`colregs_env::vessel`], 3-DOF Fossen, RK4), its speed and heading controllers
//!    ([`colregs_env::control`], with the scenario's `controller` gains, by default thesis Table
//!    5.3's, given to the pilot in [`PilotInput::controller`]) and, for the nominal behaviour, its LOS guidance
//!    ([`colregs_env::guidance`]); the trajectory is sampled every `prediction_step_s` (0.5 s) and
//!    integrated by RK4 in sub-steps of at most 0.25 s with the controller's force held over each
//!    (the heading loop rings on the rudder limit with a longer hold, see `MAX_HOLD_S`); once a held
//!    course has settled, the rest of the horizon is the model's exact straight-line solution (see
//!    `Sbmpc::predict`); every target is predicted at constant velocity (the paper's straight-line
//!    prediction);
//! 3. scores each behaviour with the **hazard** (Johansen et al. 2016 eq. (9), Hagen et al. 2018
//!    eq. (5))
//!
//!    `H(k) = max_i max_{t ∈ D} ( C_i(t) R_i(t) + κ μ_i(t) + λ τ_i ) + f(P, χ) + g(P, χ)`
//!
//!    * collision risk `R_i(t) = (d_safe / d_i(t))^q / (t − t₀)^p` while `d_i(t) ≤ d_safe`, else 0
//!      (Johansen eq. (5));
//!    * collision cost `C_i(t) = K_coll |v₀(t) − v_i(t)|²`, the relative kinetic energy
//!      (Johansen eq. (6));
//!    * COLREGs violation `μ_i(t) ∈ {0, 1}` (Johansen eq. (7)): within `d_close` of the target,
//!      `STARBOARD ∧ HEAD-ON  ∨  STARBOARD ∧ CROSSED ∧ ¬OVERTAKEN`, with
//!      `HEAD-ON = |v_i| > 0.05 ∧ v₀·v_i < −cos φ_HO |v₀||v_i| ∧ v₀·L > cos φ_AH |v₀|`,
//!      `CROSSED = v₀·v_i < cos φ_CR |v₀||v_i|`, `OVERTAKEN = v₀·v_i > cos φ_OT |v₀||v_i|`,
//!      `STARBOARD`: the line of sight `L` to the target lies to starboard of the own heading;
//!    * transitional cost `τ_i ∈ {0, 1}` (after Hagen et al. 2018, who add `λ τ` to penalise
//!      behaviours that change the character of an encounter already under way; the predicates here
//!      are this implementation's, written against the encounter's frozen role, see below);
//!    * `f(P, χ) = K_P (1 − P) + K_χ χ²` (Johansen eq. (10)), `χ` the behaviour's course offset (0
//!      for the nominal guidance), with `K_χ` larger to port than to starboard (Hagen et al. 2018);
//!    * `g(P, χ) = K_ΔP |P − P_last| + K_Δχ (χ − χ_last)²` (Johansen eq. (11)), the change from the
//!      behaviour in force, again with separate starboard and port weights;
//! 4. applies the behaviour of least hazard (ties: the earlier one, nominal first, then by course
//!    from port to starboard, then by decreasing `P`).
//!
//! # This implementation's choices
//! * **Courses from a slow reference.** The paper offsets the guidance course. With this project's
//!   40 m LOS lookahead the LOS course itself turns by up to ±90° with the cross-track error `e`, and
//!   LOS re-evaluated along the prediction would take back a course offset `χ` within a lateral shift
//!   of `Δ tan χ` (23 m for 30°). The offsets are therefore laid off from a reference course
//!   `ψ_g = χ_p + atan(−e/Δ_g)` with a long lookahead `Δ_g` (500 m; on the path `ψ_g` is the path
//!   angle `χ_p` and the LOS course) and the course is held over the horizon; `f` and `g` measure
//!   the offsets `χ` from `ψ_g`, so a course held far from the path grows dearer. The LOS guidance
//!   itself is the nominal behaviour, simulated closed-loop, with `χ = 0` as in the paper: once it
//!   is free of hazard it costs nothing, and the own ship returns to its path. A held course is also what the pilot commands between
//!   decisions, so the prediction and the execution agree.
//! * **Roles from the scoring reference.** Each target's encounter is detected, classified and frozen
//!   by this project's one [`EncounterTracker`] (stage 2 detection at 2500 m with a predicted DCPA
//!   below 100 m, the two-angle classifier, released when past and clear), stepped by the pilot at
//!   every call. `τ_i = 1` when, at the predicted closest approach (if it lies within `d_close`), the
//!   behaviour passes a head-on target starboard to starboard (Rule 14), crosses ahead of a target it
//!   gives way to in a crossing (Rule 15); and, standing on and acting for a target crossing from
//!   port that is still closing to within `d_safe` at the present velocities, when it turns to port
//!   of the course stood on (Rule 17(c)).
//! * **Rule 17 stand-on.** The paper's cost has no stand-on term: it gives way to everything. Here,
//!   for a target the own ship stands on for (crossing from port, being overtaken) the target is left
//!   out of the hazard, and every behaviour other than the nominal one at `P = 1` costs
//!   `weight_stand_on` (a change of speed alone `stand_on_speed_share` of it), until the give-way
//!   vessel is evidently not acting (Rule 17(a)(ii)): the range is `stand_on_range_m` or less, or
//!   the CPA at the present velocities is closer than `d_safe` and `stand_on_tcpa_s` or less ahead.
//!   From then on the target is in the hazard like any other, and a decision is taken at once.
//! * **Scale.** The paper's examples are ships; this is an 8.5 m craft scored against the reference's
//!   190 m preferred passing distance. `d_safe` is that distance, so a pass is free of collision risk
//!   exactly when it scores `S_r = 1`; `d_close` and the weights are documented on [`SbmpcParams`].
//!
//! * **Targets by id.** The encounter tracker keeps one pair per target id (a world id, or a
//!   sensed track's id, [`colregs_env::sensing::Tracker`]): a target seen for the first time gets a
//!   pair of its own, one no longer seen (its track deleted, a ship that has left the sea) keeps its
//!   pair standing still, so the others keep their roles. A radar track that an AIS report later
//!   names keeps its id, and with it its encounter.
//!
//! * **Long hulls.** `d_safe`, `d_close` and the stand-on range scale per target with the pair's
//!   length scale `k` (the scoring ranges' factor); in `improved` each target is also assessed over
//!   its own horizon `k T` in its own time `t/k` (`hull_scaled_horizon`).
//!
//! * **Rule 18.** In `improved` a behaviour predicted to pass a vessel Rule 18 makes the own ship
//!   keep out of the way of inside the pair's `R_min` costs `κ`, like a COLREGs violation
//!   (`rule18_keep_clear`).
//!
//! * **Preferences** ([`Pilot::set_preference`], issue 30). Two factors, both 1 unless a caller
//!   sets them, multiply the weights of the control cost `f + g` (eqs. (10) and (11)) for the
//!   decisions that follow: factor 0 multiplies the course weights `K_χ` and `K_Δχ` (starboard and
//!   port alike), factor 1 the speed weight `K_P` ([`PREFERENCE_GROUPS`]). The hazard, the
//!   COLREGs terms and the stand-on cost are untouched, so every candidate is still assessed for
//!   collision risk: a preference only moves the choice among behaviours the hazard allows, e.g.
//!   from a wide turn to a smaller one or to a slow-down. Factors of exactly 1 leave the cost
//!   bit for bit as without them (`x · 1.0 = x` in IEEE arithmetic); the presets never set them.
//!
//! The pilot allocates nothing per decision once built: trajectory buffers are sized from the
//! parameters (and grow once when a longer pair's horizon first needs it), and a pair is added
//! when a new target id is seen.

use std::f64::consts::PI;

use colregs_env::control::{control, SetPoint};
use colregs_env::cpa::cpa;
use colregs_env::encounter::{Classifier, Situation};
use colregs_env::error::{check, EnvError, Result};
use colregs_env::frame::{cross, ned_to_body, unit, wrap_pi, Vec2};
use colregs_env::guidance::Los;
use colregs_env::pilot::{Observed, Pilot, PilotInput};
use colregs_env::scoring::{EncounterTracker, ScoringConfig};
use colregs_env::status::{Responsibility, Role};
use colregs_env::vessel::{step as integrate, Integrator, VesselState};
use serde::{Deserialize, Serialize};
use serde_json::json;

use crate::land::LandView;

/// The weight groups of the control cost that [`Pilot::set_preference`]'s factors multiply, in
/// order (module doc, "Preferences").
pub const PREFERENCE_GROUPS: [&str; 2] = [
    "course: k_chi_starboard, k_chi_port, k_dchi_starboard, k_dchi_port",
    "speed: k_p",
];

/// SB-MPC parameters. `Default` is the `johansen2016` preset.
///
/// Sources: "Johansen" is Johansen, Perez and Cristofaro (2016): the cost's form and its exponents'
/// ranges, the behaviour set, the COLREGs angles; "SB-MPC implementations" are the weights of the
/// published implementations of the method by the authors' group (NTNU's `sb_mpc` and its
/// successors), which the paper's weights are usually quoted from; "Hagen" is Hagen et al. (2018);
/// "chosen here" values carry their reason.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SbmpcParams {
    /// Course offsets `χ_ca` from the path angle `[deg]`, 1 to 37 values in [−180, 180].
    /// Default −90, −75, …, 90 (Johansen §V).
    pub course_offsets_deg: Vec<f64>,
    /// Propulsion factors `P` (`u_d = P u_cruise`) `[-]`, 1 to 8 values in [0, 1.5]. Default 1, 0.5,
    /// 0 (Johansen §V's {1, ½, 0, −1} without full reverse: this project's surge controller and
    /// model are not meant for going astern).
    pub speed_factors: Vec<f64>,
    /// Prediction horizon `T` `[s]`, (0, 600]. Default 150 (chosen here: the longest TCPA of the
    /// benchmark's encounters, random 60-150 s and Imazu 150 s, so every encounter is seen whole
    /// from its start).
    pub horizon_s: f64,
    /// Prediction step: the trajectory and the hazard are evaluated this often `[s]`, (0, 1].
    /// Default 0.5 (chosen here: 14 m of own travel at 8 m/s, 300 samples over the horizon; the
    /// integration itself sub-steps at 0.25 s, see the module doc).
    pub prediction_step_s: f64,
    /// Time between decisions `[s]`, [0, 60] (0: every step); the behaviour is held in between.
    /// Default 5 (Johansen; Hagen: the behaviour is re-selected every 5 s).
    pub decision_period_s: f64,
    /// `d_safe`, the distance inside which the collision risk `R` counts `[m]`. Default 190 (chosen
    /// here: the scoring reference's preferred passing distance `r_pref`).
    pub d_safe_m: f64,
    /// `d_close`, the distance inside which COLREGs (`μ`, `τ`) apply `[m]`, at least `d_safe`.
    /// Default 500 (chosen here, about 2.6 `d_safe`: far enough out that `μ` is decided before the
    /// own ship's turn would be late, near enough that a target far off is not a COLREGs matter
    /// yet).
    pub d_close_m: f64,
    /// Lookahead of the reference course the offsets are laid off from `[m]`: `ψ_g = χ_p +
    /// atan(−e/Δ_g)` with `e` the cross-track error. Default 500 (chosen here, equal to `d_close`: a
    /// cross-track error of `d_close` turns the reference 45° back towards the path; see the module
    /// doc).
    pub reference_lookahead_m: f64,
    /// `p`, the exponent of the time to the event in `R` `[-]`, [0, 4]. Default 1 (Johansen: `p ≥ ½`;
    /// 1 as in the SB-MPC implementations: a risk twice as far ahead counts half).
    pub risk_time_exponent: f64,
    /// `t₁`, added to the time to the event in `R`: `R ∝ 1/(t − t₀ + t₁)^p` `[s]`, [0, 600].
    /// Default 0 (Johansen's form); 5 in `improved`. With `t₁ = 0` the first prediction step
    /// weighs `1/Δt` (2 s⁻¹), and once the own ship is inside `d_safe` of a target the present,
    /// which no behaviour can change, is the maximum over `t` for every behaviour: the hazard
    /// stops telling them apart, and the kinetic-energy cost `C` then favours running alongside
    /// a target at its speed (the thesis's overtaking scenario, which starts 67 m behind a slower
    /// target, trails it to the time limit). `t₁` flattens the weight of the first seconds; 5 s
    /// was chosen by a sweep over 0, 5, 10, 15, 30 s on the random suite (seeds 0-199) and the
    /// Imazu cases: time limits 24/14/13/12/14 of 200 and 3/1/2/2/2 of 22, closest approach
    /// 26.0/61.6/60.3/55.1/63.6 m, no collision in any.
    pub risk_time_offset_s: f64,
    /// `q`, the exponent of `d_safe/d` in `R` `[-]`, [1, 8]. Default 4 (Johansen: `q ≥ 1`; 4 makes
    /// the risk grow steeply inside `d_safe`, Rule 16's "substantial action").
    pub risk_distance_exponent: f64,
    /// `K_coll`, scale of the collision cost `C = K_coll |v₀ − v_i|²` `[s²/m²]`. Default 0.5,
    /// applied as it is. Provenance: 0.5 is the default scale factor of public SB-MPC
    /// implementations (NTNU's colav-simulator family's Python `sbmpc.py`; AutoBargeSim's MATLAB
    /// `sbmpc`), but the Python one multiplies it by both hull lengths,
    /// `K_coll · l_own · l_target · |v₀ − v_i|²`; for two 8.5 m Viknes hulls that is 72.25 times
    /// this cost. So this value equals theirs of 0.5 / 72.25 ≈ 0.0069 per m² of hull; Johansen et al.
    /// (2016), eq. (6), give no value. Kept (issue 30) so that every figure measured with the presets
    /// stands; a change is a behaviour change, to re-measure.
    pub k_coll: f64,
    /// `κ`, weight of the COLREGs violation `μ` `[-]`. Default 3 (SB-MPC implementations).
    pub kappa: f64,
    /// `λ`, weight of the transitional cost `τ` `[-]`. Default 3 (chosen here, equal to `κ`: a
    /// wrong-side pass weighs as much as the violation `μ` it leads to).
    pub lambda: f64,
    /// `K_P`, cost of running below nominal speed `[-]`. Default 2.5 (SB-MPC implementations).
    pub k_p: f64,
    /// `K_χ` for course deviations to starboard `[1/rad²]`. Default 1.3 (SB-MPC implementations'
    /// `K_χ`).
    pub k_chi_starboard: f64,
    /// `K_χ` for course deviations to port `[1/rad²]`. Default 2.6 (chosen here: twice the
    /// starboard weight; the later SB-MPC implementations weigh port above starboard, expressing the
    /// Rules 14-15 preference for starboard, with ratios from 1 to 30).
    pub k_chi_port: f64,
    /// `K_ΔP`, cost of a change of propulsion factor `[-]`. Default 2 (SB-MPC implementations).
    pub k_dp: f64,
    /// `K_Δχ` for a change of course to starboard `[1/rad²]`. Default 0.9 (SB-MPC
    /// implementations).
    pub k_dchi_starboard: f64,
    /// `K_Δχ` for a change of course to port `[1/rad²]`. Default 1.2 (SB-MPC implementations:
    /// port changes weigh more).
    pub k_dchi_port: f64,
    /// `φ_AH`, the "ahead" half-angle of `HEAD-ON` `[deg]`, (0, 180). Default 68.5 (Johansen;
    /// SB-MPC implementations).
    pub phi_ah_deg: f64,
    /// `φ_OT`, the angle between the velocities below which the own ship is `OVERTAKEN` `[deg]`.
    /// Default 68.5 (Johansen).
    pub phi_ot_deg: f64,
    /// `φ_HO`, the angle from reciprocal courses within which the encounter is `HEAD-ON` `[deg]`.
    /// Default 22.5 (Johansen).
    pub phi_ho_deg: f64,
    /// `φ_CR`, the angle between the velocities above which the encounter is `CROSSED` `[deg]`.
    /// Default 68.5 (Johansen).
    pub phi_cr_deg: f64,
    /// Rule 17: keep course and speed for a target the own ship stands on for until the give-way
    /// vessel is evidently not acting. Default true.
    pub stand_on: bool,
    /// "Evidently not acting" once the range is this or less `[m]`. Default 300 (chosen here: above
    /// the scoring reference's `L_min` = 200 m, where it stops penalising a stand-on manoeuvre, by
    /// the up to 5 s a decision can lag and the ~3 s a 30° turn takes at 10 m/s closing).
    /// Like `d_safe_m` and `d_close_m`, it is scaled per target by the pair's hull lengths (the
    /// scoring ranges' factor, 1 for two Viknes 830).
    pub stand_on_range_m: f64,
    /// ... or once the CPA at present velocities is closer than `d_safe` and this or less ahead
    /// `[s]`. Default 30 (chosen here, with the range: at 10 m/s closing both fire together).
    pub stand_on_tcpa_s: f64,
    /// Cost of any behaviour other than nominal at `P = 1` while standing on `[-]`. Default 3
    /// (chosen here, equal to `κ`: departing from "keep course and speed" is a COLREGs violation).
    pub weight_stand_on: f64,
    /// The share of `weight_stand_on` that a behaviour keeping the nominal course and changing only
    /// the speed costs while standing on `[-]`, [0, 1]. Default 1 (every departure costs the same).
    /// The scoring reference's Rule 17 penalty weighs a speed change 0.25 against a course
    /// change's 1.5 (§6), a share of 1/6: with it, an own ship that gives way to one target and
    /// stands on for another prefers slowing down to turning, which the reference charges the
    /// stand-on pair less for (docs/results.md, "Where the COLREGs points go").
    pub stand_on_speed_share: f64,
    /// `K_g`, the grounding cost of a behaviour whose prediction comes within `d_grounding_m` of
    /// land ([`crate::land::LandView::grounding_cost`]; not in Johansen et al., who assume open sea)
    /// `[-]`. Default 100 (chosen here: above the collision cost of a 10 m/s closing, `K_coll`·10²).
    pub weight_grounding: f64,
    /// `d_g`, the distance from land at which the grounding cost starts `[m]`. Default 20.
    pub d_grounding_m: f64,
    /// The part of the prediction the grounding cost reads `[s]`. Default 30 (chosen here: a course
    /// offset held for the whole 150 s horizon runs ashore in any channel, but the behaviour is
    /// re-chosen every `decision_period_s`).
    pub grounding_horizon_s: f64,
    /// Count the collision risk `R` and the COLREGs violation `μ` only at the prediction samples
    /// where the range to the target is closing (`(p_i − p₀)·(v_i − v₀) < 0`). Default false (the
    /// paper's hazard, which counts every sample within `d_safe`/`d_close`); true in `improved`
    /// (this repository's change): a vessel passed and opening is no collision risk, but within
    /// `d_safe` after the closest approach the paper's `R` still weighs every behaviour that
    /// returns to the path towards the target's wake, so the held course away from the path won
    /// and the own ship ran on beside or away from the target (`improved` on random 200: time
    /// limits 14 -> 10, arrivals 184 -> 190, closest approach 61.6 -> 68.0 m; Imazu arrivals
    /// 14 -> 16; no collision either way).
    pub hazard_while_closing: bool,
    /// Assess each target over its own horizon `k T` and in its own time `t/k`, with `k` the
    /// pair's length scale (the factor its hulls scale the scoring ranges by, the one `d_safe`
    /// and `d_close` already scale by; 1 for two Viknes 830): the target's samples run to
    /// `t₀ + k T` and its collision risk is `R = (d_safe k / d)^q / (t/k + t₁)^p`. Default false
    /// (the paper's one horizon for every target); true in `improved` (this repository's change).
    /// Why: the traffic mix scales a long hull's encounter, TCPA and DCPA, by the same `k`
    /// ([`colregs_env::presets`]), so a KVLCC2 (k = 4) crossing is met some 600 s ahead; with the
    /// 150 s horizon the give-way manoeuvre began when the CPA was 150 s off and ~1 km away, in
    /// short turns to starboard that each relaxed, and it passed at 198-357 m against the pair's
    /// `R_min` of 400 m (4 of 86 Rule 18 pairs on the mixed suite, seeds 0, 1000, 2000). With
    /// distances and times both scaled by `k` and the speeds unchanged, an encounter `k` times
    /// the size has the hazard of the unscaled one at the corresponding instant. With it the
    /// manoeuvre starts at detection: 86 of 86 passed at `R_min` or more (held-out seeds 5000,
    /// 6000, 7000: 105 of 107, 101 without); after the KVLCC2 refit 66 of 66 and 83 of 84,
    /// and 84 of 84 with `rule18_keep_clear` too (docs/benchmark.md). `k` is taken as at least 1 here
    /// (a pair smaller than the reference keeps `T`). Pairs of default hulls (`k` = 1) are
    /// assessed exactly as without it; the prediction buffers grow once, to the longest horizon
    /// met.
    pub hull_scaled_horizon: bool,
    /// For a vessel Rule 18 makes the own ship keep out of the way of (the tracker's frozen duty
    /// give-way with responsibility `R18(a)` or `R18(d)`), a behaviour whose predicted closest
    /// approach over the target's horizon is inside the pair's `R_min` (the scoring reference's
    /// minimum acceptable passing distance, 100 m for two Viknes 830, scaled by the pair's
    /// hulls) costs `κ` once, a COLREGs violation like `μ`. Default false; true in `improved`
    /// (this repository's change). Why: the collision cost `C R` weighs a pass by the relative
    /// kinetic energy and the time to it, so a slow, distant close pass costs next to nothing,
    /// and while another vessel sets the hazard's maximum a pass inside `R_min` of the Rule 18
    /// vessel is free: without it `improved` passed 5 of 348 Rule 18 vessels of the mixed suite
    /// (seeds 0-9000, 11000-13000; docs/benchmark.md) inside `R_min`, each while another vessel
    /// met the own ship at the same time (7036: a sailing Viknes crossing from port at 98.6 m
    /// against 100 m while one crosses from starboard and one overtakes; 3040, 8026, 9038: not
    /// under command, 86-98.5 m against 111-114 m; 13037: a KVLCC2 not under command at 345 m
    /// against 400 m); with it none, nor any of 300 on seeds looked at only afterwards. Once every
    /// behaviour passes inside `R_min` (the own ship already there) every one pays it and the
    /// choice is the cost's as before. It acts only on Rule 18 pairs, so pairs of power-driven
    /// vessels are assessed exactly as without it (both behaviour fingerprints unchanged).
    pub rule18_keep_clear: bool,
}

impl Default for SbmpcParams {
    fn default() -> Self {
        SbmpcParams::johansen2016()
    }
}

/// Names of the parameter presets.
pub const PRESETS: [&str; 2] = ["johansen2016", "improved"];

/// Headings less than this to port of the present one do not count as a turn to port under
/// Rule 17(c) `[rad]` (1°).
const PORT_TOLERANCE: f64 = PI / 180.0;
/// Speeds below this `[m/s]` count as stopped in the COLREGs predicates (Johansen's 0.05 m/s).
const MOVING_MPS: f64 = 0.05;
/// Distances below this `[m]` are taken as this in `R` (keeps `(d_safe/d)^q` finite at contact).
const MIN_DISTANCE_M: f64 = 1.0;
/// Longest time the prediction holds the controller's force `[s]`. The heading loop's derivative
/// term makes the yaw rate evolve as `r_{k+1} ≈ (1 − K_p,ψ T_d,ψ h) r_k` over a hold of `h`, which
/// is stable only for `h < 2/(K_p,ψ T_d,ψ) = 0.4 s` with thesis Table 5.3's gains (at 0.5 s the
/// predicted heading rings in a limit cycle on the rudder limit); 0.25 s keeps the factor at −0.25.
/// With other gains the hold is also at most `HOLD_FACTOR / (K_p,ψ T_d,ψ)`, the same factor.
const MAX_HOLD_S: f64 = 0.25;
/// `K_p,ψ T_d,ψ h` at the longest hold: 1.25, a yaw-rate factor of −0.25 (see [`MAX_HOLD_S`]).
const HOLD_FACTOR: f64 = 1.25;
/// A held course has settled when the heading error is below this `[rad]` (0.06°: 1 m off line
/// after 1 km)...
const SETTLED_HEADING_RAD: f64 = 1e-3;
/// ... and the yaw rate below this `[rad/s]`.
const SETTLED_RATE: f64 = 1e-4;
/// A saturated surge force holds the speed when it accelerates the hull by less than this
/// `[m/s²]` (at most 1 m over the 150 s horizon).
const SETTLED_ACCEL: f64 = 1e-4;

/// The surge motion along a settled heading (`r = 0`): either the controller's exact solution
/// `u(t) = u_d + (u₀ − u_d) e^{−K_p,u t}` of the feedback-linearised surge equation
/// `u̇ = K_p,u (u_d − u)` (thesis eq. 5.2), valid while the force stays within the actuator limits
/// (it is convex in `u`, so checking both ends suffices), or a constant speed when the force is
/// saturated at a speed it holds (the hull at its top speed).
#[derive(Debug, Clone, Copy)]
struct Surge {
    u0: f64,
    u_d: f64,
    /// `K_p,u` `[1/s]`, 0 for a constant speed.
    k: f64,
}

impl Surge {
    fn of(v: &colregs_env::vessel::VesselParams, kp_u: f64, u: f64, u_d: f64) -> Option<Surge> {
        let a = &v.actuator;
        let force = |x: f64| v.damping(x, 0.0, 0.0)[0] + kp_u * v.m * (u_d - x);
        let ok = |f: f64| !a.enabled || (f >= a.fx_min && f <= a.fx_max);
        if ok(force(u)) && ok(force(u_d)) {
            return Some(Surge {
                u0: u,
                u_d,
                k: kp_u,
            });
        }
        // Saturated: a constant speed if the clamped force balances the damping here.
        let f = v.tau_from_forces(force(u), 0.0)[0];
        let du = (f - v.damping(u, 0.0, 0.0)[0]) / v.m;
        (du.abs() < SETTLED_ACCEL).then_some(Surge {
            u0: u,
            u_d: u,
            k: 0.0,
        })
    }

    /// `(distance travelled, speed)` after `t` `[s]`.
    fn at(&self, t: f64) -> (f64, f64) {
        if self.k > 0.0 {
            let x = (-self.k * t).exp();
            (
                self.u_d * t + (self.u0 - self.u_d) * (1.0 - x) / self.k,
                self.u_d + (self.u0 - self.u_d) * x,
            )
        } else {
            (self.u0 * t, self.u0)
        }
    }
}

/// The sway motion along a settled heading (`r = 0`, no yaw coupling, `Y_vvv = 0`):
/// `v̇ = −a v − b |v| v` with `a = −Y_v/m`, `b = −Y_|v|v/m`, whose solution is
/// `v(t) = a v₀ e^{−at} / (a + b |v₀| (1 − e^{−at}))` with the lateral travel
/// `y(t) = sgn(v₀) ln(1 + (b |v₀|/a)(1 − e^{−at})) / b`. Returns `(y, v)` after `t` `[s]`.
fn sway(a: f64, b: f64, v0: f64, t: f64) -> (f64, f64) {
    let (s, w) = (v0.signum(), v0.abs());
    if w == 0.0 {
        return (0.0, 0.0);
    }
    if a > 0.0 {
        let x = (-a * t).exp();
        let den = a + b * w * (1.0 - x);
        let v = a * w * x / den;
        let y = if b > 0.0 {
            (1.0 + b * w * (1.0 - x) / a).ln() / b
        } else {
            w * (1.0 - x) / a
        };
        (s * y, s * v)
    } else if b > 0.0 {
        (s * (1.0 + b * w * t).ln() / b, s * w / (1.0 + b * w * t))
    } else {
        (v0 * t, v0)
    }
}

impl SbmpcParams {
    /// Johansen et al. (2016) with Hagen et al.'s (2018) refinements, scaled to this craft (see the
    /// type's doc).
    pub fn johansen2016() -> SbmpcParams {
        SbmpcParams {
            course_offsets_deg: (-6..=6).map(|k| 15.0 * k as f64).collect(),
            speed_factors: vec![1.0, 0.5, 0.0],
            horizon_s: 150.0,
            prediction_step_s: 0.5,
            decision_period_s: 5.0,
            d_safe_m: 190.0,
            d_close_m: 500.0,
            reference_lookahead_m: 500.0,
            risk_time_exponent: 1.0,
            risk_time_offset_s: 0.0,
            risk_distance_exponent: 4.0,
            k_coll: 0.5,
            kappa: 3.0,
            lambda: 3.0,
            k_p: 2.5,
            k_chi_starboard: 1.3,
            k_chi_port: 2.6,
            k_dp: 2.0,
            k_dchi_starboard: 0.9,
            k_dchi_port: 1.2,
            phi_ah_deg: 68.5,
            phi_ot_deg: 68.5,
            phi_ho_deg: 22.5,
            phi_cr_deg: 68.5,
            stand_on: true,
            stand_on_range_m: 300.0,
            stand_on_tcpa_s: 30.0,
            weight_stand_on: 3.0,
            stand_on_speed_share: 1.0,
            weight_grounding: 100.0,
            d_grounding_m: 20.0,
            grounding_horizon_s: 30.0,
            hazard_while_closing: false,
            hull_scaled_horizon: false,
            rule18_keep_clear: false,
        }
    }

    /// Johansen et al. (2016) with the risk's time weight flattened over the first seconds
    /// (`risk_time_offset_s` 5 s), the hazard counted only while the range closes
    /// (`hazard_while_closing`), each target assessed over its pair's scaled horizon
    /// (`hull_scaled_horizon`) and a pass inside `R_min` of a Rule 18 vessel charged
    /// (`rule18_keep_clear`), this repository's changes (see the fields' docs).
    pub fn improved() -> SbmpcParams {
        SbmpcParams {
            risk_time_offset_s: 5.0,
            hazard_while_closing: true,
            hull_scaled_horizon: true,
            rule18_keep_clear: true,
            ..SbmpcParams::johansen2016()
        }
    }

    /// A preset by name: `johansen2016` or `improved`.
    pub fn preset(name: &str) -> Result<SbmpcParams> {
        match name {
            "johansen2016" => Ok(SbmpcParams::johansen2016()),
            "improved" => Ok(SbmpcParams::improved()),
            _ => Err(EnvError::Unknown {
                kind: "sbmpc preset".into(),
                name: name.into(),
                known: PRESETS.join(", "),
            }),
        }
    }

    /// The preset name these parameters equal, or `custom`.
    pub fn label(&self) -> &'static str {
        if *self == SbmpcParams::johansen2016() {
            "johansen2016"
        } else if *self == SbmpcParams::improved() {
            "improved"
        } else {
            "custom"
        }
    }

    /// Number of prediction steps, `⌈T / Δt⌉`.
    pub fn n_steps(&self) -> usize {
        (self.horizon_s / self.prediction_step_s - 1e-9)
            .ceil()
            .max(1.0) as usize
    }

    /// Checks every field; the error names the first offending one, its value and the allowed range.
    pub fn validate(&self) -> Result<()> {
        let n = self.course_offsets_deg.len();
        if !(1..=37).contains(&n) {
            return Err(EnvError::invalid(
                "course_offsets_deg",
                format!("{n} values"),
                "1 to 37 course offsets",
            ));
        }
        for (i, v) in self.course_offsets_deg.iter().enumerate() {
            check::in_range(&format!("course_offsets_deg[{i}]"), *v, -180.0, 180.0)?;
        }
        let n = self.speed_factors.len();
        if !(1..=8).contains(&n) {
            return Err(EnvError::invalid(
                "speed_factors",
                format!("{n} values"),
                "1 to 8 speed factors",
            ));
        }
        for (i, v) in self.speed_factors.iter().enumerate() {
            check::in_range(&format!("speed_factors[{i}]"), *v, 0.0, 1.5)?;
        }
        check::in_range("horizon_s", self.horizon_s, 0.0, 600.0)?;
        check::positive("horizon_s", self.horizon_s)?;
        check::in_range("prediction_step_s", self.prediction_step_s, 0.0, 1.0)?;
        check::positive("prediction_step_s", self.prediction_step_s)?;
        if self.prediction_step_s > self.horizon_s {
            return Err(EnvError::invalid(
                "prediction_step_s",
                self.prediction_step_s,
                format!("a step no longer than horizon_s = {}", self.horizon_s),
            ));
        }
        check::in_range("decision_period_s", self.decision_period_s, 0.0, 60.0)?;
        check::positive("d_safe_m", self.d_safe_m)?;
        check::in_range("d_close_m", self.d_close_m, self.d_safe_m, 1e5)?;
        check::positive("reference_lookahead_m", self.reference_lookahead_m)?;
        check::in_range("risk_time_offset_s", self.risk_time_offset_s, 0.0, 600.0)?;
        check::in_range("risk_time_exponent", self.risk_time_exponent, 0.0, 4.0)?;
        check::in_range(
            "risk_distance_exponent",
            self.risk_distance_exponent,
            1.0,
            8.0,
        )?;
        for (name, v) in [
            ("k_coll", self.k_coll),
            ("kappa", self.kappa),
            ("lambda", self.lambda),
            ("k_p", self.k_p),
            ("k_chi_starboard", self.k_chi_starboard),
            ("k_chi_port", self.k_chi_port),
            ("k_dp", self.k_dp),
            ("k_dchi_starboard", self.k_dchi_starboard),
            ("k_dchi_port", self.k_dchi_port),
            ("weight_stand_on", self.weight_stand_on),
            ("weight_grounding", self.weight_grounding),
            ("d_grounding_m", self.d_grounding_m),
        ] {
            check::non_negative(name, v)?;
        }
        for (name, v) in [
            ("phi_ah_deg", self.phi_ah_deg),
            ("phi_ot_deg", self.phi_ot_deg),
            ("phi_ho_deg", self.phi_ho_deg),
            ("phi_cr_deg", self.phi_cr_deg),
        ] {
            if !(v.is_finite() && v > 0.0 && v < 180.0) {
                return Err(EnvError::invalid(name, v, "a number in (0, 180)"));
            }
        }
        check::in_range("stand_on_speed_share", self.stand_on_speed_share, 0.0, 1.0)?;
        check::positive("stand_on_range_m", self.stand_on_range_m)?;
        check::positive("stand_on_tcpa_s", self.stand_on_tcpa_s)?;
        check::in_range(
            "grounding_horizon_s",
            self.grounding_horizon_s,
            0.0,
            self.horizon_s,
        )?;
        Ok(())
    }
}

/// One control behaviour: the nominal guidance or a held course, at a propulsion factor.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Behaviour {
    /// LOS path following (the nominal guidance), else the held `course`.
    nominal: bool,
    /// The held course `[rad]` (for the nominal behaviour: the LOS course at the decision).
    course: f64,
    /// Course offset from the path angle `[deg]` (0 for the nominal behaviour), for reports.
    offset_deg: f64,
    /// Propulsion factor `P`.
    p: f64,
}

impl Default for Behaviour {
    fn default() -> Self {
        Behaviour {
            nominal: true,
            course: 0.0,
            offset_deg: 0.0,
            p: 1.0,
        }
    }
}

/// The cost terms of the chosen behaviour, for `debug_state`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Choice {
    behaviour: Behaviour,
    /// `H(k)`.
    cost: f64,
    /// `max_i max_t (C R + κ μ + λ τ)`.
    hazard: f64,
    /// `f + g` (and the stand-on cost).
    control: f64,
    /// Whether any target was in the hazard (else the decision was path following by default).
    active: bool,
}

/// Per-target encounter state beside the tracker's frozen role.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct StandOn {
    /// Rule 17(a)(ii): the give-way vessel is evidently not acting.
    acting: bool,
    /// The own heading when the stand-on action began `[rad]` (Rule 17(c) forbids turning to port
    /// of it while a crossing target on the port side is still closing).
    stood_on_course: f64,
}

/// The SB-MPC pilot.
#[derive(Debug, Clone)]
pub struct Sbmpc {
    params: SbmpcParams,
    name: String,
    /// The course offsets `[rad]`.
    offsets: Vec<f64>,
    /// Prediction steps of the horizon `T` (every target's under the paper's one horizon).
    n_steps: usize,
    /// Per target of the present input: the prediction steps it is assessed over (`n_steps`, or
    /// its own `k T` under `hull_scaled_horizon`).
    steps_of: Vec<usize>,
    /// The predicted own trajectory of the behaviour being scored: positions `[m]`, velocities
    /// `[m/s]`, unit heading vectors at `t₀ + (j + 1) Δt`; as long as the longest horizon seen.
    pos: Vec<Vec2>,
    vel: Vec<Vec2>,
    head: Vec<Vec2>,
    /// `1 / (t − t₀)^p` at each prediction step (Johansen eq. (5)).
    time_weight: Vec<f64>,
    /// `cos` of the COLREGs angles, `(φ_AH, φ_OT, φ_HO, φ_CR)`.
    cos_phi: [f64; 4],
    tracker: EncounterTracker,
    /// Per pair of the tracker: the id of the target it follows (`None` once it is no longer seen)
    /// and its stand-on state.
    pair_ids: Vec<Option<usize>>,
    stand_on: Vec<StandOn>,
    /// Per target of the present input: its pair.
    pair_of: Vec<usize>,
    /// Scratch: each pair's sample of this step.
    feed: Vec<Option<[f64; 6]>>,
    /// Per target of the present input: whether it enters the hazard at this decision, and its
    /// role then.
    in_hazard: Vec<bool>,
    roles: Vec<Option<Situation>>,
    /// The own ship's frozen role per target (Rules 13-18, the tracker's).
    duties: Vec<Option<Role>>,
    /// Per target of the present input: the pair's `R_min` `[m]` while Rule 18 makes the own ship
    /// keep out of her way (under `rule18_keep_clear`), else `None`.
    keep_clear: Vec<Option<f64>>,
    next_decision: f64,
    last_t: f64,
    held: Behaviour,
    /// Whether a decision has been taken this episode (`held` is the behaviour in force).
    decided: bool,
    choice: Choice,
    /// Whether the tracker has been started this episode.
    tracking: bool,
    /// The preference factors of the course and the speed weights ([`PREFERENCE_GROUPS`]; 1, 1
    /// unless [`Pilot::set_preference`] set them).
    preference: [f64; 2],
}

impl Sbmpc {
    /// An SB-MPC pilot; the parameters are validated.
    pub fn new(params: SbmpcParams) -> Result<Sbmpc> {
        params.validate()?;
        let name = format!("sbmpc:{}", params.label());
        let n = params.n_steps();
        let cos = |d: f64| d.to_radians().cos();
        let cos_phi = [
            cos(params.phi_ah_deg),
            cos(params.phi_ot_deg),
            cos(params.phi_ho_deg),
            cos(params.phi_cr_deg),
        ];
        Ok(Sbmpc {
            offsets: params
                .course_offsets_deg
                .iter()
                .map(|d| d.to_radians())
                .collect(),
            name,
            n_steps: n,
            steps_of: Vec::new(),
            pos: vec![Vec2::zeros(); n],
            vel: vec![Vec2::zeros(); n],
            head: vec![Vec2::zeros(); n],
            time_weight: (1..=n)
                .map(|j| {
                    (j as f64 * params.prediction_step_s + params.risk_time_offset_s)
                        .powf(-params.risk_time_exponent)
                })
                .collect(),
            cos_phi,
            tracker: EncounterTracker::new(&ScoringConfig::default(), Classifier::TwoAngle, 0),
            pair_ids: Vec::new(),
            stand_on: Vec::new(),
            pair_of: Vec::new(),
            feed: Vec::new(),
            in_hazard: Vec::new(),
            roles: Vec::new(),
            duties: Vec::new(),
            keep_clear: Vec::new(),
            next_decision: f64::NEG_INFINITY,
            last_t: f64::NEG_INFINITY,
            held: Behaviour::default(),
            decided: false,
            choice: Choice::default(),
            tracking: false,
            preference: [1.0, 1.0],
            params,
        })
    }

    pub fn params(&self) -> &SbmpcParams {
        &self.params
    }

    /// Feeds the encounter tracker this step's sample and updates the stand-on state; returns
    /// whether a stand-on target has just been found not acting (a decision is due at once).
    fn track(&mut self, input: &PilotInput) -> bool {
        let base_r_pref = self.tracker.config().ranges.r_pref_m;
        let n = input.others.len();
        if !self.tracking {
            self.tracker.reset(0);
            self.pair_ids.clear();
            self.stand_on.clear();
            self.tracking = true;
        }
        // Each target's pair, by id (a new id gets a new pair).
        self.pair_of.clear();
        for o in input.others {
            let k = match self.pair_ids.iter().position(|&x| x == Some(o.id)) {
                Some(k) => k,
                None => {
                    self.pair_ids.push(Some(o.id));
                    self.stand_on.push(StandOn::default());
                    self.tracker.add_target()
                }
            };
            // Rule 18 and the ranges by hull length: the target's status and length as now seen
            // (a sensed track learns them from AIS after it is first seen; the role frozen at
            // detection stays).
            self.tracker
                .set_vessel(k, input.vessel.length, o.status, o.length);
            self.pair_of.push(k);
        }
        self.feed.clear();
        self.feed.resize(self.pair_ids.len(), None);
        for (o, &k) in input.others.iter().zip(&self.pair_of) {
            self.feed[k] = Some(target_state(o));
        }
        // A pair whose target is no longer seen stands still for good.
        for (id, f) in self.pair_ids.iter_mut().zip(&self.feed) {
            if f.is_none() {
                *id = None;
            }
        }
        self.in_hazard.clear();
        self.in_hazard.resize(n, false);
        self.roles.clear();
        self.roles.resize(n, None);
        self.duties.clear();
        self.duties.resize(n, None);
        self.keep_clear.clear();
        self.keep_clear.resize(n, None);
        let own = input.state.as_array();
        self.tracker
            .observe_present(input.t, &own, self.feed.iter().copied());
        let p = &self.params;
        let p_a = input.state.position();
        let v_a = input.state.velocity();
        let mut fired = false;
        for (i, o) in input.others.iter().enumerate() {
            let pk = self.pair_of[i];
            let role = self.tracker.pairs()[pk].role();
            self.roles[i] = role;
            let pair = &self.tracker.pairs()[pk];
            let scale = pair.ranges.r_pref_m / base_r_pref;
            let duty = pair.duty();
            self.duties[i] = duty;
            if p.rule18_keep_clear {
                let r18 = pair.detection.is_some_and(|d| {
                    d.role == Role::GiveWay
                        && matches!(
                            d.responsibility,
                            Responsibility::Rule18a | Responsibility::Rule18d
                        )
                });
                if r18 && duty.is_some() {
                    self.keep_clear[i] = Some(pair.ranges.r_min_m);
                }
            }
            let so = &mut self.stand_on[pk];
            match duty {
                Some(Role::StandOn) if p.stand_on && !so.acting => {
                    // Rule 17(a)(ii): is the give-way vessel evidently not acting?
                    let range = (o.position - p_a).norm();
                    let c = cpa(p_a, v_a, o.position, o.velocity);
                    let closing = c.t_cpa >= 0.0 && c.t_cpa <= p.stand_on_tcpa_s;
                    if range <= p.stand_on_range_m * scale
                        || (closing && c.d_cpa < p.d_safe_m * scale)
                    {
                        so.acting = true;
                        so.stood_on_course = input.state.psi;
                        fired = true;
                    }
                }
                // No encounter under way (never detected, or past and clear): forget the state.
                None => *so = StandOn::default(),
                _ => {}
            }
        }
        fired
    }

    /// Target `i`'s distance scale (`i` among the present input's targets): the factor by which
    /// its hulls scale the scoring ranges ([`colregs_env::scoring::RangeConfig::length_scale`],
    /// through its tracker pair's ranges), applied to `d_safe_m` and `d_close_m`; exactly 1 for
    /// two Viknes 830 hulls.
    fn scale(&self, i: usize) -> f64 {
        self.tracker.pairs()[self.pair_of[i]].ranges.r_pref_m
            / self.tracker.config().ranges.r_pref_m
    }

    /// Target `i`'s time scale under `hull_scaled_horizon`: its distance scale [`Sbmpc::scale`],
    /// but at least 1 (a pair smaller than the reference keeps the horizon `T`); 1 without it.
    fn time_scale(&self, i: usize) -> f64 {
        if self.params.hull_scaled_horizon {
            self.scale(i).max(1.0)
        } else {
            1.0
        }
    }

    /// Whether target `i` is one the own ship is standing on for (left out of the hazard).
    fn standing_on(&self, i: usize) -> bool {
        self.params.stand_on
            && self.duties[i] == Some(Role::StandOn)
            && !self.stand_on[self.pair_of[i]].acting
    }

    /// Simulates behaviour `b` from the present state into the trajectory buffers.
    ///
    /// A held course is integrated (RK4) until the heading has settled on it (heading error below
    /// [`SETTLED_HEADING_RAD`], yaw rate below [`SETTLED_RATE`]); from there on the hull moves
    /// along its fixed heading and [`straight`] gives the exact solution of the model's surge and
    /// sway equations, at a fraction of the cost.
    /// `n_pred`: the number of prediction steps (at most the buffers' length).
    fn predict(&mut self, input: &PilotInput, b: Behaviour, n_pred: usize) {
        let dt = self.params.prediction_step_s;
        // The own ship's model and controller gains, as the scenario sets them.
        let (vessel, gains) = (input.vessel, input.controller);
        let u_d = b.p * input.cruise_speed.max(0.0);
        let mut s: VesselState = *input.state;
        let mut los = Los {
            segment: input.los.segment,
            finished: input.los.finished,
            ..Los::default()
        };
        let mut psi_d = if b.nominal { input.los.psi_d } else { b.course };
        let decoupled = vessel.yr == 0.0 && vessel.nv == 0.0 && vessel.yvvv == 0.0;
        // Sub-steps of at most MAX_HOLD_S, and short enough for the scenario's heading gains: the
        // control is held over each (see MAX_HOLD_S).
        let hold = MAX_HOLD_S.min(HOLD_FACTOR / (gains.kp_psi * gains.td_psi));
        let n_sub = (dt / hold - 1e-9).ceil().max(1.0) as usize;
        let h = dt / n_sub as f64;
        let mut j = 0;
        while j < n_pred {
            for _ in 0..n_sub {
                let tau = control(vessel, gains, &s, SetPoint::new(u_d, psi_d));
                s = integrate(vessel, &s, &tau, h, Integrator::Rk4);
            }
            self.pos[j] = s.position();
            self.vel[j] = s.velocity();
            self.head[j] = unit(s.psi);
            j += 1;
            if b.nominal {
                psi_d = los
                    .update(input.path, input.los_params, self.pos[j - 1])
                    .psi_d;
            } else if decoupled
                && wrap_pi(psi_d - s.psi).abs() < SETTLED_HEADING_RAD
                && s.r.abs() < SETTLED_RATE
            {
                if let Some(surge) = Surge::of(vessel, gains.kp_u, s.u, u_d) {
                    let e = self.head[j - 1];
                    let n = Vec2::new(-e.y, e.x); // starboard
                    let (a, bq) = (-vessel.yv / vessel.m, -vessel.yvv / vessel.m);
                    let p0 = s.position();
                    for k in j..n_pred {
                        let t = (k + 1 - j) as f64 * dt;
                        let (x_u, u) = surge.at(t);
                        let (y_v, v) = sway(a, bq, s.v, t);
                        self.pos[k] = p0 + e * x_u + n * y_v;
                        self.vel[k] = e * u + n * v;
                        self.head[k] = e;
                    }
                    return;
                }
            }
        }
    }

    /// `max_t (C R + κ μ) + λ τ` of target `o` against the first `n` samples of the predicted
    /// trajectory. `port_ban`: the course stood on, while Rule 17(c) forbids turning to port of
    /// it. `scale`: the pair's distance scale; `time_scale`: its time scale (1: the paper's
    /// `R`, with the precomputed time weights).
    #[allow(clippy::too_many_arguments)]
    fn target_hazard(
        &self,
        o: &Observed,
        role: Option<Situation>,
        port_ban: Option<f64>,
        keep_clear: Option<f64>,
        b: Behaviour,
        scale: f64,
        time_scale: f64,
        n: usize,
    ) -> f64 {
        let p = &self.params;
        let dt = p.prediction_step_s;
        let (d_safe, d_close) = (p.d_safe_m * scale, p.d_close_m * scale);
        let (d_close2, d_safe2) = (d_close * d_close, d_safe * d_safe);
        let [cos_ah, cos_ot, cos_ho, cos_cr] = self.cos_phi;
        let q = p.risk_distance_exponent;
        let q_int = q.fract() == 0.0;
        let v_i = o.velocity;
        let vi_n = v_i.norm();
        let mut worst: f64 = 0.0;
        let mut min_d2 = f64::INFINITY;
        let mut j_min = 0;
        for j in 0..n {
            let t = (j + 1) as f64 * dt;
            let p_i = o.position + v_i * t;
            let l = p_i - self.pos[j];
            let d2 = l.norm_squared();
            if d2 < min_d2 {
                min_d2 = d2;
                j_min = j;
            }
            if d2 >= d_close2 {
                continue;
            }
            let v0 = self.vel[j];
            // `hazard_while_closing`: a sample where the range is opening is no hazard.
            if p.hazard_while_closing && l.dot(&(v_i - v0)) > 0.0 {
                continue;
            }
            let d = d2.sqrt();
            let v0_n = v0.norm();
            let mut h = 0.0;
            if d2 <= d_safe2 {
                let ratio = d_safe / d.max(MIN_DISTANCE_M);
                // `hull_scaled_horizon`: the time to the event in the pair's own time `t/k`.
                let w = if time_scale == 1.0 {
                    self.time_weight[j]
                } else {
                    (t / time_scale + p.risk_time_offset_s).powf(-p.risk_time_exponent)
                };
                let r = if q_int {
                    ratio.powi(q as i32)
                } else {
                    ratio.powf(q)
                } * w; // Johansen eq. (5)
                let c = p.k_coll * (v0 - v_i).norm_squared(); // Johansen eq. (6)
                h += c * r;
            }
            // Johansen eq. (7): the COLREGs predicates at time t.
            let dot = v0.dot(&v_i);
            let starboard = cross(self.head[j], l) > 0.0;
            let head_on =
                vi_n > MOVING_MPS && dot < -cos_ho * v0_n * vi_n && v0.dot(&l) > cos_ah * v0_n * d;
            let crossed = dot < cos_cr * v0_n * vi_n;
            let overtaken = dot > cos_ot * v0_n * vi_n;
            let mu = starboard && (head_on || (crossed && !overtaken));
            if mu {
                h += p.kappa;
            }
            worst = worst.max(h);
        }
        // The transitional cost at the predicted closest approach (see the module doc).
        let tau = if min_d2 < d_close2 {
            let t = (j_min + 1) as f64 * dt;
            let rel = o.position + v_i * t - self.pos[j_min];
            match role {
                Some(Situation::HeadOn) => cross(self.head[j_min], rel) > 0.0,
                Some(Situation::CrossingGiveWay) => {
                    vi_n > MOVING_MPS && (-rel).dot(&v_i) > 0.0 // own ship ahead of the target
                }
                _ => false,
            }
        } else {
            false
        };
        // Rule 17(c), standing on and acting: no turn to port of the course stood on.
        let tau = tau || port_ban.is_some_and(|c| wrap_pi(b.course - c) < -PORT_TOLERANCE);
        // `rule18_keep_clear`: a predicted pass inside R_min of a vessel Rule 18 makes the own
        // ship keep out of the way of.
        let inside = keep_clear.is_some_and(|r| min_d2 < r * r);
        worst + if tau { p.lambda } else { 0.0 } + if inside { p.kappa } else { 0.0 }
    }

    /// `f(P, χ) + g(P, χ)` of behaviour `b`. `χ` is its course offset from the reference course
    /// `psi_g` (0 for the nominal guidance, which has no offset), `χ_last` the offset of the
    /// behaviour in force measured from the same reference.
    fn control_cost(&self, b: Behaviour, psi_g: f64) -> f64 {
        let p = &self.params;
        let offset = |x: Behaviour| {
            if x.nominal {
                0.0
            } else {
                wrap_pi(x.course - psi_g)
            }
        };
        let chi = offset(b);
        // The preference factors (module doc, "Preferences"); 1 leaves each weight as it is.
        let [w_chi, w_p] = self.preference;
        let k_chi = w_chi
            * if chi >= 0.0 {
                p.k_chi_starboard
            } else {
                p.k_chi_port
            };
        let k_p = w_p * p.k_p;
        let f = k_p * (1.0 - b.p) + k_chi * chi * chi; // Johansen eq. (10)
        let last = self.held;
        let dchi = chi - offset(last);
        let k_dchi = w_chi
            * if dchi >= 0.0 {
                p.k_dchi_starboard
            } else {
                p.k_dchi_port
            };
        let g = p.k_dp * (b.p - last.p).abs() + k_dchi * dchi * dchi; // Johansen eq. (11)
        f + g
    }

    /// One decision: the behaviour of least hazard.
    fn decide_now(&mut self, input: &PilotInput) -> Behaviour {
        let p = &self.params;
        let psi_los = input.los.psi_d;
        // The reference course: the path angle turned back towards the path over Δ_g.
        let psi_g =
            wrap_pi(input.los.chi_p + (-input.los.cross_track / p.reference_lookahead_m).atan());
        let p_a = input.state.position();
        let v_a = input.state.velocity();
        // Targets that can come within d_close over their horizon (a bound on the closing speed:
        // the own ship's present speed + 2 m/s margin, plus the target's).
        let u_own = input.state.speed().max(input.cruise_speed) + 2.0;
        let mut any = false;
        let mut standing = false;
        // The prediction runs as far as the longest horizon of a target in the hazard.
        let mut n_pred = self.n_steps;
        self.steps_of.clear();
        for i in 0..input.others.len() {
            let o = &input.others[i];
            let finite = o.position.x.is_finite()
                && o.position.y.is_finite()
                && o.velocity.x.is_finite()
                && o.velocity.y.is_finite();
            let k_t = self.time_scale(i);
            let (reach, steps) = if k_t == 1.0 {
                (p.horizon_s, self.n_steps)
            } else {
                let h = p.horizon_s * k_t;
                (h, (h / p.prediction_step_s - 1e-9).ceil().max(1.0) as usize)
            };
            self.steps_of.push(steps);
            let near =
                (o.position - p_a).norm() - (u_own + o.speed) * reach < p.d_close_m * self.scale(i);
            let so = self.standing_on(i);
            standing |= so && near;
            self.in_hazard[i] = finite && near && !so;
            any |= self.in_hazard[i];
            if self.in_hazard[i] {
                n_pred = n_pred.max(steps);
            }
        }
        if self.pos.len() < n_pred {
            // A longer horizon than any before (a longer hull's pair): the buffers grow once.
            self.pos.resize(n_pred, Vec2::zeros());
            self.vel.resize(n_pred, Vec2::zeros());
            self.head.resize(n_pred, Vec2::zeros());
        }
        let nominal = Behaviour {
            nominal: true,
            course: psi_los,
            offset_deg: 0.0,
            p: 1.0,
        };
        if !self.decided {
            // The first decision of an episode: the behaviour in force is path following.
            self.held = nominal;
            self.decided = true;
        }
        // Land within reach of the grounding horizon (crate::land).
        let land = LandView::new(input.land, p_a, 0.0);
        let (w_g, d_g, t_g) = (
            self.params.weight_grounding,
            self.params.d_grounding_m,
            self.params.grounding_horizon_s,
        );
        let land_near = !land.is_empty() && land.near(u_own * t_g + d_g);
        let n_g = ((t_g / self.params.prediction_step_s) as usize).min(self.n_steps);
        let hull_r = 0.5 * input.vessel.length.hypot(input.vessel.beam);
        if !any && !standing && !land_near {
            self.choice = Choice {
                behaviour: nominal,
                cost: 0.0,
                hazard: 0.0,
                control: 0.0,
                active: false,
            };
            return nominal;
        }
        let (n_off, n_p) = (self.offsets.len(), self.params.speed_factors.len());
        let mut best = Choice {
            behaviour: nominal,
            cost: f64::INFINITY,
            hazard: 0.0,
            control: 0.0,
            active: true,
        };
        for c in 0..=n_off {
            for k in 0..n_p {
                let pk = self.params.speed_factors[k];
                let b = if c == 0 {
                    Behaviour { p: pk, ..nominal }
                } else {
                    let off = self.offsets[c - 1];
                    Behaviour {
                        nominal: false,
                        course: wrap_pi(psi_g + off),
                        offset_deg: self.params.course_offsets_deg[c - 1],
                        p: pk,
                    }
                };
                let mut control = self.control_cost(b, psi_g);
                if standing && !(b.nominal && b.p == 1.0) {
                    control += self.params.weight_stand_on
                        * if b.nominal {
                            self.params.stand_on_speed_share
                        } else {
                            1.0
                        };
                }
                if control >= best.cost {
                    continue; // the hazard is ≥ 0: this behaviour cannot win
                }
                self.predict(input, b, n_pred);
                let mut hazard: f64 = 0.0;
                for (i, o) in input.others.iter().enumerate() {
                    if self.in_hazard[i] {
                        let so = self.stand_on[self.pair_of[i]];
                        let c = cpa(p_a, v_a, o.position, o.velocity);
                        let port_ban = (so.acting
                            && self.roles[i] == Some(Situation::CrossingStandOn)
                            && c.t_cpa > 0.0
                            && c.d_cpa < self.params.d_safe_m * self.scale(i))
                        .then_some(so.stood_on_course);
                        let (k, k_t, n) = (self.scale(i), self.time_scale(i), self.steps_of[i]);
                        let keep = self.keep_clear[i];
                        let h = self.target_hazard(o, self.roles[i], port_ban, keep, b, k, k_t, n);
                        hazard = hazard.max(h);
                    }
                }
                if land_near {
                    hazard += land.grounding_cost(&self.pos[..n_g], w_g, d_g, hull_r);
                }
                let cost = hazard + control; // Johansen eq. (9)
                if cost < best.cost {
                    best = Choice {
                        behaviour: b,
                        cost,
                        hazard,
                        control,
                        active: true,
                    };
                }
            }
        }
        self.choice = best;
        best.behaviour
    }
}

/// An observed target as a state `[x, y, ψ, u, v, r]` for the encounter tracker.
fn target_state(o: &Observed) -> [f64; 6] {
    let b = ned_to_body(o.heading, o.velocity);
    [o.position.x, o.position.y, o.heading, b.x, b.y, 0.0]
}

impl Pilot for Sbmpc {
    fn name(&self) -> String {
        self.name.clone()
    }

    fn decide(&mut self, input: &PilotInput) -> SetPoint {
        let t = input.t;
        if t < self.last_t {
            // Time went backwards: a new episode without a reset.
            self.reset();
        }
        self.last_t = t;
        let fired = self.track(input);
        if fired || t + 1e-9 >= self.next_decision {
            self.next_decision = t + self.params.decision_period_s;
            self.held = self.decide_now(input);
        }
        let b = self.held;
        let u_d = b.p * input.cruise_speed.max(0.0);
        if b.nominal {
            SetPoint::new(u_d, input.los.psi_d)
        } else {
            SetPoint::new(u_d, b.course)
        }
    }

    fn reset(&mut self) {
        self.next_decision = f64::NEG_INFINITY;
        self.last_t = f64::NEG_INFINITY;
        self.held = Behaviour::default();
        self.decided = false;
        self.choice = Choice::default();
        self.tracking = false;
    }

    fn clone_box(&self) -> Box<dyn Pilot> {
        Box::new(self.clone())
    }

    fn params(&self) -> serde_json::Value {
        serde_json::to_value(&self.params).expect("parameters always serialise")
    }

    /// Factor 0 multiplies the course weights, factor 1 the speed weight ([`PREFERENCE_GROUPS`]),
    /// from the next decision on; they stay until set again (a reset keeps them).
    fn set_preference(&mut self, factors: &[f64]) -> Result<()> {
        if factors.len() != PREFERENCE_GROUPS.len() {
            return Err(EnvError::invalid(
                "preference",
                format!("{} factor(s)", factors.len()),
                format!(
                    "{} factors for `{}`: {}",
                    PREFERENCE_GROUPS.len(),
                    self.name,
                    PREFERENCE_GROUPS.join("; ")
                ),
            ));
        }
        for (j, &f) in factors.iter().enumerate() {
            check::positive(&format!("preference[{j}]"), f)?;
        }
        self.preference = [factors[0], factors[1]];
        Ok(())
    }

    fn debug_state(&self) -> serde_json::Value {
        let c = &self.choice;
        let b = c.behaviour;
        let targets: Vec<_> = (0..self.roles.len())
            .map(|i| {
                json!({
                    "index": i,
                    "situation": self.roles[i].map(|s| s.label()),
                    "standing_on": self.standing_on(i),
                    "stand_on_acting": self.stand_on[self.pair_of[i]].acting,
                    "in_hazard": self.in_hazard[i],
                })
            })
            .collect();
        json!({
            "method": "sbmpc",
            "preset": self.params.label(),
            "targets": targets,
            "chosen": {
                "path_following": b.nominal,
                "course_offset_deg": b.offset_deg,
                "course_deg": b.course.to_degrees(),
                "speed_factor": b.p,
                "cost": if c.cost.is_finite() { json!(c.cost) } else { json!(null) },
                "hazard": c.hazard,
                "control_cost": c.control,
                "active": c.active,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use colregs_env::control::ControllerParams;
    use colregs_env::guidance::{LosOutput, LosParams, Path};
    use colregs_env::vessel::VesselParams;

    /// The largest distance `[m]` between SB-MPC's prediction of a held course (60° to starboard
    /// at half speed, from 8 m/s due north) made with the gains `predicted`, and the motion the
    /// project's own controller with the gains `actual` gives, stepped as the world steps it (RK4,
    /// 0.1 s, the force held over each step), at every prediction sample.
    fn prediction_error(predicted: &ControllerParams, actual: &ControllerParams) -> f64 {
        let vessel = VesselParams::default();
        let state = VesselState {
            u: 8.0,
            ..Default::default()
        };
        let path = Path::new("wp", &[[0.0, 0.0], [3000.0, 0.0]]).unwrap();
        let los_params = LosParams::default();
        let input = PilotInput {
            t: 0.0,
            dt: 0.1,
            state: &state,
            vessel: &vessel,
            controller: predicted,
            path: &path,
            los_params: &los_params,
            los: LosOutput::default(),
            cruise_speed: 8.0,
            others: &[],
            land: &[],
        };
        let mut mpc = Sbmpc::new(SbmpcParams::johansen2016()).unwrap();
        let b = Behaviour {
            nominal: false,
            course: 60f64.to_radians(),
            offset_deg: 60.0,
            p: 0.5,
        };
        mpc.predict(&input, b, mpc.n_steps);
        let sp = SetPoint::new(4.0, b.course);
        let mut s = state;
        let mut worst: f64 = 0.0;
        for j in 0..mpc.n_steps {
            for _ in 0..5 {
                let tau = control(&vessel, actual, &s, sp);
                s = integrate(&vessel, &s, &tau, 0.1, Integrator::Rk4);
            }
            worst = worst.max((mpc.pos[j] - s.position()).norm());
        }
        worst
    }

    #[test]
    fn an_opening_target_is_no_hazard_while_closing_only() {
        // Own ship predicted due north at 8 m/s; a target 60 m astern going south at 5 m/s is
        // opening at every sample (inside d_safe = 190 m for the first 10 s): with
        // `hazard_while_closing` it adds nothing; the paper's hazard counts its risk
        // (C R = K_coll 13² (190/60)^4 / 0.5 s at the first sample alone). The same target 60 m
        // ahead is closing, and both count it alike.
        let vessel = VesselParams::default();
        let state = VesselState {
            u: 8.0,
            ..Default::default()
        };
        let path = Path::new("wp", &[[0.0, 0.0], [3000.0, 0.0]]).unwrap();
        let los_params = LosParams::default();
        let gains = ControllerParams::default();
        let input = PilotInput {
            t: 0.0,
            dt: 0.1,
            state: &state,
            vessel: &vessel,
            controller: &gains,
            path: &path,
            los_params: &los_params,
            los: LosOutput::default(),
            cruise_speed: 8.0,
            others: &[],
            land: &[],
        };
        let b = Behaviour {
            nominal: false,
            course: 0.0,
            offset_deg: 0.0,
            p: 1.0,
        };
        let target = |x: f64| Observed {
            id: 1,
            position: Vec2::new(x, 0.0),
            velocity: Vec2::new(-5.0, 0.0),
            heading: PI,
            course: PI,
            speed: 5.0,
            length: 8.5,
            beam: 3.0,
            status: Default::default(),
        };
        let hazard = |closing_only: bool, x: f64| {
            let mut mpc = Sbmpc::new(SbmpcParams {
                hazard_while_closing: closing_only,
                ..SbmpcParams::johansen2016()
            })
            .unwrap();
            mpc.predict(&input, b, mpc.n_steps);
            mpc.target_hazard(&target(x), None, None, None, b, 1.0, 1.0, mpc.n_steps)
        };
        assert_eq!(hazard(true, -60.0), 0.0);
        assert!(hazard(false, -60.0) > 0.5 * 169.0 * (190.0f64 / 70.0).powi(4) / 0.5);
        assert_eq!(hazard(true, 600.0), hazard(false, 600.0));
        assert!(hazard(true, 600.0) > 0.0);
    }

    #[test]
    fn predicts_with_the_scenarios_controller_gains() {
        // A slower autopilot than thesis Table 5.3's (K_p,u 0.1 -> 0.05 1/s, K_p,ψ 5 -> 1 1/s,
        // T_d,ψ 1 -> 2 s). Predicted with the default gains, as before the gains reached the
        // pilot, the 150 s prediction is off by the surge lag alone by (u₀ − u_d)(1/0.05 − 1/0.1)
        // = 4 · 10 = 40 m; predicted with the gains the scenario runs, it must stay within 5 % of
        // that (2 m: what is left is the prediction's 0.25 s hold against the world's 0.1 s).
        let slow = ControllerParams {
            kp_u: 0.05,
            kp_psi: 1.0,
            td_psi: 2.0,
            ..Default::default()
        };
        let own = prediction_error(&slow, &slow);
        assert!(
            own < 2.0,
            "prediction with the scenario's gains off by {own:.2} m"
        );
        let default = prediction_error(&ControllerParams::default(), &slow);
        assert!(default > 30.0, "default gains off by only {default:.2} m");
        // Stiffer heading gains than the 0.25 s hold tolerates (K_p,ψ T_d,ψ = 10: stable only for
        // holds below 0.2 s): the hold shortens with them and the prediction still agrees.
        let stiff = ControllerParams {
            kp_u: 0.1,
            kp_psi: 10.0,
            td_psi: 1.0,
            ..Default::default()
        };
        let e = prediction_error(&stiff, &stiff);
        assert!(e < 2.0, "stiff gains: prediction off by {e:.2} m");
        println!("prediction error: {own:.3} m with the scenario's gains, {default:.1} m with the defaults, {e:.3} m stiff");
    }

    #[test]
    fn preferences_take_two_positive_factors() {
        let mut s = Sbmpc::new(SbmpcParams::improved()).unwrap();
        let e = s.set_preference(&[1.0]).unwrap_err().to_string();
        assert!(e.contains("preference") && e.contains("2 factors"), "{e}");
        let e = s.set_preference(&[1.0, 0.0]).unwrap_err().to_string();
        assert!(e.contains("preference[1]"), "{e}");
        let e = s.set_preference(&[f64::NAN, 1.0]).unwrap_err().to_string();
        assert!(e.contains("preference[0]"), "{e}");
        assert_eq!(s.preference, [1.0, 1.0]);
        s.set_preference(&[4.0, 0.25]).unwrap();
        assert_eq!(s.preference, [4.0, 0.25]);
        // The control cost of a half-speed nominal behaviour and of a 30° turn at full speed (no
        // change from the behaviour in force): Johansen eq. (10)-(11) with the scaled weights.
        let p = SbmpcParams::improved();
        let nominal = Behaviour {
            nominal: true,
            course: 0.0,
            offset_deg: 0.0,
            p: 1.0,
        };
        s.held = nominal;
        let slow = Behaviour { p: 0.5, ..nominal };
        let k_dp = p.k_dp * 0.5;
        assert!((s.control_cost(slow, 0.0) - (0.25 * p.k_p * 0.5 + k_dp)).abs() < 1e-12);
        let chi = 30f64.to_radians();
        let turn = Behaviour {
            nominal: false,
            course: chi,
            offset_deg: 30.0,
            p: 1.0,
        };
        let want = 4.0 * (p.k_chi_starboard + p.k_dchi_starboard) * chi * chi;
        assert!((s.control_cost(turn, 0.0) - want).abs() < 1e-12);
    }

    #[test]
    fn preset_and_validation_name_the_field() {
        let p = SbmpcParams::preset("johansen2016").unwrap();
        assert_eq!(p, SbmpcParams::default());
        assert_eq!(p.course_offsets_deg.len(), 13);
        assert_eq!(p.course_offsets_deg[0], -90.0);
        assert_eq!(p.course_offsets_deg[12], 90.0);
        assert_eq!(p.n_steps(), 300);
        assert!(SbmpcParams::preset("hagen").is_err());
        let i = SbmpcParams::preset("improved").unwrap();
        assert_eq!(i.risk_time_offset_s, 5.0);
        assert_eq!(i.label(), "improved");
        let bad = |f: fn(&mut SbmpcParams)| {
            let mut p = SbmpcParams::johansen2016();
            f(&mut p);
            p.validate().unwrap_err().to_string()
        };
        let e = bad(|p| p.d_safe_m = -1.0);
        assert!(e.contains("d_safe_m") && e.contains("-1"), "{e}");
        let e = bad(|p| p.d_close_m = 100.0);
        assert!(e.contains("d_close_m") && e.contains("190"), "{e}");
        let e = bad(|p| p.speed_factors = vec![]);
        assert!(e.contains("speed_factors"), "{e}");
        let e = bad(|p| p.speed_factors = vec![1.0, 2.0]);
        assert!(e.contains("speed_factors[1]") && e.contains("1.5"), "{e}");
        let e = bad(|p| p.course_offsets_deg = vec![0.0, 200.0]);
        assert!(
            e.contains("course_offsets_deg[1]") && e.contains("200"),
            "{e}"
        );
        let e = bad(|p| p.prediction_step_s = 2.0);
        assert!(
            e.contains("prediction_step_s") && e.contains("[0, 1]"),
            "{e}"
        );
        let e = bad(|p| p.phi_ho_deg = 180.0);
        assert!(e.contains("phi_ho_deg") && e.contains("(0, 180)"), "{e}");
        let e = bad(|p| p.kappa = f64::NAN);
        assert!(e.contains("kappa"), "{e}");
        let e = bad(|p| p.risk_distance_exponent = 0.5);
        assert!(e.contains("risk_distance_exponent"), "{e}");
    }
}
