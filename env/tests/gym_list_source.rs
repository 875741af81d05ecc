//! The env's `list` source: each reset draws one of the listed scenarios (uniformly, or the reset's
//! case), or with `random_share` an encounter of the random generator; bad fields are named.

use colregs_env::gym::{EnvConfig, GymEnv, ListSource, SourceConfig};
use colregs_env::presets::{self, RandomConfig};
use colregs_env::Scenario;

fn listed(n: usize) -> Vec<Scenario> {
    (0..n)
        .map(|i| {
            let mut s = presets::random(1000 + i as u64, &RandomConfig::default()).unwrap();
            s.name = format!("listed-{i}");
            s
        })
        .collect()
}

fn env(scenarios: Vec<Scenario>, random_share: f64) -> GymEnv {
    GymEnv::new(EnvConfig {
        source: SourceConfig::List(ListSource {
            scenarios,
            random_share,
            random: RandomConfig::default(),
        }),
        ..Default::default()
    })
    .unwrap()
}

fn names_of_resets(env: &mut GymEnv, n: usize, seed: u64) -> Vec<String> {
    let mut o = vec![0.0f32; env.obs_dim()];
    (0..n)
        .map(|k| {
            env.reset(if k == 0 { Some(seed) } else { None }, None, &mut o)
                .unwrap();
            env.scenario().name.clone()
        })
        .collect()
}

#[test]
fn every_reset_draws_a_listed_scenario_and_all_of_them_come_up() {
    let mut e = env(listed(3), 0.0);
    let names = names_of_resets(&mut e, 60, 7);
    for i in 0..3 {
        let k = names
            .iter()
            .filter(|n| **n == format!("listed-{i}"))
            .count();
        // Uniform over 3: 20 expected of 60, standard deviation sqrt(60 · 1/3 · 2/3) = 3.65;
        // 5 standard deviations either side.
        assert!((2..=38).contains(&k), "listed-{i} came up {k} times of 60");
    }
    assert_eq!(names.len(), 60);
    assert!(names.iter().all(|n| n.starts_with("listed-")));
}

#[test]
fn the_resets_case_picks_that_scenario_and_an_out_of_range_one_is_refused() {
    let scenarios = listed(3);
    let want = scenarios[1].clone();
    let mut e = env(scenarios, 0.0);
    let mut o = vec![0.0f32; e.obs_dim()];
    e.reset(Some(0), Some(2), &mut o).unwrap();
    assert_eq!(e.scenario(), &want);
    let err = e.reset(Some(0), Some(4), &mut o).unwrap_err().to_string();
    assert!(err.contains("case") && err.contains("1..=3"), "{err}");
}

#[test]
fn the_random_share_is_the_probability_of_a_random_encounter() {
    let mut e = env(listed(2), 0.25);
    let names = names_of_resets(&mut e, 800, 3);
    let random = names.iter().filter(|n| !n.starts_with("listed-")).count();
    // Binomial(800, 0.25): mean 200, standard deviation sqrt(800 · 0.25 · 0.75) = 12.2; 5 of them.
    assert!(
        (139..=261).contains(&random),
        "{random} random encounters of 800"
    );
}

#[test]
fn the_same_seed_draws_the_same_sequence() {
    let a = names_of_resets(&mut env(listed(4), 0.5), 40, 11);
    let b = names_of_resets(&mut env(listed(4), 0.5), 40, 11);
    let c = names_of_resets(&mut env(listed(4), 0.5), 40, 12);
    assert_eq!(a, b);
    assert_ne!(a, c);
}

#[test]
fn bad_fields_are_refused_by_name() {
    let cases = [
        (
            r#"{"source": {"type": "list", "scenarios": []}}"#,
            "source.scenarios",
        ),
        (
            r#"{"source": {"type": "list", "scenarios": [], "random_share": 0.5}}"#,
            "source.scenarios",
        ),
        (
            r#"{"source": {"type": "list", "scenarios": [SC], "random_share": 1.5}}"#,
            "source.random_share",
        ),
        (
            r#"{"source": {"type": "list", "scenarios": [SC], "random": {"min_targets": 9}}}"#,
            "source.random",
        ),
        (
            r#"{"source": {"type": "list", "scenarios": [SCBAD]}}"#,
            "source.scenarios[0].dt_s",
        ),
    ];
    let sc = listed(1)[0].to_json();
    let mut bad: serde_json::Value = serde_json::from_str(&sc).unwrap();
    bad["dt_s"] = serde_json::json!(-1.0);
    for (text, field) in cases {
        let text = text.replace("SCBAD", &bad.to_string()).replace("SC", &sc);
        let err = EnvConfig::from_json(&text)
            .and_then(|c| c.validate().map(|_| c))
            .unwrap_err()
            .to_string();
        assert!(err.contains(field), "{field}: {err}");
    }
}
