//! The multi-agent env config (`MultiConfig::from_json`); an accepted config round-trips.
#![no_main]

use colregs_env::multi::MultiConfig;
use colregs_fuzz::{round_trip, text};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(s) = text(data) else { return };
    let Ok(cfg) = MultiConfig::from_json(s) else {
        return;
    };
    round_trip(&cfg, MultiConfig::from_json);
});
