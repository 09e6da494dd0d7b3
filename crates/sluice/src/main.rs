//! The `sluice` command line: `sluice run [SCENE.ron]`, `sluice check SCENE.ron…`,
//! `sluice info CKPT`, `sluice --version` (`--help` on each documents its options and the
//! exit codes); `sluice` alone runs the built-in scene.

mod cli;

use std::process::ExitCode;

use clap::Parser;

use cli::args::{Cli, Command};

fn main() -> ExitCode {
    let cli = Cli::parse();
    let quiet = matches!(&cli.command, Some(Command::Run(r)) if r.quiet);
    cli::logging::init(cli.verbose, quiet);
    match cli
        .command
        .unwrap_or_else(|| Command::Run(Default::default()))
    {
        Command::Run(args) => {
            let threads = args.threads.map_or(0, usize::from);
            match in_pool(threads, || cli::run::run(&args)) {
                Ok(code) => code,
                Err(f) => {
                    eprintln!("error: {}", f.message);
                    ExitCode::from(f.code)
                }
            }
        }
        Command::Check { scenes, max_memory } => {
            let mut ok = true;
            let limits = sluice::Limits { max_memory };
            for (n, path) in scenes.iter().enumerate() {
                match cli::check::check(path, n, &limits) {
                    Ok(plan) => say(&plan.to_string()),
                    Err(e) => {
                        eprintln!("{e}");
                        ok = false;
                    }
                }
            }
            if ok {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(2)
            }
        }
        Command::Info { checkpoint } => match sluice::CheckpointInfo::read(&checkpoint) {
            Ok(info) => {
                say(&info.to_string());
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(2)
            }
        },
    }
}

/// Prints `text` on standard output, ignoring a closed pipe (`sluice check … | head`).
fn say(text: &str) {
    use std::io::Write as _;
    let _ = writeln!(std::io::stdout(), "{text}");
}

/// Runs `f` on a worker of a rayon pool of `threads` threads (0: RAYON_NUM_THREADS or
/// one a core), so that the solvers' parallel loops start on a pool thread instead of
/// handing every loop from the main thread to the pool and waiting (a cost larger than
/// the work of a small grid or bed). Without a pool, `f` runs here.
fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(pool) => pool.install(f),
        Err(_) => f(),
    }
}
