//! Normal elastic force, a stateless kernel of the overlap δ (m).
//!
//! - **Hertz** (Hertz 1882; Johnson 1985, *Contact Mechanics*, eq. 4.23):
//!   F_n = (4/3) E* √R* δ^{3/2} (N). Its tangent stiffness is dF_n/dδ = 2 E* √(R* δ)
//!   (N/m); the *Tsuji stiffness* used by the damping, k_n = (4/3) E* √R* (N/m^{3/2}),
//!   is the constant in F_n = k_n δ^{3/2} (Tsuji, Tanaka & Ishida 1992, Powder Technol.
//!   71:239). Stored energy (2/5) k_n δ^{5/2} (J).
//! - **Linear spring** (Cundall & Strack 1979, Géotechnique 29:47): F_n = k δ with a
//!   constant k (N/m); energy ½ k δ².
//!
//! The force is repulsive for δ > 0 and zero otherwise.

use crate::DemError;

/// The normal elastic sub-model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NormalModel {
    /// Hertz: F = (4/3) E* √R* δ^{3/2}.
    Hertz,
    /// Linear spring F = k δ with `stiffness` k (N/m).
    Linear {
        /// Spring constant k (N/m).
        stiffness: f64,
    },
}

/// Keywords accepted by [`NormalModel::from_keyword`].
pub const NORMAL_KEYWORDS: &str = "hertz, linear";

impl NormalModel {
    /// Builds the model from its keyword; `stiffness` is used by `linear` only.
    pub fn from_keyword(keyword: &str, stiffness: f64) -> Result<NormalModel, DemError> {
        match keyword {
            "hertz" => Ok(NormalModel::Hertz),
            "linear" => {
                if !(stiffness.is_finite() && stiffness > 0.0) {
                    return Err(DemError::InvalidParameter {
                        name: "linear stiffness",
                        value: stiffness,
                        reason: "must be finite and > 0",
                    });
                }
                Ok(NormalModel::Linear { stiffness })
            }
            _ => Err(DemError::UnknownKeyword {
                kind: "normal",
                keyword: keyword.into(),
                expected: NORMAL_KEYWORDS,
            }),
        }
    }

    /// The stiffness constant: (4/3) E* √R* (N/m^{3/2}) for Hertz, k (N/m) for linear.
    #[inline]
    pub fn stiffness(&self, r_star: f64, e_star: f64) -> f64 {
        match *self {
            NormalModel::Hertz => 4.0 / 3.0 * e_star * r_star.sqrt(),
            NormalModel::Linear { stiffness } => stiffness,
        }
    }

    /// Elastic force magnitude (N) for overlap `delta` and stiffness constant `k`
    /// from [`NormalModel::stiffness`].
    #[inline]
    pub fn force(&self, k: f64, delta: f64) -> f64 {
        if delta <= 0.0 {
            return 0.0;
        }
        match self {
            NormalModel::Hertz => k * delta * delta.sqrt(),
            NormalModel::Linear { .. } => k * delta,
        }
    }

    /// Stored elastic energy (J) at overlap `delta`.
    #[inline]
    pub fn energy(&self, k: f64, delta: f64) -> f64 {
        if delta <= 0.0 {
            return 0.0;
        }
        match self {
            NormalModel::Hertz => 0.4 * k * delta * delta * delta.sqrt(),
            NormalModel::Linear { .. } => 0.5 * k * delta * delta,
        }
    }
}
