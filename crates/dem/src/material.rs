//! Materials and the per-pair property table.
//!
//! Effective (pair) moduli, Hertz–Mindlin (Johnson 1985, *Contact Mechanics*, §4.2 and
//! §7.2; Mindlin & Deresiewicz 1953, J. Appl. Mech. 20:327):
//!
//! 1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂,  1/G* = 2(2 − ν₁)(1 + ν₁)/E₁ + 2(2 − ν₂)(1 + ν₂)/E₂ (Pa).
//!
//! A rigid body (a wall) has `E = ∞`. Restitution, friction and rolling friction of a
//! pair default to the geometric mean of the two materials (so a frictionless partner
//! makes a frictionless pair) and can be overridden per pair. The damping coefficient
//! that gives the pair restitution (α of Tsuji or ζ of the linear dashpot, see
//! [`crate::contact::damping`]) is solved here, once per distinct restitution: the table
//! keeps every (e, coefficient) it solved, and [`MaterialTable::set_pair`] and clones of
//! the table reuse them. A solve integrates the contact oscillator about ten times,
//! ≈ 50 ms in a release build, so a sweep that builds many worlds of the same materials
//! should build the table once and clone it.
//! R* = R₁R₂/(R₁ + R₂) and m* = m₁m₂/(m₁ + m₂) depend on sizes and are formed per contact.

use crate::contact::damping::DampingModel;
use crate::{ContactLaw, DemError};

/// A solid material (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Young's modulus E (Pa); `f64::INFINITY` for a rigid wall.
    pub youngs_modulus: f64,
    /// Poisson ratio ν (1), in [0, 0.5).
    pub poisson_ratio: f64,
    /// Density ρ (kg/m³).
    pub density: f64,
    /// Normal coefficient of restitution e (1), in (0, 1].
    pub restitution: f64,
    /// Coulomb sliding friction coefficient μ (1).
    pub sliding_friction: f64,
    /// Rolling friction coefficient μ_r (1), torque μ_r R* F_n.
    pub rolling_friction: f64,
}

impl Material {
    /// The glass beads of Li & Li (2017, "Implementation and validation of a
    /// volume-of-fluid and discrete-element-method combined solver in OpenFOAM",
    /// *Particuology*, doi:10.1016/j.partic.2017.09.007, Table 1): E = 6e10 Pa,
    /// ν = 0.23, ρ = 2526 kg/m³, e = 0.97, μ = 0.09, no rolling friction.
    pub fn glass() -> Material {
        Material {
            youngs_modulus: 6e10,
            poisson_ratio: 0.23,
            density: 2526.0,
            restitution: 0.97,
            sliding_friction: 0.09,
            rolling_friction: 0.0,
        }
    }

    /// Shear modulus G = E / (2(1 + ν)) (Pa).
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Checks every field is in range.
    pub fn validate(&self) -> Result<(), DemError> {
        let bad = |name, value, reason| {
            Err(DemError::InvalidParameter {
                name,
                value,
                reason,
            })
        };
        if self.youngs_modulus.is_nan() || self.youngs_modulus <= 0.0 {
            return bad(
                "youngs_modulus",
                self.youngs_modulus,
                "must be > 0 (∞ for rigid)",
            );
        }
        if !(0.0..0.5).contains(&self.poisson_ratio) {
            return bad("poisson_ratio", self.poisson_ratio, "must be in [0, 0.5)");
        }
        if !(self.density.is_finite() && self.density > 0.0) {
            return bad("density", self.density, "must be finite and > 0");
        }
        if !(self.restitution > 0.0 && self.restitution <= 1.0) {
            return bad("restitution", self.restitution, "must be in (0, 1]");
        }
        if !(self.sliding_friction.is_finite() && self.sliding_friction >= 0.0) {
            return bad(
                "sliding_friction",
                self.sliding_friction,
                "must be finite and ≥ 0",
            );
        }
        if !(self.rolling_friction.is_finite() && self.rolling_friction >= 0.0) {
            return bad(
                "rolling_friction",
                self.rolling_friction,
                "must be finite and ≥ 0",
            );
        }
        Ok(())
    }
}

/// Properties of a material pair, derived once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairProperties {
    /// Effective Young's modulus E* (Pa).
    pub e_star: f64,
    /// Effective shear modulus G* (Pa).
    pub g_star: f64,
    /// Restitution e of the pair (1).
    pub restitution: f64,
    /// Sliding friction μ of the pair (1).
    pub sliding_friction: f64,
    /// Rolling friction μ_r of the pair (1).
    pub rolling_friction: f64,
    /// Damping coefficient giving `restitution` for the chosen damping model (α or ζ).
    pub damping: f64,
}

/// Restitution and friction of one material pair, overriding the geometric means of
/// its two materials ([`MaterialTable::set_pair`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairOverride {
    /// Normal coefficient of restitution e of the pair (1), in (0, 1].
    pub restitution: f64,
    /// Coulomb sliding friction coefficient μ of the pair (1), ≥ 0.
    pub sliding_friction: f64,
    /// Rolling friction coefficient μ_r of the pair (1), ≥ 0.
    pub rolling_friction: f64,
}

/// The materials and the symmetric table of their pair properties.
#[derive(Clone, Debug)]
pub struct MaterialTable {
    materials: Vec<Material>,
    pairs: Vec<PairProperties>,
    damping: DampingModel,
    /// Every (restitution, damping coefficient) solved so far, so that a restitution is
    /// solved once (a handful of distinct values: a linear search).
    solved: Vec<(f64, f64)>,
}

fn compliance(m: &Material) -> (f64, f64) {
    let (e, nu) = (m.youngs_modulus, m.poisson_ratio);
    ((1.0 - nu * nu) / e, 2.0 * (2.0 - nu) * (1.0 + nu) / e)
}

impl MaterialTable {
    /// Builds the table for `materials`, solving the damping coefficient of each
    /// distinct pair restitution for `damping`, which must be the contact law's
    /// ([`crate::World::new`] checks it; [`MaterialTable::for_law`] takes it from the law).
    pub fn new(materials: Vec<Material>, damping: DampingModel) -> Result<MaterialTable, DemError> {
        if materials.is_empty() {
            return Err(DemError::InvalidParameter {
                name: "materials",
                value: 0.0,
                reason: "at least one material is needed",
            });
        }
        for m in &materials {
            m.validate()?;
        }
        let n = materials.len();
        let mut table = MaterialTable {
            materials,
            pairs: Vec::with_capacity(n * n),
            damping,
            solved: Vec::new(),
        };
        for a in 0..n {
            for b in 0..n {
                let (ma, mb) = (table.materials[a], table.materials[b]);
                let (ca, sa) = compliance(&ma);
                let (cb, sb) = compliance(&mb);
                // Two rigid materials give E* = ∞: walls never touch walls, and a
                // particle must have a finite E (checked when it is added).
                let e = (ma.restitution * mb.restitution).sqrt();
                let damping = table.coefficient(e)?;
                table.pairs.push(PairProperties {
                    e_star: 1.0 / (ca + cb),
                    g_star: 1.0 / (sa + sb),
                    restitution: e,
                    sliding_friction: (ma.sliding_friction * mb.sliding_friction).sqrt(),
                    rolling_friction: (ma.rolling_friction * mb.rolling_friction).sqrt(),
                    damping,
                });
            }
        }
        Ok(table)
    }

    /// Builds the table for `materials` with the damping model of `law`, so that the
    /// two cannot disagree: the same as `MaterialTable::new(materials, law.damping)`.
    pub fn for_law(materials: Vec<Material>, law: &ContactLaw) -> Result<MaterialTable, DemError> {
        MaterialTable::new(materials, law.damping)
    }

    /// The damping coefficient of restitution `e`, solved once per distinct `e`.
    fn coefficient(&mut self, e: f64) -> Result<f64, DemError> {
        if let Some(&(_, c)) = self.solved.iter().find(|s| s.0 == e) {
            return Ok(c);
        }
        let c = self.damping.coefficient(e)?;
        self.solved.push((e, c));
        Ok(c)
    }

    /// Overrides restitution and friction of the pair (a, b) (both orders); the damping
    /// coefficient is solved unless this table solved `restitution` already.
    pub fn set_pair(&mut self, a: usize, b: usize, pair: PairOverride) -> Result<(), DemError> {
        let n = self.materials.len();
        if a >= n {
            return Err(DemError::UnknownMaterial(a));
        }
        if b >= n {
            return Err(DemError::UnknownMaterial(b));
        }
        let probe = Material {
            restitution: pair.restitution,
            sliding_friction: pair.sliding_friction,
            rolling_friction: pair.rolling_friction,
            ..self.materials[a]
        };
        probe.validate()?;
        let damping = self.coefficient(pair.restitution)?;
        for (i, j) in [(a, b), (b, a)] {
            let p = &mut self.pairs[i * n + j];
            p.restitution = pair.restitution;
            p.sliding_friction = pair.sliding_friction;
            p.rolling_friction = pair.rolling_friction;
            p.damping = damping;
        }
        Ok(())
    }

    /// Number of materials.
    pub fn len(&self) -> usize {
        self.materials.len()
    }

    /// Whether the table is empty (never, once built).
    pub fn is_empty(&self) -> bool {
        self.materials.is_empty()
    }

    /// The material at `index`.
    pub fn material(&self, index: usize) -> Option<&Material> {
        self.materials.get(index)
    }

    /// Pair properties of materials `a` and `b` (panics on an out-of-range index;
    /// indices are checked when particles and walls are added).
    #[inline]
    pub fn pair(&self, a: usize, b: usize) -> &PairProperties {
        &self.pairs[a * self.materials.len() + b]
    }

    /// The damping model the coefficients were solved for.
    pub fn damping_model(&self) -> DampingModel {
        self.damping
    }
}
