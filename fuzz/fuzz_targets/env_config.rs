//! The single-agent env config (`EnvConfig::from_json`); an accepted config round-trips and builds
//! a `GymEnv` (or is refused with an error, never a panic).
#![no_main]

use colregs_env::gym::{EnvConfig, GymEnv};
use colregs_fuzz::{round_trip, text};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(s) = text(data) else { return };
    let Ok(cfg) = EnvConfig::from_json(s) else {
        return;
    };
    round_trip(&cfg, EnvConfig::from_json);
    let _ = GymEnv::new(cfg);
});
