//! The render config (parsed as the binding parses it: `parse_json`, then `validate`); an accepted
//! config round-trips and renders an empty scene into a frame of its size (at most 256 × 256 px
//! here, to keep each run short).
#![no_main]

use colregs_env::error::parse_json;
use colregs_env::render::{render_to_vec, RenderConfig, Scene};
use colregs_fuzz::accepted;
use libfuzzer_sys::fuzz_target;

fn parse(s: &str) -> colregs_env::Result<RenderConfig> {
    let cfg: RenderConfig = parse_json("render config", s)?;
    cfg.validate()?;
    Ok(cfg)
}

fuzz_target!(|data: &[u8]| {
    let Some(cfg) = accepted(data, parse) else {
        return;
    };
    if cfg.width <= 256 && cfg.height <= 256 {
        let frame = render_to_vec(&Scene::default(), &cfg).expect("a valid config renders");
        assert_eq!(frame.len(), cfg.frame_len());
    }
});
