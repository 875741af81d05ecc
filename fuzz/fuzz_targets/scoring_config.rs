//! The COLREGs scoring config (`ScoringConfig::from_json`); an accepted config round-trips.
#![no_main]

use colregs_env::scoring::ScoringConfig;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    colregs_fuzz::accepted(data, ScoringConfig::from_json);
});
