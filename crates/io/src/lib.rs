//! # sluice-io
//!
//! Scene files (RON + serde), ParaView output (XML VTK via vtkio, `.pvd` collections)
//! and CSV time series for sluice.
//!
//! ```
//! use sluice_io::{parse_scene, output::{FieldData, write_fields_vti}};
//!
//! let scene = parse_scene(
//!     r#"(
//!         domain: (size: (0.2, 0.01, 0.1), cells: (20, 1, 10)), // 2-D: ny = 1
//!         fluids: (
//!             liquid: (density: 998.2, viscosity: 1.0e-3),
//!             gas: (density: 1.2, viscosity: 1.85e-5),
//!             surface_tension: 0.0728,
//!         ),
//!         liquid_regions: [Below(height: 0.05)],
//!         boundaries: (z_max: PressureOutlet(pressure: 0.0)),
//!         end_time: 0.5,
//!     )"#,
//!     "tank.ron",
//! )
//! .unwrap();
//! assert!(scene.has_interface() && scene.is_2d() && !scene.has_particles());
//! let grid = scene.grid().unwrap();
//! let _boundaries = scene.boundaries(&grid).unwrap();
//!
//! let gamma = vec![1.0; grid.cell_count()];
//! let dir = std::env::temp_dir().join(format!("sluice-io-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! write_fields_vti(dir.join("t0.vti"), &grid, &[("liquid_fraction", FieldData::Scalar(&gamma))], true).unwrap();
//! # std::fs::remove_dir_all(&dir).unwrap();
//!
//! // Errors name the key, the line and column, and what was expected:
//! let err = parse_scene("(domain: (size: (1.0, 1.0, 1.0), cells: (4, 4, 4)),\n end_time: -1.0)", "x.ron")
//!     .unwrap_err();
//! assert_eq!(err.to_string(), "x.ron:2:2: end_time: -1 s is not allowed; expected a positive end time in s");
//! ```
//!
//! ## Scene format
//!
//! A scene is one RON struct. SI units throughout (m, s, kg/m³, Pa s, N/m, Pa). The
//! `implicit_some` extension is on: optional values are written bare (`capillary: 0.5`
//! rather than `Some(0.5)`). Unknown keys are errors. Only `domain` and `end_time` are
//! required; every other section and most keys have defaults (documented on each type).
//!
//! | key | type | default |
//! |---|---|---|
//! | `description` | string | `""` |
//! | `domain` | [`scene::Domain`]: `origin`, `size` (m), `cells` (whole numbers; `ny = 1` is 2-D) | required |
//! | `fluids` | [`scene::Fluids`]: `liquid`, `gas` (each `(density, viscosity)`), `surface_tension` | no fluid (DEM only) |
//! | `liquid_regions` | list of [`scene::LiquidRegion`]: `Box(min, max)`, `Sphere(centre, radius)`, `Below(height)` add liquid, `Gas(shape)` carves gas out, in order | `[]` (all gas) |
//! | `boundaries` | [`scene::BoundarySpec`]: `default`, `x_min` … `z_max`, `patches` | no-slip walls |
//! | `materials` | list of [`scene::Material`] | `[]` |
//! | `particles` | list of [`scene::ParticleSet`]: `Insert(..)`, `Packed(..)`, `List(..)` | `[]` |
//! | `coupling` | [`scene::Coupling`] | Du Plessis–Masliyah, added mass and pressure gradient on, ε_min = 0.3 |
//! | `numerics` | [`scene::Numerics`] | algebraic VOF C_γ = 1, CSF, CFL 0.5, multigrid CG, DEM `Auto`, g = (0, 0, −9.81) |
//! | `output` | [`scene::Output`] | `output/`, every 0.01 s, zlib |
//! | `end_time` | s | required |
//!
//! Boundary kinds: `NoSlipWall`, `FreeSlipWall`, `VelocityInlet(speed: Constant(v) |
//! Pulse(t0, t1, on, off) | Table([(t, v), …]), liquid_fraction)`,
//! `PressureOutlet(pressure, backflow_liquid_fraction)`, `Periodic` (whole sides, in
//! pairs); `boundaries.contact_angle: (z_min: 60.0, …)` sets static contact angles
//! (degrees, through the liquid) per wall side. A patch is `(name, side: ZMin, x: (from,
//! to), y: (from, to), kind, contact_angle)` (the angle optional, walls only) with
//! ranges **in metres** along the side's tangential axes (an omitted range covers the
//! whole side); ranges must fall on cell faces to 1e-6 of a cell and are converted to
//! whole-cell indices of [`sluice_mesh::Patch`].
//!
//! Particle sets: `Insert(material, amount: Count(n) | VolumeFraction(φ), diameter:
//! Fixed(d) | Uniform(min, max) | Normal(mean, std, clip) | Table([(d, fraction), …]),
//! region: Box(min, max) | Cylinder(base, axis, radius, length), velocity, seed)`;
//! `Packed(material, file, expected_count, velocity)` reads `id,x,y,z,d` CSV (gzip
//! allowed) relative to the scene file ([`scene::read_packed_bed`],
//! [`Scene::resolve_path`]); `List(material, particles: [(position, diameter,
//! velocity), …])`.
//!
//! Initial regions apply in order, as OpenFOAM's `setFields` does: the domain starts
//! as gas, each shape fills its inside with liquid, each `Gas(shape)` empties it again;
//! Hysing's rising bubble is `liquid_regions: [Below(height: 2.0),
//! Gas(Sphere(centre: (0.5, 0.00625, 0.5), radius: 0.25))]`
//! (`examples/rising-bubble-2d.ron`, [`scene::is_liquid_at`]).
//!
//! Checks after parsing (all problems are reported, each with its line:column):
//! positive densities, viscosities, diameters, sizes, intervals, end time; σ ≥ 0 and
//! only with two fluids; cells ≥ 1; 0 < CFL ≤ 1; restitution in (0, 1]; Poisson ratio
//! in (−1, 0.5); known material names; patches inside their side, on cell faces, not
//! overlapping, not on periodic sides; periodic sides in pairs; liquid fractions that
//! match the fluids; regions, probes and particles inside the domain; a `Gas` region
//! after a liquid one; probe names unique and without commas, quotes or control
//! characters (they name the columns of `probes.csv`); finite particle velocities;
//! listed particles that do not overlap (a cell list, at any count); an inserted set's
//! solid volume at most 0.64 of its region. [`load_scene`] then reads every packed bed
//! the scene names and refuses, with the bed's file and line, one without particles,
//! with a centre outside the domain, or with two particles overlapping by more than
//! [`scene::PACKED_OVERLAP`] (1 %) of the smaller diameter.
//!
//! ## Bounds on what is read
//!
//! A scene file is read up to [`scene::MAX_SCENE_BYTES`] (64 MiB) and must be UTF-8 (a
//! byte-order mark is skipped; UTF-16 and stray bytes are refused with their line and
//! column). A packed bed is streamed: a line longer than [`scene::MAX_PACKED_LINE`]
//! (4 KiB) or a text longer than [`scene::MAX_PACKED_BYTES`] (64 MiB, after inflating
//! gzip) is refused with the file and line, so `/dev/zero` or a gzip bomb fails after a
//! few kilobytes or at the cap ([`scene::read_packed_bed_with`] takes other bounds). A
//! checkpoint must be a regular file and is read to its stated length; its records
//! are taken only when the bytes they claim are there, a record name given twice is
//! refused, and [`checkpoint::Checkpoint::finite_array`] refuses the non-finite entry of
//! a state with its record and index.
//!
//! ## Output
//!
//! [`output::write_fields_vti`] (cell data on ImageData), [`output::write_particles_vtp`]
//! (PolyData vertices), [`output::VtkSeries`] (numbered files + `.pvd`),
//! [`output::CsvSeries`] (append-only CSV with units). Every VTK and `.pvd` file is
//! written to a temporary file in the same directory and renamed.

pub mod checkpoint;
pub mod output;
pub mod scene;

pub use scene::{Problem, Scene, SceneError, load_scene, parse_scene};
