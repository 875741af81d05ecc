//! The thesis's low-level speed and heading controllers (§5.2.3, eqs. 5.2-5.3).
//!
//! * Surge: `F_x = −X_u u − X_|u|u |u| u − X_uuu u³ − m r v + K_p,u m (u_d − u)` (feedback
//!   linearisation of the surge equation plus a P term).
//! * Heading: `l_r F_y = K_p,ψ I_z (Γ(ψ_d − ψ) + T_d,ψ (r_d − r))`, `r_d = 0`, `Γ` = wrap to `(−π, π]`.
//!
//! The forces are then clamped by the actuator limits (`VesselParams::tau_from_forces`).

use serde::{Deserialize, Serialize};

use crate::error::{check, Result};
use crate::frame::wrap_pi;
use crate::vessel::{VesselParams, VesselState};

/// Controller gains (thesis Table 5.3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControllerParams {
    /// Surge gain `K_p,u` `[1/s]`. Default 0.1.
    pub kp_u: f64,
    /// Heading gain `K_p,ψ` `[1/s]`. Default 5.0.
    pub kp_psi: f64,
    /// Heading derivative time `T_d,ψ` `[s]`. Default 1.0.
    pub td_psi: f64,
}

impl Default for ControllerParams {
    fn default() -> Self {
        ControllerParams {
            kp_u: 0.1,
            kp_psi: 5.0,
            td_psi: 1.0,
        }
    }
}

impl ControllerParams {
    pub fn validate(&self, prefix: &str) -> Result<()> {
        check::non_negative(&format!("{prefix}.kp_u"), self.kp_u)?;
        check::non_negative(&format!("{prefix}.kp_psi"), self.kp_psi)?;
        check::non_negative(&format!("{prefix}.td_psi"), self.td_psi)?;
        Ok(())
    }
}

/// A set-point for the low-level controller: desired surge speed `[m/s]` and heading `[rad]`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SetPoint {
    pub u_d: f64,
    pub psi_d: f64,
}

impl SetPoint {
    pub fn new(u_d: f64, psi_d: f64) -> Self {
        SetPoint { u_d, psi_d }
    }
}

/// Turns a set-point into the clamped force vector `τ = [F_x, F_y, l_r F_y]`.
#[inline]
pub fn control(
    vessel: &VesselParams,
    gains: &ControllerParams,
    s: &VesselState,
    sp: SetPoint,
) -> [f64; 3] {
    let (u, v, r) = (s.u, s.v, s.r);
    let fx = vessel.coriolis(u, v, r)[0]
        + vessel.damping(u, v, r)[0]
        + gains.kp_u * vessel.m * (sp.u_d - u);
    let r_d = 0.0;
    let n = gains.kp_psi * vessel.iz * (wrap_pi(sp.psi_d - s.psi) + gains.td_psi * (r_d - r));
    vessel.tau_from_forces(fx, n / vessel.actuator.l_r)
}
