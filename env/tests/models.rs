//! The named vessel models against the numbers their sources publish (`colregs_env::models`):
//! top speeds, the crash stop in closed form from the source's damping and astern thrust, the
//! steady turn in closed form from the source's yaw damping, and the IMO manoeuvrability criteria
//! (resolution MSC.137(76), §5.3: advance ≤ 4.5 L, tactical diameter ≤ 5 L, full-astern track
//! reach ≤ 15 L) for the ship they apply to (L ≥ 100 m).

use colregs_env::control::{control, SetPoint};
use colregs_env::frame::wrap_pi;
use colregs_env::models::{model, VesselModel, MODEL_NAMES};
use colregs_env::vessel::{step, Integrator, VesselState};
use colregs_env::Scenario;

const KNOT: f64 = 0.5144;

/// Full rudder to starboard at top speed, the surge controller holding it: (advance, tactical
/// diameter) `[m]` — the advance at 90° of heading change, the transfer at 180°.
fn turning_circle(m: &VesselModel, dt: f64) -> (f64, f64) {
    let p = &m.params;
    let u = p.max_surge_speed();
    let mut s = VesselState {
        u,
        ..Default::default()
    };
    let mut psi = 0.0_f64; // unwrapped
    let mut advance = None;
    for _ in 0..(20_000.0 / dt) as usize {
        let fx = control(p, &m.controller, &s, SetPoint::new(u, s.psi))[0];
        let tau = p.tau_from_forces(fx, p.actuator.fy_max);
        let next = step(p, &s, &tau, dt, Integrator::Rk4);
        psi += wrap_pi(next.psi - s.psi);
        s = next;
        if advance.is_none() && psi >= std::f64::consts::FRAC_PI_2 {
            advance = Some(s.x);
        }
        if psi >= std::f64::consts::PI {
            return (advance.unwrap(), s.y);
        }
    }
    panic!("no 180° turn");
}

/// Full astern from top speed, rudder amidships: the track reach `[m]`.
fn crash_stop(m: &VesselModel, dt: f64) -> f64 {
    let p = &m.params;
    let mut s = VesselState {
        u: p.max_surge_speed(),
        ..Default::default()
    };
    let tau = p.tau_from_forces(p.actuator.fx_min, 0.0);
    while s.u > 0.0 {
        s = step(p, &s, &tau, dt, Integrator::Rk4);
    }
    s.x
}

/// A heading step of `deg` at 80 % of top speed under the model's controller: the overshoot `[deg]`.
fn overshoot(m: &VesselModel, deg: f64, dt: f64) -> f64 {
    let p = &m.params;
    let u = 0.8 * p.max_surge_speed();
    let mut s = VesselState {
        u,
        ..Default::default()
    };
    let sp = SetPoint::new(u, deg.to_radians());
    let mut top = 0.0_f64;
    for _ in 0..(3000.0 / dt) as usize {
        let tau = control(p, &m.controller, &s, sp);
        s = step(p, &s, &tau, dt, Integrator::Rk4);
        top = top.max(s.psi.to_degrees());
    }
    assert!((s.psi.to_degrees() - deg).abs() < 0.5, "settles on {deg}°");
    top - deg
}

#[test]
fn top_speeds_are_the_sources() {
    // MSS otter.m: U_max = 6 knots; SIMMAN 2008 KVLCC2: service speed 15.5 knots.
    let otter = model("otter").unwrap().params.max_surge_speed();
    assert!((otter - 6.0 * KNOT).abs() < 1e-6, "{otter}");
    let kvlcc2 = model("kvlcc2").unwrap().params.max_surge_speed();
    assert!((kvlcc2 - 15.5 * KNOT).abs() < 1e-6, "{kvlcc2}");
    // Main dimensions: MSS otter.m (2.0 × 1.08 m), SIMMAN 2008 (320 × 58 m).
    let (o, k) = (
        model("otter").unwrap().params,
        model("kvlcc2").unwrap().params,
    );
    assert_eq!((o.length, o.beam), (2.0, 1.08));
    assert_eq!((k.length, k.beam), (320.0, 58.0));
}

#[test]
fn otter_crash_stop_and_steady_turn_match_the_source_model_in_closed_form() {
    let m = model("otter").unwrap();
    let g = 9.81;
    // Linear surge damping X_u = −24.4 g / U_max, astern bollard pull F = 13.6 g (otter.m), mass
    // m: m u̇ = −F − k u stops in s = (m/k) (U₀ − (F/k) ln(1 + k U₀ / F)).
    let (u0, mass, f) = (6.0 * KNOT, 80.0, 13.6 * g);
    let k = 24.4 * g / u0;
    let expected = mass / k * (u0 - f / k * (1.0 + k * u0 / f).ln());
    let got = crash_stop(&m, 0.001);
    assert!(
        (got - expected).abs() < 0.01 * expected,
        "{got} vs {expected}"
    );
    // Yaw: N_r (1 + 10|r|) r balances the largest differential-thrust moment
    // N = 0.395 (12.2 g + 6.8 g) (otter.m's propeller lever arms and bollard pulls).
    let n = 0.395 * (12.2 * g + 6.8 * g);
    let nr = m.params.iz; // |N_r| = M₆₆ / T_yaw with T_yaw = 1 s
    let r_ss = (-nr + (nr * nr + 40.0 * nr * n).sqrt()) / (20.0 * nr);
    let p = &m.params;
    let mut s = VesselState {
        u: u0,
        ..Default::default()
    };
    for _ in 0..60_000 {
        let fx = control(p, &m.controller, &s, SetPoint::new(u0, s.psi))[0];
        let tau = p.tau_from_forces(fx, p.actuator.fy_max);
        s = step(p, &s, &tau, 0.001, Integrator::Rk4);
    }
    assert!((s.r - r_ss).abs() < 0.01 * r_ss, "{} vs {r_ss}", s.r);
}

#[test]
fn kvlcc2_meets_the_imo_manoeuvrability_criteria() {
    let m = model("kvlcc2").unwrap();
    let l = m.params.length;
    let (advance, tactical) = turning_circle(&m, 0.5);
    assert!(
        advance <= 4.5 * l && advance > 2.0 * l,
        "advance {} L",
        advance / l
    );
    assert!(
        tactical <= 5.0 * l && tactical > 2.0 * l,
        "tactical diameter {} L",
        tactical / l
    );
    let reach = crash_stop(&m, 0.5);
    assert!(reach <= 15.0 * l, "track reach {} L", reach / l);
    // Closed form of m u̇ = −F − k u² (k = ½ρLd R'₀, F = full astern): s = (m/2k) ln(1 + k U₀²/F).
    let (k, f, u0) = (-m.params.xuu, -m.params.actuator.fx_min, 15.5 * KNOT);
    let expected = m.params.m / (2.0 * k) * (1.0 + k * u0 * u0 / f).ln();
    assert!(
        (reach - expected).abs() < 0.005 * expected,
        "{reach} vs {expected}"
    );
}

#[test]
fn controllers_are_tuned_without_overshoot_on_small_alterations() {
    for (name, dt) in [("viknes830", 0.01), ("otter", 0.01), ("kvlcc2", 0.1)] {
        let m = model(name).unwrap();
        for deg in [10.0, 30.0] {
            let o = overshoot(&m, deg, dt);
            assert!(o < 0.5, "{name}: {deg}° step overshoots by {o}°");
        }
    }
}

#[test]
fn scenario_ships_take_their_own_models() {
    let doc = r#"{"name": "mix", "own_ship": {"position_m": [0, 0], "heading_deg": 0,
        "speed_mps": 2, "waypoints_m": [[0, 0], [500, 0]], "cruise_speed_mps": 2, "vessel": "otter"},
        "targets": [{"position_m": [3000, 0], "heading_deg": 180, "speed_mps": 5, "vessel": "kvlcc2",
                     "status": "constrained_by_draught"},
                    {"position_m": [900, 200], "heading_deg": 270, "speed_mps": 3}]}"#;
    let s = Scenario::from_json(doc).unwrap();
    assert_eq!(s.own_model().unwrap(), model("otter").unwrap());
    assert_eq!(s.target_model(0).unwrap(), model("kvlcc2").unwrap());
    assert_eq!(s.target_model(1).unwrap(), model("viknes830").unwrap());
    let back = Scenario::from_json(&s.to_json()).unwrap();
    assert_eq!(back, s);
    let bad = doc.replace("\"kvlcc2\"", "\"titanic\"");
    let e = Scenario::from_json(&bad).unwrap_err().to_string();
    assert!(
        e.contains("titanic") && e.contains("targets[0].vessel"),
        "{e}"
    );
    for name in MODEL_NAMES {
        assert!(e.contains(name), "{e}");
    }
}
