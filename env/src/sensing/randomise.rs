//! Sensor domain randomisation: the random encounter generator can draw an episode's sensor
//! settings from ranges ([`SensorRanges`], `source.sensor_ranges`), so an agent trains on AIS and
//! radar of varying quality.
//!
//! The draws come from a stream of the scenario's seed that nothing else draws from
//! ([`RANDOMISE_STREAM`]), so the encounter itself (the targets, the land, the current and wind)
//! is the same with or without them; each target's AIS class is drawn there too. Every drawn
//! setting starts from the `"ais+radar"` defaults ([`super::AisConfig`], [`super::RadarConfig`],
//! each with its source) and the ranges' defaults are chosen around them.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::ais::AisClass;
use super::config::{AisConfig, RadarConfig, SensorsConfig, TrackerConfig};
use crate::error::{EnvError, Result};

/// The stream of the scenario seed's generator the randomisation draws from ("SENR" in ASCII,
/// shifted clear of the generator's small streams 0-2).
pub const RANDOMISE_STREAM: u64 = 0x5345_4E52_0000_0000;

/// Ranges of the sensor settings drawn per episode (each `[lo, hi]`, uniform; `lo = hi` fixes it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SensorRanges {
    /// AIS `dropout_probability`, within 0..=1. Default [0, 0.3] (the degraded case at
    /// the top: a third of the reports lost).
    pub ais_dropout_probability: [f64; 2],
    /// AIS `latency_s` `[s]`, within 0..=60. Default [0, 2].
    pub ais_latency_s: [f64; 2],
    /// A factor on every radar error standard deviation (`range_std_m`, `range_std_fraction`,
    /// `bearing_std_deg`: MSC.192(79)'s accuracies), within 0.1..=10. Default [1, 2] (up to
    /// doubled noise).
    pub radar_noise_scale: [f64; 2],
    /// Radar `detection_probability`, within 0..=1. Default [0.6, 0.9] (around MSC.192(79)'s
    /// 0.8).
    pub detection_probability: [f64; 2],
    /// Radar `false_alarms_per_scan`, within 0..=100. Default [0, 2] (around the assumed 1).
    pub false_alarms_per_scan: [f64; 2],
    /// Probability that a target carries Class B "CS" AIS (30 s reports) instead of Class A,
    /// 0..=1. Default 0.
    pub class_b_share: f64,
    /// Probability that a target carries no AIS (radar only), 0..=1, at most `1 − class_b_share`.
    /// Default 0.
    pub no_ais_share: f64,
}

impl Default for SensorRanges {
    fn default() -> Self {
        SensorRanges {
            ais_dropout_probability: [0.0, 0.3],
            ais_latency_s: [0.0, 2.0],
            radar_noise_scale: [1.0, 2.0],
            detection_probability: [0.6, 0.9],
            false_alarms_per_scan: [0.0, 2.0],
            class_b_share: 0.0,
            no_ais_share: 0.0,
        }
    }
}

fn check_range(field: &str, r: [f64; 2], lo: f64, hi: f64) -> Result<()> {
    let ok = r.iter().all(|x| x.is_finite() && (lo..=hi).contains(x)) && r[0] <= r[1];
    if ok {
        Ok(())
    } else {
        Err(EnvError::invalid(
            field,
            format!("[{}, {}]", r[0], r[1]),
            format!("[lo, hi] with {lo} <= lo <= hi <= {hi}"),
        ))
    }
}

/// A draw from `[lo, hi]` (`lo` when they are equal; always one draw, so a fixed range does not
/// shift the later ones).
fn draw(rng: &mut ChaCha8Rng, r: [f64; 2]) -> f64 {
    let u: f64 = rng.gen();
    r[0] + u * (r[1] - r[0])
}

impl SensorRanges {
    /// Checks every field; the error names the first offending one, under `prefix`.
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let f = |n: &str| format!("{prefix}.{n}");
        check_range(
            &f("ais_dropout_probability"),
            self.ais_dropout_probability,
            0.0,
            1.0,
        )?;
        check_range(&f("ais_latency_s"), self.ais_latency_s, 0.0, 60.0)?;
        check_range(&f("radar_noise_scale"), self.radar_noise_scale, 0.1, 10.0)?;
        check_range(
            &f("detection_probability"),
            self.detection_probability,
            0.0,
            1.0,
        )?;
        check_range(
            &f("false_alarms_per_scan"),
            self.false_alarms_per_scan,
            0.0,
            100.0,
        )?;
        crate::error::check::in_range(&f("class_b_share"), self.class_b_share, 0.0, 1.0)?;
        crate::error::check::in_range(
            &f("no_ais_share"),
            self.no_ais_share,
            0.0,
            1.0 - self.class_b_share,
        )
    }

    /// The sensors of the scenario of `seed` with `n_targets` targets: the settings, each target's
    /// AIS class, and the `sensors_seed` (all from [`RANDOMISE_STREAM`] of `seed`).
    pub fn draw(&self, seed: u64, n_targets: usize) -> (SensorsConfig, Vec<AisClass>, u64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(RANDOMISE_STREAM);
        let sensors_seed: u64 = rng.gen();
        let ais = AisConfig {
            dropout_probability: draw(&mut rng, self.ais_dropout_probability),
            latency_s: draw(&mut rng, self.ais_latency_s),
            ..AisConfig::default()
        };
        let k = draw(&mut rng, self.radar_noise_scale);
        let r0 = RadarConfig::default();
        let radar = RadarConfig {
            range_std_m: k * r0.range_std_m,
            range_std_fraction: k * r0.range_std_fraction,
            bearing_std_deg: k * r0.bearing_std_deg,
            detection_probability: draw(&mut rng, self.detection_probability),
            false_alarms_per_scan: draw(&mut rng, self.false_alarms_per_scan),
            ..r0
        };
        let classes = (0..n_targets)
            .map(|_| {
                let u: f64 = rng.gen();
                if u < self.class_b_share {
                    AisClass::B
                } else if u < self.class_b_share + self.no_ais_share {
                    AisClass::None
                } else {
                    AisClass::A
                }
            })
            .collect();
        let sensors = SensorsConfig {
            ais: Some(ais),
            radar: Some(radar),
            tracker: TrackerConfig::default(),
        };
        (sensors, classes, sensors_seed)
    }
}
