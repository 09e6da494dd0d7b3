//! The program's `tracing` subscriber: the warnings the library emits (a time step cut
//! tenfold, a pressure solve near its iteration limit, an end time no run reaches) on
//! standard error, at the level `-v` / `-vv` / `-vvv` asks for (warnings and notes,
//! debug, trace), none with `--quiet`, else `RUST_LOG`'s (`RUST_LOG=warn`), else errors
//! only.

use tracing_subscriber::EnvFilter;

/// The filter of `verbose` `-v` flags and `--quiet`, `RUST_LOG` when neither is given.
pub fn filter(verbose: u8, quiet: bool) -> EnvFilter {
    let level = match (quiet, verbose) {
        (true, _) => "off",
        (false, 0) => {
            return EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("error"));
        }
        (false, 1) => "info",
        (false, 2) => "debug",
        (false, _) => "trace",
    };
    EnvFilter::new(level)
}

/// Installs the subscriber for the whole program (once; a second call does nothing).
pub fn init(verbose: u8, quiet: bool) {
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter(verbose, quiet))
        .with_writer(std::io::stderr)
        .with_target(false)
        .without_time()
        .try_init();
}
