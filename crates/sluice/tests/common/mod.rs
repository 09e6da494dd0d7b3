//! What the tests that drive the `sluice` program share: a fresh scratch folder and a
//! run of the program.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// An empty folder `sluice-{group}-{name}-{pid}` under the system's temporary folder.
pub fn fresh_dir(group: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sluice-{group}-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `sluice ARGS` in `cwd`, with no standard input and the log level of the command line
/// alone (`RUST_LOG` of the environment removed).
#[allow(dead_code)] // Each test target uses what it needs.
pub fn sluice(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sluice"))
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .env_remove("RUST_LOG")
        .output()
        .unwrap()
}
