//! Plane geometry for Set-Based Guidance (thesis §4, Step 3): tangent points on a circle from an
//! external point (eqs. 4.6-4.8), the intersection of two lines (the thesis's `polyxpoly`), and the
//! waypoints that take the own ship round one or two safety circles on a chosen side.
//!
//! Everything is in the NED frame of [`colregs_env::frame`]: `x` north, `y` east, angles clockwise
//! from north, `cross(a, b) > 0` when `b` lies clockwise (to starboard) of `a`.

use colregs_env::frame::{body_to_ned, cross, unit, wrap_2pi, Vec2};
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

/// Which way the own ship goes round an obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// Turn to starboard and go round the obstacle's right-hand side as seen from the own ship, keeping
    /// it on the own ship's port side: the thesis's "starboard side of the obstacle" (head-on: port to
    /// port; crossing from the right: astern of the target).
    Starboard,
    /// The mirror image: turn to port, keep the obstacle on the own ship's starboard side.
    Port,
}

impl Side {
    /// `+1` for starboard, `−1` for port: the sign of `cross(motion, obstacle − point)` that is *not*
    /// allowed (a starboard pass keeps the obstacle to port, where the cross product is negative).
    #[inline]
    fn sign(self) -> f64 {
        match self {
            Side::Starboard => 1.0,
            Side::Port => -1.0,
        }
    }
}

/// The two tangent points `(Q1, Q2)` on the circle of centre `p2` and radius `r` seen from the
/// external point `p1` (thesis eqs. 4.6-4.8), or `None` when `p1` is not outside the circle.
///
/// With `P = p1 − p2`: `Q0 = p2 + P̂ r²/‖P‖` (eq. 4.6), and the half-chord `h = r √(‖P‖² − r²)/‖P‖`
/// is laid off from `Q0` along `P̂` turned by `+π/2` for `Q1` (eq. 4.7, the matrix `[0 −1; 1 0]`) and by
/// `−π/2` for `Q2` (eq. 4.8, `[0 1; −1 0]`; the thesis's text says 5π/4, its matrix is −π/2). In NED
/// a `+π/2` turn is clockwise, so `Q1` lies to port and `Q2` to starboard as seen from `p1`.
pub fn tangent_points(p1: Vec2, p2: Vec2, r: f64) -> Option<(Vec2, Vec2)> {
    let p = p1 - p2;
    let n = p.norm();
    if n.is_nan() || r.is_nan() || n <= r || r < 0.0 || !n.is_finite() {
        return None;
    }
    let ph = p / n;
    let q0 = p2 + ph * (r * r / n); // eq. (4.6)
    let h = r * (n * n - r * r).sqrt() / n;
    let q1 = q0 + body_to_ned(FRAC_PI_2, ph) * h; // eq. (4.7)
    let q2 = q0 + body_to_ned(-FRAC_PI_2, ph) * h; // eq. (4.8)
    Some((q1, q2))
}

/// Intersection of the lines `p1 + s d1` and `p2 + t d2`: `(point, s, t)`, or `None` when they are
/// (nearly) parallel. `s = cross(p2 − p1, d2)/cross(d1, d2)`, `t = cross(p2 − p1, d1)/cross(d1, d2)`.
pub fn line_intersection(p1: Vec2, d1: Vec2, p2: Vec2, d2: Vec2) -> Option<(Vec2, f64, f64)> {
    let den = cross(d1, d2);
    let scale = d1.norm() * d2.norm();
    if den.is_nan() || den.abs() <= 1e-12 * scale {
        return None;
    }
    let w = p2 - p1;
    let s = cross(w, d2) / den;
    let t = cross(w, d1) / den;
    Some((p1 + d1 * s, s, t))
}

/// Distance `[m]` from `c` to the segment `a`–`b`.
pub fn segment_distance(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    let d = b - a;
    let l2 = d.norm_squared();
    let t = if l2 > 0.0 {
        ((c - a).dot(&d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + d * t - c).norm()
}

/// The obstacle-avoidance waypoints of one plan: at most two, with the passing angle that decided
/// how many.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassPlan {
    /// The waypoints, `points[..count]` in order.
    pub points: [Vec2; 2],
    pub count: usize,
    /// The passing angle `α` `[rad]` on the chosen side: the angle between the own ship's tangent line
    /// and the next waypoint's tangent line (for one circle, the angle at the centre between the two
    /// tangent points, the thesis's `α_left`/`α_right` of Figure 4.2). Zero when no detour is needed.
    pub angle: f64,
    /// The circle radius actually used `[m]` (smaller than asked only when the own ship was already
    /// inside it).
    pub radius: f64,
}

impl PassPlan {
    fn empty(radius: f64) -> PassPlan {
        PassPlan {
            points: [Vec2::zeros(); 2],
            count: 0,
            angle: 0.0,
            radius,
        }
    }

    pub fn waypoints(&self) -> &[Vec2] {
        &self.points[..self.count]
    }
}

/// Waypoints that take the own ship from `a` to the next waypoint `w` round the circles of radius `r`
/// centred at `centres` (one circle, or the obstacle's present and CPA positions) on `side`.
///
/// The construction of thesis §4 Step 3, written for the convex hull of the circles so that one and
/// two circles are treated alike:
/// 1. from `a` and from `w`, the tangent points on every circle (eqs. 4.6-4.8); keep the tangent with
///    the circle on the allowed side, and of those the outermost line (the supporting line of the
///    hull);
/// 2. the passing angle `α` is the turn from the first line to the second, measured round the
///    obstacle;
/// 3. `α ≤ two_wp_angle` (thesis 3π/4): one waypoint, the intersection of the two lines; otherwise two,
///    the intersections of each line with the hull's supporting line whose direction bisects the turn.
///
/// If the straight segment `a`–`w` already clears every circle on `side`, no waypoint is needed.
/// Degenerate inputs are handled without NaN: if `a` is inside a circle the radius is shrunk to 90 %
/// of that distance; if `w` is inside a circle it is moved radially out to 1.05 `r`.
pub fn pass_waypoints(
    a: Vec2,
    w: Vec2,
    centres: &[Vec2],
    r: f64,
    side: Side,
    two_wp_angle: f64,
) -> PassPlan {
    let sgn = side.sign();
    let mut r = r.max(0.0);
    if centres.is_empty() {
        return PassPlan::empty(r);
    }
    let nearest = centres
        .iter()
        .map(|c| (a - c).norm())
        .fold(f64::INFINITY, f64::min);
    if nearest <= r {
        r = 0.9 * nearest;
    }
    if r <= 1e-6 {
        return PassPlan::empty(r);
    }
    let mut w = w;
    for c in centres {
        let d = w - c;
        if d.norm() <= r {
            let dir = if d.norm() > 1e-9 {
                d / d.norm()
            } else {
                let v = c - a;
                v / v.norm()
            };
            w = c + dir * (1.05 * r);
        }
    }

    // The direct route is enough when it keeps every circle clear and on the allowed side.
    let route = w - a;
    let direct_ok = centres
        .iter()
        .all(|&c| segment_distance(a, w, c) >= r && sgn * cross(route, c - a) <= 0.0);
    if direct_ok {
        return PassPlan::empty(r);
    }

    // 1. Supporting tangent lines from `a` (direction d_a) and into `w` (direction e_w).
    let mut d_a: Option<Vec2> = None;
    let mut e_w: Option<Vec2> = None;
    for &c in centres {
        if let Some((q1, q2)) = tangent_points(a, c, r) {
            // The tangent whose circle lies on the allowed side of the motion a → q.
            let q = if sgn * cross(q1 - a, c - q1) < 0.0 {
                q1
            } else {
                q2
            };
            let d = q - a;
            d_a = Some(match d_a {
                // Starboard pass: the most clockwise line supports the hull.
                Some(best) if sgn * cross(best, d) <= 0.0 => best,
                _ => d,
            });
        }
        if let Some((q1, q2)) = tangent_points(w, c, r) {
            let q = if sgn * cross(w - q1, c - q1) < 0.0 {
                q1
            } else {
                q2
            };
            let e = w - q;
            e_w = Some(match e_w {
                Some(best) if sgn * cross(best, e) >= 0.0 => best,
                _ => e,
            });
        }
    }
    let (Some(d_a), Some(e_w)) = (d_a, e_w) else {
        return PassPlan::empty(r);
    };

    // 2. The passing angle: the turn from d_a to e_w round the obstacle (towards port on a
    //    starboard pass).
    let h_a = d_a.y.atan2(d_a.x);
    let h_w = e_w.y.atan2(e_w.x);
    let angle = wrap_2pi(sgn * (h_a - h_w));

    // 3. One waypoint where the two lines meet, or two round the hull.
    if angle <= two_wp_angle {
        if let Some((x, s, t)) = line_intersection(a, d_a, w, e_w) {
            if s > 0.0 && t < 0.0 {
                return PassPlan {
                    points: [x, Vec2::zeros()],
                    count: 1,
                    angle,
                    radius: r,
                };
            }
        }
    }
    let h_m = h_a - sgn * 0.5 * angle;
    let m = unit(h_m);
    let n_out = unit(h_m + sgn * FRAC_PI_2);
    let support = centres
        .iter()
        .map(|c| c.dot(&n_out))
        .fold(f64::NEG_INFINITY, f64::max)
        + r;
    let p0 = n_out * support;
    match (
        line_intersection(a, d_a, p0, m),
        line_intersection(p0, m, w, e_w),
    ) {
        (Some((x1, _, _)), Some((x2, _, _))) => PassPlan {
            points: [x1, x2],
            count: 2,
            angle,
            radius: r,
        },
        _ => PassPlan::empty(r),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn tangent_length_is_sqrt_of_p_squared_minus_r_squared() {
        // P1 = (30, 40) from the centre (0, 0): ‖P‖ = 50, r = 14, tangent length √(2500 − 196) = 48.
        let p1 = Vec2::new(30.0, 40.0);
        let c = Vec2::zeros();
        let (q1, q2) = tangent_points(p1, c, 14.0).unwrap();
        for q in [q1, q2] {
            assert!(close((q - p1).norm(), 48.0, 1e-9), "{q:?}");
            assert!(close((q - c).norm(), 14.0, 1e-9));
            // The radius is perpendicular to the tangent.
            assert!((q - c).dot(&(q - p1)).abs() < 1e-9);
        }
        // Q1 to port of the line of sight p1 → c, Q2 to starboard.
        assert!(cross(c - p1, q1 - p1) < 0.0 && cross(c - p1, q2 - p1) > 0.0);
        assert!(tangent_points(Vec2::new(3.0, 0.0), c, 5.0).is_none());
    }

    #[test]
    fn line_intersection_of_two_known_lines() {
        // y = x (through the origin, direction (1,1)) and x = 4 (through (4, 0), direction (0, 1)).
        let (p, s, t) = line_intersection(
            Vec2::zeros(),
            Vec2::new(1.0, 1.0),
            Vec2::new(4.0, 0.0),
            Vec2::new(0.0, 1.0),
        )
        .unwrap();
        assert!(close(p.x, 4.0, 1e-12) && close(p.y, 4.0, 1e-12));
        assert!(close(s, 4.0, 1e-12) && close(t, 4.0, 1e-12));
        assert!(line_intersection(
            Vec2::zeros(),
            Vec2::new(1.0, 2.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(-2.0, -4.0)
        )
        .is_none());
    }

    #[test]
    fn one_waypoint_lies_at_r_over_cos_half_angle() {
        // Own ship 100 m south of the obstacle, next waypoint 100 m north of it, r = 20 m.
        // Tangent half-angle asin(20/100); the passing angle α = 2 asin(0.2), and the waypoint is the
        // intersection of the tangents, on the bisector at r / cos(α/2) from the centre.
        let (a, c, w) = (Vec2::new(-100.0, 0.0), Vec2::zeros(), Vec2::new(100.0, 0.0));
        let alpha = 2.0 * (0.2_f64).asin();
        let want = 20.0 / (alpha / 2.0).cos();
        let p = pass_waypoints(
            a,
            w,
            &[c],
            20.0,
            Side::Starboard,
            0.75 * std::f64::consts::PI,
        );
        assert_eq!(p.count, 1);
        assert!(close(p.angle, alpha, 1e-12));
        assert!(close(p.points[0].x, 0.0, 1e-9) && close(p.points[0].y, want, 1e-9));
        // Starboard pass goes east (right of a north-going own ship); port pass west.
        let q = pass_waypoints(a, w, &[c], 20.0, Side::Port, 0.75 * std::f64::consts::PI);
        assert!(close(q.points[0].y, -want, 1e-9));
    }

    #[test]
    fn wide_passing_angle_gives_two_waypoints_round_the_circle() {
        // Next waypoint close beside the own ship, obstacle ahead: the starboard route wraps round
        // almost the whole circle (α > 3π/4).
        let (a, c, w) = (
            Vec2::new(0.0, 0.0),
            Vec2::new(60.0, 0.0),
            Vec2::new(0.0, -30.0),
        );
        let p = pass_waypoints(
            a,
            w,
            &[c],
            20.0,
            Side::Starboard,
            0.75 * std::f64::consts::PI,
        );
        assert_eq!(p.count, 2);
        assert!(p.angle > 0.75 * std::f64::consts::PI);
        let poly = [a, p.points[0], p.points[1], w];
        for s in poly.windows(2) {
            assert!(segment_distance(s[0], s[1], c) >= 20.0 - 1e-9);
        }
        // The middle leg is tangent to the circle.
        let mid = p.points[1] - p.points[0];
        let dist = cross(mid, c - p.points[0]).abs() / mid.norm();
        assert!(close(dist, 20.0, 1e-9));
        // The first leg turns to starboard (east).
        assert!(cross(c - a, p.points[0] - a) > 0.0);
    }

    #[test]
    fn two_circles_are_both_cleared() {
        // Overtaking: present and CPA positions 80 m apart on the own ship's track.
        let a = Vec2::new(-70.0, 0.0);
        let centres = [Vec2::zeros(), Vec2::new(80.0, 0.0)];
        let w = Vec2::new(400.0, 0.0);
        let p = pass_waypoints(
            a,
            w,
            &centres,
            20.0,
            Side::Starboard,
            0.75 * std::f64::consts::PI,
        );
        assert!(p.count >= 1);
        let mut poly = vec![a];
        poly.extend_from_slice(p.waypoints());
        poly.push(w);
        for s in poly.windows(2) {
            for c in centres {
                assert!(segment_distance(s[0], s[1], c) >= 20.0 - 1e-9);
            }
        }
        assert!(p.points[0].y > 0.0);
    }

    #[test]
    fn clear_direct_route_on_the_right_side_needs_no_waypoint() {
        // Obstacle 50 m to port of the route: a starboard pass is already what the route does.
        let p = pass_waypoints(
            Vec2::new(-100.0, 0.0),
            Vec2::new(100.0, 0.0),
            &[Vec2::new(0.0, -50.0)],
            20.0,
            Side::Starboard,
            2.0,
        );
        assert_eq!(p.count, 0);
    }
}
