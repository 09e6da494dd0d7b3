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
  sluice run SCENE.ron                   run a scene: particles, one or two fluids, or both coupled
  sluice run SCENE.ron --restart         continue a run (particles, one or two fluids, or
                                         both coupled) bit for bit from the checkpoint
                                         OUTPUT/checkpoint/flow.ckpt that the scene's
                                         output.checkpoint_interval writes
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
    let mut sim = if restart {
        sluice::Simulation::restart(scene, path)?
    } else {
        sluice::Simulation::new(scene, path)?
    };
    say!("{}", sim.plan());
    if let Some(dem) = sim.dem() {
        let limits = dem.step_limits();
        say!(
            "  DEM step  {:.3e} s (stable step {:.3e} s: 0.2 × Rayleigh {:.3e} s, contact time / 25 {:.3e} s){}",
            dem.time_step(),
            limits.stable,
            limits.rayleigh,
            limits.contact,
            if sim.model().is_some() {
                "; sub-cycled inside each fluid step"
            } else {
                ""
            }
        );
    }
    if let Some(t) = sim.last_checkpoint() {
        let steps = match (sim.model(), sim.dem()) {
            (Some(m), Some(d)) => {
                format!("fluid step {}, DEM step {}", m.flow().steps(), d.steps())
            }
            (Some(m), None) => format!("step {}", m.flow().steps()),
            (None, Some(d)) => format!("DEM step {}", d.steps()),
            (None, None) => String::new(),
        };
        say!("  restart   from the checkpoint at t = {t} s, {steps}");
    }
    say!("  files     {}", sim.output_dir().display());
    let cells = sim
        .model()
        .map_or(0.0, |m| m.flow().grid().cell_count() as f64);
    let particles = sim.dem().map_or(0.0, |d| d.particles().len() as f64);
    let fluid_steps0 = sim.model().map_or(0, |m| m.flow().steps());
    let dem_steps0 = sim.dem().map_or(0, |d| d.steps());
    let start = std::time::Instant::now();
    sim.run(|p| {
        let volume = p
            .volume_drift
            .map(|d| format!("  liquid volume change {d:+.1e}"))
            .unwrap_or_default();
        let beads = p
            .particles
            .map(|q| {
                format!(
                    "  KE/particle {:.3e} J  particle speed {:.3e} m/s",
                    q.kinetic_energy_per_particle, q.max_speed
                )
            })
            .unwrap_or_default();
        say!(
            "t = {:8.4} / {} s  steps {:9}  dt {:.2e} s ({})  max speed {:.3e} m/s{volume}{beads}  wall {:7.1} s",
            p.time, p.end_time, p.steps, p.dt, p.limit, p.max_speed, p.wall_s
        );
    })?;
    let wall = start.elapsed().as_secs_f64();
    let fluid_steps = (sim.model().map_or(0, |m| m.flow().steps()) - fluid_steps0) as f64;
    let dem_steps = (sim.dem().map_or(0, |d| d.steps()) - dem_steps0) as f64;
    if fluid_steps == 0.0 && dem_steps == 0.0 {
        say!(
            "done: nothing to run, the run is at its end time {} s (raise end_time to go on)",
            sim.time()
        );
        return Ok(());
    }
    let mut rates = Vec::new();
    if cells > 0.0 {
        rates.push(format!(
            "{fluid_steps} fluid steps, {:.3e} cell-steps/s",
            fluid_steps * cells / wall
        ));
    }
    if particles > 0.0 {
        rates.push(format!(
            "{dem_steps} DEM steps, {:.3e} particle-steps/s",
            dem_steps * particles / wall
        ));
    }
    let series = if cells > 0.0 {
        "fields.pvd"
    } else {
        "particles.pvd"
    };
    say!(
        "done in {wall:.1} s: {}; ParaView: {}",
        rates.join(", "),
        sim.output_dir().join(series).display()
    );
    Ok(())
}
