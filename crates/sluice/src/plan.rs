//! What a scene models: the solvers a scene switches on, and nothing more.
//!
//! sluice builds only the physics a scene needs (DESIGN.md, "model no more than a
//! scene needs"): a scene without particles carries no DEM and no coupling; with one
//! fluid there is no interface transport; without both a liquid and a gas and a
//! positive σ there is no surface tension. A [`Plan`] is that decision, made once from
//! the scene, with the grid size, particle count and an estimate of the memory.

use crate::Limits;
use sluice_io::Scene;
use sluice_io::scene::{Curvature, DemStep, InterfaceScheme, ParticleSet, read_packed_bed};
use std::fmt;

/// Bytes per cell (ghost layers along the active axes counted) of a single-phase flow
/// model: the staggered velocity with its old and predicted values and face
/// coefficients, pressure, right-hand side and the conjugate-gradient vectors, the
/// 7-point Poisson operator and its multigrid hierarchy, ρ, μ and ε on cells and faces
/// — about 80 f64. Measured as the slope of the peak resident memory (`VmHWM`) of
/// `sluice run` over 40³ and 80³ grids of water: 635 and 640 B per cell.
pub const BYTES_PER_CELL_FLOW: f64 = 640.0;
/// Extra bytes per cell for the interface of a gas–liquid flow: γ with its old value
/// and face fluxes, the limiter's bounds and corrections, the mixture's ρ and μ on
/// faces and the interface's step limit — about 50 f64; measured as for
/// [`BYTES_PER_CELL_FLOW`] on the same grids under air: 395 B per cell.
pub const BYTES_PER_CELL_INTERFACE: f64 = 400.0;
/// Extra bytes per cell for the coupling: ε with its old value, the particle → cell
/// and face maps, the drag coefficient and the momentum source on faces, the owed
/// momentum and the added-mass velocity — about 80 f64; measured as the peak memory
/// a 40³ gas–liquid run gains with 2,000 beads (less their own): 650 B per cell.
pub const BYTES_PER_CELL_COUPLING: f64 = 650.0;
/// Bytes per particle of the DEM: state, forces, the fluid terms, the neighbour list
/// and contact history; measured as for [`BYTES_PER_CELL_FLOW`] on a bed of 100,000
/// beads: 666 B per particle.
pub const BYTES_PER_PARTICLE: f64 = 670.0;
/// The program itself (code, thread stacks, allocator arenas), measured as the peak
/// memory of a run of a 4³ grid: 9.3 MiB.
pub const BYTES_BASE: f64 = 10.0 * 1024.0 * 1024.0;

/// The cells of `cells` with one ghost layer on each side of every active axis (more
/// than one cell), which every cell field holds.
pub fn ghosted_cells(cells: [usize; 3]) -> f64 {
    cells
        .iter()
        .map(|&n| if n > 1 { n as f64 + 2.0 } else { n as f64 })
        .product()
}

/// The memory a run of `cells` cells takes (bytes): the fluid (`fluid`), its interface
/// (`interface`), the coupling (`coupled`) and `particles` particles, from the
/// measured per-cell and per-particle costs above.
pub fn memory_estimate(
    cells: [usize; 3],
    fluid: bool,
    interface: bool,
    coupled: bool,
    particles: f64,
) -> f64 {
    let g = ghosted_cells(cells);
    let mut bytes = BYTES_BASE + particles * BYTES_PER_PARTICLE;
    if fluid {
        bytes += g * BYTES_PER_CELL_FLOW;
    }
    if interface {
        bytes += g * BYTES_PER_CELL_INTERFACE;
    }
    if coupled {
        bytes += g * BYTES_PER_CELL_COUPLING;
    }
    bytes
}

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
    /// Estimated memory of the run (bytes, [`memory_estimate`]).
    pub memory_bytes: f64,
    /// Warnings on the scene as a whole, each naming its key (an end time no run
    /// reaches: [`crate::step_watch::absurd_step_warning`]).
    pub warnings: Vec<String>,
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
    /// The run would take more memory than the machine has (or `--max-memory` allows).
    #[error(
        "domain.cells and particles: the run needs ≈ {} MiB; {} {} MiB (reduce domain.cells or the particle count{})",
        mib(*.estimate),
        match set_by { crate::LimitSource::Given => "--max-memory allows", crate::LimitSource::Available => "the machine has available (MemAvailable)" },
        mib(*.limit),
        match set_by { crate::LimitSource::Given => ", or raise --max-memory", crate::LimitSource::Available => ", or set --max-memory to override" }
    )]
    Memory {
        /// Estimated bytes ([`memory_estimate`]).
        estimate: f64,
        /// The limit (bytes).
        limit: f64,
        /// Where the limit came from.
        set_by: crate::LimitSource,
    },
    /// The run would write more output files than [`crate::MAX_OUTPUT_FILES`].
    #[error(
        "end_time / output.interval: {} s / {} s makes {files:.3e} output files ({series} series); at most {} are written (expected output.interval ≥ {:e} s, or a shorter end_time)",
        crate::limits::number(*end_time),
        crate::limits::number(*interval),
        crate::MAX_OUTPUT_FILES,
        end_time * *series as f64 / crate::MAX_OUTPUT_FILES
    )]
    OutputFiles {
        /// Files the run would write.
        files: f64,
        /// `end_time` (s).
        end_time: f64,
        /// `output.interval` (s).
        interval: f64,
        /// VTK series written at each output (at least 1).
        series: usize,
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
    /// Decides what `scene` models, within the machine's memory
    /// ([`Plan::within`] with [`Limits::default`]).
    pub fn new(scene: &Scene, origin: &str) -> Result<Plan, PlanError> {
        Plan::within(scene, origin, &Limits::default())
    }

    /// Decides what `scene` models. Packed-bed files are opened and counted, so a
    /// missing or malformed file is caught here and not an hour into a run; the memory
    /// estimate and the number of output files are checked against `limits` before
    /// anything the size of the grid is allocated.
    pub fn within(scene: &Scene, origin: &str, limits: &Limits) -> Result<Plan, PlanError> {
        let grid = scene.grid()?;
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
        let has_fluid = scene.has_fluid();
        let memory = memory_estimate(
            grid.cells(),
            has_fluid,
            matches!(fluid, FluidModel::TwoPhase { .. }),
            has_fluid && scene.has_particles(),
            particles as f64,
        );
        limits.check_memory(memory)?;
        let series = usize::from(has_fluid && !scene.output.fields.is_empty())
            + usize::from(scene.has_particles() && scene.output.particles);
        crate::limits::check_output_files(scene.end_time, scene.output.interval, series)?;
        let boundaries = scene.boundaries(&grid)?;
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
        let warnings = if has_fluid {
            let speed = crate::speed_bound::physical_speed(scene, &boundaries);
            crate::step_watch::absurd_step_warning(scene, speed, None)
                .into_iter()
                .collect()
        } else {
            Vec::new()
        };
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
            warnings,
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
        for w in &self.warnings {
            writeln!(f, "  warning   {w}")?;
        }
        if !self.patches.is_empty() {
            writeln!(
                f,
                "  boundary  {} (other sides no-slip walls)",
                self.patches.join("; ")
            )?;
        }
        let number = crate::limits::number;
        writeln!(f, "  end time  {} s", number(self.end_time))?;
        match self.checkpoint_interval {
            Some(c) => writeln!(
                f,
                "  output    every {} s, checkpoints every {} s",
                number(self.output_interval),
                number(c)
            )?,
            None => writeln!(f, "  output    every {} s", number(self.output_interval))?,
        }
        write!(f, "  memory    ≈ {} MiB (estimate)", mib(self.memory_bytes))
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

/// `bytes` in MiB with a thousands separator, e.g. `502,382`, or to 0.1 MiB below 100.
fn mib(bytes: f64) -> String {
    let m = bytes / (1024.0 * 1024.0);
    if m < 100.0 {
        return format!("{m:.1}");
    }
    let digits = format!("{:.0}", m);
    let mut out = String::new();
    for (n, c) in digits.chars().enumerate() {
        if n > 0 && (digits.len() - n) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// A number to 6 significant figures without trailing zeros.
fn short(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// Loads, validates and plans the scene file at `path`: the library form of
/// `sluice check`, within the machine's memory.
pub fn check(path: impl AsRef<std::path::Path>) -> Result<Plan, PlanError> {
    check_within(path, &Limits::default())
}

/// [`check`] within `limits`.
pub fn check_within(path: impl AsRef<std::path::Path>, limits: &Limits) -> Result<Plan, PlanError> {
    let path = path.as_ref();
    let scene = sluice_io::load_scene(path)?;
    Plan::within(&scene, &path.display().to_string(), limits)
}
