//! Sensing (issue 24, phase 1): what an observing ship knows of the others, from AIS and radar through
//! a tracker, or the truth.
//!
//! * [`config`]: [`SensorsConfig`], `"perfect"` (the default), `"ais"`, `"radar"`, `"ais+radar"` or
//!   an object of [`AisConfig`], [`RadarConfig`], [`TrackerConfig`], each field with its source.
//!
//! Not yet wired into the world, the pilots or the episode record.

pub mod config;

pub use config::{AisConfig, RadarConfig, SensorsConfig, TrackerConfig};
