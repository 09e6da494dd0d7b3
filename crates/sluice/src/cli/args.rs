//! The command line: `sluice run`, `sluice check`, `sluice info`, `sluice --version`.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// What `--help` says about exit codes (also in the crate README).
pub const EXIT_CODES: &str = "Exit codes:
  0    done (the run reached its end time; every scene checked is valid)
  1    the run failed (a step, a solve or a write went wrong; the message says where)
  2    usage or scene error (a bad option, an invalid scene, a checkpoint that cannot be used)
  130  stopped by SIGINT (Ctrl-C) after writing a checkpoint; `sluice run … --restart` continues
  143  stopped by SIGTERM after writing a checkpoint; `sluice run … --restart` continues";

/// sluice — gas–liquid–solid flow: a VOF free surface, DEM spheres and their two-way
/// coupling (after Li & Li, Particuology 2017). Without a command, `sluice run`: the
/// built-in gas–liquid–solid dam break.
#[derive(Debug, Parser)]
#[command(name = "sluice", version, after_help = EXIT_CODES)]
pub struct Cli {
    /// What to do (`run` without one).
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Print warnings and notes on standard error (-v), debug (-vv) or trace (-vvv)
    /// messages; without it, errors only, or the level of RUST_LOG
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    pub verbose: u8,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scene (without one, the built-in gas–liquid–solid dam break)
    #[command(after_help = EXIT_CODES)]
    Run(RunArgs),
    /// Validate scenes and print what each would model; a scene that passes runs
    #[command(after_help = EXIT_CODES)]
    Check {
        /// Scene files (RON)
        #[arg(required = true, value_name = "SCENE.ron")]
        scenes: Vec<PathBuf>,
        /// Refuse a scene whose memory estimate passes SIZE (bytes, or with a unit: 512M,
        /// 8G) [default: the machine's available memory, MemAvailable]
        #[arg(long, value_name = "SIZE", value_parser = sluice::parse_size)]
        max_memory: Option<f64>,
    },
    /// Print what a checkpoint holds: the scene, time, steps and models
    #[command(after_help = EXIT_CODES)]
    Info {
        /// Checkpoint file (OUTPUT/checkpoint/flow.ckpt)
        #[arg(value_name = "CKPT")]
        checkpoint: PathBuf,
    },
}

/// How progress is shown.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum ProgressMode {
    /// A bar on a terminal, plain lines otherwise
    #[default]
    Auto,
    /// A bar with the ETA, redrawn on standard error (even when it is not a terminal)
    Bar,
    /// Plain lines on standard output, one every few seconds of wall time and one at
    /// each output time
    Lines,
    /// No progress
    Off,
}

/// `sluice run`'s options (the default: the built-in scene, its own output directory).
#[derive(Debug, Default, Args)]
pub struct RunArgs {
    /// Scene file (RON); without it, the built-in dam break with glass beads
    #[arg(value_name = "SCENE.ron")]
    pub scene: Option<PathBuf>,
    /// Output directory, instead of the scene's output.directory (relative to the
    /// working directory)
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads of the solvers [default: RAYON_NUM_THREADS, or one a core]
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// End the run at simulated time T seconds, instead of the scene's end_time
    #[arg(long, value_name = "T", value_parser = positive_seconds, allow_hyphen_values = true)]
    pub until: Option<f64>,
    /// Continue bit for bit from a checkpoint: CKPT, or without a value the one in the
    /// output directory (OUTPUT/checkpoint/flow.ckpt); give the scene first
    #[arg(long, value_name = "CKPT", num_args = 0..=1)]
    pub restart: Option<Option<PathBuf>>,
    /// Print nothing but errors (no plan, progress or summary)
    #[arg(long, short)]
    pub quiet: bool,
    /// How progress is shown
    #[arg(long, value_enum, value_name = "MODE", default_value_t = ProgressMode::Auto)]
    pub progress: ProgressMode,
    /// Replace the files of another run in the output directory (its checkpoint
    /// included)
    #[arg(long)]
    pub overwrite: bool,
    /// Refuse to start when the run's memory estimate passes SIZE (bytes, or with a
    /// unit: 512M, 8G) [default: the machine's available memory, MemAvailable]
    #[arg(long, value_name = "SIZE", value_parser = sluice::parse_size)]
    pub max_memory: Option<f64>,
}

/// A simulated time in seconds: finite and positive.
fn positive_seconds(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(t) if t.is_finite() && t > 0.0 => Ok(t),
        Ok(t) => Err(format!(
            "{t} is not allowed; expected a time in seconds above 0"
        )),
        Err(_) => Err(format!(
            "'{s}' is not a number; expected a time in seconds above 0"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn the_command_line_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn restart_takes_an_optional_file() {
        let parse = |a: &[&str]| match Cli::try_parse_from(a).unwrap().command {
            Some(Command::Run(r)) => r,
            c => panic!("{c:?}"),
        };
        assert_eq!(parse(&["sluice", "run", "a.ron"]).restart, None);
        assert_eq!(
            parse(&["sluice", "run", "a.ron", "--restart"]).restart,
            Some(None)
        );
        let r = parse(&["sluice", "run", "a.ron", "--restart", "c.ckpt"]);
        assert_eq!(r.restart, Some(Some(PathBuf::from("c.ckpt"))));
        assert_eq!(r.scene, Some(PathBuf::from("a.ron")));
        assert!(Cli::try_parse_from(["sluice"]).unwrap().command.is_none());
    }
}
