//! The map from the NED plane to image pixels.
//!
//! North is up and east is right: a point `p = [n, e]` lands at
//! `x = W/2 + (e − e_c)/s`, `y = H/2 − (n − n_c)/s` (continuous pixel coordinates: pixel `(i, j)`
//! covers `[i, i+1) × [j, j+1)`, its centre is `(i + ½, j + ½)`), where `[n_c, e_c]` is the view's
//! centre and `s` its scale `[m/px]`.

use crate::error::Result;
use crate::frame::Vec2;

use super::config::{RenderConfig, View};
use super::scene::Scene;

/// A resolved view: image size, centre and scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Viewport {
    /// Image width `[px]`.
    pub width: u32,
    /// Image height `[px]`.
    pub height: u32,
    /// NED point at the image centre `[m]`.
    pub centre: Vec2,
    /// Scale `[m/px]`, the same along both axes.
    pub metres_per_px: f64,
}

impl Viewport {
    /// Resolves `cfg.view` for `scene`, after validating both.
    pub fn new(scene: &Scene, cfg: &RenderConfig) -> Result<Viewport> {
        cfg.validate()?;
        scene.validate()?;
        Ok(Self::resolve(scene, cfg))
    }

    /// [`Viewport::new`] without validation.
    pub(super) fn resolve(scene: &Scene, cfg: &RenderConfig) -> Viewport {
        let (w, h) = (cfg.width as f64, cfg.height as f64);
        let (centre, metres_per_px) = match cfg.view {
            View::Fit {
                margin,
                min_half_width_m,
            } => {
                let [lo, hi] = scene.bounds();
                let free = 1.0 - 2.0 * margin;
                let s = ((hi.y - lo.y) / (w * free))
                    .max((hi.x - lo.x) / (h * free))
                    .max(2.0 * min_half_width_m / w);
                ((lo + hi) * 0.5, s)
            }
            View::Follow { half_width_m } => (scene.own.position(), 2.0 * half_width_m / w),
            View::Fixed {
                centre,
                half_width_m,
            } => (Vec2::new(centre[0], centre[1]), 2.0 * half_width_m / w),
        };
        Viewport {
            width: cfg.width,
            height: cfg.height,
            centre,
            metres_per_px,
        }
    }

    /// Continuous pixel coordinates `[x, y]` of the NED point `p` `[m]`.
    #[inline]
    pub fn to_px(&self, p: Vec2) -> [f64; 2] {
        [
            0.5 * self.width as f64 + (p.y - self.centre.y) / self.metres_per_px,
            0.5 * self.height as f64 - (p.x - self.centre.x) / self.metres_per_px,
        ]
    }

    /// The NED point `[m]` at continuous pixel coordinates `[x, y]`.
    #[inline]
    pub fn to_ned(&self, px: [f64; 2]) -> Vec2 {
        Vec2::new(
            self.centre.x - (px[1] - 0.5 * self.height as f64) * self.metres_per_px,
            self.centre.y + (px[0] - 0.5 * self.width as f64) * self.metres_per_px,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let vp = Viewport {
            width: 600,
            height: 400,
            centre: Vec2::new(100.0, -50.0),
            metres_per_px: 0.5,
        };
        // 10 m north of the centre is 20 px above the middle row (y = 200).
        assert_eq!(vp.to_px(Vec2::new(110.0, -50.0)), [300.0, 180.0]);
        let p = Vec2::new(37.0, 12.5);
        assert!((vp.to_ned(vp.to_px(p)) - p).norm() < 1e-12);
    }
}
