//! Benchmarks of sluice-vof: cell-steps per second of whole two-phase steps (the
//! algebraic interface scheme, momentum, pressure) on the 2-D Martin & Moyce dam break
//! at four resolutions and the 3-D dam-break box of the paper (0.2 × 0.1 × 0.3 m, Sun &
//! Sakai 2015 without the beads) at 5 and 2.5 mm cells, with the share of the time spent
//! in the pressure solve; and, when OpenFOAM's `interFoam` is installed, the same 2-D dam
//! break in interFoam (its damBreak tutorial's settings) beside sluice: speed per core,
//! time to solution and the front-position error of both against Martin & Moyce.

use std::time::Instant;

use sluice_mesh::{CellField, Grid};
use sluice_vof::{AlgebraicParams, Forcing, TimeStepControl, TwoPhaseModel};

use crate::bench::{BenchCase, BenchResult, Figure};
use crate::fluid::interfoam;
use crate::fluid::{
    Scheme, dam_break_setup, front_speed, martin_moyce_front, mean_deviation, run_dam_break,
    run_dam_break_at,
};

/// The fluid benchmarks.
pub fn benches() -> Vec<BenchCase> {
    vec![
        BenchCase {
            name: "fluid/dam-break-2d",
            description: "Martin & Moyce dam break (n² = 2) to T = 3 at a/5, a/10, a/20, a/40 (quick: a/5 to a/20): cell-steps/s and pressure share",
            run: dam_break_2d,
        },
        BenchCase {
            name: "fluid/dam-break-3d",
            description: "the paper's 3-D dam-break box 0.2 × 0.1 × 0.3 m at 5 mm and 2.5 mm cells (quick: 5 mm): cell-steps/s and pressure share",
            run: dam_break_3d,
        },
        BenchCase {
            name: "fluid/interfoam",
            description: "the 2-D dam break in OpenFOAM v1912 interFoam (damBreak tutorial settings) beside sluice, 1 core, when installed: speed, time to solution (sluice also at the tutorial's Courant number 1), front error",
            run: interfoam_bench,
        },
    ]
}

/// T = 3 in Martin & Moyce's units, T = t√(2g/a): the end of the compared front.
fn t_end_2d() -> f64 {
    3.0 / (2.0 * 9.81 / crate::fluid::DAM_A).sqrt()
}

fn dam_break_2d(quick: bool) -> BenchResult {
    let sizes: &[usize] = if quick {
        &[5, 10, 20]
    } else {
        &[5, 10, 20, 40]
    };
    let mut rows = Vec::new();
    for &c in sizes {
        let r = run_dam_break(c, t_end_2d(), Scheme::Algebraic)?;
        eprintln!(
            "    a/{c}: {} cells, {} steps, {:.2} s ({:.0} % pressure, {:.1} CG iterations a step)",
            r.cells,
            r.steps,
            r.seconds,
            100.0 * r.pressure_seconds / r.seconds,
            r.pressure_iterations as f64 / r.steps as f64
        );
        rows.extend(step_figures(
            &format!("dam-break-2d a/{c}"),
            r.cells,
            r.steps,
            r.seconds,
            r.pressure_seconds,
        ));
    }
    Ok(rows)
}

/// Throughput and pressure share of a run.
fn step_figures(name: &str, cells: usize, steps: u64, seconds: f64, pressure: f64) -> [Figure; 2] {
    [
        Figure {
            name: name.to_string(),
            size: cells as f64,
            value: cells as f64 * steps as f64 / seconds,
            unit: "cell-steps/s",
        },
        Figure {
            name: format!("{name} pressure share"),
            size: cells as f64,
            value: pressure / seconds,
            unit: "fraction of step time",
        },
    ]
}

/// The paper's dam-break box (Li & Li 2017, case 4; Sun & Sakai 2015): 0.2 × 0.1 × 0.3 m,
/// water 0.05 m long and 0.1 m high at x = 0, walls, pressure outlet on top; cells of
/// `h` metres; timed over `steps` steps after 5 warm-up steps.
fn dam_break_3d_run(h: f64, steps: usize) -> Result<[Figure; 2], String> {
    let n = [0.2, 0.1, 0.3].map(|l: f64| (l / h).round() as usize);
    let g = Grid::from_extent([0.0; 3], [0.2, 0.1, 0.3], n).map_err(|e| e.to_string())?;
    let gamma = CellField::from_fn(&g, |x| if x.x < 0.05 && x.z < 0.1 { 1.0 } else { 0.0 });
    let (b, mixture, params, surface) = dam_break_setup(&g)?;
    let mut m =
        TwoPhaseModel::algebraic(&g, b, mixture, params, AlgebraicParams::default(), &gamma)
            .map_err(|e| e.to_string())?;
    m.set_surface_tension(surface).map_err(|e| e.to_string())?;
    let mut control = TimeStepControl::new(1e-3, 1.2);
    let mut step = |m: &mut TwoPhaseModel| -> Result<f64, String> {
        let dt = control.next(&m.max_dt().all());
        let info = m.step(dt, &Forcing::default()).map_err(|e| e.to_string())?;
        Ok(info.flow.pressure.seconds)
    };
    for _ in 0..5 {
        step(&mut m)?;
    }
    let start = Instant::now();
    let mut pressure = 0.0;
    for _ in 0..steps {
        pressure += step(&mut m)?;
    }
    let seconds = start.elapsed().as_secs_f64();
    let cells = g.cell_count();
    eprintln!(
        "    {:.1} mm: {cells} cells, {steps} steps to t = {:.3} s, {seconds:.2} s ({:.0} % pressure)",
        h * 1e3,
        m.time(),
        100.0 * pressure / seconds
    );
    Ok(step_figures(
        &format!("dam-break-3d {:.1}mm", h * 1e3),
        cells,
        steps as u64,
        seconds,
        pressure,
    ))
}

fn dam_break_3d(quick: bool) -> BenchResult {
    let mut rows = Vec::new();
    rows.extend(dam_break_3d_run(5e-3, if quick { 20 } else { 100 })?);
    if !quick {
        rows.extend(dam_break_3d_run(2.5e-3, 30)?);
    }
    Ok(rows)
}

/// interFoam and sluice on the same 2-D dam break to T = 3, one core each: cell-steps
/// per CPU second (interFoam's `ExecutionTime` of its time loop, sluice's thread CPU
/// time of the whole run, set-up included), the ratio per core, the ratio of
/// times to solution (each at its own stable step: interFoam's tutorial Courant number
/// 1, sluice's 0.3), and the mean front deviation |ΔZ| over Martin & Moyce's points with
/// T ≤ 3, with the customary shift of T by +0.175, and the front speeds dZ/dT over
/// 1.5 ≤ T ≤ 3 (which the shift does not change) beside the experiment's.
fn interfoam_bench(quick: bool) -> BenchResult {
    let Some(exe) = interfoam::find() else {
        eprintln!(
            "    skip: no `interFoam` binary (install the Debian package openfoam, or set INTERFOAM)"
        );
        return Ok(Vec::new());
    };
    if rayon::current_num_threads() != 1 {
        eprintln!("    interFoam runs serially: measured in the 1-thread pass only");
        return Ok(Vec::new());
    }
    let sizes: &[usize] = if quick { &[10, 20] } else { &[10, 20, 40] };
    let reference = martin_moyce_front()?;
    let t_end = t_end_2d();
    let mut rows = Vec::new();
    for &c in sizes {
        let foam = interfoam::run(&exe, c, t_end, t_end / 40.0, 1.0)?;
        // interFoam at sluice's Courant number 0.3: how much of its front error is the
        // damping of its larger steps.
        let foam_small = interfoam::run(&exe, c, t_end, t_end / 40.0, 0.3)?;
        // CPU time against interFoam's CPU time (`ExecutionTime`): the machines are
        // shared, and wall time would also count other jobs' turns on the core.
        let cpu0 = crate::bench::thread_cpu_seconds();
        let mut ours = run_dam_break(c, t_end, Scheme::Algebraic)?;
        if let (Some(a), Some(b)) = (cpu0, crate::bench::thread_cpu_seconds()) {
            ours.seconds = b - a;
        }
        let cpu0 = crate::bench::thread_cpu_seconds();
        let mut plic = run_dam_break(c, t_end, Scheme::Geometric)?;
        if let (Some(a), Some(b)) = (cpu0, crate::bench::thread_cpu_seconds()) {
            plic.seconds = b - a;
        }
        // sluice at the tutorial's Courant number (maxCo 1; the interface keeps its own
        // limit 0.5 and Δt ≤ 1 ms): the time to solution a user would compare.
        let cpu0 = crate::bench::thread_cpu_seconds();
        let mut co1 = run_dam_break_at(c, t_end, Scheme::Algebraic, 1.0)?;
        if let (Some(a), Some(b)) = (cpu0, crate::bench::thread_cpu_seconds()) {
            co1.seconds = b - a;
        }
        if foam.cells != ours.cells {
            return Err(format!(
                "a/{c}: interFoam mesh has {} cells, sluice {}",
                foam.cells, ours.cells
            ));
        }
        let size = ours.cells as f64;
        let foam_speed = (foam.cells * (foam.steps - 1)) as f64 / foam.seconds;
        let ours_speed = ours.cells as f64 * ours.steps as f64 / ours.seconds;
        let dz = |front: &[(f64, f64)]| mean_deviation(front, &reference, 0.175, 3.0);
        eprintln!(
            "    a/{c}: interFoam {} steps {:.2} s, sluice {} steps {:.2} s (PLIC {:.2} s, Co 1 {} steps {:.2} s); mean |ΔZ| (shifted) interFoam {:.3} (at Co 0.3: {:.3}), sluice {:.3} (PLIC {:.3}, Co 1 {:.3})",
            foam.steps,
            foam.seconds,
            ours.steps,
            ours.seconds,
            plic.seconds,
            co1.steps,
            co1.seconds,
            dz(&foam.front),
            dz(&foam_small.front),
            dz(&ours.front),
            dz(&plic.front),
            dz(&co1.front)
        );
        let fig = |name: String, value: f64, unit: &'static str| Figure {
            name,
            size,
            value,
            unit,
        };
        rows.extend([
            fig(
                format!("interfoam dam-break-2d a/{c}"),
                foam_speed,
                "cell-steps/s",
            ),
            fig(
                format!("sluice dam-break-2d a/{c} (same case)"),
                ours_speed,
                "cell-steps/s",
            ),
            fig(
                format!("sluice/interfoam cell-steps per core a/{c}"),
                ours_speed / foam_speed,
                "ratio",
            ),
            fig(
                format!("interfoam/sluice time to T=3 a/{c}"),
                foam.seconds / ours.seconds,
                "ratio",
            ),
            fig(
                format!("interfoam/sluice-Co1 time to T=3 a/{c}"),
                foam.seconds / co1.seconds,
                "ratio",
            ),
            fig(
                format!("sluice Co 1 front mean |dZ| shifted a/{c}"),
                dz(&co1.front),
                "mean |dZ|",
            ),
            fig(
                format!("interfoam front mean |dZ| shifted a/{c}"),
                dz(&foam.front),
                "mean |dZ|",
            ),
            fig(
                format!("sluice front mean |dZ| shifted a/{c}"),
                dz(&ours.front),
                "mean |dZ|",
            ),
            fig(
                format!("interfoam Co 0.3 front mean |dZ| shifted a/{c}"),
                dz(&foam_small.front),
                "mean |dZ|",
            ),
            fig(
                format!("sluice-plic front mean |dZ| shifted a/{c}"),
                dz(&plic.front),
                "mean |dZ|",
            ),
            fig(
                format!("sluice-plic dam-break-2d a/{c} (same case)"),
                plic.cells as f64 * plic.steps as f64 / plic.seconds,
                "cell-steps/s",
            ),
            fig(
                format!("interfoam front speed dZ/dT a/{c}"),
                front_speed(&foam.front),
                "1",
            ),
            fig(
                format!("sluice front speed dZ/dT a/{c}"),
                front_speed(&ours.front),
                "1",
            ),
            fig(
                format!("interfoam front mean |dZ| raw a/{c}"),
                mean_deviation(&foam.front, &reference, 0.0, 3.0),
                "mean |dZ|",
            ),
            fig(
                format!("sluice front mean |dZ| raw a/{c}"),
                mean_deviation(&ours.front, &reference, 0.0, 3.0),
                "mean |dZ|",
            ),
        ]);
        if c == sizes[0] {
            rows.push(fig(
                "Martin & Moyce front speed dZ/dT (experiment)".into(),
                front_speed(&reference),
                "1",
            ));
        }
    }
    Ok(rows)
}
