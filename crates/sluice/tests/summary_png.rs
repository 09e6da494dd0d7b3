//! The end of a run: the summary table with the pressure solve's own row, and
//! `summary.png`: a finished `sluice run` draws its diagnostics and probes against time
//! into its output directory, a PNG of 900 × 600 pixels (the size `sluice_plot::draw`
//! renders).

use std::process::{Command, Stdio};

#[test]
fn a_finished_run_writes_summary_png() {
    let d = std::env::temp_dir().join(format!("sluice-summary-png-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(
        d.join("scene.ron"),
        r#"(domain: (size: (0.1, 0.005, 0.05), cells: (20, 1, 10)),
            fluids: (liquid: (density: 998.2, viscosity: 1.0e-3),
                     gas: (density: 1.2, viscosity: 1.85e-5)),
            liquid_regions: [Box(min: (0.0, 0.0, 0.0), max: (0.025, 0.005, 0.04))],
            boundaries: (z_max: PressureOutlet(pressure: 0.0)),
            output: (directory: "out", interval: 0.01, fields: [LiquidFraction],
                     probes: [(name: "foot", point: (0.01, 0.0025, 0.005))]),
            end_time: 0.05)"#,
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sluice"))
        .args(["run", "scene.ron", "--progress", "off"])
        .current_dir(&d)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("summary.png"), "{stdout}");
    // The summary table gives the pressure solve its own row beside the fluid's.
    assert!(
        stdout.contains("    pressure ") && stdout.contains("    fluid "),
        "{stdout}"
    );
    let png = std::fs::read(d.join("out/summary.png")).unwrap();
    // The PNG signature, then the IHDR chunk: width and height as big-endian u32.
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&png[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    assert_eq!((be(&png[16..20]), be(&png[20..24])), (900, 600));
    std::fs::remove_dir_all(&d).unwrap();
}
