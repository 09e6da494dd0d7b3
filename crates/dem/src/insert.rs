//! Particle insertion and settling.
//!
//! Random sequential addition (Widom 1966; Feder 1980): draw a diameter from the size
//! distribution and a centre uniformly in the region shrunk by the radius, accept it if it
//! overlaps no sphere placed before (checked on a hashing grid of cell d_max), until a
//! count or a solid volume fraction φ = Σ (π/6) d³ / V_region is reached. Random addition
//! jams near φ ≈ 0.38 for equal spheres, so pour-and-settle is the route to dense beds.
//! Lattice insertion fills the region with a simple-cubic lattice. A settling run steps the
//! world until the kinetic energy per particle falls below a threshold (J).

use crate::{DemError, ParticleSpec, Vec3, World};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A sphere-size distribution (diameters in m).
#[derive(Clone, Debug, PartialEq)]
pub enum SizeDistribution {
    /// One diameter.
    Constant(f64),
    /// Uniform in [min, max].
    Uniform {
        /// Smallest diameter (m).
        min: f64,
        /// Largest diameter (m).
        max: f64,
    },
    /// Normal, truncated to [min, max] by redrawing.
    Normal {
        /// Mean (m).
        mean: f64,
        /// Standard deviation (m).
        std_dev: f64,
        /// Smallest diameter (m).
        min: f64,
        /// Largest diameter (m).
        max: f64,
    },
    /// Discrete diameters with number weights (need not sum to 1).
    Table(Vec<(f64, f64)>),
}

impl SizeDistribution {
    fn validate(&self) -> Result<(), DemError> {
        let bad = |name, value| {
            Err(DemError::InvalidParameter {
                name,
                value,
                reason: "must be finite and > 0",
            })
        };
        let ok = |d: f64| d.is_finite() && d > 0.0;
        match self {
            SizeDistribution::Constant(d) if !ok(*d) => bad("diameter", *d),
            SizeDistribution::Uniform { min, max } | SizeDistribution::Normal { min, max, .. }
                if !(ok(*min) && ok(*max) && max >= min) =>
            {
                bad("diameter range", *max - *min)
            }
            SizeDistribution::Normal { std_dev, .. }
                if !(std_dev.is_finite() && *std_dev >= 0.0) =>
            {
                bad("std_dev", *std_dev)
            }
            SizeDistribution::Table(t)
                if t.is_empty()
                    || t.iter()
                        .any(|&(d, w)| !(ok(d) && w.is_finite() && w >= 0.0)) =>
            {
                bad("size table", t.len() as f64)
            }
            SizeDistribution::Table(t) if t.iter().map(|e| e.1).sum::<f64>() <= 0.0 => {
                bad("size table weights", 0.0)
            }
            _ => Ok(()),
        }
    }

    /// Largest diameter the distribution can give (m).
    pub fn max_diameter(&self) -> f64 {
        match self {
            SizeDistribution::Constant(d) => *d,
            SizeDistribution::Uniform { max, .. } | SizeDistribution::Normal { max, .. } => *max,
            SizeDistribution::Table(t) => t.iter().map(|e| e.0).fold(0.0, f64::max),
        }
    }

    /// Draws a diameter (m).
    pub fn sample(&self, rng: &mut impl Rng) -> f64 {
        match self {
            SizeDistribution::Constant(d) => *d,
            SizeDistribution::Uniform { min, max } => min + (max - min) * rng.random::<f64>(),
            SizeDistribution::Normal {
                mean,
                std_dev,
                min,
                max,
            } => {
                for _ in 0..1000 {
                    // Box–Muller.
                    let (u1, u2): (f64, f64) = (1.0 - rng.random::<f64>(), rng.random());
                    let z = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
                    let d = mean + std_dev * z;
                    if d >= *min && d <= *max {
                        return d;
                    }
                }
                mean.clamp(*min, *max)
            }
            SizeDistribution::Table(t) => {
                let total: f64 = t.iter().map(|e| e.1).sum();
                let mut u = rng.random::<f64>() * total;
                for &(d, w) in t {
                    if u < w {
                        return d;
                    }
                    u -= w;
                }
                t[t.len() - 1].0
            }
        }
    }
}

/// Where to insert.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Region {
    /// The box [min, max] (m).
    Box {
        /// Lower corner.
        min: Vec3,
        /// Upper corner.
        max: Vec3,
    },
    /// A vertical (z) cylinder.
    Cylinder {
        /// Centre of the bottom face (m).
        base: Vec3,
        /// Radius (m).
        radius: f64,
        /// Height (m).
        height: f64,
    },
}

impl Region {
    /// Volume (m³).
    pub fn volume(&self) -> f64 {
        match *self {
            Region::Box { min, max } => (max - min).iter().product(),
            Region::Cylinder { radius, height, .. } => {
                std::f64::consts::PI * radius * radius * height
            }
        }
    }

    fn bounds(&self) -> (Vec3, Vec3) {
        match *self {
            Region::Box { min, max } => (min, max),
            Region::Cylinder {
                base,
                radius,
                height,
            } => (
                base - Vec3::new(radius, radius, 0.0),
                base + Vec3::new(radius, radius, height),
            ),
        }
    }

    /// Whether a sphere of radius `r` at `c` lies entirely inside.
    pub fn contains_sphere(&self, c: &Vec3, r: f64) -> bool {
        match *self {
            Region::Box { min, max } => (0..3).all(|k| c[k] - r >= min[k] && c[k] + r <= max[k]),
            Region::Cylinder {
                base,
                radius,
                height,
            } => {
                let d = c - base;
                (d.x * d.x + d.y * d.y).sqrt() + r <= radius && d.z - r >= 0.0 && d.z + r <= height
            }
        }
    }
}

/// How many to insert.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    /// A number of spheres.
    Count(usize),
    /// A solid volume fraction of the region.
    VolumeFraction(f64),
}

/// A placed sphere: centre (m) and radius (m).
pub type Placed = (Vec3, f64);

/// Random non-overlapping insertion, reproducible from `seed`; spheres in `existing` are
/// avoided too. Fails if the target is not met within `max_attempts` draws.
pub fn insert_random(
    region: &Region,
    sizes: &SizeDistribution,
    target: Target,
    existing: &[Placed],
    seed: u64,
    max_attempts: usize,
) -> Result<Vec<Placed>, DemError> {
    sizes.validate()?;
    let (lo, hi) = region.bounds();
    let vol = region.volume();
    if !(vol.is_finite() && vol > 0.0) {
        return Err(DemError::InvalidParameter {
            name: "region volume",
            value: vol,
            reason: "must be > 0",
        });
    }
    let (count, fraction) = match target {
        Target::Count(n) => (n, f64::INFINITY),
        Target::VolumeFraction(f) if f > 0.0 && f < 0.74 => (usize::MAX, f),
        Target::VolumeFraction(f) => {
            return Err(DemError::InvalidParameter {
                name: "volume fraction",
                value: f,
                reason: "must be in (0, 0.74)",
            });
        }
    };
    let d_max = sizes
        .max_diameter()
        .max(existing.iter().map(|e| 2.0 * e.1).fold(0.0, f64::max));
    let h = d_max;
    let dims = (hi - lo).map(|e| ((e / h).floor() as usize + 1).min(1 << 10));
    let mut grid: Vec<Vec<u32>> = vec![Vec::new(); dims.x * dims.y * dims.z];
    let cell = |c: &Vec3| -> Option<[usize; 3]> {
        let r = (c - lo) / h;
        let k = [r.x.floor(), r.y.floor(), r.z.floor()];
        Some([
            (k[0].max(0.0) as usize).min(dims.x - 1),
            (k[1].max(0.0) as usize).min(dims.y - 1),
            (k[2].max(0.0) as usize).min(dims.z - 1),
        ])
    };
    let mut all: Vec<Placed> = existing.to_vec();
    for (k, e) in all.iter().enumerate() {
        if let Some(c) = cell(&e.0) {
            grid[(c[2] * dims.y + c[1]) * dims.x + c[0]].push(k as u32);
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut placed = Vec::new();
    let mut solid = 0.0;
    let mut attempts = 0;
    while placed.len() < count && solid / vol < fraction {
        if attempts >= max_attempts {
            return Err(DemError::InsertionFailed {
                placed: placed.len(),
                requested: if count == usize::MAX {
                    (fraction * vol / (solid / placed.len().max(1) as f64)) as usize
                } else {
                    count
                },
                attempts,
            });
        }
        attempts += 1;
        let d = sizes.sample(&mut rng);
        let r = 0.5 * d;
        let c = Vec3::new(
            lo.x + r + (hi.x - lo.x - d) * rng.random::<f64>(),
            lo.y + r + (hi.y - lo.y - d) * rng.random::<f64>(),
            lo.z + r + (hi.z - lo.z - d) * rng.random::<f64>(),
        );
        if !region.contains_sphere(&c, r) {
            continue;
        }
        let Some(cc) = cell(&c) else { continue };
        let mut free = true;
        'scan: for z in cc[2].saturating_sub(1)..(cc[2] + 2).min(dims.z) {
            for y in cc[1].saturating_sub(1)..(cc[1] + 2).min(dims.y) {
                for x in cc[0].saturating_sub(1)..(cc[0] + 2).min(dims.x) {
                    for &k in &grid[(z * dims.y + y) * dims.x + x] {
                        let (o, ro) = all[k as usize];
                        if (o - c).norm_squared() < (ro + r) * (ro + r) {
                            free = false;
                            break 'scan;
                        }
                    }
                }
            }
        }
        if free {
            grid[(cc[2] * dims.y + cc[1]) * dims.x + cc[0]].push(all.len() as u32);
            all.push((c, r));
            placed.push((c, r));
            solid += std::f64::consts::PI / 6.0 * d * d * d;
        }
    }
    Ok(placed)
}

/// Simple-cubic lattice of spheres of diameter `d` at centre spacing `spacing` ≥ d,
/// filling the region.
pub fn insert_lattice(region: &Region, d: f64, spacing: f64) -> Result<Vec<Placed>, DemError> {
    if !(d.is_finite() && d > 0.0 && spacing.is_finite() && spacing >= d) {
        return Err(DemError::InvalidParameter {
            name: "lattice spacing",
            value: spacing,
            reason: "must be ≥ d > 0",
        });
    }
    let (lo, hi) = region.bounds();
    let r = 0.5 * d;
    // The 1e-9 guards against (L − d)/s landing just below an integer by round-off.
    let n = (hi - lo).map(|e| (((e - d) / spacing + 1e-9).floor() + 1.0).max(0.0) as usize);
    let mut out = Vec::new();
    for k in 0..n.z {
        for j in 0..n.y {
            for i in 0..n.x {
                let c = lo
                    + Vec3::new(
                        r + i as f64 * spacing,
                        r + j as f64 * spacing,
                        r + k as f64 * spacing,
                    );
                // Inside the bounding box by construction; a cylinder also clips radially.
                if matches!(region, Region::Box { .. }) || region.contains_sphere(&c, r) {
                    out.push((c, r));
                }
            }
        }
    }
    Ok(out)
}

/// Adds placed spheres of `material` at rest to the world; returns their ids.
pub fn add_placed(
    world: &mut World,
    placed: &[Placed],
    material: usize,
) -> Result<Vec<u64>, DemError> {
    placed
        .iter()
        .map(|&(c, r)| world.add_particle(ParticleSpec::at_rest(c, r, material)))
        .collect()
}

/// What a settling run reached.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SettleReport {
    /// Whether the threshold was reached.
    pub settled: bool,
    /// Steps taken.
    pub steps: usize,
    /// Final kinetic energy per particle (J).
    pub kinetic_energy_per_particle: f64,
}

/// Steps `world` until its kinetic energy per particle is below `threshold` (J), checked
/// every `check_every` steps, for at most `max_steps` steps.
pub fn settle(
    world: &mut World,
    threshold: f64,
    check_every: usize,
    max_steps: usize,
) -> Result<SettleReport, DemError> {
    let check_every = check_every.max(1);
    let mut steps = 0;
    while steps < max_steps {
        world.step()?;
        steps += 1;
        if steps % check_every == 0 {
            let ke = world.kinetic_energy_per_particle();
            if ke < threshold {
                return Ok(SettleReport {
                    settled: true,
                    steps,
                    kinetic_energy_per_particle: ke,
                });
            }
        }
    }
    Ok(SettleReport {
        settled: false,
        steps,
        kinetic_energy_per_particle: world.kinetic_energy_per_particle(),
    })
}
