//! The fluids: a liquid and/or a gas, and the surface tension between them.

use serde::{Deserialize, Serialize};

use super::check::Checker;

/// A Newtonian fluid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fluid {
    /// Density (kg/m³).
    pub density: f64,
    /// Dynamic viscosity (Pa s).
    pub viscosity: f64,
}

/// The fluids of the scene. With both a liquid and a gas the scene has a free surface
/// (VOF interface transport); with one of them it is single-phase; with neither it is
/// DEM only (particles in vacuum).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fluids {
    /// The liquid (γ = 1), if any. Default none.
    #[serde(default)]
    pub liquid: Option<Fluid>,
    /// The gas (γ = 0), if any. Default none.
    #[serde(default)]
    pub gas: Option<Fluid>,
    /// Surface tension σ of the liquid–gas interface (N/m). Default 0; needs both fluids.
    #[serde(default)]
    pub surface_tension: f64,
}

impl Fluids {
    pub(crate) fn check(&self, c: &mut Checker) {
        for (key, fluid) in [("liquid", &self.liquid), ("gas", &self.gas)] {
            if let Some(f) = fluid {
                c.at(key, |c| {
                    c.positive("density", f.density, "density in kg/m³");
                    c.positive("viscosity", f.viscosity, "dynamic viscosity in Pa s");
                });
            }
        }
        c.non_negative(
            "surface_tension",
            self.surface_tension,
            "surface tension in N/m",
        );
        if self.surface_tension > 0.0 && (self.liquid.is_none() || self.gas.is_none()) {
            c.error(
                "surface_tension",
                format!(
                    "{} N/m given but the scene has {}; expected both a liquid and a gas for an interface (or surface_tension: 0.0)",
                    self.surface_tension,
                    match (&self.liquid, &self.gas) {
                        (Some(_), None) => "a liquid only",
                        (None, Some(_)) => "a gas only",
                        _ => "no fluid",
                    }
                ),
            );
        }
        if let (Some(l), Some(g)) = (&self.liquid, &self.gas) {
            if l.density > 0.0 && g.density > 0.0 && l.density < g.density {
                c.error(
                    "liquid.density",
                    format!(
                        "{} kg/m³ is less than the gas density {} kg/m³; expected the liquid to be the denser fluid",
                        l.density, g.density
                    ),
                );
            }
        }
    }
}
