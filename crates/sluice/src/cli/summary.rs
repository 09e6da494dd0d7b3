//! The table printed at the end of a run: the models, the steps and their range, and
//! the wall time of each component.

use std::fmt::Write as _;
use std::time::Duration;

use super::progress::human;
use sluice::Simulation;

/// The summary of `sim` after `wall` of running, with `dem_steps` DEM steps taken by
/// this process.
pub fn summary(sim: &Simulation, wall: Duration, dem_steps: u64) -> String {
    let t = sim.timings();
    let mut s = String::from("summary\n");
    let _ = writeln!(s, "  models     {}", sim.plan().solvers().join(", "));
    let what = if sim.model().is_some() {
        "fluid steps"
    } else {
        "DEM steps"
    };
    let range = if t.dt_max > 0.0 {
        format!(", dt {:.2e} … {:.2e} s", t.dt_min, t.dt_max)
    } else {
        String::new()
    };
    let _ = writeln!(s, "  steps      {} {what}{range}", t.steps);
    if sim.model().is_some() && sim.dem().is_some() {
        let _ = writeln!(s, "             {dem_steps} DEM steps (sub-cycled)");
    }
    let _ = writeln!(s, "  simulated  {} s", sim.time());
    let _ = writeln!(s, "  wall time  {}", human(wall));
    let other = wall.saturating_sub(t.fluid + t.dem + t.coupling + t.output);
    for (name, d, note) in [
        (
            "fluid",
            t.fluid.saturating_sub(t.pressure),
            "interface transport, momentum, pressure coefficients and correction",
        ),
        (
            "pressure",
            t.pressure,
            "the pressure solve (conjugate gradients)",
        ),
        ("DEM", t.dem, "contacts and integration"),
        ("coupling", t.coupling, "void fraction, drag and reaction"),
        ("output", t.output, "VTK, CSV and checkpoints"),
        ("other", other, "set-up, time-step limits and progress"),
    ] {
        if d.is_zero() && name != "other" {
            continue;
        }
        let share = 100.0 * d.as_secs_f64() / wall.as_secs_f64().max(1e-9);
        let _ = writeln!(s, "    {name:<9}{:>9}  {share:5.1} %  ({note})", human(d));
    }
    let series = if sim.model().is_some() {
        "fields.pvd"
    } else {
        "particles.pvd"
    };
    let _ = write!(
        s,
        "  files      {} (ParaView), diagnostics.csv",
        sim.output_dir().join(series).display()
    );
    s
}
