//! The fluid of a run: the two-phase flow of `sluice-vof` (interface transport,
//! equations (1)–(2) of Li & Li 2017, then momentum and pressure, with the surface
//! tension of equations (7)–(8) when σ > 0), or for a scene with one fluid its
//! incompressible flow alone ([`FluidSolver`]); built from the scene, restored from a
//! checkpoint, and written as a ParaView series of cell fields and probe values at each
//! output time. The time loop that steps it is [`crate::Simulation`]'s.
//!
//! A step that fails — a pressure solve that does not converge, a non-finite value —
//! stops the run with the time, the step and the solver's message (field and cell, or
//! the residual); the residual history of a failed solve is written to
//! `pressure-residuals.csv` beside the output. Files already written stay intact.

use crate::RunError;
use crate::checkpoint::{FLUX_FIT_POTENTIAL, FlowMeta, Restore, read_flow, set_flow};
use crate::fluid_solver::{FluidSolver, StepSummary};
use crate::simulation::fresh_csv;
use sluice_io::Scene;
use sluice_io::checkpoint::Checkpoint;
use sluice_io::output::{CsvSeries, FieldData, VtkSeries, WriteHook};
use sluice_io::scene::{Curvature, FieldName, InterfaceScheme, LiquidRegion, Preconditioner};
use sluice_mesh::{Axis, CellField, Grid, Vec3};
use sluice_vof::{
    AlgebraicParams, ContactAngles, CurvatureMethod, DtLimit, FlowError, FlowModel, FlowParams,
    Fluid, Formulation, GeometricParams, Mixture, NormalMethod, PreconditionerKind, SolveError,
    SolveParams, SurfaceTension, TwoPhaseModel,
};
use std::path::{Path, PathBuf};

/// Columns of the fluid diagnostics CSV, with units (`liquid_volume`, `gamma_overshoot`
/// and `curvature_fallback` are 0 for one fluid). `curvature_fallback` is the fraction of
/// interface cells whose height-function curvature came from their neighbours, a surface
/// fit or CSF rather than their own heights (0 without height functions): a value that
/// climbs towards 1 marks an interface breaking up below the grid scale.
pub const FLOW_DIAGNOSTICS: [(&str, &str); 9] = [
    ("t", "s"),
    ("steps", "1"),
    ("dt", "s"),
    ("liquid_volume", "m3"),
    ("max_speed", "m/s"),
    ("pressure_iterations", "1"),
    ("pressure_residual", "1"),
    ("gamma_overshoot", "1"),
    ("curvature_fallback", "1"),
];

/// Sub-samples per active axis of a cell when the initial liquid fraction is set from
/// the scene's regions: cells wholly inside or outside a region get exactly 1 or 0, a
/// cell cut by a region boundary gets the fraction of its 8 × 8 (× 8) sample points
/// inside (error ≤ 1/8 of the cell; exact for region faces on cell faces).
pub const REGION_SAMPLES: usize = 8;

/// The fluid of a run (module docs): the solver, its field series and probes, and what
/// its checkpoints record.
pub struct FluidPart {
    grid: Grid,
    model: FluidSolver,
    output_dir: PathBuf,
    fields_out: VtkSeries,
    probes: Option<(CsvSeries, Vec<[usize; 3]>)>,
    volume0: Option<f64>,
}

/// The name of what set the step `dt`: the limit equal to it, else `"max_dt"` or the
/// controller's growth bound.
pub(crate) fn binding_limit(limits: &[DtLimit], dt: f64, max_dt: f64) -> &'static str {
    limits
        .iter()
        .find(|l| l.dt == dt)
        .map(|l| l.name)
        .unwrap_or(if dt == max_dt { "max_dt" } else { "growth" })
}

/// The initial liquid fraction of every cell from the scene's liquid regions, applied
/// in order (liquid shapes, then `Gas` shapes carved out of them:
/// [`sluice_io::scene::is_liquid_at`]), by [`REGION_SAMPLES`] sub-samples per active
/// axis: γ of a cell is the fraction of its equal sub-cells whose centre lies in the
/// liquid, the midpoint rule for the cell average of the liquid indicator, so it is a
/// volume fraction in [0, 1] and the liquid volume Σ γ V errs by at most the volume of
/// the sub-cells that the region boundaries cut.
pub fn initial_liquid_fraction(grid: &Grid, regions: &[LiquidRegion]) -> CellField {
    let h = grid.spacing();
    let n = Axis::ALL.map(|a| if grid.is_active(a) { REGION_SAMPLES } else { 1 });
    let total = (n[0] * n[1] * n[2]) as f64;
    let inside = |p: [f64; 3]| sluice_io::scene::is_liquid_at(regions, p);
    CellField::from_fn(grid, |c| {
        let lo = [c.x - 0.5 * h[0], c.y - 0.5 * h[1], c.z - 0.5 * h[2]];
        let mut count = 0usize;
        for k in 0..n[2] {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    let s = [i, j, k];
                    let p = [0, 1, 2].map(|a| lo[a] + (s[a] as f64 + 0.5) * h[a] / n[a] as f64);
                    count += usize::from(inside(p));
                }
            }
        }
        count as f64 / total
    })
}

fn fluid(f: &sluice_io::scene::Fluid) -> Fluid {
    Fluid {
        density: f.density,
        viscosity: f.viscosity,
    }
}

impl FluidPart {
    /// The fluid of `scene` (from the file `origin`, for messages), restored from the
    /// checkpoint `restore` if given; the scene's formulation of the volume-averaged
    /// momentum equation is `formulation`.
    pub(crate) fn build(
        scene: &Scene,
        origin: &str,
        output_dir: &Path,
        restore: Option<Restore<'_>>,
        formulation: Formulation,
    ) -> Result<FluidPart, RunError> {
        let numerics = &scene.numerics;
        let preconditioner = match numerics.pressure.preconditioner {
            Preconditioner::Jacobi => PreconditionerKind::Jacobi,
            Preconditioner::Multigrid => PreconditionerKind::Multigrid,
            Preconditioner::IncompleteCholesky => {
                return Err(RunError::scene_key(
                    origin,
                    "numerics.pressure.preconditioner",
                    "IncompleteCholesky is not available; expected Jacobi or Multigrid".into(),
                ));
            }
        };
        let params = FlowParams {
            gravity: numerics.gravity,
            cfl: numerics.cfl,
            pressure: SolveParams {
                rel_tolerance: numerics.pressure.tolerance,
                max_iters: numerics.pressure.max_iterations,
                preconditioner,
                ..SolveParams::default()
            },
            formulation,
            ..FlowParams::default()
        };
        let grid = scene.grid()?;
        let boundaries = scene.boundaries(&grid)?;
        let setup = |e: FlowError| RunError::Flow {
            time: 0.0,
            step: 0,
            last_output: f64::NAN,
            last_checkpoint: None,
            source: e,
        };
        let (liquid, gas) = match (&scene.fluids.liquid, &scene.fluids.gas) {
            (Some(l), Some(g)) => (l, g),
            // One fluid: its flow alone, no interface transport.
            (Some(f), None) | (None, Some(f)) => {
                let flow = FlowModel::new(&grid, boundaries, fluid(f), params).map_err(setup)?;
                let liquid = scene.fluids.liquid.is_some();
                let model = FluidSolver::Single {
                    flow: Box::new(flow),
                    liquid,
                };
                return FluidPart::assemble(scene, grid, model, origin, output_dir, restore);
            }
            (None, None) => {
                return Err(RunError::scene_key(
                    origin,
                    "fluids",
                    "neither a liquid nor a gas; expected at least one".into(),
                ));
            }
        };
        let mixture = Mixture {
            liquid: fluid(liquid),
            gas: fluid(gas),
        };
        // Surface tension acts on an interface: built for two fluids only.
        let sigma = scene.fluids.surface_tension;
        let surface_tension = match (sigma > 0.0, scene.numerics.curvature) {
            (false, _) => None,
            (true, Curvature::Csf) => Some(SurfaceTension::csf(sigma)),
            (true, Curvature::HeightFunction) => Some(SurfaceTension {
                coefficient: sigma,
                curvature: CurvatureMethod::HeightFunction,
                contact_angles: ContactAngles {
                    sides: scene.boundaries.contact_angle.radians(),
                    patches: scene.boundaries.patch_contact_angles(),
                },
            }),
        };
        let gamma = initial_liquid_fraction(&grid, &scene.liquid_regions);
        let model = match &numerics.interface {
            InterfaceScheme::Algebraic { c_gamma } => TwoPhaseModel::algebraic(
                &grid,
                boundaries,
                mixture,
                params,
                AlgebraicParams {
                    c_gamma: *c_gamma,
                    ..AlgebraicParams::default()
                },
                &gamma,
            )
            .map_err(setup)?,
            InterfaceScheme::Geometric => {
                // ELVIRA in 2-D (the more accurate normal there), mixed Youngs–centred
                // normals in 3-D.
                let normal = if scene.is_2d() {
                    NormalMethod::Elvira
                } else {
                    NormalMethod::Mixed
                };
                TwoPhaseModel::geometric(
                    &grid,
                    boundaries,
                    mixture,
                    params,
                    GeometricParams {
                        normal,
                        ..GeometricParams::default()
                    },
                    &gamma,
                )
                .map_err(setup)?
            }
        };
        let mut model = model;
        if let Some(st) = surface_tension {
            model.set_surface_tension(st).map_err(setup)?;
        }
        FluidPart::assemble(
            scene,
            grid,
            FluidSolver::TwoPhase(Box::new(model)),
            origin,
            output_dir,
            restore,
        )
    }

    /// The fluid part of `model`: a restart's state restored, the output opened.
    fn assemble(
        scene: &Scene,
        grid: Grid,
        mut model: FluidSolver,
        origin: &str,
        output_dir: &Path,
        restore: Option<Restore<'_>>,
    ) -> Result<FluidPart, RunError> {
        let mut volume0 = model.liquid_volume();
        if let Some(r) = restore {
            let c = r.checkpoint;
            let (state, meta) =
                read_flow(c, &grid, model.scheme_name()).map_err(|e| r.failed(e))?;
            model.restore(&state).map_err(|e| r.refused(e))?;
            if let FluidSolver::TwoPhase(m) = &mut model
                && c.has(FLUX_FIT_POTENTIAL)
            {
                let mut psi = CellField::zeros(&grid);
                c.field_into(FLUX_FIT_POTENTIAL, &mut psi)
                    .map_err(|e| r.failed(e))?;
                m.restore_flux_fit_potential(&psi)
                    .map_err(|e| r.refused(e))?;
            }
            volume0 = volume0.map(|_| meta.volume0);
        }
        // Output after this time (s) is dropped: a restarted run writes it again.
        let restart = restore.is_some();
        let keep_until = restore.map_or(f64::NEG_INFINITY, |r| r.keep_until);
        let fields_out = VtkSeries::new(output_dir, "fields", scene.output.compress, keep_until)?;
        let probes = if scene.output.probes.is_empty() {
            None
        } else {
            let mut cells = Vec::new();
            let mut names = vec![("t".to_string(), "s")];
            for (k, p) in scene.output.probes.iter().enumerate() {
                let point = Vec3::new(p.point[0], p.point[1], p.point[2]);
                let cell = grid.locate(point).ok_or_else(|| {
                    RunError::scene_key(
                        origin,
                        &format!("output.probes[{k}].point"),
                        format!(
                            "probe '{}' at {:?} m is outside the domain {:?}..{:?} m; expected a point inside it",
                            p.name,
                            p.point,
                            grid.origin(),
                            grid.max_corner()
                        ),
                    )
                })?;
                cells.push(cell);
                names.push((format!("{}_pressure", p.name), "Pa"));
                names.push((format!("{}_liquid_fraction", p.name), "1"));
            }
            let cols: Vec<(&str, &str)> = names.iter().map(|(n, u)| (n.as_str(), *u)).collect();
            Some((
                fresh_csv(output_dir, "probes.csv", &cols, restart, keep_until)?,
                cells,
            ))
        };
        Ok(FluidPart {
            grid,
            model,
            output_dir: output_dir.to_path_buf(),
            fields_out,
            probes,
            volume0,
        })
    }

    /// Every later write of the field series and the probes is admitted first by
    /// `hook`.
    pub(crate) fn set_hook(&mut self, hook: &WriteHook) {
        self.fields_out.set_hook(hook.clone());
        if let Some((csv, _)) = &mut self.probes {
            csv.set_hook(hook.clone());
        }
    }

    /// The solver.
    pub fn model(&self) -> &FluidSolver {
        &self.model
    }

    /// The solver, to step it.
    pub(crate) fn model_mut(&mut self) -> &mut FluidSolver {
        &mut self.model
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The liquid volume at the start of the run (m³; `None` for one fluid).
    pub fn volume0(&self) -> Option<f64> {
        self.volume0
    }

    /// The relative change of the liquid volume since the start (`None` for one fluid).
    pub fn volume_drift(&self) -> Option<f64> {
        self.model
            .liquid_volume()
            .zip(self.volume0)
            .map(|(v, v0)| (v - v0) / v0)
    }

    /// Hands the model the void fraction of the particles at the start of a coupled run,
    /// so the liquid volume Σ εγV of the drift report counts the liquid the particles
    /// displace.
    pub(crate) fn set_initial_void_fraction(&mut self, eps: &CellField) -> Result<(), RunError> {
        self.model
            .set_void_fraction(eps)
            .map_err(|source| RunError::Flow {
                time: self.model.time(),
                step: self.model.flow().steps(),
                last_output: f64::NAN,
                last_checkpoint: None,
                source,
            })?;
        self.volume0 = self.model.liquid_volume();
        Ok(())
    }

    /// Sets the void fraction of the model to the coupler's restored ε (the last step's,
    /// which the interface limit of the next step reads) without touching the initial
    /// liquid volume.
    pub(crate) fn restore_void_fraction(&mut self, eps: &CellField) -> Result<(), FlowError> {
        self.model.set_void_fraction(eps)
    }

    /// Adds the fluid's records to the checkpoint `c`: the flow state, the scheme and
    /// grid, the initial liquid volume, and the flux fit's potential once it exists.
    pub(crate) fn checkpoint_into(&self, c: &mut Checkpoint) {
        let meta = FlowMeta {
            scheme: self.model.scheme_name(),
            volume0: self.volume0.unwrap_or(0.0),
        };
        set_flow(c, &self.model.state(), meta);
        if let Some(psi) = self
            .model
            .two_phase()
            .and_then(TwoPhaseModel::flux_fit_potential)
        {
            c.set_field(FLUX_FIT_POTENTIAL, psi);
        }
    }

    /// Writes the residual history of a failed pressure solve beside the output.
    pub(crate) fn write_residuals(&self, source: &FlowError) {
        if let FlowError::Pressure {
            source: SolveError::NoConvergence { history, .. },
            ..
        } = source
        {
            let path = self.output_dir.join("pressure-residuals.csv");
            let _ = std::fs::remove_file(&path);
            if let Ok(mut csv) =
                CsvSeries::open(&path, &[("iteration", "1"), ("relative_residual", "1")])
            {
                for (i, r) in history.iter().enumerate() {
                    let _ = csv.append(&[i as f64, *r]);
                }
            }
        }
    }

    /// Writes the cell fields (`wanted`, with the void fraction `eps` of a coupled run)
    /// and the probes; returns the diagnostics row of [`FLOW_DIAGNOSTICS`] after `t`
    /// and `steps` (from `dt` on) and the largest speed (m/s).
    pub(crate) fn write_output(
        &mut self,
        wanted: &[FieldName],
        eps: Option<&CellField>,
        info: Option<StepSummary>,
        last_dt: f64,
    ) -> Result<(Vec<f64>, f64), RunError> {
        let t = self.model.time();
        let g = &self.grid;
        let [nx, ny, nz] = g.cells();
        let flow = self.model.flow();
        let gamma_field = self.model.liquid_fraction_or_uniform();
        let (gamma, p, u) = (gamma_field.as_ref(), flow.pressure(), flow.velocity());
        let mut cells = Vec::with_capacity(g.cell_count());
        for k in 0..nz as isize {
            for j in 0..ny as isize {
                for i in 0..nx as isize {
                    cells.push([i, j, k]);
                }
            }
        }
        let scalar = |f: &CellField| {
            cells
                .iter()
                .map(|c| f.get(c[0], c[1], c[2]))
                .collect::<Vec<f64>>()
        };
        let velocity: Vec<[f64; 3]> = cells
            .iter()
            .map(|&c| {
                [
                    face_mean(g, &u.x, Axis::X, c),
                    face_mean(g, &u.y, Axis::Y, c),
                    face_mean(g, &u.z, Axis::Z, c),
                ]
            })
            .collect();
        let max_speed = velocity
            .iter()
            .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
            .fold(0.0, f64::max);
        let mut data: Vec<(&str, Vec<f64>)> = Vec::new();
        for (name, field, key) in [
            ("liquid_fraction", gamma, FieldName::LiquidFraction),
            ("pressure", p, FieldName::Pressure),
            ("density", flow.density(), FieldName::Density),
            ("viscosity", flow.viscosity(), FieldName::Viscosity),
        ] {
            if wanted.contains(&key) {
                data.push((name, scalar(field)));
            }
        }
        if let Some(e) = eps
            && wanted.contains(&FieldName::VoidFraction)
        {
            data.push(("void_fraction", scalar(e)));
        }
        let mut fields: Vec<(&str, FieldData<'_>)> = data
            .iter()
            .map(|(n, v)| (*n, FieldData::Scalar(v)))
            .collect();
        if wanted.contains(&FieldName::Velocity) {
            fields.push(("velocity", FieldData::Vector(&velocity)));
        }
        self.fields_out.write_fields(t, g, &fields)?;
        let (iterations, residual, overshoot) = info.map_or((0.0, 0.0, 0.0), |i| {
            (
                i.pressure_iterations as f64,
                i.pressure_residual,
                i.gamma_overshoot,
            )
        });
        let fallback = self
            .model
            .surface_force()
            .and_then(|f| f.height_stats())
            .map_or(0.0, |s| {
                (s.neighbour_mean + s.surface_fit + s.csf_fallback) as f64
                    / s.interface_cells.max(1) as f64
            });
        let row = vec![
            last_dt,
            self.model.liquid_volume().unwrap_or(0.0),
            max_speed,
            iterations,
            residual,
            overshoot,
            fallback,
        ];
        if let Some((csv, cells)) = &mut self.probes {
            let mut values = vec![t];
            for c in cells.iter() {
                let c = c.map(|v| v as isize);
                values.push(p.get(c[0], c[1], c[2]));
                values.push(gamma.get(c[0], c[1], c[2]));
            }
            csv.append(&values)?;
        }
        Ok((row, max_speed))
    }
}

/// The mean of the two `a`-faces of cell `c` (0 on a flat axis): the cell-centred
/// velocity component.
fn face_mean<L: sluice_mesh::Location>(
    g: &Grid,
    f: &sluice_mesh::Field<L>,
    a: Axis,
    c: [isize; 3],
) -> f64 {
    if !g.is_active(a) {
        return 0.0;
    }
    let mut hi = c;
    hi[a.index()] += 1;
    0.5 * (f.get(c[0], c[1], c[2]) + f.get(hi[0], hi[1], hi[2]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use sluice_vof::TimeStepControl;

    #[test]
    fn the_binding_limit_is_named() {
        let limits = [
            DtLimit {
                name: "advective",
                dt: 2e-3,
            },
            DtLimit {
                name: "capillary",
                dt: 1e-3,
            },
        ];
        // TimeStepControl::next returns the smallest of the limits, max_dt and growth.
        let mut c = TimeStepControl::new(5e-3, 1.2);
        assert_eq!(binding_limit(&limits, c.next(&limits), 5e-3), "capillary");
        let mut c = TimeStepControl::new(5e-4, 1.2);
        assert_eq!(binding_limit(&limits, c.next(&limits), 5e-4), "max_dt");
        let mut c = TimeStepControl::new(5e-3, 1.2).with_previous(Some(1e-4));
        assert_eq!(binding_limit(&limits, c.next(&limits), 5e-3), "growth");
    }
}
