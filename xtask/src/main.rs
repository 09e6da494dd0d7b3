//! `cargo xtask`: the project's own tasks. The cases and benchmarks live in
//! `sluice-validation`; this program parses the arguments, runs what that crate
//! registers, writes the reports and draws their charts with `sluice-plot`.
//!
//! - `cargo xtask validate [--quick] [--case GLOB] [--list]` runs the registered
//!   verification and validation cases and writes `target/validation/report.json` and
//!   `report.md` (with PNG charts); it exits non-zero when a metric fails.
//! - `cargo xtask bench [GROUP|GLOB] [--quick]` measures throughput (release build) and
//!   writes `target/bench/report.json`, `report.md` and charts; `GROUP` is `mesh`, `dem`,
//!   `fluid`, `interface` or `coupling`, a `GLOB` such as `fluid/interfoam` picks benchmarks by name.
//! - `cargo xtask compare OLD.json NEW.json [--tol T] [--ignore GLOB]...` lists every
//!   figure that moved between two validation reports, and the cases and metrics in one
//!   only; it exits non-zero when anything differs beyond the relative tolerance `T`
//!   (default 0: bitwise). `--ignore` leaves out metrics (timings) by a glob on
//!   `case: metric`.
//! - `cargo xtask deps` checks the dependency direction of ARCHITECTURE.md against
//!   `cargo metadata`.

mod bench;
mod compare;
mod deps;
mod fuzz;
mod glob;
mod report;
mod workspace;

use sluice_validation::Mode;
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage: cargo xtask <command>

commands:
  validate [--quick] [--case GLOB] [--list]
                 run verification and validation cases; write target/validation/report.{json,md}
  bench [GROUP|GLOB] [--quick]
                 measure throughput (release build); write target/bench/report.{json,md}
                 (GROUP: mesh, dem, fluid; GLOB: e.g. fluid/interfoam)
  compare OLD.json NEW.json [--tol T] [--ignore GLOB]...
                 list the figures that moved between two validation reports; fail when
                 one moved by more than T relative (default 0: bitwise) or a case differs;
                 --ignore leaves out metrics matching GLOB on 'case: metric' (timings)
  deps           check the crate dependency direction of ARCHITECTURE.md";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("validate") => validate(&args[1..]),
        Some("bench") => bench_cmd(&args[1..]),
        Some("compare") => compare::run(&args[1..]),
        Some("deps") => deps_cmd(),
        Some("fuzz") => fuzz::run(&args[1..]),
        Some("help") | Some("--help") | Some("-h") | None => {
            println!("{USAGE}");
            Ok(true)
        }
        Some(other) => Err(format!("unknown command '{other}'\n\n{USAGE}")),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn validate(args: &[String]) -> Result<bool, String> {
    let mut mode = Mode::Full;
    let mut pattern = "*".to_string();
    let mut list = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--quick" => mode = Mode::Quick,
            "--list" => list = true,
            "--case" => {
                pattern = it
                    .next()
                    .ok_or("--case needs a glob, e.g. --case 'mesh/*'")?
                    .clone()
            }
            other => return Err(format!("validate: unknown argument '{other}'\n\n{USAGE}")),
        }
    }
    let cases: Vec<_> = sluice_validation::all_cases()
        .into_iter()
        .filter(|c| glob::matches(&pattern, c.name) && (mode == Mode::Full || c.quick))
        .collect();
    if list {
        for c in &cases {
            println!(
                "{:32} {}{}",
                c.name,
                c.description,
                if c.quick { "" } else { " (full only)" }
            );
        }
        return Ok(true);
    }
    if cases.is_empty() {
        return Err(format!(
            "no case matches '{pattern}' in this mode (try --list)"
        ));
    }
    let dir = workspace::target_dir().join("validation");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut reports = Vec::new();
    // Cases run on a worker of a rayon pool (RAYON_NUM_THREADS or one thread a core):
    // called from the main thread, every parallel loop would hand its work to the pool
    // and wait, which costs more than the work of a small grid.
    let pool = rayon::ThreadPoolBuilder::new()
        .build()
        .map_err(|e| format!("rayon pool: {e}"))?;
    for case in &cases {
        eprint!("{:36} ", case.name);
        let t = Instant::now();
        let outcome = pool.install(|| (case.run)(mode));
        let wall_s = t.elapsed().as_secs_f64();
        let r = match outcome {
            Ok(out) => {
                let mut charts = Vec::new();
                let mut chart_error = None;
                for chart in &out.charts {
                    let file = format!("{}-{}.png", case.name.replace('/', "-"), chart.name);
                    match sluice_plot::draw(chart, &dir.join(&file)) {
                        Ok(()) => charts.push(file),
                        Err(e) => chart_error = Some(format!("chart {}: {e}", chart.name)),
                    }
                }
                let pass = chart_error.is_none()
                    && out.metrics.iter().all(|m| m.pass)
                    && !out.metrics.is_empty();
                report::CaseReport {
                    name: case.name.into(),
                    description: case.description.into(),
                    wall_s,
                    pass,
                    error: chart_error.or_else(|| {
                        out.metrics
                            .is_empty()
                            .then(|| "the case reported no metric".into())
                    }),
                    metrics: out.metrics,
                    charts,
                }
            }
            Err(e) => report::CaseReport {
                name: case.name.into(),
                description: case.description.into(),
                wall_s,
                pass: false,
                error: Some(e),
                metrics: Vec::new(),
                charts: Vec::new(),
            },
        };
        eprintln!("{} ({wall_s:.2} s)", if r.pass { "pass" } else { "FAIL" });
        for m in r.metrics.iter().filter(|m| !m.pass) {
            eprintln!(
                "    {} = {} {} outside [{}, {}] ({})",
                m.name,
                m.value,
                m.unit,
                m.lower.map_or("-inf".into(), |v| v.to_string()),
                m.upper.map_or("inf".into(), |v| v.to_string()),
                m.source
            );
        }
        if let Some(e) = &r.error {
            eprintln!("    {e}");
        }
        reports.push(r);
    }
    let report = report::Report {
        commit: workspace::commit(),
        mode,
        cases: reports,
    };
    report.write(&dir)?;
    let passed = report.cases.iter().filter(|c| c.pass).count();
    println!(
        "{passed} of {} cases pass; report in {}",
        report.cases.len(),
        dir.join("report.md").display()
    );
    Ok(report.pass())
}

fn bench_cmd(args: &[String]) -> Result<bool, String> {
    if cfg!(debug_assertions) {
        // Throughput is measured in a release build only: re-run ourselves optimised.
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = std::process::Command::new(cargo)
            .args([
                "run",
                "--quiet",
                "--release",
                "--package",
                "xtask",
                "--",
                "bench",
            ])
            .args(args)
            .current_dir(workspace::root())
            .status()
            .map_err(|e| format!("could not start the release build: {e}"))?;
        return Ok(status.success());
    }
    let mut quick = false;
    let mut group = None;
    for a in args {
        match a.as_str() {
            "--quick" => quick = true,
            g if !g.starts_with('-') && group.is_none() => group = Some(g.to_string()),
            other => return Err(format!("bench: unknown argument '{other}'\n\n{USAGE}")),
        }
    }
    let benches: Vec<_> = sluice_validation::bench::all_benches()
        .into_iter()
        .filter(|b| {
            group
                .as_ref()
                .is_none_or(|g| b.name.starts_with(&format!("{g}/")) || glob::matches(g, b.name))
        })
        .collect();
    if benches.is_empty() {
        return Err(format!(
            "no benchmark in group '{}'",
            group.unwrap_or_default()
        ));
    }
    eprintln!("baseline: STREAM-like triad on 1 thread …");
    let baseline = bench::baseline_triad();
    eprintln!("baseline: {:.3e} triad elements/s", baseline);
    let mut figures: Vec<bench::Throughput> = Vec::new();
    for b in &benches {
        eprintln!("{} — {} …", b.name, b.description);
        let mut single: std::collections::HashMap<String, f64> = Default::default();
        for threads in [1usize, 2] {
            let rows = bench::with_threads(threads, || (b.run)(quick))??;
            for sluice_validation::bench::Figure {
                name,
                size,
                value,
                unit,
            } in rows
            {
                if threads == 1 {
                    single.insert(name.clone(), value);
                }
                let speedup = single.get(&name).map_or(f64::NAN, |s| value / s);
                eprintln!("    {name:40} {threads} thread(s): {value:.3e} {unit} (×{speedup:.2})");
                figures.push(bench::Throughput {
                    name: format!("{}: {name}", b.name),
                    threads,
                    value,
                    unit: unit.to_string(),
                    size,
                    speedup,
                    per_baseline: value / baseline,
                });
            }
        }
    }
    let dir = workspace::target_dir().join("bench");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let json = serde_json::json!({
        "commit": workspace::commit(),
        "mode": if quick { "quick" } else { "full" },
        "baseline": { "name": "stream-triad", "value": baseline, "unit": "elements/s", "threads": 1 },
        "figures": figures,
    });
    report::write_atomic(
        &dir.join("report.json"),
        serde_json::to_string_pretty(&json)
            .map_err(|e| e.to_string())?
            .as_bytes(),
    )?;
    let charts = bench::bench_charts(&figures);
    let mut md = format!(
        "# sluice benchmarks\n\nCommit `{}`. Baseline (same run): STREAM-like triad, {:.3e} elements/s on 1 thread.\n\n| benchmark | threads | throughput | unit | speed-up | per baseline |\n|---|---|---|---|---|---|\n",
        workspace::commit(),
        baseline
    );
    for f in &figures {
        md.push_str(&format!(
            "| {} | {} | {:.3e} | {} | {:.2} | {:.3} |\n",
            f.name, f.threads, f.value, f.unit, f.speedup, f.per_baseline
        ));
    }
    for c in &charts {
        let file = format!("{}.png", c.name);
        sluice_plot::draw(c, &dir.join(&file))?;
        md.push_str(&format!("\n![{file}]({file})\n"));
    }
    report::write_atomic(&dir.join("report.md"), md.as_bytes())?;
    println!("bench report in {}", dir.join("report.md").display());
    Ok(true)
}

fn deps_cmd() -> Result<bool, String> {
    let meta = workspace::metadata()?;
    let mut bad = deps::violations(&meta);
    let page = std::fs::read_to_string(workspace::root().join("ARCHITECTURE.md"))
        .map_err(|e| format!("ARCHITECTURE.md: {e}"))?;
    bad.extend(deps::architecture_gaps(&page));
    if bad.is_empty() {
        println!("dependency direction follows ARCHITECTURE.md, which names every crate");
        Ok(true)
    } else {
        for b in &bad {
            eprintln!("{b}");
        }
        Ok(false)
    }
}
