//! Velocity Verlet for translation and rotation (Swope, Andersen, Berens & Wilson 1982,
//! J. Chem. Phys. 76:637): v ← v + (h/2) a; x ← x + h v; forces; v ← v + (h/2) a, with
//! a = (F_c + F_ext)/m + g (m/s²) and dω/dt = (T_c + T_ext)/I (rad/s²; spheres have an
//! isotropic inertia, so no gyroscopic term). Second order and symplectic for
//! conservative forces; velocity-dependent contact forces see the half-step velocity.

use crate::Vec3;
use crate::particles::Particles;
use rayon::prelude::*;

/// Particles per task in the parallel loops.
pub(crate) const MIN_LEN: usize = 1024;

/// v ← v + h a, ω ← ω + h α.
pub(crate) fn kick(p: &mut Particles, gravity: Vec3, h: f64) {
    let (f, fe, m, t, te, inertia) = (
        &p.force,
        &p.ext_force,
        &p.mass,
        &p.torque,
        &p.ext_torque,
        &p.inertia,
    );
    p.velocity
        .par_iter_mut()
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, v)| {
            *v += ((f[i] + fe[i]) / m[i] + gravity) * h;
        });
    p.omega
        .par_iter_mut()
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, w)| {
            *w += (t[i] + te[i]) * (h / inertia[i]);
        });
}

/// x ← x + h v.
pub(crate) fn drift(p: &mut Particles, h: f64) {
    let v = &p.velocity;
    p.position
        .par_iter_mut()
        .zip(v.par_iter())
        .with_min_len(MIN_LEN)
        .for_each(|(x, v)| *x += v * h);
}

/// Index of the first particle with a non-finite position, velocity or angular velocity.
pub(crate) fn first_non_finite(p: &Particles) -> Option<(usize, &'static str)> {
    let bad = |v: &Vec3| !(v.x.is_finite() && v.y.is_finite() && v.z.is_finite());
    let i = (0..p.len())
        .into_par_iter()
        .with_min_len(MIN_LEN)
        .position_first(|i| bad(&p.position[i]) || bad(&p.velocity[i]) || bad(&p.omega[i]))?;
    let field = if bad(&p.position[i]) {
        "position"
    } else if bad(&p.velocity[i]) {
        "velocity"
    } else {
        "angular velocity"
    };
    Some((i, field))
}
