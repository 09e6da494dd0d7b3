//! Schiller & Naumann (1933) single-sphere drag in the Wen & Yu (1966) form, whose
//! voidage weighting ε^−2.65 corrects it for neighbouring particles:
//!
//! C_d = 24/Re (1 + 0.15 Re^0.687) for Re < 1000, 0.44 above,
//! β = ¾ C_d ε (1−ε) ρ |u − u_p| / d_p · ε^{−2.65}.
//!
//! At ε → 1 the force is the single-sphere drag C_d π d²/8 ρ |u−u_p|(u−u_p), the
//! reference for settling speeds (as in OpenFOAM's `SchillerNaumann`).

use super::{DragInput, DragLaw};

/// Schiller–Naumann drag with the Wen–Yu voidage exponent −2.65.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SchillerNaumann;

impl SchillerNaumann {
    /// The drag coefficient C_d at particle Reynolds number `re`.
    pub fn cd(re: f64) -> f64 {
        if re < 1000.0 {
            24.0 / re * (1.0 + 0.15 * re.powf(0.687))
        } else {
            0.44
        }
    }
}

impl DragLaw for SchillerNaumann {
    fn beta(&self, s: &DragInput) -> f64 {
        (1.0 - s.void_fraction) * self.coefficient(s)
            / (std::f64::consts::PI / 6.0 * s.diameter.powi(3))
    }

    fn coefficient(&self, s: &DragInput) -> f64 {
        let re = s.reynolds();
        if re <= 0.0 {
            // Stokes limit: C_d·Re → 24, force 3π μ d ε·slip.
            return 3.0
                * std::f64::consts::PI
                * s.viscosity
                * s.diameter
                * s.void_fraction.powf(-2.65);
        }
        let vp = std::f64::consts::PI / 6.0 * s.diameter.powi(3);
        0.75 * Self::cd(re) * s.void_fraction * s.density * s.slip / s.diameter
            * s.void_fraction.powf(-2.65)
            * vp
    }
}
