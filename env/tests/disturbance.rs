//! Disturbances with analytic answers: drift in a current (the Bernoulli solution of the surge and
//! sway equations), the relative-velocity form of the model, wind loads against Fossen's coefficient
//! forms, the Gauss-Markov current's statistics, and LOS / ILOS / sideslip compensation in a
//! crossing current.

use colregs_env::disturbance::{
    CurrentConfig, Environment, Flow, GaussMarkov, Sea, WindConfig, WindHull, WindLoad,
};
use colregs_env::frame::{ned_to_body, unit, Vec2};
use colregs_env::guidance::Compensation;
use colregs_env::sim::simulate;
use colregs_env::vessel::{derivative, step, step_in};
use colregs_env::{CoreFactory, Integrator, PathFollowing, Scenario, VesselParams, VesselState};

fn current(speed: f64, to_deg: f64) -> Flow {
    Flow {
        current: unit(to_deg.to_radians()) * speed,
        wind: None,
    }
}

/// `W(t)` for `m Ẇ = −(a + b W) W`, `W(0) = w0 > 0` (a Bernoulli equation): `W = a W0 e^(−at/m) /
/// (a + b W0 (1 − e^(−at/m)))`, and `∫₀ᵗ W = (m/b) ln((1 − (B/A) e^(−at/m)) / (1 − B/A))` with
/// `A = 1/W0 + b/a`, `B = b/a`.
fn bernoulli(m: f64, a: f64, b: f64, w0: f64, t: f64) -> (f64, f64) {
    let e = (-a * t / m).exp();
    let w = a * w0 * e / (a + b * w0 * (1.0 - e));
    let (aa, bb) = (1.0 / w0 + b / a, b / a);
    let integral = (m / b) * ((1.0 - bb / aa * e) / (1.0 - bb / aa)).ln();
    (w, integral)
}

/// A hull at rest, no thrust, in a current along its heading: the surge velocity relative to the
/// water `w = u − V_c` obeys `m ẇ = (X_u + X_|u|u |w|) w`, so the ship is carried up to the current's
/// speed along the Bernoulli solution and its position is `V_c t − ∫ W`.
#[test]
fn a_drifting_ship_is_carried_by_a_current_along_its_heading() {
    let p = VesselParams::default();
    let flow = current(1.0, 0.0);
    let mut s = VesselState::default();
    let dt = 0.1;
    for n in 1..=6000 {
        s = step_in(&p, &s, &[0.0; 3], dt, Integrator::Rk4, &flow);
        let t = n as f64 * dt;
        if n % 1000 == 0 {
            let (w, int) = bernoulli(p.m, -p.xu, -p.xuu, 1.0, t);
            assert!(
                (s.u - (1.0 - w)).abs() < 1e-8,
                "t={t}: u={} vs {}",
                s.u,
                1.0 - w
            );
            assert!(
                (s.x - (t - int)).abs() < 1e-6,
                "t={t}: x={} vs {}",
                s.x,
                t - int
            );
            assert!(s.v.abs() < 1e-12 && s.r.abs() < 1e-12 && s.y.abs() < 1e-9);
        }
    }
    // Settled: after 600 s the ship moves with the current to within 2e-4 m/s.
    assert!((s.u - 1.0).abs() < 2e-4, "{}", s.u);
}

/// The same across the hull: a current flowing to the east on a ship heading north is taken up by
/// the sway equation `m ẇ = (Y_v + Y_|v|v |w|) w`.
#[test]
fn a_drifting_ship_is_carried_by_a_beam_current() {
    let p = VesselParams::default();
    let flow = current(0.5, 90.0);
    let mut s = VesselState::default();
    let dt = 0.05;
    for n in 1..=2400 {
        s = step_in(&p, &s, &[0.0; 3], dt, Integrator::Rk4, &flow);
        if n % 400 == 0 {
            let t = n as f64 * dt;
            let (w, int) = bernoulli(p.m, -p.yv, -p.yvv, 0.5, t);
            assert!((s.v - (0.5 - w)).abs() < 1e-8, "t={t}: v={}", s.v);
            assert!((s.y - (0.5 * t - int)).abs() < 1e-6, "t={t}: y={}", s.y);
            assert!(s.u.abs() < 1e-12 && s.r.abs() < 1e-12 && s.x.abs() < 1e-9);
        }
    }
}

/// With no current and no wind the disturbed model is the calm-water one, value for value, for
/// both integrators.
#[test]
fn zero_current_reproduces_the_calm_model_exactly() {
    let p = VesselParams::default();
    let states = [
        VesselState {
            x: 3.0,
            y: -7.0,
            psi: 0.4,
            u: 6.0,
            v: -0.3,
            r: 0.05,
        },
        VesselState {
            x: 0.0,
            y: 0.0,
            psi: -2.9,
            u: 9.5,
            v: 0.8,
            r: -0.2,
        },
    ];
    let taus = [[13100.0, 645.0, 2580.0], [-3000.0, -200.0, -800.0]];
    for s in &states {
        for tau in &taus {
            for integ in [Integrator::Rk4, Integrator::Euler] {
                let a = step(&p, s, tau, 0.1, integ);
                let b = step_in(&p, s, tau, 0.1, integ, &Flow::default());
                assert_eq!(a, b);
            }
        }
    }
}

/// Integrates the model written in the relative velocity, `M ν̇_r + C(ν_r)ν_r + D(ν_r)ν_r = τ`,
/// `η̇ = R(ψ)ν_r + v_c` (state `[x, y, ψ, u_r, v_r, r]`), with RK4.
fn relative_form(
    p: &VesselParams,
    s0: [f64; 6],
    tau: [f64; 3],
    vc: Vec2,
    dt: f64,
    n: usize,
) -> [f64; 6] {
    let f = |s: &[f64; 6]| {
        let mut d = derivative(p, s, &tau);
        d[0] += vc.x;
        d[1] += vc.y;
        d
    };
    let add = |s: &[f64; 6], h: f64, k: &[f64; 6]| {
        let mut o = *s;
        for i in 0..6 {
            o[i] += h * k[i];
        }
        o
    };
    let mut s = s0;
    for _ in 0..n {
        let k1 = f(&s);
        let k2 = f(&add(&s, 0.5 * dt, &k1));
        let k3 = f(&add(&s, 0.5 * dt, &k2));
        let k4 = f(&add(&s, dt, &k3));
        for i in 0..6 {
            s[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    s
}

/// The implemented form (rigid-body terms in ν, damping in ν_r) and the relative-velocity form give
/// the same motion in a constant current, here a turning, accelerating ship over 60 s.
#[test]
fn the_relative_velocity_form_is_the_same_model() {
    let p = VesselParams::default();
    let vc = unit(130f64.to_radians()) * 1.5;
    let tau = [9000.0, 300.0, 1200.0];
    let s0 = VesselState {
        x: 0.0,
        y: 0.0,
        psi: 0.3,
        u: 4.0,
        v: 0.2,
        r: 0.0,
    };
    let (dt, n) = (0.01, 6000);
    let mut s = s0;
    let flow = Flow {
        current: vc,
        wind: None,
    };
    for _ in 0..n {
        s = step_in(&p, &s, &tau, dt, Integrator::Rk4, &flow);
    }
    let c0 = ned_to_body(s0.psi, vc);
    let r = relative_form(
        &p,
        [s0.x, s0.y, s0.psi, s0.u - c0.x, s0.v - c0.y, s0.r],
        tau,
        vc,
        dt,
        n,
    );
    let c = ned_to_body(r[2], vc);
    assert!(
        (s.x - r[0]).abs() < 1e-6 && (s.y - r[1]).abs() < 1e-6,
        "{s:?} vs {r:?}"
    );
    assert!(colregs_env::frame::wrap_pi(s.psi - r[2]).abs() < 1e-9);
    assert!((s.u - (r[3] + c.x)).abs() < 1e-8 && (s.v - (r[4] + c.y)).abs() < 1e-8);
    assert!((s.r - r[5]).abs() < 1e-9);
    // The ship did turn (more than a full circle) and the current did move it.
    assert!(s.psi != s0.psi && (s.x.abs() + s.y.abs()) > 100.0);
}

fn wind_from(speed: f64, from_deg: f64) -> WindLoad {
    let env = Environment {
        current: None,
        wind: Some(WindConfig {
            speed_mps: speed,
            direction_deg: from_deg,
            hull: WindHull::default(),
        }),
    };
    Sea::new(&env, 8.5).flow().wind.unwrap()
}

/// Fossen's forms with the documented Viknes 830 values: `q = ½ · 1.225 · V²`, `A_F = 5.6 m²`,
/// `A_L = 12.4 m²`, `L = 8.5 m`, `c_x = 0.5`, `c_y = 0.7`, `c_n = 0.05`.
#[test]
fn wind_loads_have_the_documented_signs_and_magnitudes() {
    let q = 0.5 * 1.225 * 10.0 * 10.0;
    let tol = 1e-9;
    // Head wind on a ship at rest heading north: pure deceleration, −q A_F c_x = −171.5 N.
    let f = wind_from(10.0, 0.0).force(0.0, 0.0, 0.0);
    assert!(
        (f[0] + q * 5.6 * 0.5).abs() < tol && (f[0] + 171.5).abs() < 1e-9,
        "{f:?}"
    );
    assert!(f[1].abs() < tol && f[2].abs() < tol);
    // Beam wind from starboard (from the east): pushed to port, leeward, −q A_L c_y = −531.65 N.
    let f = wind_from(10.0, 90.0).force(0.0, 0.0, 0.0);
    assert!(
        (f[1] + q * 12.4 * 0.7).abs() < tol && (f[1] + 531.65).abs() < 1e-9,
        "{f:?}"
    );
    assert!(f[0].abs() < 1e-9 && f[2].abs() < 1e-9);
    // From port (the west): pushed to starboard.
    let f = wind_from(10.0, 270.0).force(0.0, 0.0, 0.0);
    assert!((f[1] - q * 12.4 * 0.7).abs() < tol);
    // On the starboard bow (from the north-east, γ = −45°): held back, pushed to port, and the bow
    // turned to port (leeward): N = −q A_L L c_n.
    let f = wind_from(10.0, 45.0).force(0.0, 0.0, 0.0);
    let h = std::f64::consts::FRAC_1_SQRT_2;
    assert!((f[0] + q * 5.6 * 0.5 * h).abs() < tol);
    assert!((f[1] + q * 12.4 * 0.7 * h).abs() < tol);
    assert!((f[2] + q * 12.4 * 8.5 * 0.05).abs() < tol && f[2] < 0.0);
    // A tail wind pushes ahead; a heading of east with wind from the east is a head wind again.
    assert!(wind_from(10.0, 180.0).force(0.0, 0.0, 0.0)[0] > 0.0);
    let f = wind_from(10.0, 90.0).force(std::f64::consts::FRAC_PI_2, 0.0, 0.0);
    assert!((f[0] + 171.5).abs() < 1e-9 && f[1].abs() < 1e-9);
    // Every direction, moving or not: the load is Fossen's forms in γ_rw and V_rw.
    for k in 0..24 {
        for (u, v) in [(0.0, 0.0), (6.0, 0.4), (-1.0, -0.7)] {
            let w = wind_from(12.0, 15.0 * k as f64);
            let psi = 0.7;
            let (g, vr) = w.relative(psi, u, v);
            let q = 0.5 * 1.225 * vr * vr;
            let f = w.force(psi, u, v);
            let want = [
                q * 5.6 * (-0.5 * g.cos()),
                q * 12.4 * (0.7 * g.sin()),
                q * 12.4 * 8.5 * (0.05 * (2.0 * g).sin()),
            ];
            for i in 0..3 {
                assert!(
                    (f[i] - want[i]).abs() < 1e-9 * (1.0 + want[i].abs()),
                    "{f:?} vs {want:?}"
                );
            }
        }
    }
    // Moving at 5 m/s into still air is a 5 m/s head wind.
    let calm = wind_from(0.0, 0.0).force(0.0, 5.0, 0.0);
    assert!((calm[0] + 0.5 * 1.225 * 25.0 * 5.6 * 0.5).abs() < tol);
}

/// A ship at rest in a 15 m/s head wind is blown astern until the wind's drag on the relative air
/// speed `15 − |u|` balances the hull's surge damping: `½ ρ A_F c_x (15 − |u|)² = 50 |u| + 135 u²`.
#[test]
fn a_head_wind_blows_a_drifting_ship_astern_to_the_force_balance() {
    let p = VesselParams::default();
    let flow = Flow {
        current: Vec2::zeros(),
        wind: Some(wind_from(15.0, 0.0)),
    };
    let mut s = VesselState::default();
    for _ in 0..6000 {
        s = step_in(&p, &s, &[0.0; 3], 0.1, Integrator::Rk4, &flow);
    }
    let k = 0.5 * 1.225 * 5.6 * 0.5;
    let g = |x: f64| k * (15.0 - x) * (15.0 - x) - 50.0 * x - 135.0 * x * x;
    let (mut lo, mut hi) = (0.0, 15.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    assert!(
        s.u < 0.0 && (s.u + lo).abs() < 1e-6,
        "u = {}, balance {}",
        s.u,
        -lo
    );
    assert!(s.v.abs() < 1e-12 && s.r.abs() < 1e-12);
}

fn varying(seed: u64, time_constant_s: f64) -> Sea {
    let env = Environment {
        current: Some(CurrentConfig {
            speed_mps: 2.0,
            direction_deg: 45.0,
            variation: Some(GaussMarkov {
                speed_std_mps: 0.1,
                direction_std_deg: 10.0,
                time_constant_s,
                seed,
            }),
        }),
        wind: None,
    };
    Sea::new(&env, 8.5)
}

/// The Gauss-Markov current is stationary about its means with the configured standard deviations
/// and the autocorrelation `e^(−τ/T)` of a first-order process; same seed, same current.
#[test]
fn the_gauss_markov_current_has_the_stationary_statistics() {
    let (t_c, dt, n) = (10.0, 1.0, 200_000);
    let mut sea = varying(7, t_c);
    let mut speed = Vec::with_capacity(n);
    let mut dir = Vec::with_capacity(n);
    for _ in 0..n {
        let c = sea.current();
        speed.push(c.norm() - 2.0);
        dir.push(c.y.atan2(c.x) - 45f64.to_radians());
        sea.advance(dt);
    }
    let stats = |x: &[f64], lag: usize| {
        let m = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64;
        let cov = x
            .windows(lag + 1)
            .map(|w| (w[0] - m) * (w[lag] - m))
            .sum::<f64>()
            / (x.len() - lag) as f64;
        (m, var.sqrt(), cov / var)
    };
    let (m, sd, rho) = stats(&speed, 10);
    assert!(m.abs() < 0.01, "mean {m}");
    assert!((sd - 0.1).abs() < 0.005, "std {sd}");
    assert!(
        (rho - (-1.0f64).exp()).abs() < 0.03,
        "autocorrelation {rho}"
    );
    let (m, sd, rho) = stats(&dir, 10);
    assert!(m.abs() < 0.01, "mean {m}");
    assert!(
        (sd - 10f64.to_radians()).abs() < 0.05 * 10f64.to_radians(),
        "std {sd}"
    );
    assert!(
        (rho - (-1.0f64).exp()).abs() < 0.03,
        "autocorrelation {rho}"
    );

    let (mut a, mut b, mut c) = (varying(3, 300.0), varying(3, 300.0), varying(4, 300.0));
    for _ in 0..100 {
        a.advance(0.1);
        b.advance(0.1);
        c.advance(0.1);
    }
    assert_eq!(a.current(), b.current());
    assert_ne!(a.current(), c.current());
}

/// A straight path north at 5 m/s with a 1 m/s current across it (flowing east), no targets.
fn crossing_current(compensation: &str) -> Scenario {
    Scenario::from_json(&format!(
        r#"{{"name": "cross-current", "dt_s": 0.1, "duration_s": 600,
            "own_ship": {{"position_m": [0, 0], "heading_deg": 0, "speed_mps": 5,
                         "waypoints_m": [[0, 0], [5000, 0]], "cruise_speed_mps": 5}},
            "los": {{"compensation": "{compensation}"}},
            "environment": {{"current": {{"speed_mps": 1.0, "direction_deg": 90}}}}}}"#
    ))
    .unwrap()
}

/// Mean cross-track error over the last 100 s, and the mean surge speed through the water.
fn steady_cross_track(s: &Scenario) -> (f64, f64) {
    let ep = simulate(s, &mut PathFollowing, &CoreFactory).unwrap();
    let n = ep.len();
    let k = (100.0 / s.dt_s) as usize;
    let e = ep.cross_track[n - k..].iter().sum::<f64>() / k as f64;
    let vc = Vec2::new(0.0, 1.0);
    let ur = ep.own[n - k..]
        .iter()
        .map(|o| o[3] - ned_to_body(o[2], vc).x)
        .sum::<f64>()
        / k as f64;
    (e, ur)
}

/// Plain LOS settles where the heading offset `atan(e/Δ)` crabs the hull against the current:
/// `u_r sin(atan(e/Δ)) = V_c`, i.e. `e = Δ V_c / √(u_r² − V_c²)` (u_r the surge through the
/// water); ILOS and the sideslip-compensated law both hold the path.
#[test]
fn ilos_holds_the_path_in_a_crossing_current_where_los_drifts() {
    let (e_los, ur) = steady_cross_track(&crossing_current("none"));
    let expected = 40.0 * 1.0 / (ur * ur - 1.0).sqrt();
    // The current pushes east (to starboard of a north-going path): e > 0.
    assert!(
        e_los > 0.0 && (e_los - expected).abs() < 0.01 * expected,
        "{e_los} vs {expected}"
    );
    let (e_ilos, _) = steady_cross_track(&crossing_current("integral"));
    assert!(e_ilos.abs() < 0.05, "ILOS {e_ilos}");
    let (e_side, _) = steady_cross_track(&crossing_current("sideslip"));
    assert!(e_side.abs() < 0.05, "sideslip {e_side}");
    // Compensation is an option: the default is plain LOS.
    assert_eq!(
        colregs_env::guidance::LosParams::default().compensation,
        Compensation::None
    );
}

/// Scenario documents: the environment section round-trips, is left out when calm, refuses
/// unknown keys and names bad values.
#[test]
fn the_environment_section_is_validated_by_name() {
    let s = crossing_current("integral");
    let text = s.to_json();
    assert!(text.contains("\"environment\"") && text.contains("\"compensation\":\"integral\""));
    assert_eq!(Scenario::from_json(&text).unwrap(), s);
    let calm = colregs_env::presets::thesis("head_on").unwrap().to_json();
    assert!(!calm.contains("environment") && !calm.contains("compensation"));

    let base = r#"{"name": "e", "own_ship": {"position_m": [0, 0], "heading_deg": 0, "speed_mps": 5,
        "waypoints_m": [[0, 0], [500, 0]], "cruise_speed_mps": 5}, "environment": "#;
    let err = |env: &str| {
        Scenario::from_json(&format!("{base}{env}}}"))
            .unwrap_err()
            .to_string()
    };
    let e = err(r#"{"current": {"speed_mps": 1, "direction_deg": 0, "sped": 2}}"#);
    assert!(e.contains("sped"), "{e}");
    let e = err(r#"{"tide": {}}"#);
    assert!(e.contains("tide"), "{e}");
    let e = err(r#"{"current": {"speed_mps": 9, "direction_deg": 0}}"#);
    assert!(
        e.contains("environment.current.speed_mps") && e.contains('9'),
        "{e}"
    );
    let e = err(r#"{"wind": {"speed_mps": 10, "direction_deg": "north"}}"#);
    assert!(e.contains("direction_deg"), "{e}");
    let e = err(r#"{"wind": {"speed_mps": 10, "direction_deg": 0, "hull": {"cx": -1}}}"#);
    assert!(e.contains("environment.wind.hull.cx"), "{e}");
    let e = err(
        r#"{"current": {"speed_mps": 1, "direction_deg": 0, "variation": {"time_constant_s": 0}}}"#,
    );
    assert!(
        e.contains("environment.current.variation.time_constant_s"),
        "{e}"
    );
    let e = Scenario::from_json(&format!(
        "{}{{}}, \"los\": {{\"compensation\": \"magic\"}}}}",
        base
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("magic"), "{e}");
}

/// A scenario with a current of zero speed runs the disturbed code path and gives the calm episode;
/// constant targets keep their velocity over ground in a current, guided ones are carried.
#[test]
fn a_zero_current_scenario_gives_the_calm_episode() {
    let calm = colregs_env::presets::imazu(12, 5.0, 300.0).unwrap();
    let mut still = calm.clone();
    still.environment.current = Some(CurrentConfig {
        speed_mps: 0.0,
        direction_deg: 30.0,
        variation: None,
    });
    let a = simulate(&calm, &mut PathFollowing, &CoreFactory).unwrap();
    let b = simulate(&still, &mut PathFollowing, &CoreFactory).unwrap();
    assert!(a.own == b.own && a.targets == b.targets);

    let mut wet = calm.clone();
    wet.environment.current = Some(CurrentConfig {
        speed_mps: 1.0,
        direction_deg: 90.0,
        variation: None,
    });
    let c = simulate(&wet, &mut PathFollowing, &CoreFactory).unwrap();
    let n = a.len().min(c.len());
    for (i, t) in calm.targets.iter().enumerate() {
        if t.behaviour == colregs_env::Behaviour::Constant {
            assert!(a.targets[i][..n] == c.targets[i][..n], "target {i} moved");
        }
    }
    assert!(a.own[..n] != c.own[..n], "the own ship was not carried");
}

/// The random generator's current comes from a second stream: the encounter is the one drawn
/// without it, the current's speed lies in the range, and the same seed gives the same current.
#[test]
fn random_encounters_can_draw_a_current_without_changing_the_encounter() {
    use colregs_env::presets::{random, RandomConfig};
    let plain = RandomConfig::default();
    let wet = RandomConfig {
        current_speed_mps: [0.5, 1.5],
        ..Default::default()
    };
    let mut directions = Vec::new();
    for seed in 0..20 {
        let a = random(seed, &plain).unwrap();
        let b = random(seed, &wet).unwrap();
        assert!(a.environment.is_calm());
        assert!(a.targets == b.targets && a.own_ship == b.own_ship);
        let c = b.environment.current.expect("a current");
        assert!((0.5..1.5).contains(&c.speed_mps), "{}", c.speed_mps);
        assert!((0.0..360.0).contains(&c.direction_deg));
        directions.push(c.direction_deg);
        assert_eq!(random(seed, &wet).unwrap(), b);
    }
    // A wind and a varying current on top: the encounter and the current's mean are unchanged.
    let stormy = RandomConfig {
        wind_speed_mps: [5.0, 10.0],
        current_variation: Some(GaussMarkov::default()),
        ..wet.clone()
    };
    let mut seeds = std::collections::BTreeSet::new();
    for seed in 0..20 {
        let b = random(seed, &wet).unwrap();
        let s = random(seed, &stormy).unwrap();
        assert!(s.targets == b.targets);
        let (cb, cs) = (
            b.environment.current.unwrap(),
            s.environment.current.unwrap(),
        );
        assert!(cb.speed_mps == cs.speed_mps && cb.direction_deg == cs.direction_deg);
        let g = cs.variation.expect("a variation");
        assert!(g.time_constant_s == GaussMarkov::default().time_constant_s);
        seeds.insert(g.seed);
        let w = s.environment.wind.expect("a wind");
        assert!((5.0..10.0).contains(&w.speed_mps) && (0.0..360.0).contains(&w.direction_deg));
    }
    assert_eq!(seeds.len(), 20, "each encounter's process has its own seed");
    // The compensations can be asked of every random encounter.
    let coping = RandomConfig {
        los: colregs_env::guidance::LosParams {
            compensation: Compensation::Integral,
            ..Default::default()
        },
        controller: colregs_env::ControllerParams {
            surge_feedforward: colregs_env::control::Feedforward::Water,
            ..Default::default()
        },
        ..wet.clone()
    };
    let c = random(3, &coping).unwrap();
    assert!(c.targets == random(3, &wet).unwrap().targets);
    assert_eq!(c.los.compensation, Compensation::Integral);
    assert_eq!(
        c.controller.surge_feedforward,
        colregs_env::control::Feedforward::Water
    );
    let e = random(
        0,
        &RandomConfig {
            los: colregs_env::guidance::LosParams {
                integral_gain_mps: -1.0,
                ..Default::default()
            },
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("los.integral_gain_mps"), "{e}");
    // Not one direction for all: 20 draws spread over the compass.
    let spread = directions.iter().cloned().fold(f64::MIN, f64::max)
        - directions.iter().cloned().fold(f64::MAX, f64::min);
    assert!(spread > 180.0, "{directions:?}");
    let e = random(
        0,
        &RandomConfig {
            current_speed_mps: [1.0, 0.5],
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("current_speed_mps[1]"), "{e}");
}

/// The optional observation features: the current and the wind in the own body frame, appended
/// after everything else; the default layout has none of them.
#[test]
fn disturbance_features_give_the_current_and_wind_in_the_body_frame() {
    use colregs_env::gym::{obs, EnvConfig, FixedSource, GymEnv, ObsConfig, SourceConfig};
    let mut s = crossing_current("none");
    s.own_ship.heading_deg = 90.0;
    s.environment.wind = Some(WindConfig {
        speed_mps: 10.0,
        direction_deg: 0.0,
        hull: WindHull::default(),
    });
    let config = |disturbances: bool| EnvConfig {
        source: SourceConfig::Fixed(FixedSource {
            scenario: s.clone(),
        }),
        observation: ObsConfig {
            disturbances,
            ..Default::default()
        },
        ..Default::default()
    };
    let plain = GymEnv::new(config(false)).unwrap();
    assert_eq!(plain.obs_dim(), ObsConfig::default().dim());
    assert!(!obs::names(&ObsConfig::default())
        .iter()
        .any(|n| n.starts_with("current")));
    let mut env = GymEnv::new(config(true)).unwrap();
    let n = env.obs_dim();
    assert_eq!(n, plain.obs_dim() + 4);
    let names = obs::names(&ObsConfig {
        disturbances: true,
        ..Default::default()
    });
    assert_eq!(
        &names[n - 4..],
        &["current_x", "current_y", "wind_x", "wind_y"]
    );
    let mut o = vec![0.0f32; n];
    env.reset(Some(0), None, &mut o).unwrap();
    // Heading east: the current (1 m/s to the east) is straight ahead, 1/2 of its 2 m/s scale;
    // the north wind (air moving south, 10 m/s) comes from port and moves to starboard: +1/2.
    let d = &o[n - 4..];
    assert!((d[0] - 0.5).abs() < 1e-6 && d[1].abs() < 1e-6, "{d:?}");
    assert!(d[2].abs() < 1e-6 && (d[3] - 0.5).abs() < 1e-6, "{d:?}");
}

/// Same seed, same result with a Gauss-Markov current and wind: two runs agree bit for bit, another
/// process seed gives another run, and a Gym env restored from its snapshot mid-episode continues
/// identically (with the disturbance features observed).
#[test]
fn a_varying_current_is_deterministic_and_survives_a_snapshot() {
    use colregs_env::gym::{EnvConfig, FixedSource, GymEnv, ObsConfig, SourceConfig};
    let mut s = crossing_current("integral");
    s.environment.current.as_mut().unwrap().variation = Some(GaussMarkov {
        time_constant_s: 30.0,
        speed_std_mps: 0.3,
        direction_std_deg: 20.0,
        seed: 11,
    });
    s.environment.wind = Some(WindConfig {
        speed_mps: 12.0,
        direction_deg: 200.0,
        hull: WindHull::default(),
    });
    let a = simulate(&s, &mut PathFollowing, &CoreFactory).unwrap();
    let b = simulate(&s, &mut PathFollowing, &CoreFactory).unwrap();
    assert!(a.own == b.own && a.cross_track == b.cross_track);
    let mut other = s.clone();
    other
        .environment
        .current
        .as_mut()
        .unwrap()
        .variation
        .as_mut()
        .unwrap()
        .seed = 12;
    let c = simulate(&other, &mut PathFollowing, &CoreFactory).unwrap();
    assert!(a.own != c.own);

    let config = EnvConfig {
        source: SourceConfig::Fixed(FixedSource { scenario: s }),
        observation: ObsConfig {
            disturbances: true,
            ..Default::default()
        },
        ..Default::default()
    };
    let mut env = GymEnv::new(config).unwrap();
    let mut o = vec![0.0f32; env.obs_dim()];
    env.reset(Some(3), None, &mut o).unwrap();
    let action = |k: usize| [((k as f64) * 0.37).sin(), ((k as f64) * 0.11).cos() * 0.5];
    for k in 0..40 {
        env.step(&action(k), &mut o).unwrap();
    }
    let mut copy =
        GymEnv::restore_json(&env.snapshot_json(), std::sync::Arc::new(CoreFactory)).unwrap();
    let mut o2 = vec![0.0f32; copy.obs_dim()];
    let first = o.clone();
    for k in 40..80 {
        env.step(&action(k), &mut o).unwrap();
        copy.step(&action(k), &mut o2).unwrap();
        assert_eq!(
            o.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            o2.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
    }
    // The current features moved with the process (the current varies, the heading too).
    let n = o.len();
    assert!(o[n - 4..n - 2] != first[n - 4..n - 2]);
}

/// The thesis's surge controller linearises the surge damping at the speed over ground, but the hull
/// is damped at its speed through the water: in a head current `V_c` it settles where the P term
/// makes up the difference, `K_p,u m (u_d − u) = D(u + V_c) − D(u)` with `D(x) = 50 x + 135 x|x|`,
/// i.e. 4.4895 m/s over ground for `u_d = 8` in a 1 m/s head current; in a following current it
/// saturates at the top speed through the water (9.667 m/s).
#[test]
fn the_surge_controller_loses_ground_speed_in_a_head_current() {
    let run = |to_deg: f64| {
        let mut s = crossing_current("none");
        s.own_ship.cruise_speed_mps = 8.0;
        s.own_ship.speed_mps = 8.0;
        s.environment.current.as_mut().unwrap().direction_deg = to_deg;
        let ep = simulate(&s, &mut PathFollowing, &CoreFactory).unwrap();
        ep.own[ep.len() - 600..].iter().map(|o| o[3]).sum::<f64>() / 600.0
    };
    let d = |x: f64| 50.0 * x + 135.0 * x * x.abs();
    let g = |u: f64| 0.1 * 3980.0 * (8.0 - u) - (d(u + 1.0) - d(u));
    let (mut lo, mut hi) = (0.0, 8.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    assert!((lo - 2999.0 / 668.0).abs() < 1e-9);
    let head = run(180.0);
    assert!((head - lo).abs() < 1e-3, "{head} vs {lo}");
    let top = VesselParams::default().max_surge_speed();
    let following = run(0.0);
    assert!(
        (following - (top + 1.0)).abs() < 1e-3,
        "{following} vs {}",
        top + 1.0
    );

    // With the feedforward at the speed through the water the surge error obeys u̇ = K_p,u (u_d − u)
    // exactly: the ship holds 8 m/s over ground against the head current (8 + 1 = 9 m/s through the
    // water, within the top speed), and the option changes nothing in calm water.
    let mut s = crossing_current("none");
    s.own_ship.cruise_speed_mps = 8.0;
    s.own_ship.speed_mps = 8.0;
    s.environment.current.as_mut().unwrap().direction_deg = 180.0;
    s.controller.surge_feedforward = colregs_env::control::Feedforward::Water;
    let ep = simulate(&s, &mut PathFollowing, &CoreFactory).unwrap();
    assert!(
        ep.own.iter().all(|o| (o[3] - 8.0).abs() < 1e-9),
        "{:?}",
        ep.own.last()
    );
    let calm = colregs_env::presets::imazu(5, 8.0, 150.0).unwrap();
    let mut water = calm.clone();
    water.controller.surge_feedforward = colregs_env::control::Feedforward::Water;
    let a = simulate(&calm, &mut PathFollowing, &CoreFactory).unwrap();
    let b = simulate(&water, &mut PathFollowing, &CoreFactory).unwrap();
    assert!(a.own == b.own && a.tau == b.tau);
}

/// A fleet scenario carries the single-agent scenario's environment: a fleet ship steered along its
/// LOS heading moves exactly as the world's own ship does in the same current (ILOS included), and
/// its view of the sea has the current.
#[test]
fn a_fleet_sails_in_the_scenario_current() {
    use colregs_env::multi::{Fleet, FleetScenario};
    let s = crossing_current("integral");
    let fs = FleetScenario::from_scenario(&s, 300.0).unwrap();
    assert_eq!(fs.environment, s.environment);
    let mut fleet = Fleet::from_scenario(&fs, &CoreFactory).unwrap();
    let mut world = colregs_env::World::from_scenario(&s, &CoreFactory).unwrap();
    assert!((fleet.view(0).sea.current() - Vec2::new(0.0, 1.0)).norm() < 1e-12);
    for _ in 0..2000 {
        let sp = colregs_env::SetPoint::new(5.0, fleet.guides[0].los_out.psi_d);
        fleet.step(&[sp]);
        world.step(colregs_env::SetPoint::new(
            5.0,
            world.own_guide.los_out.psi_d,
        ));
        assert_eq!(fleet.ships[0].state, world.own.state);
    }
    // It was carried and held the path (ILOS): the same numbers as the world's.
    assert!(world.own_guide.los_out.cross_track.abs() < 0.5);
    let e = FleetScenario {
        environment: colregs_env::disturbance::Environment {
            wind: Some(WindConfig {
                speed_mps: 99.0,
                direction_deg: 0.0,
                hull: WindHull::default(),
            }),
            current: None,
        },
        ..fs
    }
    .validate()
    .unwrap_err()
    .to_string();
    assert!(e.contains("environment.wind.speed_mps"), "{e}");
}
