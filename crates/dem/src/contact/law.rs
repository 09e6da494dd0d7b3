//! A contact law composed of four stateless sub-models (normal, damping, tangential,
//! rolling), chosen once from keywords, in the manner of LAMMPS `pair granular`.
//!
//! Total normal force F_n = max(0, F_e(δ) + c_n δ̇) (N): elastic plus dashpot, clipped at
//! zero so a contact never pulls (Cundall & Strack 1979; Tsuji et al. 1992). The same law
//! serves particle–particle and particle–wall contacts; a wall is a body with infinite
//! mass and radius (m* = m, R* = R of the particle).

use super::{DampingModel, NormalModel, RollingModel, TangentialModel, tangential_force};
use crate::{DemError, PairProperties, Vec3};

/// The composed contact law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactLaw {
    /// Normal elastic sub-model.
    pub normal: NormalModel,
    /// Normal damping sub-model.
    pub damping: DampingModel,
    /// Tangential sub-model.
    pub tangential: TangentialModel,
    /// Rolling-resistance sub-model.
    pub rolling: RollingModel,
}

/// The geometric and kinematic inputs of one contact, all explicit.
#[derive(Clone, Copy, Debug)]
pub struct ContactInput {
    /// Unit normal, pointing from the second body towards the first.
    pub normal: Vec3,
    /// Overlap δ > 0 (m).
    pub overlap: f64,
    /// Velocity of the first body's contact point relative to the second's (m/s).
    pub relative_velocity: Vec3,
    /// ω₁ − ω₂ (rad/s).
    pub relative_omega: Vec3,
    /// Effective radius R* (m).
    pub r_star: f64,
    /// Effective mass m* (kg).
    pub m_star: f64,
    /// Effective moment of inertia for rolling (kg m²).
    pub i_star: f64,
    /// Time step (s).
    pub dt: f64,
}

/// Force and torques of one contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactOutput {
    /// Force on the first body (N); the second receives its opposite.
    pub force: Vec3,
    /// Tangential force on the first body (N), part of `force`, for the torques.
    pub tangential_force: Vec3,
    /// Rolling torque on the first body (N m); the second receives its opposite.
    pub rolling_torque: Vec3,
}

impl ContactLaw {
    /// Hertz + Tsuji + Mindlin (no tangential damping), no rolling resistance: the law
    /// of Li & Li (2017, *Particuology*, "Implementation and validation of a
    /// volume-of-fluid and discrete-element-method combined solver in OpenFOAM").
    pub fn hertz_mindlin() -> ContactLaw {
        ContactLaw {
            normal: NormalModel::Hertz,
            damping: DampingModel::Tsuji,
            tangential: TangentialModel::Mindlin { damping_ratio: 0.0 },
            rolling: RollingModel::None,
        }
    }

    /// Checks the pairing of sub-models: Tsuji damping needs Hertz, the linear dashpot
    /// the linear spring, Mindlin stiffness Hertz.
    pub fn new(
        normal: NormalModel,
        damping: DampingModel,
        tangential: TangentialModel,
        rolling: RollingModel,
    ) -> Result<ContactLaw, DemError> {
        let hertz = matches!(normal, NormalModel::Hertz);
        match (hertz, damping) {
            (false, DampingModel::Tsuji) => {
                return Err(DemError::Unsupported(
                    "Tsuji damping needs the Hertz normal model".into(),
                ));
            }
            (true, DampingModel::LinearViscous) => {
                return Err(DemError::Unsupported(
                    "the linear dashpot gives the chosen restitution only with the linear spring; use tsuji".into(),
                ));
            }
            _ => {}
        }
        match (hertz, tangential) {
            (false, TangentialModel::Mindlin { .. }) => {
                return Err(DemError::Unsupported(
                    "Mindlin stiffness needs the Hertz normal model".into(),
                ));
            }
            (true, TangentialModel::LinearHistory { .. }) => {
                return Err(DemError::Unsupported(
                    "linear_history tangential needs the linear normal model".into(),
                ));
            }
            _ => {}
        }
        Ok(ContactLaw {
            normal,
            damping,
            tangential,
            rolling,
        })
    }

    /// Builds the law from keywords (the keyword → constructor table of each
    /// sub-model); `linear_stiffness` (N/m) is used by `linear` only.
    pub fn from_keywords(
        normal: &str,
        damping: &str,
        tangential: &str,
        rolling: &str,
        linear_stiffness: f64,
    ) -> Result<ContactLaw, DemError> {
        ContactLaw::new(
            NormalModel::from_keyword(normal, linear_stiffness)?,
            DampingModel::from_keyword(damping)?,
            TangentialModel::from_keyword(tangential, 0.0)?,
            RollingModel::from_keyword(rolling)?,
        )
    }

    /// Evaluates the contact; `history` is the tangential spring of this contact.
    #[inline(always)]
    pub fn evaluate(
        &self,
        p: &PairProperties,
        c: &ContactInput,
        history: &mut Vec3,
    ) -> ContactOutput {
        let n = c.normal;
        let k = self.normal.stiffness(c.r_star, p.e_star);
        let f_e = self.normal.force(k, c.overlap);
        let c_n = self.damping.dashpot(p.damping, c.m_star, k, c.overlap);
        let vn = c.relative_velocity.dot(&n);
        // δ̇ = −v_rel·n: positive while approaching.
        let f_n = (f_e - c_n * vn).max(0.0);
        let mut f_t = Vec3::zeros();
        if self.tangential.is_active() {
            let v_t = c.relative_velocity - n * vn;
            let (k_t, c_t) = self
                .tangential
                .stiffness(p.g_star, c.r_star, c.overlap, k, c_n);
            f_t = tangential_force(k_t, c_t, p.sliding_friction, f_n, &n, &v_t, c.dt, history);
        }
        let rolling_torque = self.rolling.torque(
            p.rolling_friction,
            c.r_star,
            f_n,
            &n,
            &c.relative_omega,
            c.i_star,
            c.dt,
        );
        ContactOutput {
            force: n * f_n + f_t,
            tangential_force: f_t,
            rolling_torque,
        }
    }

    /// Elastic energy stored in the normal spring at overlap `delta` (J).
    #[inline]
    pub fn normal_energy(&self, p: &PairProperties, r_star: f64, delta: f64) -> f64 {
        let k = self.normal.stiffness(r_star, p.e_star);
        self.normal.energy(k, delta)
    }
}
