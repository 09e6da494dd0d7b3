//! Rolling resistance: constant directional torque (model A of Ai, Chen, Rotter & Ooi
//! 2011, Powder Technol. 206:269): M_r = −μ_r R* F_n ω̂_r (N m), where ω_r is the relative
//! angular velocity ω₁ − ω₂ projected onto the contact plane (twisting excluded). A
//! constant torque would flip sign every step once rolling stops; the torque is
//! therefore capped at I_eff |ω_r| / Δt, the torque that stops the relative rolling in
//! one step (I_eff = I₁I₂/(I₁ + I₂), or I₁ against a wall).

use crate::{DemError, Vec3};

/// The rolling-resistance sub-model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RollingModel {
    /// No rolling resistance.
    None,
    /// Constant directional torque μ_r R* F_n.
    ConstantTorque,
}

/// Keywords accepted by [`RollingModel::from_keyword`].
pub const ROLLING_KEYWORDS: &str = "none, constant_torque";

impl RollingModel {
    /// Builds the model from its keyword.
    pub fn from_keyword(keyword: &str) -> Result<RollingModel, DemError> {
        match keyword {
            "none" => Ok(RollingModel::None),
            "constant_torque" | "cdt" => Ok(RollingModel::ConstantTorque),
            _ => Err(DemError::UnknownKeyword {
                kind: "rolling",
                keyword: keyword.into(),
                expected: ROLLING_KEYWORDS,
            }),
        }
    }

    /// Torque on the first body (N m); the second body receives its opposite.
    // A stateless kernel takes every input explicitly (STYLE: LAMMPS GRANULAR sub-models).
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn torque(
        &self,
        mu_r: f64,
        r_star: f64,
        f_n: f64,
        n: &Vec3,
        omega_rel: &Vec3,
        i_eff: f64,
        dt: f64,
    ) -> Vec3 {
        match self {
            RollingModel::None => Vec3::zeros(),
            RollingModel::ConstantTorque => {
                let w = omega_rel - n * omega_rel.dot(n);
                let wn = w.norm();
                if wn == 0.0 || mu_r == 0.0 {
                    return Vec3::zeros();
                }
                let m = (mu_r * r_star * f_n).min(i_eff * wn / dt);
                -w * (m / wn)
            }
        }
    }
}
