//! The multi-agent env config (`MultiConfig::from_json`); an accepted config round-trips.
#![no_main]

use colregs_env::multi::MultiConfig;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    colregs_fuzz::accepted(data, MultiConfig::from_json);
});
