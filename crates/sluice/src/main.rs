//! The `sluice` command line.

use std::process::ExitCode;

/// `println!` that ignores a closed standard output (`sluice run … | head`): the run
/// goes on and its files are written; only the progress lines are lost.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

const USAGE: &str = "sluice — gas–liquid–solid flow simulation

usage:
  sluice run SCENE.ron                   run a scene (DEM-only, or one or two fluids without particles)
  sluice run SCENE.ron --restart         continue a fluid run from the checkpoint in its
                                         output directory (output.checkpoint_interval)
  sluice check SCENE.ron [SCENE.ron …]   validate scenes and print what each would model
  sluice help                            this text";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("check") if args.len() > 1 => {
            let mut ok = true;
            for path in &args[1..] {
                match sluice::check(path) {
                    Ok(plan) => say!("{plan}"),
                    Err(e) => {
                        eprintln!("{e}");
                        ok = false;
                    }
                }
            }
            if ok {
                ExitCode::SUCCESS
            } else {
                ExitCode::FAILURE
            }
        }
        Some("run") if args.len() == 2 || (args.len() == 3 && args[2] == "--restart") => {
            let restart = args.len() == 3;
            match in_pool(|| run(&args[1], restart)) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Some("run") => {
            eprintln!("sluice run needs one scene file and optionally --restart\n\n{USAGE}");
            ExitCode::from(2)
        }
        Some("check") => {
            eprintln!("sluice check needs at least one scene file\n\n{USAGE}");
            ExitCode::from(2)
        }
        Some("help") | Some("--help") | Some("-h") => {
            say!("{USAGE}");
            ExitCode::SUCCESS
        }
        None => {
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
        Some(other) => {
            eprintln!("unknown command '{other}'\n\n{USAGE}");
            ExitCode::from(2)
        }
    }
}

/// Runs `f` on a worker of a rayon pool (RAYON_NUM_THREADS or one thread a core), so
/// that the solvers' parallel loops start on a pool thread instead of handing every loop
/// from the main thread to the pool and waiting (a cost larger than the work of a small
/// grid or bed). Without a pool, `f` runs here.
fn in_pool<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    match rayon::ThreadPoolBuilder::new().build() {
        Ok(pool) => pool.install(f),
        Err(_) => f(),
    }
}

fn run(path: &str, restart: bool) -> Result<(), sluice::RunError> {
    let scene = sluice::io::load_scene(path)?;
    if scene.has_fluid() {
        return run_flow(scene, path, restart);
    }
    if restart {
        return Err(sluice::RunError::Unsupported(format!(
            "{path}: --restart continues fluid runs; checkpoints of DEM-only runs are not available in this release"
        )));
    }
    let mut sim = sluice::Simulation::new(scene, path)?;
    say!("{}", sim.plan());
    let dem = sim.dem();
    say!(
        "  DEM step  {:.3e} s (stable step {:.3e} s: 0.2 × Rayleigh {:.3e} s, contact time / 25 {:.3e} s)",
        dem.time_step(),
        dem.step_limits().stable,
        dem.step_limits().rayleigh,
        dem.step_limits().contact
    );
    say!("  files     {}", sim.output_dir().display());
    let n = dem.particles().len() as f64;
    let start = std::time::Instant::now();
    sim.run(|p| {
        say!(
            "t = {:8.4} / {} s  steps {:9}  KE/particle {:.3e} J  max speed {:.3e} m/s  wall {:7.1} s",
            p.time, p.end_time, p.steps, p.kinetic_energy_per_particle, p.max_speed, p.wall_s
        );
    })?;
    let wall = start.elapsed().as_secs_f64();
    let steps = sim.dem().steps() as f64;
    say!(
        "done: {} DEM steps in {wall:.1} s, {:.3e} particle-steps/s; ParaView: {}",
        steps,
        steps * n / wall,
        sim.output_dir().join("particles.pvd").display()
    );
    Ok(())
}

/// Runs a fluid scene (one fluid, or a gas and a liquid) without particles.
fn run_flow(scene: sluice::io::Scene, path: &str, restart: bool) -> Result<(), sluice::RunError> {
    let mut sim = if restart {
        sluice::FlowSimulation::restart(scene, path)?
    } else {
        sluice::FlowSimulation::new(scene, path)?
    };
    say!("{}", sim.plan());
    if let Some(t) = sim.last_checkpoint() {
        say!(
            "  restart   from the checkpoint at t = {t} s, step {}",
            sim.model().flow().steps()
        );
    }
    say!("  files     {}", sim.output_dir().display());
    let cells = sim.model().flow().grid().cell_count() as f64;
    let steps0 = sim.model().flow().steps();
    let start = std::time::Instant::now();
    sim.run(|p| {
        let volume = p
            .volume_drift
            .map(|d| format!("  liquid volume change {d:+.1e}"))
            .unwrap_or_default();
        say!(
            "t = {:8.4} / {} s  steps {:7}  dt {:.2e} s ({})  max speed {:.3e} m/s{volume}  wall {:7.1} s",
            p.time, p.end_time, p.steps, p.dt, p.limit, p.max_speed, p.wall_s
        );
    })?;
    let wall = start.elapsed().as_secs_f64();
    let steps = (sim.model().flow().steps() - steps0) as f64;
    if steps == 0.0 {
        say!(
            "done: nothing to run, the run is at its end time {} s (raise end_time to go on)",
            sim.model().time()
        );
        return Ok(());
    }
    say!(
        "done: {steps} steps in {wall:.1} s, {:.3e} cell-steps/s; ParaView: {}",
        steps * cells / wall,
        sim.output_dir().join("fields.pvd").display()
    );
    Ok(())
}
