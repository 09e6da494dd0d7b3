//! Gas regions in scenes: the initial liquid fraction of a liquid column with a gas
//! bubble carved out of it holds the column's volume less the bubble's, within the
//! bound of its sub-cell sampling, and stays a volume fraction in [0, 1]; the example
//! scene of Hysing et al. (2009)'s rising bubble builds a run.

use std::f64::consts::PI;

use sluice::Simulation;
use sluice::io::load_scene;
use sluice::io::scene::LiquidRegion;
use sluice::mesh::Grid;

fn examples() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// The liquid volume of `regions` on `grid` (m³), checking that every γ is in [0, 1].
fn liquid_volume(grid: &Grid, regions: &[LiquidRegion]) -> f64 {
    let gamma = sluice::initial_liquid_fraction(grid, regions);
    gamma.for_each_interior(|i, g| assert!((0.0..=1.0).contains(&g), "γ = {g} at {i:?}"));
    gamma.interior_sum() * grid.cell_volume()
}

/// The bound of the sampled volume's error when a shape's boundary is a sphere (or, on
/// a 2-D grid, a circle) of radius `r`: γ counts the sub-cells of edge δ = h /
/// REGION_SAMPLES whose centres lie inside, so only sub-cells the boundary cuts can be
/// misclassified, each by at most its own volume, and every such sub-cell lies within
/// half its diagonal a of the boundary: the error is at most the volume of the shell
/// r ± a (the annulus r ± a, times the thickness, in 2-D).
fn shell_bound(grid: &Grid, r: f64) -> f64 {
    let h = grid.spacing();
    let n = sluice::REGION_SAMPLES as f64;
    if grid.cells()[1] == 1 {
        let a = (h[0] * h[0] + h[2] * h[2]).sqrt() / n / 2.0;
        PI * ((r + a).powi(2) - (r - a).powi(2)) * h[1]
    } else {
        let a = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt() / n / 2.0;
        4.0 / 3.0 * PI * ((r + a).powi(3) - (r - a).powi(3))
    }
}

#[test]
fn hysing_bubble_leaves_the_column_less_the_disc() {
    let scene = load_scene(examples().join("rising-bubble-2d.ron")).unwrap();
    let grid = scene.grid().unwrap();
    let thickness = grid.spacing()[1];
    let exact = (2.0 - PI * 0.25 * 0.25) * thickness;
    let v = liquid_volume(&grid, &scene.liquid_regions);
    let bound = shell_bound(&grid, 0.25);
    assert!(
        (v - exact).abs() <= bound,
        "liquid {v} m³, exact {exact} m³, bound {bound} m³"
    );
    // The midpoint rule's errors cancel around the circle: measured far inside the
    // bound (recorded for the report).
    eprintln!(
        "rising bubble h = 1/80: liquid area error {:.3e} of the disc (bound {:.3e})",
        (v - exact) / thickness / (PI * 0.0625),
        bound / thickness / (PI * 0.0625)
    );
    // The scene builds a run (the same initial γ the run starts from).
    let mut scene = scene;
    let dir = std::env::temp_dir().join(format!("sluice-regions-{}", std::process::id()));
    scene.output.directory = dir.display().to_string();
    let sim = Simulation::new(scene, "rising-bubble-2d.ron").unwrap();
    let s = sim.model().expect("two fluids").state();
    let built = s.liquid_fraction.interior_sum() * grid.cell_volume();
    assert_eq!(built.to_bits(), v.to_bits());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_gas_sphere_in_a_3d_column_takes_its_volume_within_the_sampling_bound() {
    let grid = Grid::from_extent([0.0; 3], [1.0, 1.0, 1.0], [16, 16, 16]).unwrap();
    let (r, depth) = (0.23, 0.8);
    let regions = [
        LiquidRegion::Below { height: depth },
        LiquidRegion::Gas(Box::new(LiquidRegion::Sphere {
            centre: [0.47, 0.52, 0.41],
            radius: r,
        })),
    ];
    let v = liquid_volume(&grid, &regions);
    let exact = depth - 4.0 / 3.0 * PI * r.powi(3);
    let bound = shell_bound(&grid, r);
    assert!(
        (v - exact).abs() <= bound,
        "liquid {v} m³, exact {exact} m³, bound {bound} m³"
    );
    // Carving the same sphere twice changes nothing; a drop of liquid placed inside
    // the bubble afterwards adds its own volume back, within both shells' bounds.
    let mut twice = regions.to_vec();
    twice.push(regions[1].clone());
    assert_eq!(liquid_volume(&grid, &twice).to_bits(), v.to_bits());
    let mut drop = regions.to_vec();
    let r2 = 0.1;
    drop.push(LiquidRegion::Sphere {
        centre: [0.47, 0.52, 0.41],
        radius: r2,
    });
    let exact2 = exact + 4.0 / 3.0 * PI * r2.powi(3);
    let v2 = liquid_volume(&grid, &drop);
    let bound2 = bound + shell_bound(&grid, r2);
    assert!((v2 - exact2).abs() <= bound2, "{v2} vs {exact2} ± {bound2}");
}
