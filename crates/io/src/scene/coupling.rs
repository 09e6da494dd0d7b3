//! Fluid–particle coupling choices (Li & Li 2017, equations (6) and (11)–(16)).

use serde::{Deserialize, Serialize};

use super::check::Checker;

/// Drag correlation β(ε, Re).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum DragLaw {
    /// Du Plessis & Masliyah (1991), the paper's equations (11)–(14). The default.
    #[default]
    DuPlessisMasliyah,
    /// Di Felice (1994).
    DiFelice,
    /// Gidaspow (1994): Ergun for ε < 0.8, Wen & Yu above.
    GidaspowErgunWenYu,
    /// Schiller & Naumann (1933) single-sphere drag, no void-fraction correction.
    SchillerNaumann,
}

/// How the void fraction ε of a cell is computed from the particles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum VoidFractionMethod {
    /// Exact sphere–cell overlap volumes. The default.
    #[default]
    ExactOverlap,
    /// Each particle's whole volume in the cell holding its centre.
    Centroid,
}

/// Coupling choices. Every field has a default, so `coupling: ()` (or leaving the
/// section out) gives the paper's model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Coupling {
    /// Drag law. Default `DuPlessisMasliyah`.
    pub drag: DragLaw,
    /// Added-mass force, equation (15). Default `true`.
    pub added_mass: bool,
    /// Pressure-gradient (buoyancy) force on particles. Default `true`.
    pub pressure_gradient: bool,
    /// Capillary coefficient C of equation (16), F_i = C m_p ∇γ (m²/s²). Default: none
    /// (no capillary force).
    pub capillary: Option<f64>,
    /// Void-fraction method. Default `ExactOverlap`.
    pub void_fraction: VoidFractionMethod,
    /// Lower bound ε_min of the void fraction, equation (6). Default 0.3.
    pub min_void_fraction: f64,
}

impl Default for Coupling {
    fn default() -> Self {
        Coupling {
            drag: DragLaw::default(),
            added_mass: true,
            pressure_gradient: true,
            capillary: None,
            void_fraction: VoidFractionMethod::default(),
            min_void_fraction: 0.3,
        }
    }
}

impl Coupling {
    pub(crate) fn check(&self, c: &mut Checker) {
        let e = self.min_void_fraction;
        if !(e > 0.0 && e < 1.0) {
            c.error(
                "min_void_fraction",
                format!("{e} is not allowed; expected a void fraction in (0, 1)"),
            );
        }
        if let Some(cap) = self.capillary {
            c.finite("capillary", cap, "capillary coefficient in m²/s²");
        }
    }
}
