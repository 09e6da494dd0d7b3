//! Mixture properties of the gas–liquid fluid, Li & Li (2017) equations (4) and (5):
//!
//! ρ = γ ρ_l + (1 − γ) ρ_g,   μ = γ μ_l + (1 − γ) μ_g,
//!
//! with γ the liquid volume fraction of the *fluid* in a cell (not of the cell: the
//! solid fraction 1 − ε is accounted for separately by the void fraction ε).
//! Reference: L. Li, B. Li, Particuology 2017, doi:10.1016/j.partic.2017.09.004.

use sluice_mesh::Real;

/// One fluid: density (kg/m³) and dynamic viscosity (Pa s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fluid {
    /// Density ρ (kg/m³).
    pub density: Real,
    /// Dynamic viscosity μ (Pa s).
    pub viscosity: Real,
}

/// The two fluids of a VOF scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mixture {
    /// The liquid phase (γ = 1).
    pub liquid: Fluid,
    /// The gas phase (γ = 0).
    pub gas: Fluid,
}

impl Mixture {
    /// Mixture density ρ(γ), equation (4) (kg/m³).
    #[inline]
    pub fn density(&self, gamma: Real) -> Real {
        gamma * self.liquid.density + (1.0 - gamma) * self.gas.density
    }

    /// Mixture viscosity μ(γ), equation (5) (Pa s).
    #[inline]
    pub fn viscosity(&self, gamma: Real) -> Real {
        gamma * self.liquid.viscosity + (1.0 - gamma) * self.gas.viscosity
    }

    /// Density ratio ρ_l / ρ_g, the figure that decides how hard the interface is.
    pub fn density_ratio(&self) -> Real {
        self.liquid.density / self.gas.density
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WATER_AIR: Mixture = Mixture {
        liquid: Fluid {
            density: 998.2,
            viscosity: 1.002e-3,
        },
        gas: Fluid {
            density: 1.205,
            viscosity: 1.81e-5,
        },
    };

    #[test]
    fn pure_phases_and_midpoint() {
        assert_eq!(WATER_AIR.density(1.0), 998.2);
        assert_eq!(WATER_AIR.density(0.0), 1.205);
        assert!((WATER_AIR.density(0.5) - 0.5 * (998.2 + 1.205)).abs() < 1e-12);
        assert!((WATER_AIR.viscosity(0.25) - (0.25 * 1.002e-3 + 0.75 * 1.81e-5)).abs() < 1e-18);
        assert!((WATER_AIR.density_ratio() - 828.38).abs() < 0.01);
    }
}
