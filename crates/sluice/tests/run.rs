//! `Simulation`, the one time loop: a DEM-only scene, a gas–liquid scene and a
//! single-fluid channel run to their end time and leave ParaView and CSV output; a
//! failing step stops the run and keeps what was written; a scene it cannot run is
//! refused with the reason.

use sluice::io::output::read_csv;
use sluice::{RunError, Simulation};

use std::path::PathBuf;

fn scene_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sluice-run-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn load(dir: &std::path::Path, text: &str) -> sluice::io::Scene {
    let path = dir.join("scene.ron");
    std::fs::write(&path, text).unwrap();
    sluice::io::load_scene(&path).unwrap()
}

const SOFT: &str = r#"materials: [(name: "soft", youngs_modulus: 1e7, poisson_ratio: 0.3, density: 2500.0, restitution: 0.5, sliding_friction: 0.3)],"#;

#[test]
fn a_dem_scene_settles_and_writes_its_series() {
    let dir = scene_dir("settle");
    let scene = load(
        &dir,
        &format!(
            r#"(domain: (size: (0.02, 0.02, 0.04), cells: (4, 4, 8)), {SOFT}
               particles: [Insert(material: "soft", amount: Count(40), diameter: Fixed(0.003),
                                  region: Box(min: (0.0, 0.0, 0.01), max: (0.02, 0.02, 0.04)), seed: 3)],
               output: (directory: "out", interval: 0.05),
               end_time: 0.4)"#
        ),
    );
    let mut sim = Simulation::new(scene, "scene.ron").unwrap();
    let mut calls = 0;
    sim.run(|_| calls += 1).unwrap();
    assert_eq!(calls, 8, "one progress call per output interval");
    let t = sim.dem().expect("particles").time();
    assert!(
        (t - 0.4).abs() <= sim.dem().expect("particles").time_step(),
        "ended at {t}"
    );
    // Output: t = 0 and eight intervals, in the pvd and the CSV.
    let pvd = std::fs::read_to_string(dir.join("out/particles.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 9, "{pvd}");
    let (header, rows) = read_csv(dir.join("out/diagnostics.csv")).unwrap();
    assert_eq!(header[0], "t [s]");
    assert_eq!(rows.len(), 9);
    // Dropped from rest, the beads gain kinetic energy, then lose it in damped contacts:
    // the potential energy falls (they fell), and by 0.4 s they are nearly at rest.
    let ke: Vec<f64> = rows.iter().map(|r| r[2]).collect();
    let pe: Vec<f64> = rows.iter().map(|r| r[3]).collect();
    assert_eq!(ke[0], 0.0);
    let peak = ke.iter().cloned().fold(0.0, f64::max);
    assert!(ke[8] < 0.05 * peak, "KE {ke:?}");
    assert!(pe[8] < pe[0], "PE {pe:?}");
    assert!(rows[8][5] > 0.0, "resting beads touch");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_materials_rolling_friction_acts() {
    // The same pour with μ_r = 0 and 0.3: the rolling torque slows the beads' spin on
    // the floor and on each other, so their kinetic energy after 0.1 s differs.
    let dir = scene_dir("rolling");
    let mut energy = Vec::new();
    for mu_r in [0.0, 0.3] {
        let material = SOFT.replace(
            "sliding_friction: 0.3)",
            &format!("sliding_friction: 0.3, rolling_friction: {mu_r})"),
        );
        let text = format!(
            r#"(domain: (size: (0.02, 0.02, 0.04), cells: (4, 4, 8)), {material}
               particles: [Insert(material: "soft", amount: Count(40), diameter: Fixed(0.003),
                                  region: Box(min: (0.0, 0.0, 0.01), max: (0.02, 0.02, 0.04)), seed: 3)],
               output: (directory: "out", interval: 0.05),
               end_time: 0.1)"#
        );
        let mut sim = Simulation::new(load(&dir, &text), "scene.ron").unwrap();
        let mut last = None;
        sim.run(|p| last = Some(*p)).unwrap();
        let beads = last.expect("progress").particles.expect("beads");
        energy.push(beads.kinetic_energy_per_particle);
        std::fs::remove_dir_all(dir.join("out")).unwrap();
    }
    assert_ne!(energy[0], energy[1], "{energy:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn scenes_the_loop_cannot_take_are_refused_with_the_reason() {
    let dir = scene_dir("fluid");
    let empty = "(domain: (size: (0.1, 0.01, 0.1), cells: (10, 1, 10)), end_time: 1.0)";
    let err = Simulation::new(load(&dir, empty), "scene.ron")
        .err()
        .expect("refused");
    // A scene error naming the key, not a missing feature.
    assert!(matches!(err, RunError::Scene(_)) && err.is_input(), "{err}");
    assert!(
        err.to_string()
            .contains("scene.ron:fluids: neither a fluid nor particles: nothing to simulate"),
        "{err}"
    );
    let ilu = two_phase_tank("numerics: (pressure: (preconditioner: IncompleteCholesky)),");
    let err = Simulation::new(load(&dir, &ilu), "scene.ron")
        .err()
        .expect("refused")
        .to_string();
    assert!(err.contains("numerics.pressure.preconditioner"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Water 3 cm deep under air in a closed-sided 2-D tank open at the top.
fn two_phase_tank(extra: &str) -> String {
    format!(
        r#"(domain: (size: (0.1, 0.01, 0.1), cells: (16, 1, 16)),
            fluids: (liquid: (density: 998.2, viscosity: 1e-3), gas: (density: 1.2, viscosity: 1.85e-5)),
            liquid_regions: [Below(height: 0.03125)],
            boundaries: (z_max: PressureOutlet(pressure: 0.0)),
            output: (directory: "out", interval: 0.01, probes: [(name: "floor", point: (0.05, 0.005, 0.001))]),
            {extra}
            end_time: 0.05)"#
    )
}

#[test]
fn a_tank_at_rest_stays_at_rest_and_writes_fields_diagnostics_and_probes() {
    let dir = scene_dir("tank");
    let mut sim = Simulation::new(load(&dir, &two_phase_tank("")), "scene.ron").unwrap();
    let mut last = None;
    sim.run(|p| last = Some(*p)).unwrap();
    let p = last.expect("progress");
    assert!((p.time - 0.05).abs() < 1e-12, "ended at {}", p.time);
    // Balanced gravity: the still tank stays still (hydrostatic case of issue 4) and
    // the interface transport conserves the liquid to round-off.
    assert!(p.max_speed < 1e-9, "{p:?}");
    assert!(p.volume_drift.expect("two phases").abs() < 1e-12, "{p:?}");
    let pvd = std::fs::read_to_string(dir.join("out/fields.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 6, "t = 0 and 5 intervals");
    let (header, rows) = read_csv(dir.join("out/diagnostics.csv")).unwrap();
    assert_eq!(header[3], "liquid_volume [m3]");
    assert_eq!(rows.len(), 6);
    // 3.125 cm of water over 0.1 m × 0.01 m.
    assert!(
        (rows[0][3] - 0.03125 * 0.1 * 0.01).abs() < 1e-15,
        "{rows:?}"
    );
    let (header, rows) = read_csv(dir.join("out/probes.csv")).unwrap();
    assert_eq!(header[1], "floor_pressure [Pa]");
    // The floor cell's centre is 3.125 mm above the floor, under 2.8125 cm of water
    // and 6.875 cm of air (pressure 0 at the outlet face).
    let expected = 998.2 * 9.81 * (0.03125 - 0.003125) + 1.2 * 9.81 * (0.1 - 0.03125);
    let last_row = rows.last().unwrap();
    assert!(
        (last_row[1] - expected).abs() < 1e-6 * expected,
        "floor pressure {} vs {expected}",
        last_row[1]
    );
    // γ stays 1 up to Δt × the projection's divergence residual (vof docs).
    assert!((last_row[2] - 1.0).abs() < 1e-9, "floor γ {}", last_row[2]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_geometric_scheme_runs_a_collapsing_column_and_keeps_its_volume() {
    let dir = scene_dir("plic");
    let text = two_phase_tank("numerics: (interface: Geometric),").replace(
        "Below(height: 0.03125)",
        "Box(min: (0.0, 0.0, 0.0), max: (0.025, 0.01, 0.05))",
    );
    let mut sim = Simulation::new(load(&dir, &text), "scene.ron").unwrap();
    assert_eq!(sim.model().expect("a fluid").scheme_name(), "geometric");
    let mut last = None;
    sim.run(|p| last = Some(*p)).unwrap();
    let p = last.expect("progress");
    // The column collapses (it moves) and no liquid reaches the outlet by 0.05 s: PLIC
    // transport conserves the liquid to round-off.
    assert!(p.max_speed > 0.1, "{p:?}");
    assert!(p.volume_drift.expect("two phases").abs() < 1e-12, "{p:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_drop_carries_its_laplace_pressure_when_the_scene_has_surface_tension() {
    // A 2-D drop (a cylinder) of radius 5 mm, R/h = 8, σ = 0.07 N/m, no gravity:
    // inside it the pressure exceeds the outside by σ/R = 14 Pa (Laplace). CSF
    // curvature is within ~1 % in the mean at R/h = 8 (vof tests), height functions to
    // a few 1e-3: windows 3 % and 1 %.
    for (curvature, tolerance) in [("Csf", 0.03), ("HeightFunction", 0.01)] {
        let dir = scene_dir(&format!("drop-{curvature}"));
        let text = format!(
            r#"(domain: (size: (0.02, 0.000625, 0.02), cells: (32, 1, 32)),
            fluids: (liquid: (density: 998.2, viscosity: 1e-3), gas: (density: 1.2, viscosity: 1.85e-5),
                     surface_tension: 0.07),
            liquid_regions: [Sphere(centre: (0.01, 0.0003125, 0.01), radius: 0.005)],
            numerics: (gravity: (0.0, 0.0, 0.0), max_dt: 1e-4, curvature: {curvature}),
            output: (directory: "out", interval: 0.001,
                     probes: [(name: "centre", point: (0.01, 0.0003125, 0.01)),
                              (name: "corner", point: (0.0005, 0.0003125, 0.0005))]),
            end_time: 0.002)"#
        );
        let mut sim = Simulation::new(load(&dir, &text), "scene.ron").unwrap();
        assert!(
            sim.model()
                .expect("a fluid")
                .two_phase()
                .unwrap()
                .surface_tension()
                .is_active()
        );
        let mut last = None;
        sim.run(|p| last = Some(*p)).unwrap();
        assert!(last.unwrap().volume_drift.expect("two phases").abs() < 1e-12);
        let (_, rows) = read_csv(dir.join("out/probes.csv")).unwrap();
        let r = rows.last().unwrap();
        let jump = r[1] - r[3];
        assert!(
            (jump - 14.0).abs() < tolerance * 14.0,
            "{curvature}: Laplace jump {jump} Pa vs 14 Pa"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn a_pressure_solve_that_fails_stops_the_run_and_keeps_the_output() {
    let dir = scene_dir("stall");
    // Two CG iterations cannot reach 1e-14 on a collapsing column.
    let text = two_phase_tank("numerics: (pressure: (tolerance: 1e-14, max_iterations: 2)),")
        .replace(
            "Below(height: 0.03125)",
            "Box(min: (0.0, 0.0, 0.0), max: (0.03, 0.01, 0.06))",
        );
    let mut sim = Simulation::new(load(&dir, &text), "scene.ron").unwrap();
    let err = sim.run(|_| {}).expect_err("stops");
    let msg = err.to_string();
    assert!(
        matches!(err, RunError::Flow { .. }) && msg.contains("did not converge"),
        "{msg}"
    );
    assert!(
        msg.contains("the last good output is at t = 0.000000 s"),
        "{msg}"
    );
    let (_, history) = read_csv(dir.join("out/pressure-residuals.csv")).unwrap();
    assert!(history.len() >= 2, "{history:?}");
    // The t = 0 output is intact and readable.
    let pvd = std::fs::read_to_string(dir.join("out/fields.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 1, "{pvd}");
    assert!(dir.join("out/fields_000000.vti").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn region_fractions_are_exact_on_cell_faces_and_close_for_a_sphere() {
    use sluice::io::scene::LiquidRegion;
    let g = sluice::mesh::Grid::from_extent([0.0; 3], [1.0, 1.0, 1.0], [20, 20, 20]).unwrap();
    let cube = [LiquidRegion::Box {
        min: [0.2, 0.1, 0.0],
        max: [0.5, 0.6, 0.35],
    }];
    let gamma = sluice::initial_liquid_fraction(&g, &cube);
    let vol = gamma.interior_sum() * g.cell_volume();
    assert!((vol - 0.3 * 0.5 * 0.35).abs() < 1e-12, "{vol}");
    let drop = [LiquidRegion::Sphere {
        centre: [0.5, 0.5, 0.5],
        radius: 0.3,
    }];
    let gamma = sluice::initial_liquid_fraction(&g, &drop);
    let vol = gamma.interior_sum() * g.cell_volume();
    let exact = 4.0 / 3.0 * std::f64::consts::PI * 0.3f64.powi(3);
    // Sampling 8³ points a cell: the error of each cut cell is a fraction of a sample
    // slab; over the ~450 cut cells it averages out to well under 1 %.
    assert!(((vol - exact) / exact).abs() < 5e-3, "{vol} vs {exact}");
}

#[test]
fn a_too_large_fixed_dem_step_is_refused_with_both_numbers() {
    let dir = scene_dir("dt");
    let scene = load(
        &dir,
        r#"(domain: (size: (0.02, 0.02, 0.02), cells: (2, 2, 2)),
            materials: [(name: "glass", youngs_modulus: 6e10, poisson_ratio: 0.23, density: 2526.0, restitution: 0.97, sliding_friction: 0.09)],
            particles: [List(material: "glass", particles: [(position: (0.01, 0.01, 0.01), diameter: 0.0025)])],
            numerics: (dem_dt: Fixed(1e-5)),
            end_time: 0.01)"#,
    );
    let err = Simulation::new(scene, "scene.ron")
        .err()
        .expect("refused")
        .to_string();
    // The paper's 1e-5 s step cannot resolve a 2.5 mm glass bead's contacts.
    assert!(err.starts_with("numerics.dem_dt: "), "{err}");
    assert!(
        err.contains("requested time step 1.0000e-5 s exceeds the stable step"),
        "{err}"
    );
    assert!(
        err.contains("Rayleigh time 1.38") && err.contains("Hertz contact time 8.0"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// One fluid runs without interface transport: a plane channel 4H long fed by a uniform
/// inlet U at Re = UH/ν = 10 develops the Poiseuille profile u = 6U (z/H)(1 − z/H)
/// (centre 1.5 U) within ≈ 0.6H + 0.05 Re H of the inlet. Measured three quarters of the
/// way along, after 5 s (5 diffusion times H²/(π²ν) ≈ 1 s), the profile matches to 0.5 %
/// of 1.5U: the error of the mirror no-slip ghost is O((h/H)²), 1/256 at 16 cells across.
/// A restart from the checkpoint at 2.5 s ends bit for bit where the whole run does.
#[test]
fn a_single_fluid_channel_develops_the_poiseuille_profile() {
    let dir = scene_dir("channel");
    let (h_ch, u_in, nu) = (0.01, 0.01, 1e-5);
    let text = |end: f64| {
        format!(
            r#"(domain: (size: (0.04, 0.001, {h_ch}), cells: (64, 1, 16)),
               fluids: (liquid: (density: 1000.0, viscosity: {mu})),
               boundaries: (default: NoSlipWall,
                            x_min: VelocityInlet(speed: Constant({u_in}), liquid_fraction: 1.0),
                            x_max: PressureOutlet(pressure: 0.0, backflow_liquid_fraction: 1.0)),
               numerics: (gravity: (0.0, 0.0, 0.0)),
               output: (directory: "out", interval: 0.5, checkpoint_interval: 2.5),
               end_time: {end})"#,
            mu = 1000.0 * nu
        )
    };
    let mut sim = Simulation::new(load(&dir, &text(5.0)), "scene.ron").unwrap();
    assert!(
        sim.model().expect("a fluid").two_phase().is_none(),
        "no interface transport"
    );
    assert_eq!(
        sim.model().expect("a fluid").scheme_name(),
        sluice::SINGLE_PHASE
    );
    let mut drifts = Vec::new();
    sim.run(|p| drifts.push(p.volume_drift)).unwrap();
    assert!(
        drifts.iter().all(Option::is_none),
        "no liquid volume to track"
    );
    let u = sim.model().expect("a fluid").flow().velocity().x.clone();
    let i = 48; // x = 0.75 L = 3H
    let mut worst: f64 = 0.0;
    for k in 0..16 {
        let z = (k as f64 + 0.5) / 16.0;
        let exact = 6.0 * u_in * z * (1.0 - z);
        worst = worst.max((u.get(i, 0, k) - exact).abs() / (1.5 * u_in));
    }
    assert!(worst < 5e-3, "largest deviation {worst} of 1.5U");
    let (_, rows) = read_csv(dir.join("out/diagnostics.csv")).unwrap();
    assert_eq!(rows.len(), 11);
    assert!(
        rows.iter().all(|r| r[3] == 0.0),
        "liquid_volume column is 0"
    );
    // Restart from the checkpoint at 2.5 s: the same end state, bit for bit.
    let whole = sim.model().expect("a fluid").state();
    let mut first = Simulation::new(load(&dir, &text(2.5)), "scene.ron").unwrap();
    first.run(|_| {}).unwrap();
    let mut second = Simulation::restart(load(&dir, &text(5.0)), "scene.ron").unwrap();
    let t = second.last_checkpoint().expect("restarted");
    assert!((t - 2.5).abs() < 1e-9, "restarted at {t}");
    second.run(|_| {}).unwrap();
    let resumed = second.model().expect("a fluid").state();
    assert_eq!(resumed.steps, whole.steps);
    assert_eq!(resumed.velocity.x.data(), whole.velocity.x.data());
    assert_eq!(resumed.pressure.data(), whole.pressure.data());
    // The same checkpoint under a scene with a gas as well: refused.
    let two = text(5.0).replace(
        "fluids: (liquid:",
        "fluids: (gas: (density: 1.2, viscosity: 1.8e-5), liquid:",
    );
    let msg = Simulation::restart(load(&dir, &two), "scene.ron")
        .err()
        .expect("another model")
        .to_string();
    // The scene the checkpoint records names the keys of the gas.
    assert!(
        msg.contains("fluids.gas.density") && msg.contains("fluids.gas.viscosity"),
        "{msg}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Water 2 cm deep under air with `beads` glass beads falling into it, two-way coupled.
fn beads_in_water(extra: &str) -> String {
    format!(
        r#"(domain: (size: (0.02, 0.01, 0.04), cells: (8, 4, 16)),
            fluids: (liquid: (density: 998.2, viscosity: 1e-3), gas: (density: 1.2, viscosity: 1.85e-5)),
            liquid_regions: [Below(height: 0.02)],
            boundaries: (z_max: PressureOutlet(pressure: 0.0)),
            materials: [(name: "glass", youngs_modulus: 1e7, poisson_ratio: 0.23, density: 2500.0, restitution: 0.9, sliding_friction: 0.3)],
            particles: [Insert(material: "glass", amount: Count(20), diameter: Fixed(1.5e-3),
                               region: Box(min: (0.002, 0.001, 0.022), max: (0.018, 0.009, 0.038)), seed: 2)],
            output: (directory: "out", interval: 0.02, fields: [LiquidFraction, VoidFraction]),
            {extra}
            end_time: 0.1)"#
    )
}

#[test]
fn a_coupled_scene_runs_and_writes_fluid_particles_and_void_fraction() {
    let dir = scene_dir("coupled");
    let mut sim = Simulation::new(load(&dir, &beads_in_water("")), "scene.ron").unwrap();
    assert_eq!(sim.coupler().name(), "two-way CFD–DEM");
    let mut last = None;
    sim.run(|p| last = Some(*p)).unwrap();
    let p = last.expect("progress");
    assert!((p.time - 0.1).abs() < 1e-12, "ended at {}", p.time);
    // The liquid the beads displace is counted from the start: Σ εγV is conserved by the
    // transport to round-off as they fall through the surface.
    assert!(p.volume_drift.expect("two phases").abs() < 1e-12, "{p:?}");
    let beads = p.particles.expect("particles");
    assert!(beads.max_speed > 0.05, "the beads fell: {beads:?}");
    let fields = std::fs::read_to_string(dir.join("out/fields.pvd")).unwrap();
    assert_eq!(
        fields.matches("<DataSet").count(),
        6,
        "t = 0 and 5 intervals"
    );
    let particles = std::fs::read_to_string(dir.join("out/particles.pvd")).unwrap();
    assert_eq!(particles.matches("<DataSet").count(), 6);
    let (header, rows) = read_csv(dir.join("out/diagnostics.csv")).unwrap();
    let col = |name: &str| header.iter().position(|h| h.starts_with(name)).expect(name);
    let eps = col("min_void_fraction");
    // 20 beads of 1.5 mm in 2.5 mm cells: some cell holds part of a bead.
    assert!(
        rows.iter().all(|r| r[eps] < 1.0 && r[eps] >= 0.3),
        "{rows:?}"
    );
    assert!(rows.iter().all(|r| r[col("floor_moved_volume")] == 0.0));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_drag_treatment_key_acts() {
    // The explicit drag holds the start-of-step force over the fluid step, the
    // semi-implicit one relaxes it inside: the beads' speeds differ after 0.04 s of
    // falling through the surface (their relaxation time, ~10 ms, is 50 fluid steps),
    // and the plan names the choice.
    let dir = scene_dir("drag-treatment");
    let mut speeds = Vec::new();
    for key in ["", "coupling: (drag_treatment: Explicit),"] {
        let text = beads_in_water(key).replace("end_time: 0.1", "end_time: 0.04");
        let mut sim = Simulation::new(load(&dir, &text), "scene.ron").unwrap();
        let treatment = if key.is_empty() {
            "SemiImplicit"
        } else {
            "Explicit"
        };
        assert!(sim.plan().to_string().contains(&format!("({treatment})")));
        let mut last = None;
        sim.run(|p| last = Some(*p)).unwrap();
        speeds.push(last.expect("progress").particles.expect("beads").max_speed);
        std::fs::remove_dir_all(dir.join("out")).unwrap();
    }
    assert_ne!(speeds[0], speeds[1], "{speeds:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn coupling_choices_the_scene_cannot_use_are_refused_with_the_key() {
    let dir = scene_dir("coupling-refused");
    let centroid = beads_in_water("coupling: (void_fraction: Centroid),").replace(
        "domain: (size: (0.02, 0.01, 0.04), cells: (8, 4, 16))",
        "domain: (size: (0.02, 0.01, 0.04), cells: (16, 8, 32))",
    );
    let msg = Simulation::new(load(&dir, &centroid), "scene.ron")
        .err()
        .expect("refused")
        .to_string();
    assert!(
        msg.starts_with(
            "coupling.void_fraction: Centroid with particles of 1.5 mm in cells of 1.25 mm"
        ),
        "{msg}"
    );
    let capillary = beads_in_water("coupling: (capillary: Some(1.0)),")
        .replace(", gas: (density: 1.2, viscosity: 1.85e-5)", "")
        .replace("liquid_regions: [Below(height: 0.02)],", "")
        .replace(
            "z_max: PressureOutlet(pressure: 0.0)",
            "z_max: PressureOutlet(pressure: 0.0, backflow_liquid_fraction: 1.0)",
        );
    let msg = Simulation::new(load(&dir, &capillary), "scene.ron")
        .err()
        .expect("refused")
        .to_string();
    assert!(msg.starts_with("coupling.capillary: "), "{msg}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_dem_step_bounds_impacts_at_the_scenes_fastest_speed() {
    // A 20 m/s jet through the floor (the paper's spout beds use 20-30 m/s): beads it
    // drives collide at up to its speed, so the Hertz contact-time bound of the DEM step
    // is taken there, not at the default 1 m/s.
    let dir = scene_dir("impact");
    let jet = beads_in_water("").replace(
        "boundaries: (z_max: PressureOutlet(pressure: 0.0)),",
        "boundaries: (z_max: PressureOutlet(pressure: 0.0), z_min: VelocityInlet(speed: Constant(20.0), liquid_fraction: 0.0)),",
    );
    let sim = Simulation::new(load(&dir, &jet), "scene.ron").unwrap();
    let bound = sim
        .dem()
        .expect("particles")
        .params()
        .time_step
        .max_impact_speed;
    assert_eq!(bound, 20.0);
    // Without the jet: the free fall across the 4 cm domain, 0.89 m/s, is below the
    // default of 1 m/s.
    let still = Simulation::new(load(&dir, &beads_in_water("")), "scene.ron").unwrap();
    let bound = still
        .dem()
        .expect("particles")
        .params()
        .time_step
        .max_impact_speed;
    assert_eq!(bound, 1.0);
    std::fs::remove_dir_all(&dir).unwrap();
}
