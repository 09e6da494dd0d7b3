//! Which fluid–particle forces a coupled scene switches on, and why: the program models
//! no more than a scene needs, and says so. A force the scene makes negligible is off by
//! default with the reason; the scene's `coupling` keys can force it on or off.

use sluice_io::Scene;
use sluice_io::scene::Switch;

/// A force whose size relative to the particle's weight or inertia is the density
/// ratio ρ_f/ρ_p (the buoyancy and the added mass, ½ρ_f/ρ_p) is negligible below this
/// ratio: under 1 % of the motion. Glass in air (5e-4) is below, glass in water (0.4)
/// far above.
pub const NEGLIGIBLE_DENSITY_RATIO: f64 = 1e-2;

/// One force of a coupled scene: on or off, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceChoice {
    /// The force, e.g. `"added mass"`.
    pub name: &'static str,
    /// Whether it is applied.
    pub on: bool,
    /// Why, e.g. `"ρ_f/ρ_p = 4.7e-4 < 1e-2 (coupling.added_mass: Auto)"`.
    pub reason: String,
}

/// The largest fluid density over the lightest particle material's density.
pub fn density_ratio(scene: &Scene) -> f64 {
    let fluid = [&scene.fluids.liquid, &scene.fluids.gas]
        .into_iter()
        .flatten()
        .map(|f| f.density)
        .fold(0.0, f64::max);
    let solid = scene
        .materials
        .iter()
        .map(|m| m.density)
        .fold(f64::INFINITY, f64::min);
    fluid / solid
}

fn switched(name: &'static str, key: &str, switch: Switch, ratio: f64) -> ForceChoice {
    match switch {
        Switch::On => ForceChoice {
            name,
            on: true,
            reason: format!("coupling.{key}: On"),
        },
        Switch::Off => ForceChoice {
            name,
            on: false,
            reason: format!("coupling.{key}: Off"),
        },
        Switch::Auto => {
            let on = ratio >= NEGLIGIBLE_DENSITY_RATIO;
            let cmp = if on { "≥" } else { "<" };
            ForceChoice {
                name,
                on,
                reason: format!(
                    "ρ_f/ρ_p = {ratio:.2e} {cmp} {NEGLIGIBLE_DENSITY_RATIO:e} (coupling.{key}: Auto{})",
                    if on { "" } else { "; On forces it" }
                ),
            }
        }
    }
}

/// The forces of a coupled scene in the order the plan prints them: drag (always),
/// the pressure gradient (model A) or buoyancy (model B), the added mass, the capillary
/// force, the shear lift, and the wet collisions (the contacts' restitution from their Stokes number).
pub fn coupling_forces(scene: &Scene) -> Vec<ForceChoice> {
    let c = &scene.coupling;
    let ratio = density_ratio(scene);
    let mut out = vec![ForceChoice {
        name: "drag",
        on: true,
        reason: format!("{:?}", c.drag),
    }];
    let pressure = match c.formulation {
        sluice_io::scene::Formulation::A => "pressure gradient",
        sluice_io::scene::Formulation::B => "buoyancy",
    };
    out.push(switched(
        pressure,
        "pressure_gradient",
        c.pressure_gradient,
        ratio,
    ));
    out.push(switched("added mass", "added_mass", c.added_mass, ratio));
    out.push(match c.capillary {
        Some(cap) => ForceChoice {
            name: "capillary",
            on: true,
            reason: format!("C = {cap} m²/s² (coupling.capillary)"),
        },
        None => ForceChoice {
            name: "capillary",
            on: false,
            reason: "no coupling.capillary".into(),
        },
    });
    out.push(ForceChoice {
        name: "lift",
        on: c.lift,
        reason: if c.lift {
            "Saffman 1965 with Mei 1992's correction, from the slip and the vorticity (coupling.lift: true)".into()
        } else {
            "no shear lift (coupling.lift: false)".into()
        },
    });
    out.push(ForceChoice {
        name: "wet collisions",
        on: c.wet_collisions,
        reason: if c.wet_collisions {
            "e = e_dry exp(−35/St), no rebound below St = 10, Legendre et al. 2006 (coupling.wet_collisions: true)".into()
        } else {
            "contacts keep the materials' dry restitution (coupling.wet_collisions: false)".into()
        },
    });
    out
}

#[cfg(test)]
mod tests {
    use super::coupling_forces;

    fn on(scene_coupling: &str, force: &str) -> Option<bool> {
        let text = format!(
            "(domain: (size: (1.0, 1.0, 1.0), cells: (4, 4, 4)), end_time: 1.0{scene_coupling})"
        );
        let scene = sluice_io::scene::parse_scene(&text, "inline").unwrap();
        coupling_forces(&scene)
            .into_iter()
            .find(|f| f.name == force)
            .map(|f| f.on)
    }

    #[test]
    fn the_plan_lists_the_lift_off_unless_the_scene_asks() {
        assert_eq!(on("", "lift"), Some(false));
        assert_eq!(on(", coupling: (lift: true)", "lift"), Some(true));
    }

    fn wet(scene_coupling: &str) -> Option<bool> {
        let text = format!(
            "(domain: (size: (1.0, 1.0, 1.0), cells: (4, 4, 4)), end_time: 1.0{scene_coupling})"
        );
        let scene = sluice_io::scene::parse_scene(&text, "inline").unwrap();
        coupling_forces(&scene)
            .into_iter()
            .find(|f| f.name == "wet collisions")
            .map(|f| f.on)
    }

    #[test]
    fn the_plan_lists_wet_collisions_off_unless_the_scene_asks() {
        assert_eq!(wet(""), Some(false));
        assert_eq!(wet(", coupling: (wet_collisions: true)"), Some(true));
    }
}
