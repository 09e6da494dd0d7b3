//! The references of the collision: the bead's fall through still water under each drag
//! law, and the Stokes drag of the approaching pair.

use super::*;

/// The mass (kg) and volume (m³) of one bead of `glass`.
pub(super) fn bead_mass_volume(glass: &Material) -> (f64, f64) {
    let v = PI / 6.0 * D.powi(3);
    (glass.density * v, v)
}

/// The drag input of a bead in water at void fraction `void_fraction` and slip `slip`.
pub(super) fn in_water(void_fraction: f64, slip: f64) -> DragInput {
    DragInput {
        void_fraction,
        density: WATER_FLUID.density,
        viscosity: WATER_FLUID.viscosity,
        diameter: D,
        slip,
    }
}

/// The single-bead equation of motion from rest in still water,
/// (m + C_a ρ V) dv/dt = V (ρ_p − ρ) g − c(ε, v) v with the drag coefficient c of `law`
/// at the void fraction `eps` (1: a lone bead in unbounded liquid), integrated by RK4 at
/// 10⁻⁵ s (the relaxation time is 0.05 s): (time, distance, speed) every step until
/// `distance`, the last point interpolated onto it.
pub(super) fn single_bead_fall(law: &dyn DragLaw, eps: f64, distance: f64) -> Vec<(f64, f64, f64)> {
    let (m, v) = bead_mass_volume(&Material::glass());
    let inertia = m + ADDED_MASS * WATER_FLUID.density * v;
    let weight = v * (Material::glass().density - WATER_FLUID.density) * G;
    let accel = |u: f64| (weight - law.coefficient(&in_water(eps, u)) * u) / inertia;
    let h = 1e-5;
    let (mut t, mut s, mut u) = (0.0, 0.0, 0.0);
    let mut path = vec![(t, s, u)];
    while s < distance && t < 1.0 {
        let k1 = (u, accel(u));
        let k2 = (u + 0.5 * h * k1.1, accel(u + 0.5 * h * k1.1));
        let k3 = (u + 0.5 * h * k2.1, accel(u + 0.5 * h * k2.1));
        let k4 = (u + h * k3.1, accel(u + h * k3.1));
        let (s1, u1) = (
            s + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
            u + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
        );
        if s1 >= distance {
            let f = (distance - s) / (s1 - s);
            path.push((t + f * h, distance, u + f * (u1 - u)));
            break;
        }
        (t, s, u) = (t + h, s1, u1);
        path.push((t, s, u));
    }
    path
}

/// The pair's impact Stokes number m* U/(6π μ R*²) (Yang & Hunt 2006) at the normal
/// approach speed `u`: two equal beads of mass m + ½ρV (with their added masses, as
/// Legendre et al. define St) make m* = (m + ½ρV)/2 and R* = R/2; against a wall it is
/// (ρ_p + ½ρ) U d/(9μ), and for the pair twice that.
pub(super) fn pair_stokes(glass: &Material, u: f64) -> f64 {
    let (m, v) = bead_mass_volume(glass);
    let m_star = 0.5 * (m + ADDED_MASS * WATER_FLUID.density * v);
    let r_star = 0.25 * D;
    m_star * u / (6.0 * PI * WATER_FLUID.viscosity * r_star * r_star)
}

/// A constructor of a drag law.
pub(super) type NewLaw = fn() -> Box<dyn DragLaw>;

/// The drag laws of the comparison, the paper's first.
pub(super) const LAWS: [(&str, NewLaw); 5] = [
    ("Du Plessis–Masliyah", || Box::new(DuPlessisMasliyah)),
    ("Schiller–Naumann", || Box::new(SchillerNaumann)),
    ("Di Felice", || Box::new(DiFelice)),
    ("Gidaspow", || Box::new(GidaspowErgunWenYu)),
    ("Beetstra", || Box::new(Beetstra)),
];

/// A new drag law of index `k` of [`LAWS`].
pub(super) fn law_box(k: usize) -> Box<dyn DragLaw> {
    (LAWS[k].1)()
}
