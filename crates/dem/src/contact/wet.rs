//! Wet (immersed) collisions: the restitution of a contact in a viscous fluid from its
//! impact Stokes number (Legendre, Zenit, Daniel & Guiraud 2006, Chem. Eng. Sci.
//! 61:3543, fitted to the sphere–wall data of Joseph et al. 2001, J. Fluid Mech.
//! 433:329, and Gondret et al. 2002, Phys. Fluids 14:643):
//!
//! e_wet / e_dry = exp(−β / St),  β = 35,  and no rebound below St_c ≈ 10,
//!
//! with the Stokes number of Legendre et al., the particle's inertia *with its added
//! mass* over the viscous force of the draining film:
//!
//! St = (ρ_p + C_M ρ_f) U d / (9 μ),  C_M = ½,
//!
//! U the normal approach speed at impact, d the diameter, ρ_f and μ the surrounding
//! fluid's density and viscosity. Legendre et al. introduced the added mass so that
//! drops (ρ_p ≈ ρ_f) and solid spheres collapse onto one curve, and β = 35 was fitted
//! with it; the plain St = ρ_p U d/(9μ) of Joseph and Gondret is smaller by
//! ρ_p/(ρ_p + ½ρ_f) (0.83 for glass in water), so using it with β = 35 would move the
//! curve by that factor in St. The added-mass form is therefore the one used here.
//!
//! A pair of particles is reduced to an equivalent sphere–wall impact as in Yang & Hunt
//! (2006, Phys. Fluids 18:121506) and Kempe & Fröhlich (2012, J. Fluid Mech. 709:445):
//! St = m* U / (6π μ R*²), with the reduced effective mass m* = m₁m₂/(m₁ + m₂) of the two
//! bodies' masses plus added masses (m_i + C_M ρ_f V_i) and the reduced radius
//! R* = R₁R₂/(R₁ + R₂). Against a wall (m₂, R₂ → ∞) it is the sphere's St above.
//!
//! The restitution of a contact is fixed when it starts, from U at its first step of
//! overlap, and kept until it ends: the damping coefficient (α of Tsuji or ζ of the
//! linear dashpot, [`crate::contact::damping`]) of that restitution is looked up once
//! per contact in a [`CoefficientTable`] built from the same clipped-oscillator
//! restitution functions the dry coefficients are solved with. Below St_c the model has
//! no rebound; a dashpot of finite coefficient cannot reach e = 0, so the contact takes
//! the coefficient of [`NO_REBOUND_RESTITUTION`], which leaves a rebound of 1 % of the
//! impact speed (a bead then rises 10⁻⁴ of its drop height, and its next contact is
//! slower still).
//!
//! Units: viscosity Pa s, densities kg/m³, speeds m/s, lengths m, masses kg.

use super::DampingModel;
use super::damping::{linear_restitution, tsuji_restitution};
use crate::{DemError, PairProperties};

/// The restitution a contact below the critical Stokes number takes: "no rebound" with a
/// dashpot of finite coefficient (module docs). 0.01 keeps the Tsuji α ≈ 10.3, so the
/// dashpot stays well inside the explicit step's stability at the default 25 steps a
/// contact.
pub const NO_REBOUND_RESTITUTION: f64 = 0.01;

/// The slot value of a contact that has not started (no damping fixed yet).
pub(crate) const NOT_STARTED: f64 = -1.0;

/// The parameters of the Legendre et al. (2006) wet-restitution model (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WetCollisions {
    /// β of e_wet/e_dry = exp(−β/St) (1); 35 (Legendre et al. 2006).
    pub beta: f64,
    /// Critical Stokes number St_c below which there is no rebound (1); 10 (Joseph et
    /// al. 2001; Gondret et al. 2002).
    pub critical_stokes: f64,
    /// Added-mass coefficient C_M of the Stokes number (1); ½ for a sphere.
    pub added_mass_coefficient: f64,
}

impl Default for WetCollisions {
    fn default() -> Self {
        WetCollisions::legendre_2006()
    }
}

impl WetCollisions {
    /// β = 35, St_c = 10, C_M = ½ (Legendre et al. 2006).
    pub fn legendre_2006() -> WetCollisions {
        WetCollisions {
            beta: 35.0,
            critical_stokes: 10.0,
            added_mass_coefficient: 0.5,
        }
    }

    /// Checks every parameter is finite and ≥ 0.
    pub fn validate(&self) -> Result<(), DemError> {
        for (name, v) in [
            ("wet beta", self.beta),
            ("wet critical_stokes", self.critical_stokes),
            ("wet added_mass_coefficient", self.added_mass_coefficient),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(DemError::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be finite and ≥ 0",
                });
            }
        }
        Ok(())
    }

    /// The impact Stokes number St = m* U/(6π μ R*²) of a contact with reduced effective
    /// mass `m_star` (kg, added masses included), reduced radius `r_star` (m) and
    /// approach speed `speed` (m/s) in a fluid of viscosity `viscosity` (Pa s); infinite
    /// in an inviscid fluid. For a sphere against a wall it is (ρ_p + C_M ρ_f) U d/(9μ).
    pub fn stokes(m_star: f64, r_star: f64, speed: f64, viscosity: f64) -> f64 {
        if viscosity <= 0.0 {
            return f64::INFINITY;
        }
        m_star * speed / (6.0 * std::f64::consts::PI * viscosity * r_star * r_star)
    }

    /// The mass plus added mass m + C_M ρ_f V (kg) of a sphere of mass `mass` and radius
    /// `radius` in a fluid of density `fluid_density`.
    pub fn effective_mass(&self, mass: f64, radius: f64, fluid_density: f64) -> f64 {
        let volume = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
        mass + self.added_mass_coefficient * fluid_density * volume
    }

    /// e_wet/e_dry = exp(−β/St) for St ≥ St_c, 0 below (no rebound).
    pub fn restitution_ratio(&self, stokes: f64) -> f64 {
        if stokes < self.critical_stokes {
            0.0
        } else {
            (-self.beta / stokes).exp()
        }
    }
}

/// The damping coefficient (α or ζ) against the restitution e of one damping model, on
/// e ∈ [[`NO_REBOUND_RESTITUTION`], 1]: e(c) of the clipped oscillator
/// ([`tsuji_restitution`], [`linear_restitution`]) tabulated on a grid of c, then
/// inverted by monotone cubic Hermite interpolation of c against ln e (Fritsch &
/// Carlson 1980, SIAM J. Numer. Anal. 17:238, with harmonic-mean slopes; e is monotone
/// in c). The solve of [`DampingModel::coefficient`] bisects the same e(c) and costs
/// about 40 integrations; a contact's lookup costs a binary search.
#[derive(Clone, Debug, PartialEq)]
pub struct CoefficientTable {
    /// Coefficients c_k, increasing from 0.
    coefficient: Vec<f64>,
    /// ln e(c_k), decreasing from 0.
    log_restitution: Vec<f64>,
    /// dc/d(ln e) at each point.
    slope: Vec<f64>,
}

/// Grid points of a [`CoefficientTable`]: the interpolation error in e is below 10⁻⁵
/// (a test compares the table with the clipped oscillator).
const TABLE_POINTS: usize = 64;

impl CoefficientTable {
    /// The table of `model`; refused for [`DampingModel::None`], whose restitution is 1
    /// whatever the coefficient.
    pub fn new(model: DampingModel) -> Result<CoefficientTable, DemError> {
        let restitution: fn(f64) -> f64 = match model {
            DampingModel::Tsuji => tsuji_restitution,
            DampingModel::LinearViscous => linear_restitution,
            DampingModel::None => {
                return Err(DemError::Unsupported(
                    "wet collisions change the restitution through the dashpot; damping `none` has none".into(),
                ));
            }
        };
        // The grid ends at the first power of two whose restitution is below the
        // no-rebound one (16 for Tsuji).
        let mut top = 1.0;
        while restitution(top) > NO_REBOUND_RESTITUTION {
            top *= 2.0;
        }
        // Quadratic spacing: the points crowd where e(c) is steepest, near c = 0.
        let mut coefficient = Vec::with_capacity(TABLE_POINTS);
        let mut log_restitution = Vec::with_capacity(TABLE_POINTS);
        for k in 0..TABLE_POINTS {
            let s = k as f64 / (TABLE_POINTS - 1) as f64;
            let c = top * s * s;
            coefficient.push(c);
            log_restitution.push(if k == 0 { 0.0 } else { restitution(c).ln() });
        }
        let secant = |k: usize| {
            (coefficient[k + 1] - coefficient[k]) / (log_restitution[k + 1] - log_restitution[k])
        };
        let n = TABLE_POINTS;
        let slope = (0..n)
            .map(|k| match k {
                0 => secant(0),
                k if k == n - 1 => secant(n - 2),
                k => {
                    let (d0, d1) = (secant(k - 1), secant(k));
                    // Both secants are negative (c rises as ln e falls): the harmonic mean
                    // keeps the interpolant monotone.
                    if d0 * d1 <= 0.0 {
                        0.0
                    } else {
                        2.0 / (1.0 / d0 + 1.0 / d1)
                    }
                }
            })
            .collect();
        Ok(CoefficientTable {
            coefficient,
            log_restitution,
            slope,
        })
    }

    /// The coefficient of restitution `e`, clamped to [[`NO_REBOUND_RESTITUTION`], 1].
    pub fn coefficient(&self, e: f64) -> f64 {
        let l = e.clamp(NO_REBOUND_RESTITUTION, 1.0).ln();
        let t = &self.log_restitution;
        // First grid point whose ln e is at or below l (t decreases).
        let k = t.partition_point(|&x| x > l).clamp(1, t.len() - 1);
        let (l0, l1) = (t[k - 1], t[k]);
        let (c0, c1) = (self.coefficient[k - 1], self.coefficient[k]);
        let (m0, m1) = (self.slope[k - 1], self.slope[k]);
        let h = l1 - l0;
        if h == 0.0 {
            return c1;
        }
        // Cubic Hermite basis on [l0, l1].
        let s = (l - l0) / h;
        let (s2, s3) = (s * s, s * s * s);
        (2.0 * s3 - 3.0 * s2 + 1.0) * c0
            + (s3 - 2.0 * s2 + s) * h * m0
            + (-2.0 * s3 + 3.0 * s2) * c1
            + (s3 - s2) * h * m1
    }
}

/// The wet model of a world: its parameters and the coefficient table of its damping.
#[derive(Clone, Debug)]
pub(crate) struct WetModel {
    pub(crate) params: WetCollisions,
    pub(crate) table: CoefficientTable,
}

impl WetModel {
    /// The damping coefficient of a contact of the pair `pair` that starts now, with
    /// reduced effective mass `m_star` (kg, the Stokes number's added mass C_M ρ_f V
    /// included), reduced radius `r_star` (m), approach speed `speed` ≥ 0 (m/s) and
    /// viscosity `mu` (Pa s): that of e_dry exp(−β/St) (the pair's own where St = ∞),
    /// times √(m*_in/m*) with m*_in/m* = `inertia_ratio`, the reduced mass the DEM
    /// accelerates (with the coupling's added masses m_a, `fluid_terms_mut`) over the
    /// reduced mass the contact law's dashpot is scaled by: the dashpot
    /// c √(m* k) δ^{1/4} then has the coefficient c √(m*_in/m*) of the oscillator whose
    /// inertia is m*_in, and the contact rebounds at the chosen e.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn coefficient(
        &self,
        pair: &PairProperties,
        m_star: f64,
        r_star: f64,
        speed: f64,
        mu: f64,
        inertia_ratio: f64,
    ) -> f64 {
        let st = WetCollisions::stokes(m_star, r_star, speed, mu);
        let c = if st == f64::INFINITY {
            pair.damping
        } else {
            self.table
                .coefficient(pair.restitution * self.params.restitution_ratio(st))
        };
        c * inertia_ratio.sqrt()
    }
}
