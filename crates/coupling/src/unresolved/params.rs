//! The settings of an [`UnresolvedCoupler`](super::UnresolvedCoupler) and what a step
//! reports.

use sluice_dem::WetCollisions;

use crate::drag::DragLaw;
use crate::void_fraction::{VoidFractionInfo, VoidFractionMethod};

/// Which way the coupling acts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// The fluid moves the particles; the particles do not act on the fluid (ε = 1, no
    /// reaction): dilute suspensions, tracer studies, and a check of the forces alone.
    OneWay,
    /// Both act on each other: the paper's model.
    TwoWay,
}

/// How the drag between fluid and particles is advanced in time (module docs, "Drag
/// treatment").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DragTreatment {
    /// Implicit in each DEM half kick and on the fluid's momentum diagonal (K): stable
    /// for any step.
    #[default]
    SemiImplicit,
    /// The drag `c_p (u_f^n − v_p^n)` of the start of the step held constant on both
    /// sides: forward Euler, unstable for `Δt > 2 m_eff/c_p`.
    Explicit,
}

/// The fluid forces a coupling applies besides the drag (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Forces {
    /// The pressure-gradient force `−V_p∇p` (model A) or the buoyancy (model B).
    pub pressure_gradient: bool,
    /// The added-mass coefficient `C_a` of equation (15) (½ for a sphere), `None` off.
    pub added_mass: Option<f64>,
    /// The capillary coefficient C of equation (16) (m² s⁻²... per unit of `∇γ`,
    /// `F = C m_p ∇γ`), `None` off.
    pub capillary: Option<f64>,
    /// The Saffman–Mei shear lift ([`crate::lift`]), from the slip and the fluid's
    /// vorticity at the particle; off by default (it matters for a particle slipping
    /// through a strong shear, as near walls and jets).
    pub lift: bool,
}

impl Default for Forces {
    fn default() -> Self {
        Forces {
            pressure_gradient: true,
            added_mass: Some(0.5),
            capillary: None,
            lift: false,
        }
    }
}

/// The settings of an [`UnresolvedCoupler`](super::UnresolvedCoupler).
#[derive(Debug)]
pub struct CouplingParams {
    /// The drag law.
    pub drag: Box<dyn DragLaw>,
    /// How particles map to cells: the kernel of the void fraction, the gather and the
    /// spread.
    pub void_fraction: VoidFractionMethod,
    /// The floor ε_min of the void fraction, equation (6).
    pub min_void_fraction: f64,
    /// The other forces.
    pub forces: Forces,
    /// One-way or two-way.
    pub direction: Direction,
    /// Semi-implicit (default) or explicit drag (module docs, "Drag treatment").
    pub drag_treatment: DragTreatment,
    /// The wet-collision model of the DEM contacts (Legendre et al. 2006,
    /// [`sluice_dem::contact::wet`]), `None` off: each contact's restitution becomes
    /// e_dry exp(−β/St) of its impact Stokes number, with the viscosity and density of
    /// the fluid gathered at each particle every step.
    pub wet_collisions: Option<WetCollisions>,
}

/// What the last coupled step did, for a run's diagnostics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CouplingInfo {
    /// The void fraction of [`Coupler::to_fluid`](crate::Coupler::to_fluid) (the volume its floor moved).
    pub void_fraction: VoidFractionInfo,
    /// Largest drag coefficient `K/(ρ ε)` over the faces (s⁻¹): the inverse of the
    /// fluid's drag relaxation time.
    pub max_drag_rate: f64,
    /// The drag force on the fluid summed over the faces (N).
    pub drag_on_fluid: [f64; 3],
}
