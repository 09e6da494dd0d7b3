//! Particle materials and particle sets: inserted in a region with a size
//! distribution, read from a packed-bed file, or listed one by one.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::check::Checker;
use super::domain::Domain;

/// Densest random packing assumed by the fit check: the solid volume of an inserted
/// set may be at most this fraction of its region's volume.
pub const MAX_PACKING_FRACTION: f64 = 0.64;

/// A particle material (a contact model's parameters).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Name that particle sets refer to.
    pub name: String,
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Poisson ratio ν (−1 < ν < 0.5).
    pub poisson_ratio: f64,
    /// Density (kg/m³).
    pub density: f64,
    /// Normal coefficient of restitution e (0 < e ≤ 1).
    pub restitution: f64,
    /// Coulomb sliding friction coefficient μ_f (≥ 0).
    pub sliding_friction: f64,
    /// Rolling friction coefficient μ_r (≥ 0, dimensionless): a contact's rolling torque
    /// is capped at μ_r R* F_n, the constant directional torque of Ai, Chen, Rotter & Ooi
    /// (2011, Powder Technol. 206:269), the program's rolling model when any material
    /// sets it. Default 0 (no rolling resistance).
    #[serde(default)]
    pub rolling_friction: f64,
}

impl Material {
    pub(crate) fn check(&self, c: &mut Checker) {
        if self.name.trim().is_empty() {
            c.error("name", "an empty name; expected a material name");
        }
        c.positive(
            "youngs_modulus",
            self.youngs_modulus,
            "Young's modulus in Pa",
        );
        let nu = self.poisson_ratio;
        if !(nu > -1.0 && nu < 0.5) {
            c.error(
                "poisson_ratio",
                format!("{nu} is not allowed; expected a Poisson ratio in (-1, 0.5)"),
            );
        }
        c.positive("density", self.density, "density in kg/m³");
        let e = self.restitution;
        if !(e > 0.0 && e <= 1.0) {
            c.error(
                "restitution",
                format!("{e} is not allowed; expected a coefficient of restitution in (0, 1]"),
            );
        }
        c.non_negative(
            "sliding_friction",
            self.sliding_friction,
            "friction coefficient",
        );
        c.non_negative(
            "rolling_friction",
            self.rolling_friction,
            "rolling friction coefficient",
        );
    }
}

/// Particle diameter distribution (m).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Diameter {
    /// Every particle the same diameter (m).
    Fixed(f64),
    /// Uniformly distributed in `[min, max]` (m).
    Uniform {
        /// Smallest diameter (m).
        min: f64,
        /// Largest diameter (m).
        max: f64,
    },
    /// Normally distributed (m), optionally clipped to `[clip.0, clip.1]` (resampled).
    Normal {
        /// Mean diameter (m).
        mean: f64,
        /// Standard deviation (m).
        std: f64,
        /// Lower and upper limits (m). Default: none (diameters below 1% of the mean
        /// are resampled).
        #[serde(default)]
        clip: Option<(f64, f64)>,
    },
    /// Discrete sizes: `(diameter [m], number fraction)` pairs; fractions are
    /// normalised to sum to 1.
    Table(Vec<(f64, f64)>),
}

impl Diameter {
    /// Mean of d³ (m³) over the distribution (a normal's clip is ignored here).
    pub fn mean_cube(&self) -> f64 {
        match self {
            Diameter::Fixed(d) => d.powi(3),
            Diameter::Uniform { min, max } => {
                if max > min {
                    (max.powi(4) - min.powi(4)) / (4.0 * (max - min))
                } else {
                    min.powi(3)
                }
            }
            Diameter::Normal { mean, std, .. } => mean.powi(3) + 3.0 * mean * std * std,
            Diameter::Table(t) => {
                let total: f64 = t.iter().map(|p| p.1).sum();
                if total > 0.0 {
                    t.iter().map(|&(d, f)| f * d.powi(3)).sum::<f64>() / total
                } else {
                    0.0
                }
            }
        }
    }

    /// Mean particle volume (m³).
    pub fn mean_volume(&self) -> f64 {
        PI / 6.0 * self.mean_cube()
    }

    /// Largest diameter the distribution can produce (m); a normal without clip gives
    /// mean + 4 std.
    pub fn max_diameter(&self) -> f64 {
        match self {
            Diameter::Fixed(d) => *d,
            Diameter::Uniform { max, .. } => *max,
            Diameter::Normal { mean, std, clip } => clip.map_or(mean + 4.0 * std, |c| c.1),
            Diameter::Table(t) => t.iter().map(|p| p.0).fold(0.0, f64::max),
        }
    }

    pub(crate) fn check(&self, c: &mut Checker) {
        match self {
            Diameter::Fixed(d) => c.positive("", *d, "diameter in m"),
            Diameter::Uniform { min, max } => {
                c.positive("min", *min, "diameter in m");
                c.positive("max", *max, "diameter in m");
                if max < min {
                    c.error(
                        "max",
                        format!("{max} m is below min = {min} m; expected min ≤ max"),
                    );
                }
            }
            Diameter::Normal { mean, std, clip } => {
                c.positive("mean", *mean, "mean diameter in m");
                c.non_negative("std", *std, "standard deviation in m");
                if let Some((lo, hi)) = clip {
                    if !(*lo > 0.0 && hi > lo) {
                        c.error(
                            "clip",
                            format!("({lo}, {hi}) m; expected 0 < lower < upper"),
                        );
                    } else if mean < lo || mean > hi {
                        c.error("clip", format!("({lo}, {hi}) m does not contain the mean {mean} m; expected lower ≤ mean ≤ upper"));
                    }
                }
            }
            Diameter::Table(t) => {
                if t.is_empty() {
                    c.error(
                        "",
                        "an empty table; expected at least one (diameter, number fraction) pair",
                    );
                }
                for (n, &(d, f)) in t.iter().enumerate() {
                    c.index(n, |c| {
                        c.index(0, |c| c.positive("", d, "diameter in m"));
                        c.index(1, |c| c.non_negative("", f, "number fraction"));
                    });
                }
                if !t.is_empty() && t.iter().map(|p| p.1).sum::<f64>() <= 0.0 {
                    c.error("", "the number fractions sum to 0; expected a positive sum");
                }
            }
        }
    }
}

/// How many particles an inserted set holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Amount {
    /// This many particles.
    Count(usize),
    /// As many as give this solid volume fraction of the insertion region
    /// (0 < φ ≤ 0.64).
    VolumeFraction(f64),
}

/// An axis name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum AxisName {
    /// x.
    X,
    /// y.
    Y,
    /// z.
    Z,
}

/// Where particles are inserted (particle centres lie in the region shrunk by the
/// largest radius).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Region {
    /// Axis-aligned box `[min, max]` (m).
    Box {
        /// Lowest corner (m).
        min: [f64; 3],
        /// Highest corner (m).
        max: [f64; 3],
    },
    /// A cylinder along `axis` from `base` (centre of the base disc, m), of `radius`
    /// and `length` (m).
    Cylinder {
        /// Centre of the base disc (m).
        base: [f64; 3],
        /// Direction of the cylinder axis.
        axis: AxisName,
        /// Radius (m).
        radius: f64,
        /// Length along the axis (m).
        length: f64,
    },
}

impl Region {
    /// Volume (m³).
    pub fn volume(&self) -> f64 {
        match self {
            Region::Box { min, max } => (0..3).map(|a| (max[a] - min[a]).max(0.0)).product(),
            Region::Cylinder { radius, length, .. } => PI * radius * radius * length,
        }
    }

    /// Bounding box `(min, max)` (m).
    pub fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        match self {
            Region::Box { min, max } => (*min, *max),
            Region::Cylinder {
                base,
                axis,
                radius,
                length,
            } => {
                let a = *axis as usize;
                let mut lo = base.map(|v| v - radius);
                let mut hi = base.map(|v| v + radius);
                lo[a] = base[a];
                hi[a] = base[a] + length;
                (lo, hi)
            }
        }
    }

    pub(crate) fn check(&self, c: &mut Checker, domain: &Domain) {
        match self {
            Region::Box { min, max } => {
                for a in 0..3 {
                    if !(min[a].is_finite() && max[a].is_finite() && max[a] > min[a]) {
                        c.at("max", |c| {
                            c.index(a, |c| {
                                c.error(
                                    "",
                                    format!(
                                        "{} is not above min {}; expected max > min",
                                        max[a], min[a]
                                    ),
                                )
                            })
                        });
                    }
                }
            }
            Region::Cylinder { radius, length, .. } => {
                c.positive("radius", *radius, "radius in m");
                c.positive("length", *length, "length in m");
            }
        }
        let (lo, hi) = self.bounds();
        if !domain.contains_box(lo, hi) {
            c.error(
                "",
                format!(
                    "the region spans {lo:?}..{hi:?} m, outside the domain {:?}..{:?} m; expected an insertion region inside the domain",
                    domain.origin,
                    domain.max_corner()
                ),
            );
        }
    }
}

/// One particle of an explicit list.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ListedParticle {
    /// Centre (m).
    pub position: [f64; 3],
    /// Diameter (m).
    pub diameter: f64,
    /// Initial velocity (m/s). Default zero.
    #[serde(default)]
    pub velocity: [f64; 3],
}

/// A set of particles of one material.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ParticleSet {
    /// Random non-overlapping insertion in a region.
    Insert {
        /// Material name (one of `materials`).
        material: String,
        /// How many particles.
        amount: Amount,
        /// Size distribution.
        diameter: Diameter,
        /// Where to insert them.
        region: Region,
        /// Initial velocity (m/s). Default zero.
        #[serde(default)]
        velocity: [f64; 3],
        /// Random seed of the insertion. Default 0.
        #[serde(default)]
        seed: u64,
    },
    /// A packed state from a CSV file with the header `id,x,y,z,d` (m), optionally
    /// gzip-compressed (`.csv.gz`). A relative path is relative to the scene file's
    /// directory (see [`crate::Scene::resolve_path`]).
    Packed {
        /// Material name (one of `materials`).
        material: String,
        /// Path of the CSV file.
        file: String,
        /// Number of particles the file is expected to hold (checked on loading; used
        /// by [`crate::Scene::particle_count_estimate`]). Default: unknown.
        #[serde(default)]
        expected_count: Option<usize>,
        /// Initial velocity (m/s). Default zero.
        #[serde(default)]
        velocity: [f64; 3],
    },
    /// Particles given one by one.
    List {
        /// Material name (one of `materials`).
        material: String,
        /// The particles.
        particles: Vec<ListedParticle>,
    },
}

impl ParticleSet {
    /// The material name.
    pub fn material(&self) -> &str {
        match self {
            ParticleSet::Insert { material, .. }
            | ParticleSet::Packed { material, .. }
            | ParticleSet::List { material, .. } => material,
        }
    }

    /// Number of particles, or an estimate: a volume fraction divided by the mean
    /// particle volume; a packed file's `expected_count` (0 when not given).
    pub fn count_estimate(&self) -> usize {
        match self {
            ParticleSet::Insert {
                amount: Amount::Count(n),
                ..
            } => *n,
            ParticleSet::Insert {
                amount: Amount::VolumeFraction(phi),
                diameter,
                region,
                ..
            } => {
                let v = diameter.mean_volume();
                if v > 0.0 {
                    (phi * region.volume() / v).round().max(0.0) as usize
                } else {
                    0
                }
            }
            ParticleSet::Packed { expected_count, .. } => expected_count.unwrap_or(0),
            ParticleSet::List { particles, .. } => particles.len(),
        }
    }

    pub(crate) fn check(&self, c: &mut Checker, domain: &Domain, materials: &[Material]) {
        let material = self.material();
        if !materials.iter().any(|m| m.name == material) {
            let names: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
            c.error(
                "material",
                if names.is_empty() {
                    format!("unknown material '{material}'; expected a name from `materials`, which is empty")
                } else {
                    format!("unknown material '{material}'; expected one of: {}", names.join(", "))
                },
            );
        }
        match self {
            ParticleSet::Insert {
                amount,
                diameter,
                region,
                velocity,
                ..
            } => {
                c.at("diameter", |c| diameter.check(c));
                c.at("region", |c| region.check(c, domain));
                check_velocity(c, velocity);
                let solid = match amount {
                    Amount::Count(0) => {
                        c.error("amount", "Count(0); expected at least one particle");
                        return;
                    }
                    Amount::Count(n) => *n as f64 * diameter.mean_volume(),
                    Amount::VolumeFraction(phi) => {
                        if !(*phi > 0.0 && *phi <= MAX_PACKING_FRACTION) {
                            c.error(
                                "amount",
                                format!("VolumeFraction({phi}); expected a solid volume fraction in (0, {MAX_PACKING_FRACTION}]"),
                            );
                        }
                        return;
                    }
                };
                let room = region.volume() * MAX_PACKING_FRACTION;
                if solid.is_finite() && room > 0.0 && solid > room {
                    c.error(
                        "amount",
                        format!(
                            "{} particles of mean volume {:.3e} m³ make {:.3e} m³ of solid, but the region of {:.3e} m³ holds at most {:.3e} m³ at a packing fraction of {MAX_PACKING_FRACTION}; expected fewer particles or a larger region",
                            self.count_estimate(),
                            diameter.mean_volume(),
                            solid,
                            region.volume(),
                            room
                        ),
                    );
                }
            }
            ParticleSet::Packed {
                file,
                expected_count,
                velocity,
                ..
            } => {
                check_velocity(c, velocity);
                if !(file.ends_with(".csv") || file.ends_with(".csv.gz")) {
                    c.error(
                        "file",
                        format!(
                            "'{file}'; expected a .csv or .csv.gz file with the header id,x,y,z,d"
                        ),
                    );
                }
                if *expected_count == Some(0) {
                    c.error("expected_count", "0; expected at least one particle");
                }
            }
            ParticleSet::List { particles, .. } => {
                if particles.is_empty() {
                    c.error("particles", "an empty list; expected at least one particle");
                }
                c.at("particles", |c| check_list(c, domain, particles));
            }
        }
    }
}

/// Each component of the velocity at `velocity` must be finite.
fn check_velocity(c: &mut Checker, velocity: &[f64; 3]) {
    c.at("velocity", |c| {
        for (a, v) in velocity.iter().enumerate() {
            c.index(a, |c| c.finite("", *v, "velocity in m/s"));
        }
    });
}

/// How deep listed particles may overlap, as a fraction of the smaller diameter: none
/// beyond the round-off of positions and diameters written in decimal (they are placed
/// by hand, not settled).
const LISTED_OVERLAP: f64 = 1e-9;

/// Overlaps reported per particle set; a set with more is reported as such.
pub(crate) const OVERLAPS_REPORTED: usize = 20;

/// Checks listed particles one by one (diameter, velocity, inside the domain) and for
/// overlaps among those that pass, by a cell list ([`super::overlap`]) at any count.
fn check_list(c: &mut Checker, domain: &Domain, particles: &[ListedParticle]) {
    let mut valid = Vec::with_capacity(particles.len());
    for (n, p) in particles.iter().enumerate() {
        c.index(n, |c| {
            c.positive("diameter", p.diameter, "diameter in m");
            check_velocity(c, &p.velocity);
            if !domain.contains(p.position) {
                c.error(
                    "position",
                    format!(
                        "{:?} m is outside the domain {:?}..{:?} m; expected a particle inside the domain",
                        p.position,
                        domain.origin,
                        domain.max_corner()
                    ),
                );
            } else if p.diameter.is_finite() && p.diameter > 0.0 {
                valid.push(n);
            }
        });
    }
    let spheres: Vec<_> = valid
        .iter()
        .map(|&n| (particles[n].position, particles[n].diameter))
        .collect();
    let (found, more) = super::overlap::overlaps(&spheres, LISTED_OVERLAP, OVERLAPS_REPORTED);
    for o in &found {
        c.index(valid[o.later], |c| {
            c.error(
                "position",
                format!(
                    "this particle overlaps particles[{}] (centre distance {:.4e} m < {:.4e} m, the sum of radii); expected non-overlapping particles",
                    valid[o.earlier], o.distance, o.contact
                ),
            )
        });
    }
    if more {
        c.error(
            "",
            format!("more than {OVERLAPS_REPORTED} pairs of particles overlap (the first are listed); expected non-overlapping particles"),
        );
    }
}
