//! Land and static obstacles: simple polygons in the scenario's NED metres, and the geometry the
//! world, the observation and the baselines ask of them (hull contact, ray casts, distances).
//!
//! A scenario's `"obstacles"` is a list of `{"type": "polygon", "vertices_m": [[north, east], ...]}`.
//! A polygon is accepted when it has at least 3 finite vertices, no two consecutive vertices equal
//! (the ring is closed implicitly: do not repeat the first vertex at the end), a non-zero area, and
//! no two non-adjacent edges meeting (a simple polygon; convex or not, either orientation). The
//! polygon is the closed region its ring bounds: touching its boundary is contact.

use serde::{Deserialize, Serialize};

use crate::collision::HullBox;
use crate::error::{EnvError, Result};
use crate::frame::{cross, Vec2};
use crate::vessel::VesselState;

/// The largest number of vertices accepted in one polygon (the self-intersection check is
/// quadratic in it).
pub const MAX_VERTICES: usize = 20_000;

/// A static obstacle of a scenario document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Obstacle {
    /// A simple polygon (land, an island, a pier): its vertices `[[north, east], ...]` `[m]`, in
    /// order around the ring (either direction), not closed.
    Polygon { vertices_m: Vec<[f64; 2]> },
}

impl Obstacle {
    /// The polygon's vertices `[m]`.
    pub fn vertices(&self) -> &[[f64; 2]] {
        match self {
            Obstacle::Polygon { vertices_m } => vertices_m,
        }
    }
}

/// A validated polygon with its bounding box, ready for geometric queries.
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    vertices: Vec<Vec2>,
    /// Bounding box corners `[m]`.
    min: Vec2,
    max: Vec2,
}

/// `a → b` and `c → d` share a point (closed segments; collinear overlaps count).
fn segments_meet(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    let o1 = cross(b - a, c - a);
    let o2 = cross(b - a, d - a);
    let o3 = cross(d - c, a - c);
    let o4 = cross(d - c, b - c);
    let on = |p: Vec2, q: Vec2, r: Vec2| {
        // r on segment p-q, given collinear.
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    if ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))
    {
        return true;
    }
    (o1 == 0.0 && on(a, b, c))
        || (o2 == 0.0 && on(a, b, d))
        || (o3 == 0.0 && on(c, d, a))
        || (o4 == 0.0 && on(c, d, b))
}

/// The point of segment `a → b` nearest to `p`.
#[inline]
pub fn nearest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let ab = b - a;
    let l2 = ab.norm_squared();
    if l2 <= 0.0 {
        return a;
    }
    let s = ((p - a).dot(&ab) / l2).clamp(0.0, 1.0);
    a + ab * s
}

/// Distance along the ray `o + t d` (`d` a unit vector, `0 ≤ t ≤ t_max`) to where it first meets
/// segment `a → b`.
#[inline]
pub fn ray_segment(o: Vec2, d: Vec2, a: Vec2, b: Vec2, t_max: f64) -> Option<f64> {
    let e = b - a;
    let denom = cross(d, e);
    let ao = a - o;
    if denom.abs() < 1e-12 {
        // Parallel: a hit only if collinear, at the nearer end point ahead.
        if cross(ao, d).abs() > 1e-9 {
            return None;
        }
        let (ta, tb) = (ao.dot(&d), (b - o).dot(&d));
        let (lo, hi) = (ta.min(tb), ta.max(tb));
        if hi < 0.0 || lo > t_max {
            return None;
        }
        return Some(lo.max(0.0));
    }
    let t = cross(ao, e) / denom;
    let s = cross(ao, d) / denom;
    if (0.0..=t_max).contains(&t) && (0.0..=1.0).contains(&s) {
        Some(t)
    } else {
        None
    }
}

impl Polygon {
    /// Validates `vertices` (see the module doc); `field` names them in errors.
    pub fn new(field: &str, vertices: &[[f64; 2]]) -> Result<Polygon> {
        let n = vertices.len();
        if !(3..=MAX_VERTICES).contains(&n) {
            return Err(EnvError::invalid(
                field,
                format!("{n} vertices"),
                format!("3 to {MAX_VERTICES} vertices"),
            ));
        }
        let mut v = Vec::with_capacity(n);
        for (i, p) in vertices.iter().enumerate() {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(EnvError::invalid(
                    format!("{field}[{i}]"),
                    format!("[{}, {}]", p[0], p[1]),
                    "finite coordinates",
                ));
            }
            v.push(Vec2::new(p[0], p[1]));
        }
        for i in 0..n {
            if v[i] == v[(i + 1) % n] {
                return Err(EnvError::invalid(
                    format!("{field}[{}]", (i + 1) % n),
                    format!("[{}, {}], equal to vertex {i}", v[i].x, v[i].y),
                    "distinct consecutive vertices (the ring closes itself: do not repeat the \
                     first vertex at the end)",
                ));
            }
        }
        // Simple: no two non-adjacent edges meet (bounding-box pre-test per pair).
        for i in 0..n {
            let (a, b) = (v[i], v[(i + 1) % n]);
            for j in i + 2..n {
                if i == 0 && j == n - 1 {
                    continue; // adjacent through the closing edge
                }
                let (c, d) = (v[j], v[(j + 1) % n]);
                if a.x.max(b.x) < c.x.min(d.x)
                    || c.x.max(d.x) < a.x.min(b.x)
                    || a.y.max(b.y) < c.y.min(d.y)
                    || c.y.max(d.y) < a.y.min(b.y)
                {
                    continue;
                }
                if segments_meet(a, b, c, d) {
                    return Err(EnvError::invalid(
                        field,
                        format!("edges {i}-{} and {j}-{} cross", (i + 1) % n, (j + 1) % n),
                        "a simple polygon (no edge meets another except its neighbours at \
                         their shared vertex)",
                    ));
                }
            }
        }
        // Adjacent edges folding back onto each other overlap without crossing.
        for i in 0..n {
            let (p, q, r) = (v[i], v[(i + 1) % n], v[(i + 2) % n]);
            if cross(q - p, r - q) == 0.0 && (q - p).dot(&(r - q)) < 0.0 {
                return Err(EnvError::invalid(
                    format!("{field}[{}]", (i + 1) % n),
                    "a vertex where the ring folds back on itself",
                    "a simple polygon",
                ));
            }
        }
        let area2: f64 = (0..n).map(|i| cross(v[i], v[(i + 1) % n])).sum();
        if area2.abs() <= 1e-9 {
            return Err(EnvError::invalid(
                field,
                "a polygon of zero area",
                "a polygon enclosing an area",
            ));
        }
        let mut min = v[0];
        let mut max = v[0];
        for p in &v {
            min = min.inf(p);
            max = max.sup(p);
        }
        Ok(Polygon {
            vertices: v,
            min,
            max,
        })
    }

    /// The vertices `[m]`.
    pub fn vertices(&self) -> &[Vec2] {
        &self.vertices
    }

    /// The edges, as `(start, end)` pairs, the closing edge last.
    pub fn edges(&self) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| (self.vertices[i], self.vertices[(i + 1) % n]))
    }

    /// The bounding box `(min, max)` `[m]`.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        (self.min, self.max)
    }

    /// Distance from `p` to the bounding box (0 inside it) `[m]`: a lower bound of
    /// [`Polygon::distance`].
    #[inline]
    pub fn bounds_distance(&self, p: Vec2) -> f64 {
        let dx = (self.min.x - p.x).max(p.x - self.max.x).max(0.0);
        let dy = (self.min.y - p.y).max(p.y - self.max.y).max(0.0);
        dx.hypot(dy)
    }

    /// Whether `p` lies inside or on the polygon (even-odd rule; boundary points count).
    pub fn contains(&self, p: Vec2) -> bool {
        if p.x < self.min.x || p.x > self.max.x || p.y < self.min.y || p.y > self.max.y {
            return false;
        }
        let mut inside = false;
        for (a, b) in self.edges() {
            if (nearest_on_segment(p, a, b) - p).norm_squared() == 0.0 {
                return true;
            }
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// The point of the polygon's boundary nearest to `p`.
    pub fn nearest_boundary_point(&self, p: Vec2) -> Vec2 {
        let mut best = self.vertices[0];
        let mut best_d2 = f64::INFINITY;
        for (a, b) in self.edges() {
            let q = nearest_on_segment(p, a, b);
            let d2 = (q - p).norm_squared();
            if d2 < best_d2 {
                best_d2 = d2;
                best = q;
            }
        }
        best
    }

    /// Distance from `p` to the polygon, 0 inside or on it `[m]`.
    pub fn distance(&self, p: Vec2) -> f64 {
        if self.contains(p) {
            0.0
        } else {
            (self.nearest_boundary_point(p) - p).norm()
        }
    }

    /// Distance along the ray `o + t d` (`d` unit, `0 ≤ t ≤ t_max`) to the first boundary point it
    /// meets (0 when `o` is inside).
    pub fn ray_hit(&self, o: Vec2, d: Vec2, t_max: f64) -> Option<f64> {
        if self.bounds_distance(o) > t_max {
            return None;
        }
        if self.contains(o) {
            return Some(0.0);
        }
        self.edges()
            .filter_map(|(a, b)| ray_segment(o, d, a, b, t_max))
            .min_by(f64::total_cmp)
    }

    /// Whether the hull box touches or overlaps the polygon: a corner of either inside the other,
    /// or an edge of each meeting.
    pub fn touches_box(&self, hull: &HullBox) -> bool {
        if self.bounds_distance(hull.centre) > hull.bounding_radius() {
            return false;
        }
        let c = hull.corners();
        if c.iter().any(|p| self.contains(*p)) {
            return true;
        }
        if self.vertices.iter().any(|p| box_contains(hull, *p)) {
            return true;
        }
        self.edges()
            .any(|(a, b)| (0..4).any(|k| segments_meet(a, b, c[k], c[(k + 1) % 4])))
    }
}

/// Whether `p` lies inside or on the hull box.
fn box_contains(b: &HullBox, p: Vec2) -> bool {
    let f = crate::frame::unit(b.heading);
    let s = Vec2::new(-f.y, f.x);
    let rel = p - b.centre;
    rel.dot(&f).abs() <= b.half_length && rel.dot(&s).abs() <= b.half_beam
}

/// Validates a scenario's obstacles into polygons (fields named `obstacles[i].vertices_m`).
pub fn polygons(obstacles: &[Obstacle]) -> Result<Vec<Polygon>> {
    obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| Polygon::new(&format!("obstacles[{i}].vertices_m"), o.vertices()))
        .collect()
}

/// The index of the first of `polygons` that the hull of a ship in state `s` (`length × beam`
/// `[m]`) touches: where it grounds.
pub fn grounded(polygons: &[Polygon], s: &VesselState, length: f64, beam: f64) -> Option<usize> {
    if polygons.is_empty() {
        return None;
    }
    let hull = HullBox::new(s.position(), s.psi, length, beam);
    polygons.iter().position(|g| g.touches_box(&hull))
}

/// The distance from `p` to the nearest of `polygons` (0 on land; infinite without any) `[m]`.
pub fn land_distance(polygons: &[Polygon], p: Vec2) -> f64 {
    polygons
        .iter()
        .map(|g| g.distance(p))
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(lo: f64, hi: f64) -> Polygon {
        Polygon::new("sq", &[[lo, lo], [lo, hi], [hi, hi], [hi, lo]]).unwrap()
    }

    #[test]
    fn validation_names_the_field_and_refuses_bad_rings() {
        let err = |v: &[[f64; 2]]| Polygon::new("obstacles[2].vertices_m", v).unwrap_err();
        let e = err(&[[0.0, 0.0], [1.0, 0.0]]).to_string();
        assert!(
            e.contains("obstacles[2].vertices_m") && e.contains("2 vertices"),
            "{e}"
        );
        let e = err(&[[0.0, 0.0], [1.0, f64::NAN], [0.0, 1.0]]).to_string();
        assert!(e.contains("obstacles[2].vertices_m[1]"), "{e}");
        // Closed ring (first vertex repeated).
        let e = err(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 0.0]]).to_string();
        assert!(e.contains("do not repeat"), "{e}");
        // A bow tie crosses itself.
        let e = err(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]).to_string();
        assert!(e.contains("cross"), "{e}");
        // Collinear: the ring folds back on itself and encloses nothing.
        let e = err(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]).to_string();
        assert!(e.contains("folds back"), "{e}");
        // A non-convex L shape and either orientation are fine.
        Polygon::new(
            "l",
            &[
                [0.0, 0.0],
                [0.0, 2.0],
                [1.0, 2.0],
                [1.0, 1.0],
                [2.0, 1.0],
                [2.0, 0.0],
            ],
        )
        .unwrap();
        Polygon::new("cw", &[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).unwrap();
        Polygon::new("ccw", &[[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]]).unwrap();
    }

    #[test]
    fn containment_distance_and_rays_of_a_square() {
        let s = square(0.0, 10.0);
        assert!(s.contains(Vec2::new(5.0, 5.0)));
        assert!(s.contains(Vec2::new(0.0, 5.0))); // boundary
        assert!(!s.contains(Vec2::new(-0.1, 5.0)));
        assert_eq!(s.distance(Vec2::new(-3.0, 5.0)), 3.0);
        assert_eq!(s.distance(Vec2::new(13.0, 14.0)), 5.0); // 3-4-5 from the corner
        let hit = s.ray_hit(Vec2::new(-20.0, 5.0), Vec2::new(1.0, 0.0), 100.0);
        assert_eq!(hit, Some(20.0));
        assert_eq!(
            s.ray_hit(Vec2::new(-20.0, 5.0), Vec2::new(1.0, 0.0), 19.0),
            None
        );
        assert_eq!(
            s.ray_hit(Vec2::new(-20.0, 5.0), Vec2::new(-1.0, 0.0), 100.0),
            None
        );
        // Diagonal ray to the corner (0, 0) from (-3, -3): distance 3√2.
        let d = Vec2::new(1.0, 1.0).normalize();
        let t = s.ray_hit(Vec2::new(-3.0, -3.0), d, 100.0).unwrap();
        assert!((t - 18.0_f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn hull_box_contact_with_a_wall_at_half_length() {
        // A wall x ≥ 100; a hull 8.5 × 3 heading north touches it when its centre is 4.25 m short.
        let wall = Polygon::new(
            "w",
            &[[100.0, -50.0], [100.0, 50.0], [200.0, 50.0], [200.0, -50.0]],
        )
        .unwrap();
        let at = |x: f64, psi: f64| HullBox::new(Vec2::new(x, 0.0), psi, 8.5, 3.0);
        assert!(wall.touches_box(&at(95.75, 0.0)));
        assert!(!wall.touches_box(&at(95.74, 0.0)));
        // Broadside (heading east): half the beam.
        let east = std::f64::consts::FRAC_PI_2;
        assert!(wall.touches_box(&at(98.5, east)));
        assert!(!wall.touches_box(&at(98.49, east)));
        // A spike of land poking into the hull's side, no corner of the hull inside the land.
        let spike = Polygon::new("s", &[[-1.0, 5.0], [0.0, 1.0], [1.0, 5.0]]).unwrap();
        let hull = HullBox::new(Vec2::new(0.0, 0.0), 0.0, 8.5, 3.0);
        assert!(spike.touches_box(&hull));
    }
}
