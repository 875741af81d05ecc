//! Closest point of approach (thesis §3.6, eqs. 3.27-3.28).
//!
//! `t_CPA = −(p_A − p_B)·(v_A − v_B) / ‖v_A − v_B‖²` (0 when `‖v_A − v_B‖ ≤ ε`) and
//! `d_CPA = ‖(p_A + v_A t_CPA) − (p_B + v_B t_CPA)‖`. The thesis prints eq. 3.27 without the leading
//! minus sign; with it, `t_CPA > 0` for vessels that are closing, as its text and eq. 3.34 require.

use crate::frame::Vec2;

/// Relative speeds below this `[m/s]` count as "no relative motion" (`t_CPA = 0`).
pub const EPS_REL_SPEED: f64 = 1e-9;

/// Time `[s]` and distance `[m]` of the closest point of approach between two constant-velocity points.
/// `t_CPA` is negative when the closest approach lies in the past.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cpa {
    pub t_cpa: f64,
    pub d_cpa: f64,
}

/// CPA of A (position `pa`, velocity `va`) and B (`pb`, `vb`).
#[inline]
pub fn cpa(pa: Vec2, va: Vec2, pb: Vec2, vb: Vec2) -> Cpa {
    let dp = pa - pb;
    let dv = va - vb;
    let dv2 = dv.norm_squared();
    let t_cpa = if dv2.sqrt() <= EPS_REL_SPEED {
        0.0
    } else {
        -dp.dot(&dv) / dv2
    };
    let d_cpa = (dp + dv * t_cpa).norm();
    Cpa { t_cpa, d_cpa }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_on_with_lateral_offset() {
        // A at origin going north at 5 m/s, B 1000 m north and 30 m east going south at 5 m/s:
        // they close at 10 m/s, so t_CPA = 100 s, d_CPA = 30 m.
        let c = cpa(
            Vec2::zeros(),
            Vec2::new(5.0, 0.0),
            Vec2::new(1000.0, 30.0),
            Vec2::new(-5.0, 0.0),
        );
        assert!((c.t_cpa - 100.0).abs() < 1e-12);
        assert!((c.d_cpa - 30.0).abs() < 1e-12);
    }

    #[test]
    fn opening_vessels_have_negative_tcpa_and_equal_velocities_zero() {
        let c = cpa(
            Vec2::zeros(),
            Vec2::new(-1.0, 0.0),
            Vec2::new(100.0, 0.0),
            Vec2::new(1.0, 0.0),
        );
        assert!(c.t_cpa < 0.0);
        let c = cpa(
            Vec2::zeros(),
            Vec2::new(3.0, 4.0),
            Vec2::new(30.0, 40.0),
            Vec2::new(3.0, 4.0),
        );
        assert_eq!(c.t_cpa, 0.0);
        assert!((c.d_cpa - 50.0).abs() < 1e-12);
    }
}
