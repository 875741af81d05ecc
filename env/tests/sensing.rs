//! The sensing core (issue 24, phase 1): the AIS reporting table and the radar's detection
//! statistics. Every expected number comes from the standards cited in `env/src/sensing/` or from an
//! analytic answer computed here.

use colregs_env::obstacle::Polygon;
use colregs_env::sensing::ais::{reporting_interval, AisClass, AisTransmitter};
use colregs_env::sensing::config::KNOT;
use colregs_env::sensing::radar::Radar;
use colregs_env::sensing::{AisConfig, RadarConfig};
use colregs_env::{Vec2, VesselState};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

// ── statistics for the bounds ────────────────────────────────────────────────────────────────────

/// `ln Γ(x)` for `x > 0` (Lanczos, g = 7, n = 9; Numerical Recipes 3rd ed. §6.1).
fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    let x = x - 1.0;
    let t = x + 7.5;
    let s: f64 = C[0] + (1..9).map(|i| C[i] / (x + i as f64)).sum::<f64>();
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + s.ln()
}

/// The regularised lower incomplete gamma function `P(a, x)`: its series below `a + 1`, its continued
/// fraction (modified Lentz) above (Numerical Recipes 3rd ed. §6.2).
fn gamma_p(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let front = (-x + a * x.ln() - ln_gamma(a)).exp();
    if x < a + 1.0 {
        let (mut term, mut sum, mut n) = (1.0 / a, 1.0 / a, a);
        while term.abs() > sum.abs() * 1e-16 {
            n += 1.0;
            term *= x / n;
            sum += term;
        }
        sum * front
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            d = if d.abs() < tiny { tiny } else { d };
            c = b + an / c;
            c = if c.abs() < tiny { tiny } else { c };
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-16 {
                break;
            }
        }
        1.0 - front * h
    }
}

/// The `p` quantile of the chi-square distribution with `k` degrees of freedom (`P(k/2, x/2) = p`,
/// by bisection).
fn chi2_quantile(p: f64, k: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, k + 50.0 * k.sqrt() + 100.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if gamma_p(0.5 * k, 0.5 * mid) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The standard normal quantile 0.9995 (two-sided 99.9 %) for the binomial and Poisson bounds.
const Z999: f64 = 3.290_526_731_491_926;

#[test]
fn the_chi_square_quantiles_are_right() {
    // Two degrees of freedom have the closed form −2 ln(1 − p).
    for p in [0.025, 0.5, 0.95, 0.99] {
        let q = chi2_quantile(p, 2.0);
        assert!((q - (-2.0 * (1.0f64 - p).ln())).abs() < 1e-9, "{p} {q}");
    }
    // One degree: the square of the normal quantile, 0.95 -> 1.959964².
    let q = chi2_quantile(0.95, 1.0);
    assert!((q - 1.959_963_984_540_054f64.powi(2)).abs() < 1e-8, "{q}");
    // Many degrees: Wilson-Hilferty is accurate to a few parts in 10⁴ at k = 400.
    let k = 400.0f64;
    let wh = k * (1.0 - 2.0 / (9.0 * k) + 1.959_964 * (2.0 / (9.0 * k)).sqrt()).powi(3);
    assert!((chi2_quantile(0.975, k) / wh - 1.0).abs() < 1e-3);
}

// ── AIS ──────────────────────────────────────────────────────────────────────────────────────────

#[test]
fn the_ais_reporting_intervals_are_the_itu_tables() {
    // ITU-R M.1371-5 Annex 1 Table 1 (Class A) and Table 2 (Class B "CS").
    use AisClass::{A, B};
    let cases: [(AisClass, f64, bool, bool, f64); 14] = [
        (A, 2.0, false, true, 180.0), // at anchor or moored, not faster than 3 kn: 3 min
        (A, 3.0, false, true, 180.0),
        (A, 4.0, false, true, 10.0), // at anchor or moored, faster than 3 kn: 10 s
        (A, 0.0, false, false, 10.0), // 0-14 kn: 10 s
        (A, 10.0, false, false, 10.0),
        (A, 10.0, true, false, 10.0 / 3.0), // 0-14 kn and changing course: 3 1/3 s
        (A, 14.0, false, false, 10.0),
        (A, 18.0, false, false, 6.0), // 14-23 kn: 6 s
        (A, 18.0, true, false, 2.0),  // 14-23 kn and changing course: 2 s
        (A, 30.0, false, false, 2.0), // > 23 kn: 2 s
        (A, 30.0, true, false, 2.0),
        (B, 1.0, false, false, 180.0), // Class B CS, not faster than 2 kn: 3 min
        (B, 5.0, false, false, 30.0),  // Class B CS, faster than 2 kn: 30 s
        (B, 5.0, true, false, 30.0),
    ];
    for (class, kn, turning, moored, want) in cases {
        assert_eq!(
            reporting_interval(class, kn, turning, moored),
            Some(want),
            "{class:?} {kn} kn turning {turning} moored {moored}"
        );
    }
    assert_eq!(reporting_interval(AisClass::None, 10.0, false, false), None);
}

/// The reports of one transmitter over `seconds` at 10 Hz for a target in `state`.
fn reports(
    class: AisClass,
    state: VesselState,
    config: &AisConfig,
    seconds: f64,
    seed: u64,
) -> Vec<colregs_env::sensing::AisReport> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut tx = AisTransmitter::new(1, class, &mut rng);
    let mut out = Vec::new();
    let n = (seconds * 10.0).round() as usize;
    for k in 0..=n {
        let t = k as f64 * 0.1;
        let s = VesselState {
            x: state.u * t,
            ..state
        };
        tx.poll(t, &s, config, &mut rng, &mut out);
    }
    out
}

#[test]
fn a_turning_ship_reports_at_the_changing_course_rate_and_class_b_every_thirty_seconds() {
    let c = AisConfig::default();
    // Changing course: 1°/s is more than 5° in 30 s. 10 kn: one report every 3 1/3 s, which at
    // 0.1 s steps falls on every 33rd or 34th step: 180 in 600 s.
    let turning = VesselState {
        u: 10.0 * KNOT,
        r: 1f64.to_radians(),
        ..Default::default()
    };
    let n = reports(AisClass::A, turning, &c, 600.0, 1).len();
    assert!((180..=181).contains(&n), "{n}");
    // 4° in 30 s is not changing course: 10 s.
    let slow_turn = VesselState {
        r: (4.0f64 / 30.0).to_radians(),
        ..turning
    };
    let n = reports(AisClass::A, slow_turn, &c, 600.0, 1).len();
    assert!((60..=61).contains(&n), "{n}");
    let b = VesselState {
        u: 5.0 * KNOT,
        ..Default::default()
    };
    let n = reports(AisClass::B, b, &c, 600.0, 1).len();
    assert!((20..=21).contains(&n), "{n}");
}

#[test]
fn ais_dropout_loses_its_share_and_latency_delays_the_state() {
    let s = VesselState {
        u: 10.0 * KNOT,
        ..Default::default()
    };
    // 10 000 reports sent, each lost with p = 0.3: the received count is binomial.
    let lossy = AisConfig {
        dropout_probability: 0.3,
        ..AisConfig::default()
    };
    let n = 10_000.0;
    let got = reports(AisClass::A, s, &lossy, n * 10.0, 2).len() as f64;
    let (mean, sd) = (0.7 * n, (n * 0.7 * 0.3f64).sqrt());
    assert!(
        (got - mean).abs() < Z999 * sd + 1.0,
        "{got} vs {mean} ± {sd}"
    );
    // Without noise, a report received at t carries the position at t − latency.
    let exact = AisConfig {
        position_std_m: 0.0,
        sog_std_kn: 0.0,
        cog_std_deg: 0.0,
        latency_s: 2.0,
        ..AisConfig::default()
    };
    let r = reports(AisClass::A, s, &exact, 60.0, 3);
    assert!(!r.is_empty());
    for rep in &r {
        assert!((rep.received_t - rep.measured_t - 2.0).abs() < 0.1 + 1e-9);
        assert!((rep.position.x - s.u * rep.measured_t).abs() < 1e-9);
        // SOG 10 kn to the 0.1 kn; COG north.
        assert!((rep.sog - 10.0 * KNOT).abs() < 1e-12 && rep.cog == 0.0);
    }
}

#[test]
fn ais_position_errors_have_the_configured_spread() {
    // 20 000 Class A reports of a ship at rest: the sample variance of the north error of
    // σ = 5 m lies within the chi-square(n − 1) 99.9 % interval, computed here.
    let c = AisConfig::default();
    let r = reports(AisClass::A, VesselState::default(), &c, 200_000.0, 4);
    let n = r.len() as f64;
    let mean = r.iter().map(|x| x.position.x).sum::<f64>() / n;
    let var = r.iter().map(|x| (x.position.x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let lo = 25.0 * chi2_quantile(0.0005, n - 1.0) / (n - 1.0);
    let hi = 25.0 * chi2_quantile(0.9995, n - 1.0) / (n - 1.0);
    assert!(
        (lo..=hi).contains(&var),
        "{var} not in [{lo}, {hi}] over {n}"
    );
}

// ── radar ────────────────────────────────────────────────────────────────────────────────────────

#[test]
fn the_radar_detects_with_its_probability_and_false_alarms_are_poisson() {
    let c = RadarConfig::default();
    let radar = Radar::new(c);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut out = Vec::new();
    let scans = 20_000usize;
    let (mut hits, mut false_alarms, mut inner) = (0usize, 0usize, 0usize);
    for _ in 0..scans {
        radar.scan(
            Vec2::zeros(),
            [(1, Vec2::new(1000.0, 500.0))],
            &[],
            &mut rng,
            &mut out,
        );
        hits += out.iter().filter(|d| d.source == Some(1)).count();
        for d in out.iter().filter(|d| d.source.is_none()) {
            false_alarms += 1;
            assert!(d.range <= c.max_range_m);
            inner += usize::from(d.range <= 0.5 * c.max_range_m);
        }
    }
    let n = scans as f64;
    // Pd = 0.8 (MSC.192(79)): binomial(n, 0.8).
    let (mean, sd) = (0.8 * n, (n * 0.8 * 0.2f64).sqrt());
    assert!(
        (hits as f64 - mean).abs() < Z999 * sd,
        "{hits} vs {mean} ± {sd}"
    );
    // One false alarm per scan: the total is Poisson(n), mean and variance n.
    assert!(
        (false_alarms as f64 - n).abs() < Z999 * n.sqrt(),
        "{false_alarms}"
    );
    // Uniform over the disc: a quarter of them inside half the radius, binomially.
    let f = false_alarms as f64;
    let sd = (f * 0.25 * 0.75).sqrt();
    assert!(
        (inner as f64 - 0.25 * f).abs() < Z999 * sd,
        "{inner} of {f}"
    );
}

#[test]
fn the_range_and_bearing_errors_have_the_standard_deviations_of_msc_192() {
    // A target at 5 km: σ_r = max(30 m, 1 % of 5 km) = 50 m, σ_θ = 1°.
    let c = RadarConfig {
        detection_probability: 1.0,
        false_alarms_per_scan: 0.0,
        ..RadarConfig::default()
    };
    let radar = Radar::new(c);
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut out = Vec::new();
    let (mut dr, mut db) = (Vec::new(), Vec::new());
    for _ in 0..20_000 {
        radar.scan(
            Vec2::zeros(),
            [(1, Vec2::new(0.0, 5000.0))],
            &[],
            &mut rng,
            &mut out,
        );
        dr.push(out[0].range - 5000.0);
        db.push(out[0].bearing - std::f64::consts::FRAC_PI_2);
    }
    let n = dr.len() as f64;
    let var = |x: &[f64]| x.iter().map(|e| e * e).sum::<f64>() / n;
    // n · s² / σ² ~ χ²(n) around a known mean.
    let (lo, hi) = (chi2_quantile(0.0005, n) / n, chi2_quantile(0.9995, n) / n);
    let r = var(&dr) / 2500.0;
    let b = var(&db) / 1f64.to_radians().powi(2);
    assert!((lo..=hi).contains(&r), "range {r} not in [{lo}, {hi}]");
    assert!((lo..=hi).contains(&b), "bearing {b} not in [{lo}, {hi}]");
}

#[test]
fn land_hides_a_target_behind_it_and_not_one_beside_it() {
    // An island from 400 to 600 m north, 100 m either side of the own ship's meridian.
    let island = Polygon::new(
        "island",
        &[
            [400.0, -100.0],
            [400.0, 100.0],
            [600.0, 100.0],
            [600.0, -100.0],
        ],
    )
    .unwrap();
    let c = RadarConfig {
        false_alarms_per_scan: 0.0,
        ..RadarConfig::default()
    };
    let radar = Radar::new(c);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut out = Vec::new();
    let (behind, beside) = (Vec2::new(1000.0, 0.0), Vec2::new(1000.0, 400.0));
    let (mut hidden, mut seen, scans) = (0, 0, 2000);
    for _ in 0..scans {
        let targets = [(1, behind), (2, beside)];
        radar.scan(
            Vec2::zeros(),
            targets,
            std::slice::from_ref(&island),
            &mut rng,
            &mut out,
        );
        hidden += out.iter().filter(|d| d.source == Some(1)).count();
        seen += out.iter().filter(|d| d.source == Some(2)).count();
    }
    assert_eq!(hidden, 0);
    let n = scans as f64;
    let sd = (n * 0.8 * 0.2f64).sqrt();
    assert!((seen as f64 - 0.8 * n).abs() < Z999 * sd, "{seen}");
}
