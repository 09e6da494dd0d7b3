//! `cargo xtask fuzz [--iterations N] [--target T] [--seed S] [--time-limit-ms L]`: a
//! mutation fuzzer over the readers of `sluice-io` ([`targets`]): seeds from the
//! example scenes, beds and a checkpoint, mutated ([`mutate`]) and fed one at a time to
//! a worker thread that must answer within the time limit (default 2,000 ms) without
//! panicking. An input that panics or hangs is written to `target/fuzz/TARGET/` and
//! fails the command; the report gives the inputs tried, accepted and refused per
//! target.

mod mutate;
mod targets;

use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use mutate::Rng;
use targets::Target;

const USAGE: &str = "usage: cargo xtask fuzz [--iterations N] [--target scene|packed|checkpoint|all] [--seed S] [--time-limit-ms L]";

/// What one target's run found.
#[derive(Default)]
struct Tally {
    tried: u64,
    accepted: u64,
    panics: Vec<PathBuf>,
    hang: Option<PathBuf>,
    slowest: Duration,
}

/// Runs the command with its arguments; `Ok(false)` when an input panicked or hung.
pub fn run(args: &[String]) -> Result<bool, String> {
    let mut iterations = 2000u64;
    let mut only: Option<Target> = None;
    let mut seed = 1u64;
    let mut limit = Duration::from_millis(2000);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |what: &str| {
            it.next()
                .ok_or_else(|| format!("{a} needs {what}\n{USAGE}"))
                .cloned()
        };
        match a.as_str() {
            "--iterations" => {
                iterations = value("a count")?
                    .parse()
                    .map_err(|_| format!("--iterations: expected a whole number\n{USAGE}"))?
            }
            "--seed" => {
                seed = value("a number")?
                    .parse()
                    .map_err(|_| format!("--seed: expected a whole number\n{USAGE}"))?
            }
            "--time-limit-ms" => {
                limit =
                    Duration::from_millis(value("milliseconds")?.parse().map_err(|_| {
                        format!("--time-limit-ms: expected a whole number\n{USAGE}")
                    })?)
            }
            "--target" => {
                let t = value("a target")?;
                only =
                    match t.as_str() {
                        "all" => None,
                        name => Some(*Target::ALL.iter().find(|x| x.name() == name).ok_or_else(
                            || format!("--target: unknown target '{name}'\n{USAGE}"),
                        )?),
                    }
            }
            other => return Err(format!("fuzz: unknown argument '{other}'\n{USAGE}")),
        }
    }
    let root = crate::workspace::root();
    let out = crate::workspace::target_dir().join("fuzz");
    let scratch = std::env::temp_dir().join(format!("sluice-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).map_err(|e| format!("{}: {e}", scratch.display()))?;
    // A panic is an answer the fuzzer counts, not a message for the terminal.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let mut clean = true;
    let mut report = Vec::new();
    for target in Target::ALL
        .into_iter()
        .filter(|t| only.is_none_or(|o| o == *t))
    {
        let tally = fuzz(target, &root, &out, &scratch, iterations, seed, limit);
        let tally = match tally {
            Ok(t) => t,
            Err(e) => {
                std::panic::set_hook(hook);
                return Err(e);
            }
        };
        clean &= tally.panics.is_empty() && tally.hang.is_none();
        report.push((target, tally));
        if report.last().is_some_and(|(_, t)| t.hang.is_some()) {
            // The hung worker cannot be stopped; later targets would share its core.
            break;
        }
    }
    std::panic::set_hook(hook);
    let _ = std::fs::remove_dir_all(&scratch);
    println!(
        "{:12} {:>8} {:>9} {:>9} {:>7} {:>10}",
        "target", "inputs", "accepted", "refused", "panics", "slowest"
    );
    for (t, r) in &report {
        println!(
            "{:12} {:>8} {:>9} {:>9} {:>7} {:>8.1}ms",
            t.name(),
            r.tried,
            r.accepted,
            r.tried - r.accepted - r.panics.len() as u64,
            r.panics.len(),
            r.slowest.as_secs_f64() * 1e3
        );
        for p in &r.panics {
            println!("  panicked: {}", p.display());
        }
        if let Some(h) = &r.hang {
            println!("  hung past {} ms: {}", limit.as_millis(), h.display());
        }
    }
    Ok(clean)
}

/// Fuzzes `target` for `iterations` inputs; panicking and hanging inputs are saved
/// under `out`.
fn fuzz(
    target: Target,
    root: &Path,
    out: &Path,
    scratch: &Path,
    iterations: u64,
    seed: u64,
    limit: Duration,
) -> Result<Tally, String> {
    let seeds = target.seeds(root)?;
    let mut rng = Rng::new(seed ^ (target as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15));
    let mut tally = Tally::default();
    let save = |kind: &str, n: u64, input: &[u8]| -> Result<PathBuf, String> {
        let dir = out.join(target.name());
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let path = dir.join(format!("{kind}-{seed}-{n}.bin"));
        std::fs::write(&path, input).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(path)
    };
    for n in 0..iterations {
        let input = target.input(&mut rng, &seeds);
        let file = scratch.join(format!("{}-{n}.in", target.name()));
        let (tx, rx) = mpsc::channel();
        let (data, path) = (input.clone(), file.clone());
        let started = Instant::now();
        std::thread::spawn(move || {
            let r = std::panic::catch_unwind(|| target.run(&data, &path, n));
            let _ = tx.send(r);
        });
        match rx.recv_timeout(limit) {
            Ok(Ok(Ok(accepted))) => tally.accepted += u64::from(accepted),
            Ok(Ok(Err(e))) => return Err(format!("fuzz {}: {e}", target.name())),
            Ok(Err(_)) | Err(mpsc::RecvTimeoutError::Disconnected) => {
                tally.panics.push(save("panic", n, &input)?)
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {
                tally.tried += 1;
                tally.hang = Some(save("hang", n, &input)?);
                return Ok(tally);
            }
        }
        tally.slowest = tally.slowest.max(started.elapsed());
        tally.tried += 1;
        let _ = std::fs::remove_file(&file);
    }
    Ok(tally)
}
