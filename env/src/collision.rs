//! Hull contact: each vessel is an oriented rectangle of its length and beam, centred on its
//! position and aligned with its heading. Contact is tested by the separating-axis theorem.

use crate::frame::{unit, Vec2};

/// An oriented rectangular hull footprint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullBox {
    pub centre: Vec2,
    pub heading: f64,
    pub half_length: f64,
    pub half_beam: f64,
}

impl HullBox {
    pub fn new(centre: Vec2, heading: f64, length: f64, beam: f64) -> Self {
        HullBox {
            centre,
            heading,
            half_length: 0.5 * length,
            half_beam: 0.5 * beam,
        }
    }

    /// Radius of the circumscribed circle `[m]`.
    #[inline]
    pub fn bounding_radius(&self) -> f64 {
        self.half_length.hypot(self.half_beam)
    }

    /// The four corners, bow-starboard first, clockwise.
    pub fn corners(&self) -> [Vec2; 4] {
        let f = unit(self.heading) * self.half_length;
        let s = unit(self.heading + std::f64::consts::FRAC_PI_2) * self.half_beam;
        let c = self.centre;
        [c + f + s, c - f + s, c - f - s, c + f - s]
    }

    /// Half-extent of the box projected on unit axis `axis`.
    #[inline]
    fn projected_half_extent(&self, axis: Vec2) -> f64 {
        let f = unit(self.heading);
        let s = Vec2::new(-f.y, f.x);
        self.half_length * f.dot(&axis).abs() + self.half_beam * s.dot(&axis).abs()
    }
}

/// The squared centre distance `[m²]` beyond which two hulls of `length` × `beam` cannot touch: the
/// first test of [`hulls_touch`], `(r_a + r_b)²` of the bounding radii, formed the same way.
pub fn reach_squared(length: f64, beam: f64) -> f64 {
    let b = HullBox::new(Vec2::zeros(), 0.0, length, beam);
    let rr = b.bounding_radius() + b.bounding_radius();
    rr * rr
}

/// [`reach_squared`] for two hulls of different sizes `[m]`.
pub fn reach_squared_pair(length_a: f64, beam_a: f64, length_b: f64, beam_b: f64) -> f64 {
    let a = HullBox::new(Vec2::zeros(), 0.0, length_a, beam_a);
    let b = HullBox::new(Vec2::zeros(), 0.0, length_b, beam_b);
    let rr = a.bounding_radius() + b.bounding_radius();
    rr * rr
}

/// Whether two hull boxes touch or overlap.
#[inline]
pub fn hulls_touch(a: &HullBox, b: &HullBox) -> bool {
    let d = b.centre - a.centre;
    let rr = a.bounding_radius() + b.bounding_radius();
    if d.norm_squared() > rr * rr {
        return false;
    }
    let fa = unit(a.heading);
    let fb = unit(b.heading);
    let axes = [fa, Vec2::new(-fa.y, fa.x), fb, Vec2::new(-fb.y, fb.x)];
    axes.iter()
        .all(|ax| d.dot(ax).abs() <= a.projected_half_extent(*ax) + b.projected_half_extent(*ax))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn side_by_side_hulls_touch_at_one_beam() {
        let a = HullBox::new(Vec2::zeros(), 0.0, 8.5, 3.0);
        let b = HullBox::new(Vec2::new(0.0, 2.99), 0.0, 8.5, 3.0);
        let c = HullBox::new(Vec2::new(0.0, 3.01), 0.0, 8.5, 3.0);
        assert!(hulls_touch(&a, &b));
        assert!(!hulls_touch(&a, &c));
    }

    #[test]
    fn t_bone_contact_uses_length_plus_beam() {
        // B crosses A's bow at right angles: contact when the centres are 4.25 + 1.5 m apart.
        let a = HullBox::new(Vec2::zeros(), 0.0, 8.5, 3.0);
        let near = HullBox::new(Vec2::new(5.74, 0.0), FRAC_PI_2, 8.5, 3.0);
        let far = HullBox::new(Vec2::new(5.76, 0.0), FRAC_PI_2, 8.5, 3.0);
        assert!(hulls_touch(&a, &near));
        assert!(!hulls_touch(&a, &far));
    }

    #[test]
    fn diagonal_boxes_inside_bounding_circles_can_miss() {
        // Corner-to-corner: bounding circles overlap, the boxes do not.
        let a = HullBox::new(Vec2::zeros(), 0.0, 8.5, 3.0);
        let b = HullBox::new(Vec2::new(8.0, 3.5), 0.0, 8.5, 3.0);
        assert!((b.centre).norm() < a.bounding_radius() + b.bounding_radius());
        assert!(!hulls_touch(&a, &b));
    }
}
