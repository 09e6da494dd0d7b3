//! Checkpoints and `Simulation::restart`: a run stopped and continued from its
//! checkpoint ends in the same state, bit for bit, with the same diagnostics and output
//! series as a run that never stopped — a gas–liquid run, glass beads falling into
//! water under air (both interface schemes) and into water alone, and a DEM-only bed —
//! because the restarted run takes the same operations in the same order (so the
//! comparison is exact, not within a tolerance); output written after the checkpoint (a
//! run that died before its next one) is dropped and written again; a missing or
//! mismatched checkpoint (grid, kind of run, particle set, any scene key a restart may
//! not change, a torn file) is refused with its path and the reason, before any file is
//! touched; a run stopped through its `RunControl` between outputs continues bit for
//! bit.

use sluice::io::Scene;
use sluice::{RunError, Simulation, flow_checkpoint_path};

use std::path::{Path, PathBuf};

fn scene_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sluice-restart-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A 2-D water column collapsing under air with surface tension (height functions) and
/// the geometric interface, 24 × 12 cells, output every 0.02 s, checkpoints every
/// 0.04 s, to `end` s.
fn dam(dir: &Path, end: f64, cells: usize) -> Scene {
    let text = format!(
        r#"(domain: (size: (0.1, 0.005, 0.05), cells: ({cells}, 1, 12)),
            fluids: (liquid: (density: 998.2, viscosity: 1.0e-3),
                     gas: (density: 1.2, viscosity: 1.85e-5), surface_tension: 0.0728),
            liquid_regions: [Box(min: (0.0, 0.0, 0.0), max: (0.025, 0.005, 0.04))],
            boundaries: (z_max: PressureOutlet(pressure: 0.0)),
            numerics: (interface: Geometric, curvature: HeightFunction, cfl: 0.3),
            output: (directory: "out", interval: 0.02, checkpoint_interval: 0.04,
                     fields: [LiquidFraction, Velocity, Pressure]),
            end_time: {end})"#
    );
    let path = dir.join("scene.ron");
    std::fs::write(&path, text).unwrap();
    sluice::io::load_scene(&path).unwrap()
}

fn bits(sim: &Simulation) -> Vec<u64> {
    let s = sim.model().expect("a fluid").state();
    let mut v = vec![s.time.to_bits(), s.steps];
    s.liquid_fraction
        .for_each_interior(|_, x| v.push(x.to_bits()));
    s.pressure.for_each_interior(|_, x| v.push(x.to_bits()));
    s.velocity.x.for_each_interior(|_, x| v.push(x.to_bits()));
    s.velocity.z.for_each_interior(|_, x| v.push(x.to_bits()));
    v
}

/// Asserts that two states are the same bit for bit, naming the first entry that
/// differs and how many do.
fn same_bits(a: &[u64], b: &[u64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let differ: Vec<usize> = (0..a.len()).filter(|&i| a[i] != b[i]).collect();
    assert!(
        differ.is_empty(),
        "{what}: {} of {} entries differ, the first at {}",
        differ.len(),
        a.len(),
        differ[0]
    );
}

fn read(p: PathBuf) -> String {
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn a_run_continued_from_its_checkpoint_ends_bit_for_bit_where_an_unbroken_run_does() {
    // The unbroken run to 0.1 s.
    let whole_dir = scene_dir("whole");
    let mut whole = Simulation::new(dam(&whole_dir, 0.1, 24), "scene.ron").unwrap();
    whole.run(|_| {}).unwrap();
    assert_eq!(whole.last_checkpoint(), Some(0.1));

    // The broken run: to 0.04 s (checkpoint), on to 0.06 s (output and checkpoint),
    // then the 0.04 s checkpoint put back, as if the run had died after writing its
    // 0.06 s output but before its next checkpoint.
    let dir = scene_dir("broken");
    let mut first = Simulation::new(dam(&dir, 0.04, 24), "scene.ron").unwrap();
    first.run(|_| {}).unwrap();
    let ckpt = flow_checkpoint_path(&dir.join("out"));
    let at_004 = std::fs::read(&ckpt).unwrap();
    let mut second = Simulation::restart(dam(&dir, 0.06, 24), "scene.ron").unwrap();
    assert_eq!(second.last_checkpoint(), Some(0.04));
    second.run(|_| {}).unwrap();
    std::fs::write(&ckpt, at_004).unwrap();
    let csv = read(dir.join("out/diagnostics.csv"));
    assert_eq!(
        csv.lines().count(),
        1 + 4,
        "header and t = 0, 0.02, 0.04, 0.06"
    );

    let mut resumed = Simulation::restart(dam(&dir, 0.1, 24), "scene.ron").unwrap();
    assert_eq!(resumed.last_checkpoint(), Some(0.04));
    resumed.run(|_| {}).unwrap();

    same_bits(&bits(&resumed), &bits(&whole), "final state");
    assert_eq!(
        read(dir.join("out/diagnostics.csv")),
        read(whole_dir.join("out/diagnostics.csv")),
        "diagnostics"
    );
    let pvd = read(dir.join("out/fields.pvd"));
    assert_eq!(pvd, read(whole_dir.join("out/fields.pvd")), "series");
    assert_eq!(pvd.matches("<DataSet").count(), 6, "{pvd}");
    // The column collapsed: the test compares a flow, not a fluid at rest.
    assert!(
        whole
            .model()
            .expect("a fluid")
            .flow()
            .velocity()
            .x
            .interior_max_abs()
            > 0.05
    );
    std::fs::remove_dir_all(&whole_dir).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_missing_or_mismatched_checkpoint_is_refused_with_its_path() {
    let dir = scene_dir("refused");
    let err = Simulation::restart(dam(&dir, 0.04, 24), "scene.ron")
        .err()
        .expect("no checkpoint yet");
    let msg = err.to_string();
    assert!(
        matches!(err, RunError::NoCheckpoint { .. })
            && msg.contains("checkpoint/flow.ckpt")
            && msg.contains("run without --restart"),
        "{msg}"
    );
    Simulation::new(dam(&dir, 0.02, 24), "scene.ron")
        .unwrap()
        .run(|_| {})
        .unwrap();
    let msg = Simulation::restart(dam(&dir, 0.04, 20), "scene.ron")
        .err()
        .expect("another grid")
        .to_string();
    assert!(msg.contains("domain.cells[0] changed"), "{msg}");
    // A checkpoint of format 1 (fluid runs only, before particles had checkpoints) is
    // read as a fluid run; one of an unknown format is refused.
    let ckpt = flow_checkpoint_path(&dir.join("out"));
    let bytes = std::fs::read(&ckpt).unwrap();
    let mut c = sluice::io::checkpoint::Checkpoint::read(&ckpt).unwrap();
    c.set_integer("format", 1);
    c.write(&ckpt).unwrap();
    let old = Simulation::restart(dam(&dir, 0.04, 24), "scene.ron").unwrap();
    assert_eq!(old.last_checkpoint(), Some(0.02));
    c.set_integer("format", 7);
    c.write(&ckpt).unwrap();
    let msg = Simulation::restart(dam(&dir, 0.04, 24), "scene.ron")
        .err()
        .expect("unknown format")
        .to_string();
    assert!(
        msg.contains("format 7; this sluice reads checkpoints of format 1 and 2"),
        "{msg}"
    );
    // A torn file.
    std::fs::write(&ckpt, &bytes[..bytes.len() / 2]).unwrap();
    let msg = Simulation::restart(dam(&dir, 0.04, 24), "scene.ron")
        .err()
        .expect("torn")
        .to_string();
    assert!(msg.contains("checksum") || msg.contains("torn"), "{msg}");
    // A well-formed checkpoint whose liquid fraction is out of bounds: refused with the
    // checkpoint's path, not as a failure of the run at t = 0.
    std::fs::write(&ckpt, &bytes).unwrap();
    let mut c = sluice::io::checkpoint::Checkpoint::read(&ckpt).unwrap();
    let n = 24 * 12;
    let mut gamma = c.array("liquid_fraction", n).unwrap().to_vec();
    gamma[5] = 1.5;
    c.set_array("liquid_fraction", gamma);
    c.write(&ckpt).unwrap();
    let err = Simulation::restart(dam(&dir, 0.04, 24), "scene.ron")
        .err()
        .expect("gamma out of bounds");
    let msg = err.to_string();
    assert!(
        matches!(err, RunError::Checkpoint { .. })
            && msg.contains("checkpoint/flow.ckpt")
            && msg.contains("liquid fraction"),
        "{msg}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Glass beads (1.5 mm, softened to E = 10⁷ Pa so the DEM step stays near 10⁻⁵ s)
/// dropped from 2–3.8 cm into water 2 cm deep under air, open at the top, with the
/// interface scheme `interface` (`None`: placed in the lowest 8 mm of a closed box of
/// water alone, one fluid, to settle onto its floor with wet collisions), two-way
/// coupled, 8 × 4 × 16 cells, fluid steps of at most 0.25 ms, `count` beads, output
/// every 0.01 s, checkpoints every 0.02 s, to `end` s.
fn beads(dir: &Path, interface: Option<&str>, count: usize, end: f64) -> Scene {
    let (gas, air, z) = match interface {
        Some(s) => (
            ", gas: (density: 1.2, viscosity: 1.85e-5)",
            format!(
                "liquid_regions: [Below(height: 0.02)],
                 boundaries: (z_max: PressureOutlet(pressure: 0.0)),
                 numerics: (interface: {s}, max_dt: 2.5e-4),"
            ),
            (0.022, 0.038),
        ),
        None => (
            "",
            "numerics: (max_dt: 2.5e-4), coupling: (wet_collisions: true),".to_string(),
            (0.001, 0.008),
        ),
    };
    let (z0, z1) = z;
    let text = format!(
        r#"(domain: (size: (0.02, 0.01, 0.04), cells: (8, 4, 16)),
            fluids: (liquid: (density: 998.2, viscosity: 1e-3){gas}),
            {air}
            materials: [(name: "glass", youngs_modulus: 1e7, poisson_ratio: 0.23, density: 2500.0, restitution: 0.9, sliding_friction: 0.3)],
            particles: [Insert(material: "glass", amount: Count({count}), diameter: Fixed(1.5e-3),
                               region: Box(min: (0.002, 0.001, {z0}), max: (0.018, 0.009, {z1})), seed: 2)],
            output: (directory: "out", interval: 0.01, checkpoint_interval: 0.02,
                     fields: [LiquidFraction, VoidFraction, Velocity, Pressure]),
            end_time: {end})"#
    );
    let path = dir.join("scene.ron");
    std::fs::write(&path, text).unwrap();
    sluice::io::load_scene(&path).unwrap()
}

/// Every bit of a coupled run's state: the fluid's, the particles' (by storage index,
/// ids included), the void fraction and the momentum still owed to the fluid.
fn coupled_bits(sim: &Simulation) -> Vec<u64> {
    let mut v = bits(sim);
    v.extend(dem_bits(sim));
    let eps = sim.coupler().void_fraction().expect("two-way coupling");
    eps.for_each_interior(|_, x| v.push(x.to_bits()));
    v.extend(sim.coupler().pending_momentum().map(f64::to_bits));
    v
}

fn dem_bits(sim: &Simulation) -> Vec<u64> {
    let w = sim.dem().expect("particles");
    let p = w.particles();
    let mut v = vec![w.time().to_bits(), w.steps()];
    v.extend(p.ids());
    for a in [
        p.positions(),
        p.velocities(),
        p.angular_velocities(),
        p.contact_forces(),
        p.external_forces(),
    ] {
        v.extend(a.iter().flat_map(|x| [x.x, x.y, x.z]).map(f64::to_bits));
    }
    v
}

/// The output a run leaves that a restart must reproduce.
fn outputs(dir: &Path, files: &[&str]) -> Vec<String> {
    files
        .iter()
        .map(|f| read(dir.join("out").join(f)))
        .collect()
}

/// The coupled scene `interface` run to 0.06 s straight through, and run to 0.02 s then
/// restarted twice (to 0.04 s, then to 0.06 s): the same final state, bit for bit, and
/// the same diagnostics and series.
fn coupled_restart(interface: Option<&str>) {
    let name = interface.unwrap_or("water");
    let whole_dir = scene_dir(&format!("beads-whole-{name}"));
    let mut whole = Simulation::new(beads(&whole_dir, interface, 20, 0.06), "scene.ron").unwrap();
    whole.run(|_| {}).unwrap();

    let dir = scene_dir(&format!("beads-broken-{name}"));
    Simulation::new(beads(&dir, interface, 20, 0.02), "scene.ron")
        .unwrap()
        .run(|_| {})
        .unwrap();
    let mut second = Simulation::restart(beads(&dir, interface, 20, 0.04), "scene.ron").unwrap();
    assert_eq!(second.last_checkpoint(), Some(0.02));
    second.run(|_| {}).unwrap();
    let mut resumed = Simulation::restart(beads(&dir, interface, 20, 0.06), "scene.ron").unwrap();
    resumed.run(|_| {}).unwrap();

    // The beads have reached the water and move in it: the comparison covers the
    // coupling, not particles in free fall above a fluid at rest.
    let w = whole.dem().expect("particles");
    let lowest = w
        .particles()
        .positions()
        .iter()
        .map(|x| x.z)
        .fold(1.0, f64::min);
    assert!(lowest < 0.018, "lowest bead at z = {lowest} m");
    assert!(
        whole
            .model()
            .unwrap()
            .flow()
            .velocity()
            .z
            .interior_max_abs()
            > 1e-3
    );
    let steps = whole.model().unwrap().flow().steps();
    assert!(
        steps > 200 && w.steps() > 1000,
        "{steps} fluid steps, {} DEM steps",
        w.steps()
    );

    same_bits(
        &coupled_bits(&resumed),
        &coupled_bits(&whole),
        &format!("final state ({name})"),
    );
    let files = ["diagnostics.csv", "fields.pvd", "particles.pvd"];
    assert_eq!(outputs(&dir, &files), outputs(&whole_dir, &files), "{name}");
    let last = "particles_000006.vtp";
    assert_eq!(
        std::fs::read(dir.join("out").join(last)).unwrap(),
        std::fs::read(whole_dir.join("out").join(last)).unwrap(),
        "the particle file of the end ({name})"
    );
    std::fs::remove_dir_all(&whole_dir).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn beads_falling_into_water_under_air_restart_bit_for_bit_with_the_algebraic_interface() {
    coupled_restart(Some("Algebraic(c_gamma: 1.0)"));
}

#[test]
fn beads_falling_into_water_under_air_restart_bit_for_bit_with_the_geometric_interface() {
    coupled_restart(Some("Geometric"));
}

#[test]
fn beads_falling_into_water_alone_restart_bit_for_bit() {
    coupled_restart(None);
}

/// `count` soft spheres poured into a 2 × 2 × 4 cm box, DEM only, output every 0.05 s,
/// checkpoints every 0.1 s, to `end` s.
fn bed(dir: &Path, count: usize, end: f64) -> Scene {
    let path = dir.join("scene.ron");
    std::fs::write(
        &path,
        format!(
            r#"(domain: (size: (0.02, 0.02, 0.04), cells: (4, 4, 8)),
            materials: [(name: "soft", youngs_modulus: 1e7, poisson_ratio: 0.3, density: 2500.0, restitution: 0.5, sliding_friction: 0.3)],
            particles: [Insert(material: "soft", amount: Count({count}), diameter: Fixed(0.003),
                               region: Box(min: (0.0, 0.0, 0.01), max: (0.02, 0.02, 0.04)), seed: 3)],
            output: (directory: "out", interval: 0.05, checkpoint_interval: 0.1),
            end_time: {end})"#
        ),
    )
    .unwrap();
    sluice::io::load_scene(&path).unwrap()
}

#[test]
fn a_dem_run_continued_from_its_checkpoint_ends_bit_for_bit_where_an_unbroken_run_does() {
    let whole_dir = scene_dir("bed-whole");
    let mut whole = Simulation::new(bed(&whole_dir, 80, 0.3), "scene.ron").unwrap();
    whole.run(|_| {}).unwrap();
    let dir = scene_dir("bed-broken");
    Simulation::new(bed(&dir, 80, 0.1), "scene.ron")
        .unwrap()
        .run(|_| {})
        .unwrap();
    let mut resumed = Simulation::restart(bed(&dir, 80, 0.3), "scene.ron").unwrap();
    // The DEM's clock stops within half a DEM step of the output time.
    let t = resumed.last_checkpoint().expect("restarted");
    let dt = resumed.dem().unwrap().time_step();
    assert!((t - 0.1).abs() <= 0.5 * dt, "checkpoint at {t} s");
    resumed.run(|_| {}).unwrap();
    // The beds have landed and touch: contact history is part of what is compared.
    let contacts = whole.dem().unwrap().contact_count();
    assert!(contacts > 20, "{contacts} contacts");
    same_bits(&dem_bits(&resumed), &dem_bits(&whole), "final state");
    let files = ["diagnostics.csv", "particles.pvd"];
    assert_eq!(outputs(&dir, &files), outputs(&whole_dir, &files));
    assert_eq!(read(dir.join("out/diagnostics.csv")).lines().count(), 1 + 7);
    std::fs::remove_dir_all(&whole_dir).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_checkpoint_of_another_kind_of_run_or_particle_set_is_refused() {
    let dir = scene_dir("refused-particles");
    Simulation::new(beads(&dir, Some("Geometric"), 20, 0.02), "scene.ron")
        .unwrap()
        .run(|_| {})
        .unwrap();
    let msg = Simulation::restart(beads(&dir, Some("Geometric"), 19, 0.04), "scene.ron")
        .err()
        .expect("another particle count")
        .to_string();
    // The scene the checkpoint records names the key (the particle records, checked
    // for checkpoints without one, would say 20 particles against 19).
    assert!(
        msg.contains("checkpoint/flow.ckpt")
            && msg.contains("particles[0].Insert.amount.Count changed"),
        "{msg}"
    );
    let msg = Simulation::restart(
        beads(&dir, Some("Algebraic(c_gamma: 1.0)"), 20, 0.04),
        "scene.ron",
    )
    .err()
    .expect("another scheme")
    .to_string();
    assert!(msg.contains("numerics.interface"), "{msg}");
    // The coupled checkpoint under a DEM-only scene of the same output directory.
    let msg = Simulation::restart(bed(&dir, 20, 0.04), "scene.ron")
        .err()
        .expect("another kind of run")
        .to_string();
    assert!(
        msg.contains(
            "written by a run with particles and a fluid; the scene is a DEM run without a fluid"
        ),
        "{msg}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A coupled run (beads into water under air) asked to stop through `RunControl` in the
/// middle of an output interval writes a checkpoint of that step, and the run restarted
/// from it ends bit for bit as one that never stopped, with the same diagnostics and
/// series: the stop flag is how the `sluice` program stops on SIGINT and SIGTERM.
#[test]
fn a_coupled_run_stopped_between_outputs_continues_bit_for_bit() {
    use std::sync::atomic::{AtomicBool, Ordering};
    let interface = Some("Algebraic(c_gamma: 1.0)");
    let whole_dir = scene_dir("stop-whole");
    let mut whole = Simulation::new(beads(&whole_dir, interface, 20, 0.04), "scene.ron").unwrap();
    whole.run(|_| {}).unwrap();

    let dir = scene_dir("stop-broken");
    let mut first = Simulation::new(beads(&dir, interface, 20, 0.04), "scene.ron").unwrap();
    let stop = AtomicBool::new(false);
    // Asked to stop at the first step past 0.013 s: between the outputs of 0.01 and
    // 0.02 s, and before the first checkpoint (0.02 s).
    let mut on_step = |s: &Simulation| {
        if s.time() > 0.013 {
            stop.store(true, Ordering::Relaxed);
        }
    };
    let end = first
        .run_with(
            sluice::RunControl::new()
                .stop_when(&stop)
                .on_step(&mut on_step),
        )
        .unwrap();
    let sluice::RunEnd::Stopped { time, checkpoint } = end else {
        panic!("{end:?}");
    };
    assert!(time > 0.013 && time < 0.02, "stopped at {time} s");
    assert_eq!(checkpoint, flow_checkpoint_path(&dir.join("out")));
    assert_eq!(first.last_checkpoint(), Some(time));
    let mut resumed = Simulation::restart(beads(&dir, interface, 20, 0.04), "scene.ron").unwrap();
    assert_eq!(
        resumed.run_with(sluice::RunControl::new()).unwrap(),
        sluice::RunEnd::Done
    );
    same_bits(
        &coupled_bits(&resumed),
        &coupled_bits(&whole),
        "final state",
    );
    let files = ["diagnostics.csv", "fields.pvd", "particles.pvd"];
    assert_eq!(outputs(&dir, &files), outputs(&whole_dir, &files));
    // The restarted run took only the steps after the checkpoint.
    assert!(resumed.timings().steps < whole.timings().steps);
    std::fs::remove_dir_all(&whole_dir).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A restart under a scene whose physics changed (another liquid density, a larger
/// domain on the same cells, another field list) is refused naming each key; a longer
/// end time and other output intervals are changes a restart may make.
#[test]
fn a_restart_under_a_changed_scene_names_the_keys_that_differ() {
    let dir = scene_dir("changed");
    Simulation::new(dam(&dir, 0.04, 24), "scene.ron")
        .unwrap()
        .run(|_| {})
        .unwrap();
    // The scene of the first run with its end time raised, and `from` replaced by `to`.
    let changed = |from: &str, to: &str| {
        dam(&dir, 0.06, 24);
        let text = std::fs::read_to_string(dir.join("scene.ron")).unwrap();
        assert!(text.contains(from), "{from}");
        std::fs::write(dir.join("scene.ron"), text.replace(from, to)).unwrap();
        let scene = sluice::io::load_scene(dir.join("scene.ron")).unwrap();
        Simulation::restart(scene, "scene.ron")
    };
    let before = std::fs::read(dir.join("out/diagnostics.csv")).unwrap();
    for (from, to, key) in [
        (
            "density: 998.2",
            "density: 13534.0",
            "fluids.liquid.density",
        ),
        (
            "size: (0.1, 0.005, 0.05)",
            "size: (0.2, 0.01, 0.1)",
            "domain.size[0]",
        ),
        ("Velocity, Pressure]", "Velocity]", "output.fields[2]"),
    ] {
        let err = changed(from, to).err().expect(key);
        let msg = err.to_string();
        assert!(
            matches!(err, RunError::SceneChanged { .. }) && msg.contains(key),
            "{key}: {msg}"
        );
    }
    // Refused before any series is touched.
    assert_eq!(
        std::fs::read(dir.join("out/diagnostics.csv")).unwrap(),
        before
    );
    let ok = changed("interval: 0.02", "interval: 0.01").expect("output interval");
    assert_eq!(ok.last_checkpoint(), Some(0.04));
    std::fs::remove_dir_all(&dir).unwrap();
}
