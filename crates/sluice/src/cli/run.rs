//! `sluice run`: loads the scene (or the built-in one), applies the options, guards the
//! output directory, runs with progress and signals, and prints the summary.

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use sluice::{RunControl, RunEnd, RunError, Simulation};

use super::args::RunArgs;
use super::progress::Reporter;
use super::signals::Signals;
use super::summary::summary;

/// The built-in scene (`sluice run` without a scene file).
pub const DEFAULT_SCENE: &str = include_str!("default.ron");

/// The name the built-in scene goes by in messages.
pub const DEFAULT_ORIGIN: &str = "<built-in dam break>";

/// Why `sluice run` did not finish: a message and the exit code.
pub struct Failure {
    /// What to print (one line or the run's error).
    pub message: String,
    /// 1: the run failed; 2: usage or scene error.
    pub code: u8,
}

impl Failure {
    fn usage(message: impl Into<String>) -> Failure {
        Failure {
            message: message.into(),
            code: 2,
        }
    }
}

impl From<RunError> for Failure {
    fn from(e: RunError) -> Failure {
        Failure {
            code: if e.is_input() { 2 } else { 1 },
            message: e.to_string(),
        }
    }
}

/// `println!` that ignores a closed standard output (`sluice run … | head`): the run
/// goes on and its files are written; only the lines are lost.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

/// The files of a run in `dir` (any entry but hidden ones: the temporary files of a
/// killed run), for the refusal to write over them.
fn files_of_a_run(dir: &Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut names: Vec<String> = entries
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .collect();
    names.sort();
    names
}

/// Loads the scene and applies `--out` and `--until`; returns it with its origin.
fn scene_of(args: &RunArgs) -> Result<(sluice::io::Scene, String), Failure> {
    let (mut scene, origin) = match &args.scene {
        Some(p) => (
            sluice::io::load_scene(p).map_err(RunError::from)?,
            p.display().to_string(),
        ),
        None => (
            sluice::io::parse_scene(DEFAULT_SCENE, DEFAULT_ORIGIN).map_err(RunError::from)?,
            DEFAULT_ORIGIN.to_string(),
        ),
    };
    if let Some(out) = &args.out {
        let abs = std::path::absolute(out).map_err(|e| {
            Failure::usage(format!(
                "--out {}: {e}; expected a directory path",
                out.display()
            ))
        })?;
        scene.output.directory = abs.display().to_string();
    }
    if let Some(t) = args.until {
        scene.end_time = t;
    }
    Ok((scene, origin))
}

/// The command that continues the run, for the stop message.
fn resume_command(args: &RunArgs) -> String {
    let mut c = String::from("sluice run");
    if let Some(p) = &args.scene {
        c += &format!(" {}", p.display());
    }
    if let Some(o) = &args.out {
        c += &format!(" --out {}", o.display());
    }
    c + " --restart"
}

/// Runs `sluice run`; on success returns the exit code (0, or 130/143 when stopped by
/// a signal).
pub fn run(args: &RunArgs) -> Result<ExitCode, Failure> {
    let (scene, origin) = scene_of(args)?;
    let output_dir = scene.resolve_path(&scene.output.directory);
    let checkpoint = sluice::flow_checkpoint_path(&output_dir);
    match &args.restart {
        None => {
            let files = files_of_a_run(&output_dir);
            if !files.is_empty() && !args.overwrite {
                let more = match files.len() {
                    n if n > 3 => format!(" and {} more", n - 3),
                    _ => String::new(),
                };
                return Err(Failure::usage(format!(
                    "output directory {} holds another run's files ({}{more}); pass --overwrite to replace them, --restart to continue that run, or --out DIR to write elsewhere",
                    output_dir.display(),
                    files[..files.len().min(3)].join(", ")
                )));
            }
        }
        Some(_) if args.overwrite => {
            return Err(Failure::usage(
                "--overwrite and --restart exclude each other: a restart continues the run in the output directory",
            ));
        }
        Some(_) => {}
    }
    // Installed before the set-up, so that a signal during it stops the run after its
    // first step instead of killing it.
    let signals = Signals::install().map_err(|e| Failure {
        message: format!("cannot install the SIGINT/SIGTERM handlers: {e}"),
        code: 1,
    })?;
    let limits = sluice::Limits {
        max_memory: args.max_memory,
    };
    let built = match &args.restart {
        None => Simulation::within(scene, &origin, None, &limits),
        Some(None) => Simulation::within(scene, &origin, Some(&checkpoint), &limits),
        Some(Some(ckpt)) => Simulation::within(scene, &origin, Some(ckpt), &limits),
    };
    let mut sim = built.map_err(|e| match e {
        RunError::EndBeforeCheckpoint {
            checkpoint_time,
            path,
            ..
        } if args.until.is_some() => Failure::usage(format!(
            "--until {} s is before the checkpoint's time {checkpoint_time} s ({}); expected a time after it",
            args.until.unwrap_or_default(),
            path.display()
        )),
        e => e.into(),
    })?;
    // A new run must not leave the old run's checkpoint to a later --restart; removed
    // once the scene has been accepted, so that a refused scene loses nothing.
    if args.restart.is_none() && args.overwrite && checkpoint.exists() {
        std::fs::remove_file(&checkpoint).map_err(|e| Failure {
            message: format!("--overwrite: {}: {e}", checkpoint.display()),
            code: 1,
        })?;
    }
    if !args.quiet {
        header(&sim);
    }
    let mode = if args.quiet {
        super::args::ProgressMode::Off
    } else {
        args.progress
    };
    let mut reporter = Reporter::new(mode);
    let dem_steps0 = sim.dem().map_or(0, |d| d.steps());
    let start = Instant::now();
    let end = {
        let mut on_step = |s: &Simulation| reporter.step(s);
        let control = RunControl::new()
            .stop_when(&signals.stop)
            .on_step(&mut on_step);
        sim.run_with(control)
    };
    let wall = start.elapsed();
    reporter.finish(&sim);
    let end = end?;
    let dem_steps = sim.dem().map_or(0, |d| d.steps()) - dem_steps0;
    match end {
        RunEnd::Done => {
            // The chart is a view of the series already written, so a restart that finds
            // the run at its end (one killed between its last step and its chart) draws
            // the chart the run would have drawn. A failure to draw it is reported, and
            // the run, whose files are whole, still succeeds.
            let png = super::summary_png::write_summary_png(sim.output_dir());
            if !args.quiet {
                if sim.timings().steps == 0 {
                    say!(
                        "done: nothing to run, the run is at its end time {} s (raise end_time or --until to go on)",
                        sim.time()
                    );
                } else {
                    say!("{}", summary(&sim, wall, dem_steps));
                    if let Ok(p) = &png {
                        say!("  chart      {}", p.display());
                    }
                }
                if let Err(e) = png {
                    eprintln!("warning: summary.png not drawn: {e}");
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        RunEnd::Stopped { time, checkpoint } => {
            let (name, code) = signals.received();
            eprintln!(
                "stopped by {name} at t = {time} s; checkpoint {} written; continue with: {}",
                checkpoint.display(),
                resume_command(args)
            );
            Ok(ExitCode::from(code))
        }
    }
}

/// What the run models, where it writes, and where a restart continues from.
fn header(sim: &Simulation) {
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
        say!(
            "  restart   from the checkpoint at t = {t} s, step {}",
            sim.steps()
        );
    }
    say!("  threads   {}", rayon::current_num_threads());
    say!("  files     {}", sim.output_dir().display());
}
