//! Headless rendering: a [`Scene`] (vessels, path, tracks, safety circles, cones, labels) drawn into
//! an `H × W × 3` row-major RGB buffer, for Gymnasium's `rgb_array` mode and for trajectory pictures.
//!
//! The view is north-up: screen `x` is east, screen `y` is −north, and a heading `ψ` (clockwise
//! from north, see [`crate::frame`]) of 90° points right. See [`Viewport`] for the exact map.
//! Rendering is a pure function of the scene and the config: the same input gives the same bytes.
//! It needs no dependency: shapes are anti-aliased by this module's own rasteriser and text uses a
//! built-in 5×7 bitmap font.
//!
//! ```
//! use colregs_env::render::{render_to_vec, RenderConfig, Scene};
//! use colregs_env::{Vec2, VesselState};
//!
//! let targets = [VesselState { x: 200.0, y: 50.0, psi: std::f64::consts::PI, ..Default::default() }];
//! let labels = ["HO".to_string()];
//! let path = [Vec2::new(0.0, 0.0), Vec2::new(400.0, 0.0)];
//! let scene = Scene { t: 12.3, targets: &targets, own_path: &path, labels: &labels, ..Scene::default() };
//! let frame = render_to_vec(&scene, &RenderConfig::default()).unwrap();
//! assert_eq!(frame.len(), 600 * 600 * 3);
//! ```

mod config;
mod draw;
mod font;
mod raster;
mod scene;
mod view;

use std::io::Write;

pub use config::{Palette, RenderConfig, Rgb, View, MAX_COORD_M, MAX_SIZE_PX, MIN_SIZE_PX};
pub use font::{text_size, ADVANCE, GLYPH_H, GLYPH_W};
pub use scene::{Circle, Cone, LineStyle, Scene};
pub use view::Viewport;

use crate::error::{EnvError, Result};

/// Gap between the image border and the time text's top-left corner `[px]`.
pub const CORNER_PX: u32 = draw::CORNER_PX as u32;

/// Renders `scene` into `out`, a row-major `height × width × 3` RGB buffer (every byte is written).
///
/// Errors: an invalid config or scene (a size outside `[16, 4096]`, a non-finite or out-of-range
/// coordinate, more tracks or labels than targets, …) or `out.len() != height · width · 3`.
pub fn render(scene: &Scene, cfg: &RenderConfig, out: &mut [u8]) -> Result<()> {
    let vp = Viewport::new(scene, cfg)?;
    let n = cfg.frame_len();
    if out.len() != n {
        return Err(EnvError::invalid(
            "out",
            format!("a buffer of {} bytes", out.len()),
            format!(
                "exactly height × width × 3 = {} × {} × 3 = {n} bytes",
                cfg.height, cfg.width
            ),
        ));
    }
    draw::draw(scene, cfg, &vp, out);
    Ok(())
}

/// [`render`] into a new buffer of `height × width × 3` bytes.
pub fn render_to_vec(scene: &Scene, cfg: &RenderConfig) -> Result<Vec<u8>> {
    cfg.validate()?;
    let mut out = vec![0u8; cfg.frame_len()];
    render(scene, cfg, &mut out)?;
    Ok(out)
}

/// Encodes an RGB buffer as a binary PPM (`P6`) image.
pub fn encode_ppm(width: u32, height: u32, rgb: &[u8]) -> Result<Vec<u8>> {
    let n = width as usize * height as usize * 3;
    if width == 0 || height == 0 || rgb.len() != n {
        return Err(EnvError::invalid(
            "rgb",
            format!("a buffer of {} bytes for {width} × {height} px", rgb.len()),
            "a non-empty image of exactly height × width × 3 bytes",
        ));
    }
    let mut out = Vec::with_capacity(n + 20);
    // Writing into a Vec cannot fail.
    let _ = write!(out, "P6\n{width} {height}\n255\n");
    out.extend_from_slice(rgb);
    Ok(out)
}

/// Writes an RGB buffer to `path` as a binary PPM (`P6`) image.
pub fn write_ppm(path: &std::path::Path, width: u32, height: u32, rgb: &[u8]) -> Result<()> {
    let bytes = encode_ppm(width, height, rgb)?;
    std::fs::write(path, bytes).map_err(|e| EnvError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}
