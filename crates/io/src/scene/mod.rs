//! The scene file: one RON document describing a whole run.
//!
//! See the crate documentation for the format; each section has its own module.

mod boundary;
mod check;
mod coupling;
mod domain;
mod error;
mod files;
mod fluids;
mod locate;
mod numerics;
mod output;
mod overlap;
mod packed;
mod parse;
mod particles;
mod regions;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sluice_mesh::{Boundaries, Grid, Patch, Side};

pub use boundary::{BoundaryKind, BoundarySpec, ContactAngles, PatchSpec, SideName, Speed};
pub use coupling::{
    Coupling, DEFAULT_MAX_FLOOR_MOVED_FRACTION, DEFAULT_MIN_VOID_FRACTION, Direction, DragLaw,
    DragTreatment, Formulation, Switch, VoidFractionMethod,
};
pub use domain::Domain;
pub use error::{Problem, SceneError};
pub use files::PACKED_OVERLAP;
pub use fluids::{Fluid, Fluids};
pub use numerics::{Curvature, DemStep, InterfaceScheme, Numerics, Preconditioner, PressureSolver};
pub use output::{FieldName, Output, Probe};
pub use packed::{
    MAX_PACKED_BYTES, MAX_PACKED_LINE, PackedError, PackedLimits, PackedParticle, read_packed_bed,
    read_packed_bed_with,
};
pub use parse::{MAX_SCENE_BYTES, load_scene, parse_scene};
pub use particles::{
    Amount, AxisName, Diameter, ListedParticle, MAX_PACKING_FRACTION, Material, ParticleSet, Region,
};
pub use regions::{LiquidRegion, is_liquid_at};

use check::Checker;

/// A whole scene. Only `domain` and `end_time` are required; every other section has
/// a default (no fluid, no particles, no-slip walls, the paper's coupling, default
/// numerics and output).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Free text shown in reports. Default empty.
    #[serde(default)]
    pub description: String,
    /// Domain box and grid.
    pub domain: Domain,
    /// Liquid and gas. Default: none (a DEM-only scene).
    #[serde(default)]
    pub fluids: Fluids,
    /// Where the liquid starts: shapes of liquid and `Gas(shape)` carved out of them,
    /// applied in order ([`LiquidRegion`]). Default none (all gas).
    #[serde(default)]
    pub liquid_regions: Vec<LiquidRegion>,
    /// Boundary conditions. Default: no-slip walls all round.
    #[serde(default)]
    pub boundaries: BoundarySpec,
    /// Particle materials. Default none.
    #[serde(default)]
    pub materials: Vec<Material>,
    /// Particle sets. Default none.
    #[serde(default)]
    pub particles: Vec<ParticleSet>,
    /// Coupling choices.
    #[serde(default)]
    pub coupling: Coupling,
    /// Numerical choices.
    #[serde(default)]
    pub numerics: Numerics,
    /// Output settings.
    #[serde(default)]
    pub output: Output,
    /// Simulated time at which the run ends (s).
    pub end_time: f64,
    /// Directory of the scene file, against which relative paths resolve.
    #[serde(skip)]
    pub base_dir: Option<PathBuf>,
}

impl Scene {
    /// Checks every physical and geometrical constraint, returning `(key path,
    /// message)` for each problem (empty: the scene is valid).
    pub fn check(&self) -> Vec<(String, String)> {
        let mut c = Checker::default();
        let (has_liquid, has_gas) = (self.has_liquid(), self.has_gas());
        c.at("domain", |c| self.domain.check(c));
        let domain_ok = c.problems.is_empty();
        c.at("fluids", |c| self.fluids.check(c));
        c.at("liquid_regions", |c| {
            for (n, r) in self.liquid_regions.iter().enumerate() {
                c.index(n, |c| {
                    if !has_liquid {
                        c.error("", "a liquid region but `fluids` has no liquid; expected fluids.liquid");
                    } else if !has_gas {
                        c.error("", "a liquid region but `fluids` has no gas, so the domain is all liquid anyway; expected fluids.gas or no liquid_regions");
                    }
                    if domain_ok {
                        r.check(c, &self.domain);
                    }
                });
            }
            regions::check_order(c, &self.liquid_regions);
        });
        if domain_ok {
            c.at("boundaries", |c| {
                self.boundaries.check(c, &self.domain, has_liquid, has_gas)
            });
        }
        c.at("materials", |c| {
            for (n, m) in self.materials.iter().enumerate() {
                c.index(n, |c| {
                    m.check(c);
                    if let Some(k) = self.materials[..n].iter().position(|q| q.name == m.name) {
                        c.error(
                            "name",
                            format!(
                                "'{}' is also the name of materials[{k}]; expected unique names",
                                m.name
                            ),
                        );
                    }
                });
            }
        });
        c.at("particles", |c| {
            for (n, set) in self.particles.iter().enumerate() {
                c.index(n, |c| set.check(c, &self.domain, &self.materials));
            }
        });
        c.at("coupling", |c| self.coupling.check(c));
        c.at("numerics", |c| self.numerics.check(c));
        if self.boundaries.any_contact_angle() {
            let key = if self.boundaries.contact_angle.any_set() {
                "boundaries.contact_angle"
            } else {
                "boundaries.patches"
            };
            if !self.has_surface_tension() {
                c.error(
                    key,
                    "a contact angle other than 90° but no surface tension; expected fluids.surface_tension > 0 with a liquid and a gas",
                );
            } else if self.numerics.curvature != Curvature::HeightFunction {
                c.error(
                    "numerics.curvature",
                    format!(
                        "{:?} with a contact angle other than 90° in {key}; expected HeightFunction, which imposes the angle",
                        self.numerics.curvature
                    ),
                );
            }
        }
        if domain_ok {
            c.at("output", |c| self.output.check(c, &self.domain));
        }
        if !(self.end_time.is_finite() && self.end_time > 0.0) {
            c.error(
                "end_time",
                format!(
                    "{} s is not allowed; expected a positive end time in s",
                    self.end_time
                ),
            );
        }
        c.problems
    }

    /// Whether the scene has a liquid.
    pub fn has_liquid(&self) -> bool {
        self.fluids.liquid.is_some()
    }

    /// Whether the scene has a gas.
    pub fn has_gas(&self) -> bool {
        self.fluids.gas.is_some()
    }

    /// Whether the scene has any fluid (else it is DEM only).
    pub fn has_fluid(&self) -> bool {
        self.has_liquid() || self.has_gas()
    }

    /// Whether the scene has a liquid–gas interface to transport (both fluids).
    pub fn has_interface(&self) -> bool {
        self.has_liquid() && self.has_gas()
    }

    /// Whether surface tension acts (an interface and σ > 0).
    pub fn has_surface_tension(&self) -> bool {
        self.has_interface() && self.fluids.surface_tension > 0.0
    }

    /// Whether the scene has particles (so a DEM, and a coupling if it has a fluid).
    pub fn has_particles(&self) -> bool {
        !self.particles.is_empty()
    }

    /// Whether the grid is 2-D (one cell along y).
    pub fn is_2d(&self) -> bool {
        self.domain.cells[1] == 1
    }

    /// Estimated total particle count (exact for counts and lists; packed files count
    /// their `expected_count`, 0 when not given).
    pub fn particle_count_estimate(&self) -> usize {
        self.particles.iter().map(ParticleSet::count_estimate).sum()
    }

    /// The material called `name`.
    pub fn material(&self, name: &str) -> Option<&Material> {
        self.materials.iter().find(|m| m.name == name)
    }

    /// A path from the scene resolved against the scene file's directory (unchanged
    /// when absolute or when the scene was not loaded from a file).
    pub fn resolve_path(&self, path: &str) -> PathBuf {
        let p = Path::new(path);
        match &self.base_dir {
            Some(dir) if p.is_relative() => dir.join(p),
            _ => p.to_path_buf(),
        }
    }

    /// The grid of the domain.
    pub fn grid(&self) -> Result<Grid, SceneError> {
        Grid::from_extent(self.domain.origin, self.domain.size, self.domain.cells)
            .map_err(|e| invalid("domain", e.to_string()))
    }

    /// The boundary conditions on `grid` (the grid of [`Scene::grid`]).
    pub fn boundaries(&self, grid: &Grid) -> Result<Boundaries, SceneError> {
        let defaults = Side::ALL.map(|s| self.boundaries.side_kind(s).to_patch_kind());
        let mut patches = Vec::with_capacity(self.boundaries.patches.len());
        for (n, spec) in self.boundaries.patches.iter().enumerate() {
            let (lo, hi) = spec
                .cell_ranges(&self.domain)
                .map_err(|(key, msg)| invalid(&format!("boundaries.patches[{n}].{key}"), msg))?;
            patches.push(Patch {
                name: spec.name.clone(),
                side: spec.side.side(),
                lo,
                hi,
                kind: spec.kind.to_patch_kind(),
            });
        }
        Boundaries::new(grid, defaults, patches).map_err(|e| invalid("boundaries", e.to_string()))
    }
}

fn invalid(path: &str, message: String) -> SceneError {
    SceneError::Invalid {
        origin: "scene".into(),
        problems: vec![Problem {
            path: path.into(),
            line: 0,
            column: 0,
            message,
        }],
    }
}
