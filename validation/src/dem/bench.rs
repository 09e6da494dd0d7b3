//! Benchmarks of sluice-dem: particle-steps per second of whole steps on the settled
//! spout–fluid bed (24,500 glass beads of 2.5 mm in 0.15 × 0.015 × 0.75 m, read from
//! `examples/beds/bed_E6e10.csv.gz`), its memory per particle, the growth of the cost of a
//! step with the particle count at equal density, and an optional comparison with
//! LIGGGHTS on the same bed when the `liggghts` binary is installed.

use crate::bench::{BenchCase, BenchResult, Figure, time_per_call};
use sluice_dem::*;
use std::time::Instant;

/// The DEM benchmarks.
pub fn benches() -> Vec<BenchCase> {
    vec![
        BenchCase {
            name: "dem/bed",
            description: "whole steps of the settled 24,500-bead spout bed at E = 6e10 Pa (its stable step) and 1e7 Pa",
            run: bed_bench,
        },
        BenchCase {
            name: "dem/memory",
            description: "heap bytes per particle of the spout bed (lists, history, buffers included)",
            run: memory_bench,
        },
        BenchCase {
            name: "dem/scaling",
            description: "time per step of a gas-free lattice bed at equal density, N = 1e3 to 1e5 (full: 1e6), and its growth exponent",
            run: scaling_bench,
        },
        BenchCase {
            name: "dem/liggghts",
            description: "the spout bed in LIGGGHTS (Hertz, tangential history, same step), 1 core, when installed; fastest of 3 rounds of 10 runs of 200 steps, alternating with sluice (quick: 1 run)",
            run: liggghts_bench,
        },
    ]
}

fn e<T>(r: Result<T, DemError>) -> Result<T, String> {
    r.map_err(|e| e.to_string())
}

/// The spout bed's box (m).
const BOX: [f64; 3] = [0.15, 0.015, 0.75];

fn bed_path() -> std::path::PathBuf {
    crate::paths::root().join("examples/beds/bed_E6e10.csv.gz")
}

fn read_bed() -> Result<Vec<state_io::BedParticle>, String> {
    let p = bed_path();
    state_io::read_bed(&p).map_err(|err| format!("{}: {err}", p.display()))
}

/// The spout bed as a world of the paper's glass with Young's modulus `e_mod` (Pa), at
/// its stable step, after `warm` steps.
pub(crate) fn bed_world(e_mod: f64, warm: usize) -> Result<World, String> {
    let bed = read_bed()?;
    let law = ContactLaw::hertz_mindlin();
    let glass = Material {
        youngs_modulus: e_mod,
        ..Material::glass()
    };
    let wall = Material {
        youngs_modulus: f64::INFINITY,
        ..glass
    };
    let table = e(MaterialTable::new(vec![glass, wall], law.damping))?;
    // The LIGGGHTS bed carries the overlaps of its own contact law (a few 1e-6 of d).
    let params = WorldParams {
        overlap_policy: OverlapPolicy::Relax { iterations: 50 },
        ..Default::default()
    };
    let mut w = e(World::new(table, law, params))?;
    for wall in e(Wall::box_inside(
        Vec3::zeros(),
        Vec3::new(BOX[0], BOX[1], BOX[2]),
        1,
    ))? {
        e(w.add_wall(wall))?;
    }
    for b in &bed {
        e(w.add_particle(ParticleSpec::at_rest(b.position, 0.5 * b.diameter, 0)))?;
    }
    let dt = w.step_limits().stable;
    e(w.set_time_step(dt, SubCycling::Refuse))?;
    e(w.run(warm))?;
    Ok(w)
}

/// Particle-steps per second of `w`, stepping `batch` steps per timed call.
fn throughput(w: &mut World, batch: usize, min_s: f64) -> Result<f64, String> {
    let n = w.particles().len() as f64;
    let mut err = None;
    let t = time_per_call(min_s, 3, || {
        if let Err(x) = w.run(batch) {
            err = Some(x.to_string());
        }
    });
    if let Some(x) = err {
        return Err(x);
    }
    Ok(n * batch as f64 / t)
}

fn bed_bench(quick: bool) -> BenchResult {
    let min_s = if quick { 1.0 } else { 4.0 };
    let mut rows = Vec::new();
    // At 1e7 Pa the stiffly settled bed compresses under its weight (overlaps grow about
    // 300-fold, to ~0.5 % of d): 200 warm-up steps let the first transient pass; the timed
    // steps still see a slowly compacting bed, with the same pairs and contacts.
    for (e_mod, warm) in [(6e10, 20), (1e7, 200)] {
        let mut w = bed_world(e_mod, warm)?;
        let n = w.particles().len() as f64;
        let v = throughput(&mut w, 10, min_s)?;
        eprintln!(
            "    E = {e_mod:e} Pa: dt = {:.3e} s, {} pairs listed, {} in the contact list, {} contacts, {} list builds, {} contact-list builds",
            w.time_step(),
            w.neighbour_list().len(),
            w.neighbour_list().contact_list_len(),
            w.contact_count(),
            w.neighbour_list().builds(),
            w.neighbour_list().contact_builds()
        );
        rows.push(Figure {
            name: format!("step bed-24500 E{e_mod:e}"),
            size: n,
            value: v,
            unit: "particle-steps/s",
        });
    }
    Ok(rows)
}

fn memory_bench(_quick: bool) -> BenchResult {
    let w = bed_world(6e10, 20)?;
    let n = w.particles().len() as f64;
    Ok(vec![Figure {
        name: "memory bed-24500".into(),
        size: n,
        value: w.memory_bytes() as f64 / n,
        unit: "B/particle",
    }])
}

/// A gravity-free simple-cubic lattice of about `n` beads of 2 mm at spacing 1.05 d in a
/// cube of walls, with random speeds of 0.1 m/s: equal density (φ = 0.45) at every n.
fn lattice_world(n: usize) -> Result<World, String> {
    use rand::{Rng, SeedableRng};
    use sluice_dem::insert::{Region, add_placed, insert_lattice};
    const D: f64 = 2e-3;
    let side = (n as f64).cbrt().round().max(1.0) as usize;
    let l = side as f64 * 1.05 * D;
    let law = ContactLaw::hertz_mindlin();
    let bead = Material {
        youngs_modulus: 1e7,
        ..Material::glass()
    };
    let table = e(MaterialTable::new(vec![bead], law.damping))?;
    let params = WorldParams {
        gravity: Vec3::zeros(),
        ..Default::default()
    };
    let mut w = e(World::new(table, law, params))?;
    for wall in e(Wall::box_inside(Vec3::zeros(), Vec3::repeat(l), 0))? {
        e(w.add_wall(wall))?;
    }
    let region = Region::Box {
        min: Vec3::zeros(),
        max: Vec3::repeat(l),
    };
    let placed = e(insert_lattice(&region, D, 1.05 * D))?;
    e(add_placed(&mut w, &placed, 0))?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    for v in w.particles_mut().velocities_mut() {
        *v = Vec3::new(
            rng.random::<f64>() - 0.5,
            rng.random::<f64>() - 0.5,
            rng.random::<f64>() - 0.5,
        ) * 0.2;
    }
    let dt = w.step_limits().stable;
    e(w.set_time_step(dt, SubCycling::Refuse))?;
    // Let collisions start, so the timed steps see contacts and list rebuilds.
    e(w.run(50))?;
    Ok(w)
}

fn scaling_bench(quick: bool) -> BenchResult {
    let sizes: &[usize] = if quick {
        &[1_000, 10_000, 100_000]
    } else {
        &[1_000, 10_000, 100_000, 1_000_000]
    };
    let mut rows = Vec::new();
    let mut pts = Vec::new();
    for &n in sizes {
        let mut w = lattice_world(n)?;
        let np = w.particles().len() as f64;
        let batch = (200_000 / w.particles().len()).clamp(1, 100);
        let v = throughput(&mut w, batch, if quick { 0.5 } else { 2.0 })?;
        pts.push((np.ln(), (1.0 / v * np).ln()));
        rows.push(Figure {
            name: format!("step lattice-{n}"),
            size: np,
            value: v,
            unit: "particle-steps/s",
        });
    }
    // Least-squares slope of ln(time per step) against ln N.
    let m = pts.len() as f64;
    let (sx, sy) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x, b + y));
    let (mx, my) = (sx / m, sy / m);
    let (num, den) = pts.iter().fold((0.0, 0.0), |(a, b), &(x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    rows.push(Figure {
        name: "cost-growth lattice".into(),
        size: pts.last().map_or(0.0, |p| p.0.exp()),
        value: num / den,
        unit: "exponent",
    });
    Ok(rows)
}

/// LIGGGHTS on the spout bed: Hertz with tangential history, the paper's glass, the same
/// step and batches of steps as sluice; particle-steps per second of its main loop on one
/// core, and the ratio sluice / LIGGGHTS per core (sluice timed on one thread in the same
/// call). Skipped with a message when the `liggghts` binary is absent, and in the
/// 2-thread pass (LIGGGHTS runs serially here).
fn liggghts_bench(quick: bool) -> BenchResult {
    let exe = std::env::var("LIGGGHTS").unwrap_or_else(|_| "liggghts".into());
    let found = std::process::Command::new(&exe)
        .arg("-h")
        .stdin(std::process::Stdio::null())
        .output()
        .is_ok();
    if !found {
        eprintln!(
            "    skip: no `{exe}` binary (install the Debian package liggghts, or set LIGGGHTS)"
        );
        return Ok(Vec::new());
    }
    if rayon::current_num_threads() != 1 {
        eprintln!("    LIGGGHTS runs serially: measured in the 1-thread pass only");
        return Ok(Vec::new());
    }
    let (steps, batches, rounds) = if quick { (200, 1, 1) } else { (200, 10, 3) };
    // sluice on one thread, same bed, step and steps, alternating with LIGGGHTS; each
    // run is `batches` timed batches of `steps` steps, and each code keeps its fastest
    // batch over all rounds (the machines are shared: the fastest batch is the least
    // disturbed one, and short batches alternating in rounds expose both codes to the
    // same disturbances; LIGGGHTS times each `run` itself, its "Loop time", which leaves
    // out the run's set-up as sluice's batches leave out the world's).
    let (mut sluice, mut lig, mut n) = (0.0f64, 0.0f64, 0);
    for _ in 0..rounds {
        let mut w = bed_world(6e10, 20)?;
        let dt = w.time_step();
        n = w.particles().len();
        for _ in 0..batches {
            let t0 = Instant::now();
            e(w.run(steps))?;
            sluice = sluice.max((n * steps) as f64 / t0.elapsed().as_secs_f64());
        }
        lig = lig.max(run_liggghts(&exe, dt, steps, batches)?);
    }
    Ok(vec![
        Figure {
            name: "liggghts bed-24500 E6e10".into(),
            size: n as f64,
            value: lig,
            unit: "particle-steps/s",
        },
        Figure {
            name: "sluice bed-24500 E6e10 (same steps)".into(),
            size: n as f64,
            value: sluice,
            unit: "particle-steps/s",
        },
        Figure {
            name: "sluice/liggghts per core".into(),
            size: n as f64,
            value: sluice / lig,
            unit: "ratio",
        },
    ])
}

/// Runs LIGGGHTS on the bed for `batches` runs of `steps` steps of `dt` (s); returns the
/// particle-steps per second of its fastest run's main loop ("Loop time").
fn run_liggghts(exe: &str, dt: f64, steps: usize, batches: usize) -> Result<f64, String> {
    use std::fmt::Write as _;
    let bed = read_bed()?;
    let dir = std::env::temp_dir().join(format!("sluice-liggghts-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|x| format!("{}: {x}", dir.display()))?;
    let mut data = format!(
        "LIGGGHTS data file: sluice spout bed\n\n{} atoms\n1 atom types\n\n0 {} xlo xhi\n0 {} ylo yhi\n0 {} zlo zhi\n\nAtoms\n\n",
        bed.len(),
        BOX[0],
        BOX[1],
        BOX[2]
    );
    let rho = Material::glass().density;
    for (k, b) in bed.iter().enumerate() {
        // atom_style granular: id type diameter density x y z.
        let _ = writeln!(
            data,
            "{} 1 {:.9e} {rho} {:.12e} {:.12e} {:.12e}",
            k + 1,
            b.diameter,
            b.position.x,
            b.position.y,
            b.position.z
        );
    }
    let skin = 0.2 * bed.iter().map(|b| b.diameter).fold(0.0, f64::max);
    let g = Material::glass();
    let mut script = format!(
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\nhard_particles yes\n\
read_data bed.data\nneighbor {skin} bin\nneigh_modify delay 0\n\
fix m1 all property/global youngsModulus peratomtype {e}\n\
fix m2 all property/global poissonsRatio peratomtype {nu}\n\
fix m3 all property/global coefficientRestitution peratomtypepair 1 {rest}\n\
fix m4 all property/global coefficientFriction peratomtypepair 1 {mu}\n\
pair_style gran model hertz tangential history\npair_coeff * *\ntimestep {dt:e}\n\
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n",
        e = g.youngs_modulus,
        nu = g.poisson_ratio,
        rest = g.restitution,
        mu = g.sliding_friction,
    );
    for (k, (axis, lo, hi)) in [
        ("xplane", 0.0, BOX[0]),
        ("yplane", 0.0, BOX[1]),
        ("zplane", 0.0, BOX[2]),
    ]
    .iter()
    .enumerate()
    {
        for (s, at) in [lo, hi].iter().enumerate() {
            let _ = writeln!(
                script,
                "fix w{k}{s} all wall/gran model hertz tangential history primitive type 1 {axis} {at}"
            );
        }
    }
    let _ = write!(script, "fix integr all nve/sphere\nthermo {steps}\n");
    for _ in 0..batches {
        let _ = writeln!(script, "run {steps}");
    }
    let io = |x: std::io::Error| format!("{}: {x}", dir.display());
    std::fs::write(dir.join("bed.data"), data).map_err(io)?;
    std::fs::write(dir.join("in.bed"), script).map_err(io)?;
    let out = std::process::Command::new(exe)
        .args(["-in", "in.bed", "-log", "log.lammps", "-echo", "none"])
        .current_dir(&dir)
        .stdin(std::process::Stdio::null())
        .output()
        .map_err(|x| format!("could not run {exe}: {x}"))?;
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let _ = std::fs::remove_dir_all(&dir);
    if !out.status.success() {
        return Err(format!(
            "{exe} failed ({}): {}",
            out.status,
            text.lines().rev().take(5).collect::<Vec<_>>().join(" | ")
        ));
    }
    // "Loop time of 12.3 on 1 procs for 200 steps with 24500 atoms", once a run.
    let mut best = 0.0f64;
    let mut runs = 0;
    for line in text.lines().filter(|l| l.starts_with("Loop time of")) {
        let words: Vec<&str> = line.split_whitespace().collect();
        let secs: f64 = words
            .get(3)
            .and_then(|s| s.parse().ok())
            .ok_or("Loop time")?;
        let atoms: f64 = words
            .iter()
            .position(|&w| w == "with")
            .and_then(|k| words.get(k + 1))
            .and_then(|s| s.parse().ok())
            .ok_or("atom count")?;
        if atoms as usize != bed.len() {
            return Err(format!(
                "{exe} kept {atoms} of {} atoms (lost some at the box)",
                bed.len()
            ));
        }
        best = best.max(atoms * steps as f64 / secs);
        runs += 1;
    }
    if runs != batches {
        return Err(format!(
            "{exe}: {runs} 'Loop time' lines in its output for {batches} runs"
        ));
    }
    Ok(best)
}
