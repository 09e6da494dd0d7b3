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

/// 0 when every component of `vs` is finite, NaN otherwise (or when their sum overflows,
/// which the callers' exact search then clears): one addition a component instead of a
/// test, for the hot loops' screening.
#[inline(always)]
fn screen(vs: &[&Vec3]) -> f64 {
    vs.iter().map(|v| v.x + v.y + v.z).sum::<f64>() * 0.0
}

/// The first half kick and the drift in one pass, which also zeroes the contact force and
/// torque for the coming force pass: v ← v + (h/2) a, ω ← ω + (h/2) α, x ← x + h v. With
/// `closing`, the previous sub-step's closing half kick (same forces, so the same
/// increment) is made first, in the same pass. Returns whether a velocity or angular
/// velocity may be non-finite after the closing kick (false without one), the largest
/// squared displacement from `reference` (0 when its length differs) and whether any
/// position, velocity or angular velocity may be non-finite at the end. The screening
/// is conservative (a sum that overflows also flags), so a flag calls for the exact
/// search of [`first_non_finite`]. The arithmetic is the kicks' then the drift's, in that
/// order.
pub(crate) fn kick_drift(
    p: &mut Particles,
    reference: &[[f32; 3]],
    gravity: Vec3,
    h: f64,
    closing: bool,
) -> (bool, f64, bool) {
    let hh = 0.5 * h;
    let Particles {
        position,
        velocity,
        omega,
        mass,
        inertia,
        force,
        torque,
        ext_force,
        ext_torque,
        external,
        ..
    } = p;
    let (mass, inertia, ext_force, ext_torque) = (&*mass, &*inertia, &*ext_force, &*ext_torque);
    let ext = *external;
    let use_ref = reference.len() == position.len();
    let (closed, d2, end) = velocity
        .par_chunks_mut(MIN_LEN)
        .zip(omega.par_chunks_mut(MIN_LEN))
        .zip(position.par_chunks_mut(MIN_LEN))
        .zip(
            force
                .par_chunks_mut(MIN_LEN)
                .zip(torque.par_chunks_mut(MIN_LEN)),
        )
        .enumerate()
        .map(|(c, (((v, w), x), (f, t)))| {
            let a = c * MIN_LEN;
            let len = v.len();
            let (w, x, f, t) = (&mut w[..len], &mut x[..len], &mut f[..len], &mut t[..len]);
            let (m, inr) = (&mass[a..a + len], &inertia[a..a + len]);
            let (mut closed, mut d2, mut end) = (0.0f64, 0.0f64, 0.0f64);
            for k in 0..len {
                let (fi, ti) = if ext {
                    (f[k] + ext_force[a + k], t[k] + ext_torque[a + k])
                } else {
                    (f[k], t[k])
                };
                let dv = (fi * (1.0 / m[k]) + gravity) * hh;
                let dw = ti * (hh / inr[k]);
                if closing {
                    v[k] += dv;
                    w[k] += dw;
                    closed += screen(&[&v[k], &w[k]]);
                }
                v[k] += dv;
                w[k] += dw;
                x[k] += v[k] * h;
                f[k] = Vec3::zeros();
                t[k] = Vec3::zeros();
                if use_ref {
                    d2 = d2.max(displacement2(&x[k], &reference[a + k]));
                }
                end += screen(&[&x[k], &v[k], &w[k]]);
            }
            (closed, d2, end)
        })
        .reduce(
            || (0.0, 0.0, 0.0),
            |a, b| (a.0 + b.0, a.1.max(b.1), a.2 + b.2),
        );
    (closed != 0.0, d2, end != 0.0)
}

/// The second half kick, v ← v + (h/2) a, ω ← ω + (h/2) α; returns whether a velocity or
/// angular velocity may be non-finite (the positions, unchanged since the drift, were
/// checked there; the screening is that of [`kick_drift`]).
pub(crate) fn kick_check(p: &mut Particles, gravity: Vec3, hh: f64) -> bool {
    let Particles {
        velocity,
        omega,
        mass,
        inertia,
        force,
        torque,
        ext_force,
        ext_torque,
        external,
        ..
    } = p;
    let ext = *external;
    let bad = velocity
        .par_chunks_mut(MIN_LEN)
        .zip(omega.par_chunks_mut(MIN_LEN))
        .enumerate()
        .map(|(c, (v, w))| {
            let a = c * MIN_LEN;
            let len = v.len();
            let w = &mut w[..len];
            let (m, inr, f, t) = (
                &mass[a..a + len],
                &inertia[a..a + len],
                &force[a..a + len],
                &torque[a..a + len],
            );
            let mut bad = 0.0;
            for k in 0..len {
                let (fi, ti) = if ext {
                    (f[k] + ext_force[a + k], t[k] + ext_torque[a + k])
                } else {
                    (f[k], t[k])
                };
                v[k] += (fi * (1.0 / m[k]) + gravity) * hh;
                w[k] += ti * (hh / inr[k]);
                bad += screen(&[&v[k], &w[k]]);
            }
            bad
        })
        .sum::<f64>();
    bad != 0.0
}
