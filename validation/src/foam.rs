//! What the OpenFOAM peers of the benchmarks share (`interfoam`, `dpmfoam`): finding a
//! solver binary, writing ASCII dictionaries, running `blockMesh` and a solver serially on
//! a case folder, and reading the per-step CPU times of its log.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The solver binary named by the environment variable `var`, else `name`; `None` when
/// it cannot be started (not installed).
pub(crate) fn find(var: &str, name: &str) -> Option<String> {
    let exe = std::env::var(var).unwrap_or_else(|_| name.into());
    let ok = Command::new(&exe)
        .arg("-help")
        .env("WM_PROJECT_DIR", project_dir())
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok();
    ok.then_some(exe)
}

/// `WM_PROJECT_DIR` for the OpenFOAM tools: the environment's, else the Debian
/// package's `/usr/share/openfoam`.
fn project_dir() -> String {
    std::env::var("WM_PROJECT_DIR").unwrap_or_else(|_| "/usr/share/openfoam".into())
}

const HEADER: &str = "FoamFile\n{\n    version 2.0;\n    format ascii;\n";

/// An ASCII OpenFOAM file of `class` named `object` with `body` after its header.
pub(crate) fn foam_file(class: &str, object: &str, body: &str) -> String {
    format!("{HEADER}    class {class};\n    object {object};\n}}\n{body}")
}

/// The `system/blockMeshDict` of one box block of `extent` (m) and `cells`, its vertices
/// numbered as OpenFOAM's hex (0–3 the bottom face z = 0, 4–7 the top), and the
/// `boundary` entries (`name { type …; faces (…); }` lines) in those numbers.
pub(crate) fn block_mesh_dict(extent: [f64; 3], cells: [usize; 3], boundary: &str) -> String {
    let [lx, ly, lz] = extent;
    let [nx, ny, nz] = cells;
    foam_file(
        "dictionary",
        "blockMeshDict",
        &format!(
            "convertToMeters 1;\nvertices\n(\n (0 0 0) ({lx} 0 0) ({lx} {ly} 0) (0 {ly} 0)\n \
             (0 0 {lz}) ({lx} 0 {lz}) ({lx} {ly} {lz}) (0 {ly} {lz})\n);\n\
             blocks\n(\n hex (0 1 2 3 4 5 6 7) ({nx} {ny} {nz}) simpleGrading (1 1 1)\n);\n\
             edges ();\nboundary\n(\n{boundary});\nmergePatchPairs ();\n"
        ),
    )
}

/// A fresh, empty scratch folder for a case, named after `stem` and this process.
pub(crate) fn scratch_dir(stem: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("{stem}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Writes every `(path, text)`, creating the folders.
pub(crate) fn write_files(files: Vec<(PathBuf, String)>) -> Result<(), String> {
    for (path, text) in files {
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
        }
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(())
}

/// Runs the OpenFOAM tool `exe` on the case `dir` and returns its standard output (the
/// log), or an error quoting the first lines of its standard error.
pub(crate) fn tool(exe: &str, dir: &Path) -> Result<String, String> {
    let out = Command::new(exe)
        .arg("-case")
        .arg(dir)
        .env("WM_PROJECT_DIR", project_dir())
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("could not run {exe}: {e}"))?;
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        return Err(format!(
            "{exe} failed ({}): {}",
            out.status,
            err.lines()
                .filter(|l| !l.trim().is_empty())
                .take(6)
                .collect::<Vec<_>>()
                .join(" | ")
        ));
    }
    Ok(text)
}

/// Meshes the case `dir` with the `blockMesh` beside the solver `exe` (else the one on
/// the path).
pub(crate) fn block_mesh(exe: &str, dir: &Path) -> Result<(), String> {
    let block_mesh = Path::new(exe)
        .parent()
        .map(|p| p.join("blockMesh"))
        .filter(|p| p.exists())
        .map_or_else(|| "blockMesh".to_string(), |p| p.display().to_string());
    tool(&block_mesh, dir).map(|_| ())
}

/// The `ExecutionTime` (cumulative CPU seconds) at the end of each step of a solver's
/// log, in order.
pub(crate) fn execution_times(log: &str) -> Vec<f64> {
    log.lines()
        .filter_map(|l| l.strip_prefix("ExecutionTime = "))
        .filter_map(|l| l.split_whitespace().next()?.parse().ok())
        .collect()
}

/// The blocks of a solver's log, one a time step: from each `Time = ` line to the next.
pub(crate) fn step_blocks(log: &str) -> Vec<&str> {
    let mut starts: Vec<usize> = Vec::new();
    let mut at = 0;
    for line in log.split_inclusive('\n') {
        if line.starts_with("Time = ") {
            starts.push(at);
        }
        at += line.len();
    }
    starts
        .iter()
        .enumerate()
        .map(|(k, &s)| &log[s..starts.get(k + 1).copied().unwrap_or(log.len())])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A log in the form OpenFOAM's solvers print: the header's `Time   :` line is no
    /// step, and every step closes with its cumulative CPU time.
    const LOG: &str = "Time   : 00:42:08\nStarting time loop\n\nTime = 0.0001\n\n    3 move-collide subCycles\nExecutionTime = 1.43 s  ClockTime = 1 s\n\nTime = 0.0002\nExecutionTime = 2.69 s  ClockTime = 3 s\nEnd\n";

    #[test]
    fn steps_and_times_are_read_from_a_log() {
        let blocks = step_blocks(LOG);
        assert_eq!(blocks.len(), 2);
        assert!(blocks[0].contains("3 move-collide") && !blocks[1].contains("move-collide"));
        assert_eq!(execution_times(LOG), vec![1.43, 2.69]);
        assert_eq!(execution_times(blocks[1]), vec![2.69]);
    }
}
