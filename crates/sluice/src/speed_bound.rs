//! The largest fluid speed a scene can make, and the bound above which a run is taken
//! to have gone unstable.
//!
//! A flow started from rest and driven by gravity, inlets, outlet pressures and surface
//! tension cannot carry its fluid faster than the sum of the free-fall speed over the
//! domain's diagonal, `√(2|g|L)` (all potential energy turned into kinetic), the
//! fastest inlet, the Bernoulli speed of the largest pressure difference between
//! outlets, `√(2Δp/ρ_min)`, and the capillary speed of the finest cell,
//! `√(σ/(ρ_min h))` (the speed of a capillary wave one cell long, the fastest the
//! interface can drive). Gravity along a periodic axis accelerates the fluid until the
//! viscous stress balances it, with no such bound: those scenes get none. Locally a jet
//! squeezed through a gap may exceed it by the ratio of areas, so a run stops only at
//! [`UNSTABLE_FACTOR`] times that speed: an unstable step grows the speed by orders of
//! magnitude within a few steps while the adaptive step shrinks towards zero, and the
//! run would otherwise crawl on for hours writing nothing.

use sluice_io::Scene;
use sluice_mesh::{Axis, Boundaries, PatchKind, Side};

/// How many times the scene's largest physical speed a face speed may reach before the
/// run stops as unstable.
pub const UNSTABLE_FACTOR: f64 = 10.0;

/// The largest physical speed (m/s) of `scene` on its `boundaries` (module docs);
/// infinite where gravity drives a periodic axis.
pub fn physical_speed(scene: &Scene, boundaries: &Boundaries) -> f64 {
    let gv = scene.numerics.gravity;
    if Axis::ALL
        .iter()
        .any(|&a| boundaries.is_periodic_axis(a) && gv[a.index()] != 0.0)
    {
        return f64::INFINITY;
    }
    let g = (gv[0] * gv[0] + gv[1] * gv[1] + gv[2] * gv[2]).sqrt();
    let s = scene.domain.size;
    let diagonal = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    let h = (0..3)
        .filter(|&a| scene.domain.cells[a] > 1)
        .map(|a| s[a] / scene.domain.cells[a] as f64)
        .fold(f64::INFINITY, f64::min);
    let fluids = &scene.fluids;
    let lightest = [fluids.liquid.as_ref(), fluids.gas.as_ref()]
        .into_iter()
        .flatten()
        .map(|f| f.density)
        .fold(f64::INFINITY, f64::min);
    let capillary = if fluids.surface_tension > 0.0 && h.is_finite() && lightest.is_finite() {
        (fluids.surface_tension / (lightest * h)).sqrt()
    } else {
        0.0
    };
    let kinds: Vec<&PatchKind> = Side::ALL
        .iter()
        .map(|&s| boundaries.default_kind(s))
        .chain(boundaries.patches().iter().map(|p| &p.kind))
        .collect();
    let pressures: Vec<f64> = kinds
        .iter()
        .filter_map(|k| match k {
            PatchKind::PressureOutlet { pressure, .. } => Some(*pressure),
            _ => None,
        })
        .collect();
    let spread = pressures.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - pressures.iter().cloned().fold(f64::INFINITY, f64::min);
    let bernoulli = if spread > 0.0 && lightest.is_finite() {
        (2.0 * spread / lightest).sqrt()
    } else {
        0.0
    };
    (2.0 * g * diagonal).sqrt() + crate::build::fastest_inlet(boundaries) + bernoulli + capillary
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dam_break_is_bound_by_free_fall_and_its_capillary_speed() {
        let scene = sluice_io::scene::parse_scene(
            r#"(domain: (size: (0.2, 0.1, 0.3), cells: (20, 10, 30)),
                fluids: (liquid: (density: 998.2, viscosity: 1e-3),
                         gas: (density: 1.2, viscosity: 1.85e-5), surface_tension: 0.0728),
                end_time: 1.0)"#,
            "dam",
        )
        .unwrap();
        // √(2 g L) over the 0.374 m diagonal is 2.71 m/s; σ/(ρ_air h) gives 2.46 m/s.
        let grid = sluice_mesh::Grid::from_extent([0.0; 3], [0.2, 0.1, 0.3], [20, 10, 30]).unwrap();
        let walls = sluice_mesh::Boundaries::walls(&grid);
        let u = physical_speed(&scene, &walls);
        let expected =
            (2.0 * 9.81 * 0.374_165_738_677_394_1_f64).sqrt() + (0.0728f64 / (1.2 * 0.01)).sqrt();
        assert!((u - expected).abs() < 1e-12, "{u} against {expected}");
        // Two outlets 12 Pa apart add Bernoulli's √(2 · 12 / 1.2) = 4.47 m/s.
        let mut sides: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
        for (side, pressure) in [(Side::XMin, 12.0), (Side::XMax, 0.0)] {
            sides[side as usize] = PatchKind::PressureOutlet {
                pressure,
                backflow_liquid_fraction: 0.0,
            };
        }
        let open = sluice_mesh::Boundaries::new(&grid, sides, Vec::new()).unwrap();
        let v = physical_speed(&scene, &open);
        assert!((v - u - 20f64.sqrt()).abs() < 1e-12, "{v}");
    }
}
