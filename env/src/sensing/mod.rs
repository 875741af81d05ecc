//! Sensing (issue 24, phase 1): what an observing ship knows of the others, from AIS and radar through
//! a tracker, or the truth.
//!
//! * [`config`]: [`SensorsConfig`], `"perfect"` (the default), `"ais"`, `"radar"`, `"ais+radar"` or
//!   an object of [`AisConfig`], [`RadarConfig`], [`TrackerConfig`], each field with its source.
//! * [`ais`]: each target's AIS transmitter: ITU-R M.1371 reporting intervals, reported fields with
//!   their errors and rounding, dropout, latency.
//! * [`radar`]: one scan: detection probability, range and bearing errors (IMO MSC.192(79)), land
//!   hiding what lies behind it, Poisson false alarms; detections converted to NED with covariance.
//! * [`tracker`]: a Kalman filter per track on the constant-velocity model, AIS by identity, radar by
//!   global nearest neighbour ([`assign`]), M-of-N confirmation, deletion.
//!
//! Not yet wired into the world, the pilots or the episode record.

pub mod ais;
pub mod assign;
pub mod config;
pub mod radar;
pub mod tracker;

pub use ais::{reporting_interval, AisClass, AisReport, AisTransmitter};
pub use config::{AisConfig, RadarConfig, SensorsConfig, TrackerConfig};
pub use radar::{Detection, Radar};
pub use tracker::{Track, Tracker, RADAR_TRACK_ID_BASE};
