//! Every input the fuzz targets (fuzz/) found a failure with, kept as a test: it must now give an
//! error that names the problem, not a panic, a NaN or a hang.

use colregs_env::{simulate, CoreFactory, EnvError, PathFollowing, Scenario};

/// scenario_json, 2026-12-24: coastal:harbour with `dt_s` 5.1 (allowed: up to 10 s). RK4 with the
/// Viknes 830's yaw dynamics diverges at that step, and the episode used to be recorded with
/// -inf and NaN states (and scored); now the run stops with an error naming the ship, the time,
/// the state and `dt_s`.
#[test]
fn a_diverging_integration_is_an_error_that_names_it() {
    let text = include_str!("../../fuzz/regressions/scenario_json/rk4-dt-5.1-diverges.json");
    let sc = Scenario::from_json(text).expect("the scenario is valid");
    match simulate(&sc, &mut PathFollowing, &CoreFactory) {
        Err(EnvError::InvalidValue {
            field,
            value,
            allowed,
        }) => {
            assert_eq!(field, "state of the own ship");
            assert!(value.contains("NaN") || value.contains("inf"), "{value}");
            assert!(
                allowed.contains("dt_s") && allowed.contains("5.1"),
                "{allowed}"
            );
        }
        other => panic!("expected an error naming the diverged state, got {other:?}"),
    }
    // The same scenario at the thesis's dt (0.1 s) runs to its end with finite states.
    let mut stable = sc.clone();
    stable.dt_s = 0.1;
    let ep = simulate(&stable, &mut PathFollowing, &CoreFactory).expect("runs");
    assert!(ep.own.iter().flatten().all(|v| v.is_finite()));
}
