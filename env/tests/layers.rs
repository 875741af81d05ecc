//! The crate's layers (docs/architecture.md): the pure simulation imports nothing from the rules of
//! the road, the reward, the agent, the envs (gym, multi) or the renderer; the rules import nothing
//! from the reward, the agent, the envs or the renderer; the renderer imports nothing from the rules,
//! the reward, the agent or the envs; the agent and the batch, shared by both envs, use neither.

const SIMULATION: [(&str, &str); 24] = [
    ("frame.rs", include_str!("../src/frame.rs")),
    ("models.rs", include_str!("../src/models.rs")),
    ("status.rs", include_str!("../src/status.rs")),
    ("ais_types.rs", include_str!("../src/ais_types.rs")),
    ("vessel.rs", include_str!("../src/vessel.rs")),
    ("control.rs", include_str!("../src/control.rs")),
    ("guidance.rs", include_str!("../src/guidance.rs")),
    ("cpa.rs", include_str!("../src/cpa.rs")),
    ("encounter.rs", include_str!("../src/encounter.rs")),
    ("collision.rs", include_str!("../src/collision.rs")),
    ("disturbance.rs", include_str!("../src/disturbance.rs")),
    ("scenario.rs", include_str!("../src/scenario.rs")),
    ("presets.rs", include_str!("../src/presets.rs")),
    ("pilot.rs", include_str!("../src/pilot.rs")),
    ("track.rs", include_str!("../src/track.rs")),
    ("world.rs", include_str!("../src/world.rs")),
    ("sim.rs", include_str!("../src/sim.rs")),
    ("error.rs", include_str!("../src/error.rs")),
    ("sensing/mod.rs", include_str!("../src/sensing/mod.rs")),
    (
        "sensing/config.rs",
        include_str!("../src/sensing/config.rs"),
    ),
    ("sensing/ais.rs", include_str!("../src/sensing/ais.rs")),
    ("sensing/radar.rs", include_str!("../src/sensing/radar.rs")),
    (
        "sensing/assign.rs",
        include_str!("../src/sensing/assign.rs"),
    ),
    (
        "sensing/tracker.rs",
        include_str!("../src/sensing/tracker.rs"),
    ),
];

const RULES: [(&str, &str); 7] = [
    ("scoring/mod.rs", include_str!("../src/scoring/mod.rs")),
    (
        "scoring/config.rs",
        include_str!("../src/scoring/config.rs"),
    ),
    (
        "scoring/formulas.rs",
        include_str!("../src/scoring/formulas.rs"),
    ),
    (
        "scoring/report.rs",
        include_str!("../src/scoring/report.rs"),
    ),
    ("scoring/rules.rs", include_str!("../src/scoring/rules.rs")),
    ("scoring/track.rs", include_str!("../src/scoring/track.rs")),
    (
        "scoring/tracker.rs",
        include_str!("../src/scoring/tracker.rs"),
    ),
];

const RENDER: [(&str, &str); 7] = [
    ("render/mod.rs", include_str!("../src/render/mod.rs")),
    ("render/config.rs", include_str!("../src/render/config.rs")),
    ("render/draw.rs", include_str!("../src/render/draw.rs")),
    ("render/font.rs", include_str!("../src/render/font.rs")),
    ("render/raster.rs", include_str!("../src/render/raster.rs")),
    ("render/scene.rs", include_str!("../src/render/scene.rs")),
    ("render/view.rs", include_str!("../src/render/view.rs")),
];

fn uses(src: &str, module: &str) -> bool {
    src.contains(&format!("crate::{module}")) || src.contains(&format!("super::{module}"))
}

fn check(layer: &[(&str, &str)], forbidden: &[&str]) {
    for (file, src) in layer {
        for m in forbidden {
            assert!(!uses(src, m), "{file} uses `{m}`, a layer above it");
        }
    }
}

#[test]
fn the_simulation_uses_no_layer_above_it() {
    check(
        &SIMULATION,
        &[
            "scoring", "reward", "agent", "batch", "gym", "multi", "render",
        ],
    );
}

#[test]
fn the_rules_use_only_the_simulation() {
    check(
        &RULES,
        &["reward", "agent", "batch", "gym", "multi", "render"],
    );
}

#[test]
fn the_renderer_uses_only_the_simulation() {
    check(
        &RENDER,
        &["scoring", "reward", "agent", "batch", "gym", "multi"],
    );
}

const SHARED: [(&str, &str); 5] = [
    ("agent/mod.rs", include_str!("../src/agent/mod.rs")),
    ("agent/action.rs", include_str!("../src/agent/action.rs")),
    ("agent/obs.rs", include_str!("../src/agent/obs.rs")),
    ("agent/config.rs", include_str!("../src/agent/config.rs")),
    ("batch.rs", include_str!("../src/batch.rs")),
];

/// The agent and the batch serve both envs, so they use neither (code, not doc links).
#[test]
fn the_agent_and_the_batch_use_neither_env() {
    for (file, src) in SHARED {
        let code: String = src
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect();
        for m in ["gym", "multi", "render"] {
            assert!(!uses(&code, m), "{file} uses `{m}`");
        }
    }
}

#[test]
fn the_check_sees_a_use() {
    assert!(uses("use crate::gym::GymEnv;", "gym"));
    assert!(!uses("use crate::world::World;", "gym"));
}
