//! Encounter classification on the unambiguous Imazu cases (1 head-on, 2 crossing give-way,
//! 3 overtaking, 4 crossing stand-on) and on the edge cases listed in `colregs-scoring.md`.

use colregs_env::encounter::{
    classify, classify_thesis, classify_two_angle, Classifier, PairGeometry, Situation,
};
use colregs_env::presets::imazu;
use colregs_env::Vec2;

fn geometry_at_start(case: usize) -> PairGeometry {
    let s = imazu(case, 8.0, 150.0).unwrap();
    let o = &s.own_ship;
    let t = &s.targets[0];
    PairGeometry::new(
        Vec2::new(o.position_m[0], o.position_m[1]),
        o.heading_deg.to_radians(),
        o.speed_mps,
        Vec2::new(t.position_m[0], t.position_m[1]),
        t.heading_deg.to_radians(),
        t.speed_mps,
    )
}

#[test]
fn imazu_single_target_cases_two_angle() {
    assert_eq!(classify_two_angle(&geometry_at_start(1)), Situation::HeadOn);
    assert_eq!(
        classify_two_angle(&geometry_at_start(2)),
        Situation::CrossingGiveWay
    );
    assert_eq!(
        classify_two_angle(&geometry_at_start(3)),
        Situation::OvertakingGiveWay
    );
    assert_eq!(
        classify_two_angle(&geometry_at_start(4)),
        Situation::CrossingStandOn
    );
}

#[test]
fn imazu_single_target_cases_thesis() {
    assert_eq!(classify_thesis(&geometry_at_start(1)), Situation::HeadOn);
    assert_eq!(
        classify_thesis(&geometry_at_start(2)),
        Situation::CrossingGiveWay
    );
    assert_eq!(
        classify_thesis(&geometry_at_start(3)),
        Situation::OvertakingGiveWay
    );
    assert_eq!(
        classify_thesis(&geometry_at_start(4)),
        Situation::CrossingStandOn
    );
}

#[test]
fn imazu_case_4_angles_are_the_hand_computed_ones() {
    // Own at (-1200, 0) heading north; target at 200·(-4.243, -4.243) heading 45°.
    // Own→target = (351.4, -848.6): bearing atan2(-848.6, 351.4) = -67.5°, so β = -67.5°.
    // Target→own bearing = 112.5°, so α = 112.5° - 45° = 67.5°.
    let g = geometry_at_start(4);
    assert!((g.beta_deg + 67.5).abs() < 0.01, "{}", g.beta_deg);
    assert!((g.alpha_deg - 67.5).abs() < 0.01, "{}", g.alpha_deg);
}

fn pair(own: (f64, f64, f64, f64), tgt: (f64, f64, f64, f64)) -> PairGeometry {
    PairGeometry::new(
        Vec2::new(own.0, own.1),
        own.2.to_radians(),
        own.3,
        Vec2::new(tgt.0, tgt.1),
        tgt.2.to_radians(),
        tgt.3,
    )
}

#[test]
fn dead_ahead_head_on_is_head_on() {
    // β = 0 exactly (must not be normalised to 360° and missed).
    let g = pair((0.0, 0.0, 0.0, 5.0), (1000.0, 0.0, 180.0, 5.0));
    assert_eq!(g.beta_deg, 0.0);
    assert_eq!(classify_two_angle(&g), Situation::HeadOn);
    assert_eq!(classify_thesis(&g), Situation::HeadOn);
    // Also with the own heading given as 360°.
    let g = pair((0.0, 0.0, 360.0, 5.0), (1000.0, 0.0, -180.0, 5.0));
    assert_eq!(classify(Classifier::TwoAngle, &g), Situation::HeadOn);
}

#[test]
fn faster_vessel_from_astern_is_overtaking_not_head_on() {
    // Target 500 m astern on the same course, faster: the own ship is being overtaken.
    let g = pair((0.0, 0.0, 0.0, 5.0), (-500.0, 0.0, 0.0, 8.0));
    assert_eq!(classify_two_angle(&g), Situation::OvertakenStandOn);
    // Seen from the faster vessel: it overtakes.
    let g = pair((-500.0, 0.0, 0.0, 8.0), (0.0, 0.0, 0.0, 5.0));
    assert_eq!(classify_two_angle(&g), Situation::OvertakingGiveWay);
}

#[test]
fn crossing_sides_and_sector_boundaries() {
    // Target abeam to starboard heading north-west (towards the own ship's track ahead):
    // β = 90°; target→own bearing −90°, so α = −90° − (−45°) = −45° → give-way.
    let g = pair((0.0, 0.0, 0.0, 5.0), (0.0, 500.0, -45.0, 5.0));
    assert_eq!(classify_two_angle(&g), Situation::CrossingGiveWay);
    // Mirror: target to port heading north-east: β = −90°, α = 90° − 45° = 45° → stand-on.
    let g = pair((0.0, 0.0, 0.0, 5.0), (0.0, -500.0, 45.0, 5.0));
    assert_eq!(classify_two_angle(&g), Situation::CrossingStandOn);
    // A target abeam pointing straight at the own ship (α = 0) is in no crossing sector.
    let g = pair((0.0, 0.0, 0.0, 5.0), (0.0, 500.0, -90.0, 5.0));
    assert_eq!(classify_two_angle(&g), Situation::None);
    // A target exactly 112.5° on the starboard side is outside the open crossing sector (strict <).
    let b = 112.5_f64.to_radians();
    let g = pair(
        (0.0, 0.0, 0.0, 5.0),
        (1000.0 * b.cos(), 1000.0 * b.sin(), -45.0, 5.0),
    );
    assert!((g.beta_deg - 112.5).abs() < 1e-9);
    assert_ne!(classify_two_angle(&g), Situation::CrossingGiveWay);
    // Head-on needs both |β| and |α| under 13°: a target 12° off the bow on a reciprocal course
    // sees the own ship 12° off its own bow.
    let b = 12.0_f64.to_radians();
    let g = pair(
        (0.0, 0.0, 0.0, 5.0),
        (1000.0 * b.cos(), 1000.0 * b.sin(), 180.0, 5.0),
    );
    assert_eq!(classify_two_angle(&g), Situation::HeadOn);
    // At 14° the pair is no longer head-on; on parallel reciprocal courses the target also sees the
    // own ship 14° to *its* starboard (α = +14°), outside the give-way sector (−112.5°, −10°): none.
    let b = 14.0_f64.to_radians();
    let g = pair(
        (0.0, 0.0, 0.0, 5.0),
        (1000.0 * b.cos(), 1000.0 * b.sin(), 180.0, 5.0),
    );
    assert!((g.alpha_deg - 14.0).abs() < 1e-9);
    assert_eq!(classify_two_angle(&g), Situation::None);
}

#[test]
fn thesis_sectors_follow_figure_3_5() {
    // The thesis uses only where the own ship lies as seen from the obstacle (α).
    let at = |alpha_deg: f64| {
        // Obstacle at the origin heading north; own ship 500 m away at bearing α from it.
        let a = alpha_deg.to_radians();
        pair(
            (500.0 * a.cos(), 500.0 * a.sin(), 180.0, 5.0),
            (0.0, 0.0, 0.0, 5.0),
        )
    };
    assert_eq!(classify_thesis(&at(14.0)), Situation::HeadOn);
    assert_eq!(classify_thesis(&at(16.0)), Situation::CrossingStandOn);
    assert_eq!(classify_thesis(&at(-16.0)), Situation::CrossingGiveWay);
    assert_eq!(classify_thesis(&at(112.0)), Situation::CrossingStandOn);
    assert_eq!(classify_thesis(&at(113.0)), Situation::OvertakingGiveWay);
    assert_eq!(classify_thesis(&at(-113.0)), Situation::OvertakingGiveWay);
}

#[test]
fn labels_round_trip() {
    for s in Situation::ALL {
        assert_eq!(Situation::from_label(s.label()), Some(s));
        let json = serde_json::to_string(&s).unwrap();
        assert_eq!(json, format!("\"{}\"", s.label()));
    }
}
