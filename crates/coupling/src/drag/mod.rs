//! Drag laws: the fluid–particle momentum-exchange coefficient β.
//!
//! Li & Li (2017), equation (11): the drag on particle p is
//!
//! F_d = V_p β / (1 − ε) · (u − u_p),
//!
//! with V_p the particle volume, ε the void fraction of the cell and β (kg m⁻³ s⁻¹) the
//! momentum-exchange coefficient of a drag law. A law is a pure function of the local
//! state ([`DragInput`]); the particle loop lives once, in the coupler, not per law.

mod du_plessis_masliyah;
mod schiller_naumann;

pub use du_plessis_masliyah::DuPlessisMasliyah;
pub use schiller_naumann::SchillerNaumann;

/// The local state a drag law sees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DragInput {
    /// Void (fluid) fraction ε of the cell, in (0, 1].
    pub void_fraction: f64,
    /// Fluid density ρ (kg/m³).
    pub density: f64,
    /// Fluid dynamic viscosity μ (Pa s).
    pub viscosity: f64,
    /// Particle diameter d_p (m).
    pub diameter: f64,
    /// Magnitude of the slip velocity |u − u_p| (m/s).
    pub slip: f64,
}

impl DragInput {
    /// Particle Reynolds number Re = ε ρ |u − u_p| d_p / μ.
    pub fn reynolds(&self) -> f64 {
        self.void_fraction * self.density * self.slip * self.diameter / self.viscosity
    }
}

/// A drag correlation.
pub trait DragLaw: Send + Sync + std::fmt::Debug {
    /// The momentum-exchange coefficient β (kg m⁻³ s⁻¹) of equation (11).
    fn beta(&self, s: &DragInput) -> f64;

    /// The drag force coefficient per unit slip velocity on one particle,
    /// V_p β / (1 − ε) (kg/s), so that F_d = `coefficient` · (u − u_p).
    fn coefficient(&self, s: &DragInput) -> f64 {
        let vp = std::f64::consts::PI / 6.0 * s.diameter.powi(3);
        vp * self.beta(s) / (1.0 - s.void_fraction)
    }
}

/// The steady settling speed of one sphere, where drag balances buoyant weight:
/// `coefficient(u) · u = V_p (ρ_p − ρ) g`. Found by bisection on `u` in (0, 1e3) m/s;
/// the drag force of every law here increases monotonically with `u`.
pub fn terminal_velocity(
    law: &dyn DragLaw,
    particle_density: f64,
    g: f64,
    mut s: DragInput,
) -> f64 {
    let vp = std::f64::consts::PI / 6.0 * s.diameter.powi(3);
    let weight = vp * (particle_density - s.density) * g;
    let (mut lo, mut hi) = (0.0f64, 1e3f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        s.slip = mid;
        if law.coefficient(&s) * mid > weight {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}
