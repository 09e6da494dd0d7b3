//! Whether the scene's drag law serves the particle Reynolds numbers the scene can
//! produce: each correlation is fitted over a range (Beetstra et al. 2007 to Re = 1,000,
//! Di Felice 1994 to 1e4, Schiller & Naumann 1933 to 2e5), and beyond it the law
//! extrapolates a fit, which the plan says before the run starts.
//!
//! The scene's slip speed is bounded by the larger of the fastest inlet and each
//! particle's free terminal speed in each fluid (a bead falling into a liquid, a jet
//! through a bed). Both are estimates of the largest slip, not of a typical one: the
//! warning says that the law may be outside its range, with the figures.

use sluice_coupling::drag::{DragInput, DragLaw, SchillerNaumann, terminal_velocity};
use sluice_io::scene::Scene;

/// The particle Reynolds number the scene can reach (in `law`'s own definition, at
/// ε = 1, where the superficial and interstitial numbers agree and are largest) and the
/// slip speed and fluid that give it: particles up to `largest` (m) in diameter, inlets
/// up to `inlet` (m/s).
pub fn scene_reynolds(
    scene: &Scene,
    law: &dyn DragLaw,
    largest: f64,
    inlet: f64,
) -> Option<(f64, f64, &'static str)> {
    let g = scene.numerics.gravity;
    let g = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
    let heaviest = scene
        .materials
        .iter()
        .map(|m| m.density)
        .fold(0.0, f64::max);
    [("liquid", &scene.fluids.liquid), ("gas", &scene.fluids.gas)]
        .into_iter()
        .filter_map(|(name, f)| f.as_ref().map(|f| (name, f)))
        .map(|(name, f)| {
            let input = DragInput {
                void_fraction: 1.0,
                density: f.density,
                viscosity: f.viscosity,
                diameter: largest,
                slip: 0.0,
            };
            let settling = if heaviest > f.density && g > 0.0 {
                terminal_velocity(&SchillerNaumann, heaviest, g, input)
            } else {
                0.0
            };
            let slip = settling.max(inlet);
            let re = law.reynolds(&DragInput { slip, ..input });
            (re, slip, name)
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))
}

/// The warning for `coupling.drag` when the scene's Reynolds number exceeds the law's
/// documented range, `None` when the law serves it or has no stated bound.
pub fn drag_range_warning(
    scene: &Scene,
    law: &dyn DragLaw,
    largest: f64,
    inlet: f64,
) -> Option<String> {
    let max = law.max_reynolds()?;
    let (re, slip, fluid) = scene_reynolds(scene, law, largest, inlet)?;
    (re > max).then(|| {
        format!(
            "coupling.drag: {} is fitted up to Re = {max:e}; particles of {:.3} mm at a slip of {slip:.3} m/s in the {fluid} reach Re = {re:.0} (the larger of the fastest inlet and the free terminal speed); beyond its range the law extrapolates — DuPlessisMasliyah has no upper bound",
            law.name(),
            largest * 1e3,
        )
    })
}
