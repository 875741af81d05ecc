//! The single-agent env config (`EnvConfig::from_json`); an accepted config round-trips and builds
//! a `GymEnv` (or is refused with an error, never a panic).
#![no_main]

use colregs_env::gym::{EnvConfig, GymEnv};
use colregs_fuzz::accepted;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Some(cfg) = accepted(data, EnvConfig::from_json) {
        let _ = GymEnv::new(cfg);
    }
});
