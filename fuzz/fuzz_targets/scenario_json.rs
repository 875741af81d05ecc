//! Scenario JSON (`Scenario::from_json`: serde, `deny_unknown_fields`, then validation). An
//! accepted scenario round-trips, and runs (its duration capped to 30 s and 3000 steps) with path
//! following to finite states.
#![no_main]

use colregs_env::{simulate, CoreFactory, PathFollowing, Scenario};
use colregs_fuzz::accepted;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(mut sc) = accepted(data, Scenario::from_json) else {
        return;
    };
    sc.duration_s = sc.duration_s.min(30.0);
    if sc.duration_s / sc.dt_s > 3000.0 {
        return;
    }
    if let Ok(ep) = simulate(&sc, &mut PathFollowing, &CoreFactory) {
        for x in ep.own.iter().chain(ep.targets.iter().flatten()) {
            assert!(
                x.iter().all(|v| v.is_finite()),
                "a non-finite state {x:?} of {}",
                sc.name
            );
        }
    }
});
