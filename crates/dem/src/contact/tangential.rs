//! Tangential force with an incremental spring history and a Coulomb cap.
//!
//! **Mindlin** no-slip stiffness (Mindlin 1949; Mindlin & Deresiewicz 1953, J. Appl. Mech.
//! 20:327): k_t = 8 G* √(R* δ) (N/m). Spring history ξ (m) per contact, as in Cundall &
//! Strack (1979) and LAMMPS `tangential mindlin`: each step ξ is rotated into the current
//! contact plane (its component along n removed, its length kept), then incremented by
//! v_t Δt; the force is F_t = −k_t ξ − c_t v_t, capped at |F_t| ≤ μ F_n; at the cap the
//! stored spring is rescaled to ξ = −(F_t + c_t v_t)/k_t so that it stays consistent with
//! the force it gives. The **linear history** variant uses a constant k_t (N/m), for the
//! linear normal spring. Tangential damping c_t is `damping_ratio` × the normal dashpot
//! coefficient (0 = off).

use crate::{DemError, Vec3};

/// The tangential sub-model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TangentialModel {
    /// No tangential force (frictionless).
    None,
    /// Mindlin k_t = 8 G* √(R* δ), history, Coulomb cap.
    Mindlin {
        /// c_t / c_n, the tangential dashpot relative to the normal one (0 = off).
        damping_ratio: f64,
    },
    /// Constant k_t = `stiffness_ratio` × k_n (linear normal spring), history, Coulomb cap.
    LinearHistory {
        /// k_t / k_n.
        stiffness_ratio: f64,
        /// c_t / c_n (0 = off).
        damping_ratio: f64,
    },
}

/// Keywords accepted by [`TangentialModel::from_keyword`].
pub const TANGENTIAL_KEYWORDS: &str = "none, mindlin, linear_history";

impl TangentialModel {
    /// Builds the model from its keyword; `linear_history` takes k_t/k_n = 2/7 (the ratio
    /// that makes normal and tangential periods of a solid sphere match).
    pub fn from_keyword(keyword: &str, damping_ratio: f64) -> Result<TangentialModel, DemError> {
        if !(damping_ratio.is_finite() && damping_ratio >= 0.0) {
            return Err(DemError::InvalidParameter {
                name: "tangential damping ratio",
                value: damping_ratio,
                reason: "must be finite and ≥ 0",
            });
        }
        match keyword {
            "none" => Ok(TangentialModel::None),
            "mindlin" => Ok(TangentialModel::Mindlin { damping_ratio }),
            "linear_history" => Ok(TangentialModel::LinearHistory {
                stiffness_ratio: 2.0 / 7.0,
                damping_ratio,
            }),
            _ => Err(DemError::UnknownKeyword {
                kind: "tangential",
                keyword: keyword.into(),
                expected: TANGENTIAL_KEYWORDS,
            }),
        }
    }

    /// Tangential stiffness k_t (N/m) and dashpot c_t (N s/m) at overlap `delta`, given
    /// the normal stiffness constant `k_n` and normal dashpot `c_n`.
    #[inline]
    pub fn stiffness(
        &self,
        g_star: f64,
        r_star: f64,
        delta: f64,
        k_n: f64,
        c_n: f64,
    ) -> (f64, f64) {
        match *self {
            TangentialModel::None => (0.0, 0.0),
            TangentialModel::Mindlin { damping_ratio } => {
                (8.0 * g_star * (r_star * delta).sqrt(), damping_ratio * c_n)
            }
            TangentialModel::LinearHistory {
                stiffness_ratio,
                damping_ratio,
            } => (stiffness_ratio * k_n, damping_ratio * c_n),
        }
    }

    /// Whether the model carries a force at all.
    #[inline]
    pub fn is_active(&self) -> bool {
        !matches!(self, TangentialModel::None)
    }
}

/// The tangential kernel: updates the spring `history` and returns the force on the
/// first body (N). `n` is the unit normal (towards the first body), `v_t` the tangential
/// velocity of the first body's contact point relative to the second (m/s), `f_n` ≥ 0 the
/// normal force (N), `mu` the friction coefficient, `dt` the step (s).
// A stateless kernel takes every input explicitly (STYLE: LAMMPS GRANULAR sub-models).
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn tangential_force(
    k_t: f64,
    c_t: f64,
    mu: f64,
    f_n: f64,
    n: &Vec3,
    v_t: &Vec3,
    dt: f64,
    history: &mut Vec3,
) -> Vec3 {
    let len2 = history.norm_squared();
    if len2 > 0.0 {
        let along = history.dot(n);
        let mut rotated = *history - n * along;
        let r2 = rotated.norm_squared();
        if r2 > 0.0 {
            rotated *= (len2 / r2).sqrt();
        }
        *history = rotated;
    }
    *history += v_t * dt;
    let mut f = -(*history * k_t) - v_t * c_t;
    let f_max = mu * f_n;
    let f2 = f.norm_squared();
    if f2 > f_max * f_max {
        if f2 > 0.0 {
            f *= f_max / f2.sqrt();
        }
        *history = if k_t > 0.0 {
            -(f + v_t * c_t) / k_t
        } else {
            Vec3::zeros()
        };
    }
    f
}
