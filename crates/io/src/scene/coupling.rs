//! Fluid–particle coupling choices (Li & Li 2017, equations (6) and (11)–(16)).

use serde::{Deserialize, Serialize};

use super::check::Checker;

/// Drag correlation β(ε, Re) of Li & Li (2017) equation (11), F_d = V_p β/(1−ε) (u − u_p).
/// Each variant names a law of `sluice-coupling`'s `drag` module, where its equation,
/// Reynolds-number definition and range are documented.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum DragLaw {
    /// Du Plessis & Masliyah (1991), Transport in Porous Media 6:207, the paper's equations
    /// (12)–(14). The default.
    #[default]
    DuPlessisMasliyah,
    /// Schiller & Naumann (1933), Z. Ver. Dtsch. Ing. 77:318: single-sphere drag, no
    /// void-fraction correction.
    SchillerNaumann,
    /// Wen & Yu (1966), Chem. Eng. Prog. Symp. Ser. 62:100: Schiller–Naumann times ε^−2.65.
    WenYu,
    /// Gidaspow (1994), Multiphase Flow and Fluidization: Ergun (1952) for ε < 0.8, Wen &
    /// Yu above (a jump at 0.8).
    GidaspowErgunWenYu,
    /// Di Felice (1994), Int. J. Multiphase Flow 20:153: Dallavalle's sphere drag times
    /// ε^(2−χ(Re)).
    DiFelice,
    /// Beetstra, van der Hoef & Kuipers (2007), AIChE J. 53:489: a fit to lattice-Boltzmann
    /// simulations of random sphere arrays.
    Beetstra,
    /// Du Plessis & Masliyah (1991) for ε ≤ 0.7, Wen & Yu (1966) for ε ≥ 0.9, a smooth
    /// cubic switch between: the paper's dense law with the single-sphere limit at ε = 1.
    DuPlessisMasliyahWenYu,
}

/// How the void fraction ε of a cell is computed from the particles (Li & Li 2017,
/// equation (6)); the same kernel maps fluid fields to the particles and their forces
/// back to the fluid.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum VoidFractionMethod {
    /// Exact sphere–cell overlap volumes. The default.
    #[default]
    ExactOverlap,
    /// Each particle's whole volume in the cell holding its centre: ε jumps when a
    /// centre crosses a face, so only for particles much smaller than a cell.
    Centroid,
    /// Exact overlap, then a conservative diffusion over `bandwidth` (m, the width b of
    /// the equivalent Gaussian exp(−|x|²/b²); 2–3 particle diameters), for particles as
    /// large as a cell or larger.
    Smoothed {
        /// Bandwidth b (m).
        bandwidth: f64,
    },
}

/// A force that is on, off, or decided from the scene ([`Switch::Auto`]): on when it
/// matters for the scene's materials and fluids.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Switch {
    /// On when the scene makes the force matter (each force documents its test); the
    /// plan prints the decision and its reason. The default.
    #[default]
    Auto,
    /// Always on.
    On,
    /// Always off.
    Off,
}

/// Which phase carries the pressure gradient in the volume-averaged momentum equation
/// (Zhou et al. 2010, J. Fluid Mech. 661:482; the model types of CFDEMcoupling).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Formulation {
    /// Set I: ε∇p, ε∇·τ and ερg on the fluid; −V_p∇p and the drag on each particle.
    /// The default.
    #[default]
    A,
    /// Set II: ∇p and ∇·τ on the fluid; the buoyancy −ρV_p g and the drag over ε on each
    /// particle.
    B,
}

/// Which way the coupling acts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Direction {
    /// Fluid and particles act on each other: the paper's model. The default.
    #[default]
    TwoWay,
    /// The fluid moves the particles and feels nothing back (ε = 1, no reaction).
    OneWay,
}

/// How the drag is advanced in time in each fluid step and its DEM sub-steps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum DragTreatment {
    /// Implicit in each DEM half kick and on the fluid's momentum diagonal (the
    /// coefficient K): stable for any step, whatever the particles' relaxation time
    /// m_eff/c_p. The default.
    #[default]
    SemiImplicit,
    /// The drag c_p (u_f − v_p) of the start of the fluid step held constant over it on
    /// both sides (forward Euler, as many CFD–DEM codes do): unstable for a fluid step
    /// above 2 m_eff/c_p, so only for comparing with such codes.
    Explicit,
}

/// The floor ε_min of the void fraction by default. Random close packing of equal
/// spheres leaves ε ≈ 0.36 (Scott & Kilgour 1969, J. Phys. D 2:863), so a floor of 0.3
/// never clamps a physical packing of equal spheres; it keeps the drag laws, which grow
/// as (1 − ε)²/ε³, finite where a kernel's discretisation over-fills a cell (the solid
/// the floor cuts is moved to neighbouring cells, so no volume is lost).
pub const DEFAULT_MIN_VOID_FRACTION: f64 = 0.3;

/// Coupling choices. Every field has a default, so `coupling: ()` (or leaving the
/// section out) gives the paper's model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Coupling {
    /// Drag law. Default `DuPlessisMasliyah`.
    pub drag: DragLaw,
    /// One-way or two-way. Default `TwoWay`.
    pub direction: Direction,
    /// Which phase carries ∇p. Default `A`.
    pub formulation: Formulation,
    /// Added-mass force, equation (15), C_a = ½. Default `Auto`: on when the densest
    /// fluid is at least 1 % of the lightest particle's density (glass in air, 5e-4, is
    /// off).
    pub added_mass: Switch,
    /// Pressure-gradient force −V_p∇p (model A; the buoyancy −ρV_p g in model B).
    /// Default `Auto`, with the test of `added_mass`.
    pub pressure_gradient: Switch,
    /// Capillary coefficient C of equation (16), F_i = C m_p ∇γ (m²/s²). Default: none
    /// (no capillary force). Needs a gas and a liquid.
    pub capillary: Option<f64>,
    /// Void-fraction method. Default `ExactOverlap`.
    pub void_fraction: VoidFractionMethod,
    /// Lower bound ε_min of the void fraction, equation (6). Default
    /// [`DEFAULT_MIN_VOID_FRACTION`].
    pub min_void_fraction: f64,
    /// Wet collisions: each particle contact takes the restitution
    /// e_dry exp(−35/St) of its impact Stokes number St = (ρ_p + ½ρ_f) U d/(9μ), with no
    /// rebound below St = 10 (Legendre et al. 2006, Chem. Eng. Sci. 61:3543), from the
    /// fluid around each particle. Needs a contact law with a dashpot. Default `false`
    /// (the dry restitution of the materials).
    pub wet_collisions: bool,
    /// How the drag is advanced in time. Default `SemiImplicit`.
    pub drag_treatment: DragTreatment,
    /// The Saffman–Mei shear lift, F = 1.615 d² √(ρμ/|ω|) f(Re_p, β) (u − v) × ω
    /// (Saffman 1965, J. Fluid Mech. 22:385; Mei 1992, Int. J. Multiphase Flow 18:145).
    /// Default `false`: in the paper's cases the particles slip through shear weaker
    /// than their drag by far; it matters for small particles in strong shear.
    pub lift: bool,
    /// The largest share of the particles' volume the floor `min_void_fraction` may move
    /// to neighbouring cells before the run stops (0 to 1). Default
    /// [`DEFAULT_MAX_FLOOR_MOVED_FRACTION`].
    pub max_floor_moved_fraction: f64,
}

/// The default of `coupling.max_floor_moved_fraction`. The floor moves solid only out of
/// cells a kernel over-fills, which a packing of spheres on cells a few diameters wide
/// never does (random close packing leaves ε ≈ 0.36, above the default floor 0.3); solid
/// moved is solid the fluid sees away from its particles. At 5 % of the particles' volume
/// the misplaced solid is of the order of the scatter of packed-bed drag correlations
/// (Ergun's constants 150 and 1.75 are fitted to data within about ±5 %, Macdonald et
/// al. 1979, Ind. Eng. Chem. Fundam. 18:199), so a run past it says the cells are too
/// small for the particles.
pub const DEFAULT_MAX_FLOOR_MOVED_FRACTION: f64 = 0.05;

impl Default for Coupling {
    fn default() -> Self {
        Coupling {
            drag: DragLaw::default(),
            direction: Direction::default(),
            formulation: Formulation::default(),
            added_mass: Switch::Auto,
            pressure_gradient: Switch::Auto,
            capillary: None,
            void_fraction: VoidFractionMethod::default(),
            min_void_fraction: DEFAULT_MIN_VOID_FRACTION,
            wet_collisions: false,
            drag_treatment: DragTreatment::SemiImplicit,
            lift: false,
            max_floor_moved_fraction: DEFAULT_MAX_FLOOR_MOVED_FRACTION,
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
        let m = self.max_floor_moved_fraction;
        if !(0.0..=1.0).contains(&m) {
            c.error(
                "max_floor_moved_fraction",
                format!("{m} is not allowed; expected a share of the particles' volume in [0, 1]"),
            );
        }
        if let Some(cap) = self.capillary {
            c.finite("capillary", cap, "capillary coefficient in m²/s²");
        }
        if let VoidFractionMethod::Smoothed { bandwidth } = self.void_fraction
            && !(bandwidth.is_finite() && bandwidth > 0.0)
        {
            c.error(
                "void_fraction.bandwidth",
                format!("{bandwidth} is not allowed; expected a positive length in m (2–3 particle diameters)"),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::scene::parse_scene;

    const BOX: &str = "domain: (size: (1.0, 1.0, 1.0), cells: (4, 4, 4)), end_time: 1.0";

    #[test]
    fn the_floor_tolerance_defaults_to_five_percent_and_refuses_a_share_outside_0_1() {
        let plain = parse_scene(&format!("({BOX})"), "a").unwrap();
        assert_eq!(plain.coupling.max_floor_moved_fraction, 0.05);
        let e = parse_scene(
            &format!("({BOX}, coupling: (max_floor_moved_fraction: 1.5))"),
            "b",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("max_floor_moved_fraction"), "{e}");
    }

    #[test]
    fn wet_collisions_is_off_by_default_and_read_as_a_bool() {
        let plain = parse_scene(&format!("({BOX})"), "a").unwrap();
        assert!(!plain.coupling.wet_collisions);
        let on = parse_scene(&format!("({BOX}, coupling: (wet_collisions: true))"), "b").unwrap();
        assert!(on.coupling.wet_collisions);
        let err = parse_scene(&format!("({BOX}, coupling: (wet_collisions: 3))"), "c")
            .unwrap_err()
            .to_string();
        assert!(err.contains("wet_collisions"), "{err}");
    }

    #[test]
    fn drag_treatment_is_semi_implicit_by_default_and_names_a_bad_value() {
        use crate::scene::DragTreatment;
        let plain = parse_scene(&format!("({BOX})"), "a").unwrap();
        assert_eq!(plain.coupling.drag_treatment, DragTreatment::SemiImplicit);
        let on = parse_scene(
            &format!("({BOX}, coupling: (drag_treatment: Explicit))"),
            "b",
        );
        assert_eq!(on.unwrap().coupling.drag_treatment, DragTreatment::Explicit);
        let err = parse_scene(
            &format!("({BOX}, coupling: (drag_treatment: Implicit))"),
            "c",
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains("Implicit"), "{err}");
    }
}
