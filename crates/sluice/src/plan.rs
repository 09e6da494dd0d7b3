//! What a scene models: the solvers a scene switches on, and nothing more.
//!
//! sluice builds only the physics a scene needs (DESIGN.md, "model no more than a
//! scene needs"): a scene without particles carries no DEM and no coupling; with one
//! fluid there is no interface transport; without both a liquid and a gas and a
//! positive σ there is no surface tension. A [`Plan`] is that decision, made once from
//! the scene, with the grid size, particle count and an estimate of the memory.

use sluice_io::Scene;
use sluice_io::scene::{Curvature, DemStep, InterfaceScheme, ParticleSet, read_packed_bed};
use std::fmt;

/// Estimated bytes per fluid cell of a single-phase flow: staggered velocity and its old
/// value (6 f64), pressure and right-hand side (2), conjugate-gradient work vectors (4),
/// the 7-point Poisson matrix (7 × (8 + 4) B), multigrid levels (≈ 1/7 of the finest).
pub const BYTES_PER_CELL_FLOW: f64 = (12.0 * 8.0 + 84.0) * 8.0 / 7.0;
/// Extra bytes per cell for the interface: γ and its old value, ρ, μ, three face
/// fluxes, curvature (8 f64).
pub const BYTES_PER_CELL_INTERFACE: f64 = 8.0 * 8.0;
/// Extra bytes per cell for coupling: ε and its old value, the drag coefficient and the
/// three components of the particle momentum source (6 f64).
pub const BYTES_PER_CELL_COUPLING: f64 = 6.0 * 8.0;
/// Bytes per particle budgeted for the DEM: state, neighbour list and contact history
/// (the DEM issue's goal is ≤ 500 B).
pub const BYTES_PER_PARTICLE: f64 = 500.0;

/// The fluid model a scene switches on.
#[derive(Clone, Debug, PartialEq)]
pub enum FluidModel {
    /// No fluid: a DEM-only scene (particles in vacuum).
    None,
    /// One fluid, no interface transport.
    SinglePhase {
        /// `"liquid"` or `"gas"`.
        phase: &'static str,
    },
    /// Gas and liquid with an interface.
    TwoPhase {
        /// The interface scheme, e.g. `algebraic (C_γ = 1)`.
        interface: String,
        /// Surface tension with its curvature method, or `None` when σ = 0.
        surface_tension: Option<String>,
    },
}

/// The DEM part of a plan.
#[derive(Clone, Debug, PartialEq)]
pub struct DemModel {
    /// Number of particles (from the counts in the scene, or the packed files).
    pub particles: usize,
    /// Number of particle sets.
    pub sets: usize,
    /// Number of materials.
    pub materials: usize,
    /// How the DEM step is chosen, e.g. `auto (sub-cycled at its stable step)`.
    pub step: String,
}

/// The coupling part of a plan.
#[derive(Clone, Debug, PartialEq)]
pub struct CouplingModel {
    /// Drag law name.
    pub drag: String,
    /// How the drag is advanced: `SemiImplicit` or `Explicit`.
    pub drag_treatment: String,
    /// `TwoWay` or `OneWay`.
    pub direction: String,
    /// The volume-averaged formulation, `A` or `B` (Zhou et al. 2010).
    pub formulation: String,
    /// Every fluid–particle force, on or off, with the reason.
    pub forces: Vec<crate::forces::ForceChoice>,
    /// Void-fraction method.
    pub void_fraction: String,
    /// Warnings on choices the scene makes doubtful, each naming its key (a drag law
    /// outside its Reynolds range, [`crate::drag_range`]).
    pub warnings: Vec<String>,
}

/// What a scene would model, decided once from the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Where the scene came from.
    pub origin: String,
    /// Cell counts per axis.
    pub cells: [usize; 3],
    /// Cell spacing per axis (m).
    pub spacing: [f64; 3],
    /// 2 or 3.
    pub dimension: usize,
    /// The fluid model.
    pub fluid: FluidModel,
    /// The DEM, if the scene has particles.
    pub dem: Option<DemModel>,
    /// The coupling, if the scene has both a fluid and particles.
    pub coupling: Option<CouplingModel>,
    /// Sides whose default is not a no-slip wall (`ZMax PressureOutlet`), then the
    /// patches (`'jet' VelocityInlet on ZMin`).
    pub patches: Vec<String>,
    /// End time (s).
    pub end_time: f64,
    /// Output interval (s).
    pub output_interval: f64,
    /// Checkpoint interval (s), if the scene asks for checkpoints.
    pub checkpoint_interval: Option<f64>,
    /// Estimated memory of the run (bytes).
    pub memory_bytes: f64,
}

/// Why a scene cannot be planned.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// The scene file could not be read or is invalid.
    #[error("{0}")]
    Scene(#[from] sluice_io::SceneError),
    /// A coupling choice the scene cannot use (the key and why).
    #[error("{key}: {message}")]
    Coupling {
        /// Key path, e.g. `coupling.void_fraction`.
        key: String,
        /// What is wrong and what to choose instead.
        message: String,
    },
    /// A packed-bed file named by the scene cannot be read.
    #[error("{key}: {message}")]
    PackedBed {
        /// Key path of the particle set, e.g. `particles[0].file`.
        key: String,
        /// What is wrong.
        message: String,
    },
}

impl Plan {
    /// Decides what `scene` models. Packed-bed files are opened and counted, so a
    /// missing or malformed file is caught here and not an hour into a run.
    pub fn new(scene: &Scene, origin: &str) -> Result<Plan, PlanError> {
        let grid = scene.grid()?;
        let boundaries = scene.boundaries(&grid)?;
        let fluid = match (scene.has_liquid(), scene.has_gas()) {
            (false, false) => FluidModel::None,
            (true, false) => FluidModel::SinglePhase { phase: "liquid" },
            (false, true) => FluidModel::SinglePhase { phase: "gas" },
            (true, true) => FluidModel::TwoPhase {
                interface: match &scene.numerics.interface {
                    InterfaceScheme::Algebraic { c_gamma } => {
                        format!("algebraic compression VOF (C_γ = {c_gamma})")
                    }
                    InterfaceScheme::Geometric => "geometric PLIC VOF".to_string(),
                },
                surface_tension: scene.has_surface_tension().then(|| {
                    format!(
                        "σ = {} N/m, {} curvature",
                        scene.fluids.surface_tension,
                        match scene.numerics.curvature {
                            Curvature::Csf => "CSF",
                            Curvature::HeightFunction => "height-function",
                        }
                    )
                }),
            },
        };
        let mut particles = 0usize;
        let mut largest: f64 = 0.0;
        for (n, set) in scene.particles.iter().enumerate() {
            particles += match set {
                ParticleSet::Packed {
                    file,
                    expected_count,
                    ..
                } => {
                    let path = scene.resolve_path(file);
                    let bed = read_packed_bed(&path).map_err(|e| PlanError::PackedBed {
                        key: format!("particles[{n}].file"),
                        message: format!("{}: {e}", path.display()),
                    })?;
                    if let Some(expected) = expected_count
                        && *expected != bed.len()
                    {
                        return Err(PlanError::PackedBed {
                            key: format!("particles[{n}].expected_count"),
                            message: format!(
                                "{} holds {} particles; the scene expects {expected}",
                                path.display(),
                                bed.len()
                            ),
                        });
                    }
                    largest = bed.iter().map(|p| p.diameter).fold(largest, f64::max);
                    bed.len()
                }
                ParticleSet::Insert { diameter, .. } => {
                    largest = largest.max(diameter.max_diameter());
                    set.count_estimate()
                }
                ParticleSet::List { particles, .. } => {
                    largest = particles.iter().map(|p| p.diameter).fold(largest, f64::max);
                    set.count_estimate()
                }
            };
        }
        let mut kernel_warnings = Vec::new();
        if scene.has_fluid() && scene.has_particles() {
            kernel_warnings = check_coupling(scene, &grid, largest)?;
        } else if scene.coupling != sluice_io::scene::Coupling::default() {
            // Every coupling key acts between a fluid and particles; set on a scene with
            // one of them only, it would be read and ignored.
            return Err(PlanError::Coupling {
                key: "coupling".into(),
                message: format!(
                    "the scene has {}; the coupling acts between a fluid and particles: remove the coupling section or add the missing part",
                    if scene.has_fluid() {
                        "a fluid but no particles"
                    } else if scene.has_particles() {
                        "particles but no fluid"
                    } else {
                        "neither a fluid nor particles"
                    }
                ),
            });
        }
        let dem = scene.has_particles().then(|| DemModel {
            particles,
            sets: scene.particles.len(),
            materials: scene.materials.len(),
            step: match scene.numerics.dem_dt {
                DemStep::Auto => "auto (sub-cycled at the stable step of the materials)".into(),
                DemStep::Fixed(dt) => format!("fixed {dt:e} s (checked against the stable step)"),
            },
        });
        let coupling = (scene.has_fluid() && scene.has_particles()).then(|| {
            let c = &scene.coupling;
            CouplingModel {
                drag: format!("{:?}", c.drag),
                drag_treatment: format!("{:?}", c.drag_treatment),
                direction: format!("{:?}", c.direction),
                formulation: format!("{:?}", c.formulation),
                forces: crate::forces::coupling_forces(scene),
                void_fraction: format!("{:?} (ε_min = {})", c.void_fraction, c.min_void_fraction),
                warnings: crate::drag_range::drag_range_warning(
                    scene,
                    crate::build::drag_law(c.drag).as_ref(),
                    largest,
                    crate::build::fastest_inlet(&boundaries),
                )
                .into_iter()
                .chain(kernel_warnings)
                .collect(),
            }
        });
        let mut patches: Vec<String> = sluice_mesh::Side::ALL
            .iter()
            .filter(|&&side| *boundaries.default_kind(side) != sluice_mesh::PatchKind::NoSlipWall)
            .map(|&side| format!("{} {}", side.name(), boundaries.default_kind(side).name()))
            .collect();
        patches.extend(
            boundaries
                .patches()
                .iter()
                .map(|p| format!("'{}' {} on {}", p.name, p.kind.name(), p.side.name())),
        );
        let cells = grid.cell_count() as f64;
        let mut memory = 0.0;
        if fluid != FluidModel::None {
            memory += cells * BYTES_PER_CELL_FLOW;
        }
        if matches!(fluid, FluidModel::TwoPhase { .. }) {
            memory += cells * BYTES_PER_CELL_INTERFACE;
        }
        if coupling.is_some() {
            memory += cells * BYTES_PER_CELL_COUPLING;
        }
        memory += particles as f64 * BYTES_PER_PARTICLE;
        Ok(Plan {
            origin: origin.to_string(),
            cells: grid.cells(),
            spacing: grid.spacing(),
            dimension: grid.dimension(),
            fluid,
            dem,
            coupling,
            patches,
            end_time: scene.end_time,
            output_interval: scene.output.interval,
            checkpoint_interval: scene.output.checkpoint_interval,
            memory_bytes: memory,
        })
    }

    /// Names of the active solvers, in step order.
    pub fn solvers(&self) -> Vec<&'static str> {
        let mut s = Vec::new();
        if self.coupling.is_some() {
            s.push("void fraction");
        }
        match &self.fluid {
            FluidModel::None => {}
            FluidModel::SinglePhase { .. } => s.push("incompressible flow"),
            FluidModel::TwoPhase {
                surface_tension, ..
            } => {
                s.push("interface transport");
                s.push("incompressible flow");
                if surface_tension.is_some() {
                    s.push("surface tension");
                }
            }
        }
        if self.coupling.is_some() {
            s.push("fluid-particle coupling");
        }
        if self.dem.is_some() {
            s.push("DEM");
        }
        s
    }
}

impl fmt::Display for Plan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [nx, ny, nz] = self.cells;
        writeln!(f, "{}: valid", self.origin)?;
        writeln!(
            f,
            "  grid      {nx} × {ny} × {nz} = {} cells ({}-D), spacing {} × {} × {} mm",
            nx * ny * nz,
            self.dimension,
            short(self.spacing[0] * 1e3),
            short(self.spacing[1] * 1e3),
            short(self.spacing[2] * 1e3)
        )?;
        writeln!(f, "  solvers   {}", self.solvers().join(" → "))?;
        match &self.fluid {
            FluidModel::None => writeln!(f, "  fluid     none (no flow solver, no coupling)")?,
            FluidModel::SinglePhase { phase } => writeln!(
                f,
                "  fluid     {phase} only (no interface transport, no surface tension)"
            )?,
            FluidModel::TwoPhase {
                interface,
                surface_tension,
            } => {
                writeln!(f, "  fluid     gas + liquid, {interface}")?;
                match surface_tension {
                    Some(st) => writeln!(f, "  tension   {st}")?,
                    None => writeln!(f, "  tension   none (σ = 0)")?,
                }
            }
        }
        match &self.dem {
            Some(d) => writeln!(
                f,
                "  DEM       {} particles in {} set(s), {} material(s); step {}",
                d.particles, d.sets, d.materials, d.step
            )?,
            None => writeln!(f, "  DEM       none (no particles)")?,
        }
        if let Some(c) = &self.coupling {
            writeln!(
                f,
                "  coupling  {}, model {}; drag {} ({}); void fraction {}",
                c.direction, c.formulation, c.drag, c.drag_treatment, c.void_fraction
            )?;
            for force in &c.forces {
                writeln!(
                    f,
                    "    {:<18} {} ({})",
                    force.name,
                    if force.on { "on" } else { "off" },
                    force.reason
                )?;
            }
            for w in &c.warnings {
                writeln!(f, "  warning   {w}")?;
            }
        }
        if !self.patches.is_empty() {
            writeln!(
                f,
                "  boundary  {} (other sides no-slip walls)",
                self.patches.join("; ")
            )?;
        }
        writeln!(f, "  end time  {} s", self.end_time)?;
        match self.checkpoint_interval {
            Some(c) => writeln!(
                f,
                "  output    every {} s, checkpoints every {c} s",
                self.output_interval
            )?,
            None => writeln!(f, "  output    every {} s", self.output_interval)?,
        }
        write!(
            f,
            "  memory    ≈ {:.1} MiB (estimate)",
            self.memory_bytes / (1024.0 * 1024.0)
        )
    }
}

/// Refuses coupling choices the scene cannot use: the centroid void fraction with
/// particles larger than the smallest active cell side (a particle's whole volume in
/// one cell overfills it and ε jumps by more than a cell's worth as the centre crosses
/// a face; use `ExactOverlap` or `Smoothed`), and a capillary force without both a gas
/// and a liquid (equation (16) acts on the interface).
fn check_coupling(
    scene: &Scene,
    grid: &sluice_mesh::Grid,
    largest: f64,
) -> Result<Vec<String>, PlanError> {
    use sluice_io::scene::VoidFractionMethod;
    let h = sluice_mesh::Axis::ALL
        .into_iter()
        .filter(|a| grid.is_active(*a))
        .map(|a| grid.h(a))
        .fold(f64::INFINITY, f64::min);
    if scene.coupling.void_fraction == VoidFractionMethod::Centroid && largest > h {
        return Err(PlanError::Coupling {
            key: "coupling.void_fraction".into(),
            message: format!(
                "Centroid with particles of {} mm in cells of {} mm: a particle larger than a cell overfills it; expected ExactOverlap or Smoothed(bandwidth: …)",
                short(largest * 1e3),
                short(h * 1e3)
            ),
        });
    }
    if scene.coupling.capillary.is_some() && !scene.has_interface() {
        return Err(PlanError::Coupling {
            key: "coupling.capillary".into(),
            message: "a capillary force (Li & Li 2017, eq. (16)) acts on a gas–liquid interface; the scene has one fluid: remove the key or add the other fluid".into(),
        });
    }
    Ok(kernel_warning(scene.coupling.void_fraction, largest, h)
        .into_iter()
        .collect())
}

/// A warning for a void-fraction kernel that `cargo xtask validate --case
/// coupling/stability` measured more than 10 % off a lone bead's terminal speed for
/// particles of `d` in cells of `h` (2 mm and 0.2 mm glass hovering in water, d/h =
/// 0.2–2): a particle of about a cell fills its own cell, and the drag law's
/// ε-correction and the fluid its cell drags along move its settling speed — the
/// centroid by 26–33 % at d/h = 1, exact overlap by 17–32 % in 5 of its 6 runs at d/h =
/// 1–2 (ε at the floor from 1.5) — where a kernel of 3 d keeps ε ≈ 1 and the speed
/// within 2.2 % at every d/h, and one of 1 d within 2–11 %.
fn kernel_warning(method: sluice_io::scene::VoidFractionMethod, d: f64, h: f64) -> Option<String> {
    use sluice_io::scene::VoidFractionMethod as V;
    let sizes = format!(
        "particles of {} mm in cells of {} mm",
        short(d * 1e3),
        short(h * 1e3)
    );
    let fix = format!(
        "expected Smoothed(bandwidth: {}) (3 particle diameters, in m) or cells of at least {} mm",
        short(3.0 * d),
        short(2.0 * d * 1e3)
    );
    match method {
        V::Centroid if d > 0.5 * h => Some(format!(
            "coupling.void_fraction: Centroid with {sizes} (d/Δx = {}): each particle's whole volume in one cell leaves ε = {} there, and lone beads settled 26–33 % off their terminal speed at d/Δx = 1 (coupling/stability); {fix}",
            short(d / h),
            short(1.0 - std::f64::consts::PI / 6.0 * (d / h).powi(3)),
        )),
        V::ExactOverlap if d >= h => Some(format!(
            "coupling.void_fraction: ExactOverlap with {sizes} (d/Δx = {}): a particle as large as a cell fills most of it, and lone beads settled 17–32 % off their terminal speed in 5 of 6 runs at d/Δx = 1–2, with ε at its floor from 1.5 (coupling/stability); {fix}",
            short(d / h)
        )),
        V::Smoothed { bandwidth } if d >= h && bandwidth < SMOOTHED_MIN * d => Some(format!(
            "coupling.void_fraction: Smoothed with a bandwidth of {} m for {sizes}: a kernel narrower than {SMOOTHED_MIN} particle diameter spreads a particle as large as a cell little beyond its own cells, towards ExactOverlap's 17–32 % error (one of 1 diameter was 2–11 % off, of 3 within 2.2 %: coupling/stability); {fix}",
            short(bandwidth)
        )),
        _ => None,
    }
}

/// The narrowest smoothing kernel, in particle diameters, that the stability chart
/// measured for particles as large as a cell (2–11 % off; 3 diameters within 2.2 %).
const SMOOTHED_MIN: f64 = 1.0;

/// A number to 6 significant figures without trailing zeros.
fn short(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// Loads, validates and plans the scene file at `path`: the library form of
/// `sluice check`.
pub fn check(path: impl AsRef<std::path::Path>) -> Result<Plan, PlanError> {
    let path = path.as_ref();
    let scene = sluice_io::load_scene(path)?;
    Plan::new(&scene, &path.display().to_string())
}
