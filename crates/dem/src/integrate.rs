//! Velocity Verlet for translation and rotation (Swope, Andersen, Berens & Wilson 1982,
//! J. Chem. Phys. 76:637): v ← v + (h/2) a; x ← x + h v; forces; v ← v + (h/2) a, with
//! a = (F_c + F_ext)/m + g (m/s²) and dω/dt = (T_c + T_ext)/I (rad/s²; spheres have an
//! isotropic inertia, so no gyroscopic term). Second order and symplectic for
//! conservative forces; velocity-dependent contact forces see the half-step velocity.

use crate::Vec3;
use crate::neighbour::displacement2;
use crate::particles::Particles;
use rayon::prelude::*;

/// Particles per task in the parallel loops.
pub(crate) const MIN_LEN: usize = 1024;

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

/// The first half kick and the drift in one pass, which also zeroes the contact force and
/// torque for the coming force pass: v ← v + (h/2) a, ω ← ω + (h/2) α, x ← x + h v. With
/// `closing`, the previous sub-step's closing half kick (same forces, so the same
/// increment) is made first, in the same pass. Returns whether a velocity or angular
/// velocity was non-finite after the closing kick (false without one), the largest
/// squared displacement from `reference` (0 when its length differs) and whether any
/// position, velocity or angular velocity is non-finite at the end. The arithmetic is
/// the kicks' then the drift's, in that order.
pub(crate) fn kick_drift(
    p: &mut Particles,
    reference: &[[f32; 3]],
    gravity: Vec3,
    h: f64,
    closing: bool,
) -> (bool, f64, bool) {
    let hh = 0.5 * h;
    let (fe, m, te, inertia) = (&p.ext_force, &p.mass, &p.ext_torque, &p.inertia);
    let ext = p.external;
    let use_ref = reference.len() == p.position.len();
    let bad = |v: &Vec3| !(v.x.is_finite() && v.y.is_finite() && v.z.is_finite());
    p.velocity
        .par_iter_mut()
        .zip(p.omega.par_iter_mut())
        .zip(p.position.par_iter_mut())
        .zip(p.force.par_iter_mut().zip(p.torque.par_iter_mut()))
        .enumerate()
        .with_min_len(MIN_LEN)
        .map(|(i, (((v, w), x), (f, t)))| {
            let (fi, ti) = if ext {
                (*f + fe[i], *t + te[i])
            } else {
                (*f, *t)
            };
            let dv = (fi * (1.0 / m[i]) + gravity) * hh;
            let dw = ti * (hh / inertia[i]);
            let mut closed_bad = false;
            if closing {
                *v += dv;
                *w += dw;
                closed_bad = bad(v) || bad(w);
            }
            *v += dv;
            *w += dw;
            *x += *v * h;
            *f = Vec3::zeros();
            *t = Vec3::zeros();
            let d2 = if use_ref {
                displacement2(x, &reference[i])
            } else {
                0.0
            };
            (closed_bad, d2, bad(x) || bad(v) || bad(w))
        })
        .reduce(
            || (false, 0.0, false),
            |a, b| (a.0 || b.0, a.1.max(b.1), a.2 || b.2),
        )
}

/// The second half kick, v ← v + (h/2) a, ω ← ω + (h/2) α; returns whether any velocity
/// or angular velocity is non-finite (the positions, unchanged since the drift, were
/// checked there).
pub(crate) fn kick_check(p: &mut Particles, gravity: Vec3, hh: f64) -> bool {
    let (f, fe, m, t, te, inertia) = (
        &p.force,
        &p.ext_force,
        &p.mass,
        &p.torque,
        &p.ext_torque,
        &p.inertia,
    );
    let ext = p.external;
    let bad = |v: &Vec3| !(v.x.is_finite() && v.y.is_finite() && v.z.is_finite());
    p.velocity
        .par_iter_mut()
        .zip(p.omega.par_iter_mut())
        .enumerate()
        .with_min_len(MIN_LEN)
        .map(|(i, (v, w))| {
            let (fi, ti) = if ext {
                (f[i] + fe[i], t[i] + te[i])
            } else {
                (f[i], t[i])
            };
            *v += (fi * (1.0 / m[i]) + gravity) * hh;
            *w += ti * (hh / inertia[i]);
            bad(v) || bad(w)
        })
        .reduce(|| false, |a, b| a || b)
}
