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

/// The inputs of a half kick besides the velocities and the contact forces: the
/// increments Δv = (h/2)((F + F_ext)/m + g) and Δω = (h/2)(T + T_ext)/I.
#[derive(Clone, Copy)]
struct Kick<'a> {
    mass: &'a [f64],
    inertia: &'a [f64],
    ext_force: &'a [Vec3],
    ext_torque: &'a [Vec3],
    external: bool,
    gravity: Vec3,
    hh: f64,
}

impl<'a> Kick<'a> {
    /// From the masses, inertias, external force and torque with whether a coupling wrote
    /// them, gravity and h/2 (the particles' fields one by one: a function taking the
    /// particles would borrow the velocities the kick writes).
    fn new(
        mass: &'a [f64],
        inertia: &'a [f64],
        (ext_force, ext_torque, external): (&'a [Vec3], &'a [Vec3], bool),
        gravity: Vec3,
        hh: f64,
    ) -> Kick<'a> {
        Kick {
            mass,
            inertia,
            ext_force,
            ext_torque,
            external,
            gravity,
            hh,
        }
    }

    /// The inputs of particles `a..a + len`, cut to that length (no bounds checks in the
    /// loops; the external arrays are read only once a coupling wrote them).
    #[inline(always)]
    fn window(&self, a: usize, len: usize) -> Kick<'a> {
        let ext = |v: &'a [Vec3]| {
            if self.external {
                &v[a..a + len]
            } else {
                &v[..0]
            }
        };
        Kick {
            mass: &self.mass[a..a + len],
            inertia: &self.inertia[a..a + len],
            ext_force: ext(self.ext_force),
            ext_torque: ext(self.ext_torque),
            ..*self
        }
    }

    /// (Δv, Δω) of particle `k` of the window, from its contact force and torque.
    #[inline(always)]
    fn increments(&self, k: usize, f: &Vec3, t: &Vec3) -> (Vec3, Vec3) {
        let (fi, ti) = if self.external {
            (*f + self.ext_force[k], *t + self.ext_torque[k])
        } else {
            (*f, *t)
        };
        (
            (fi * (1.0 / self.mass[k]) + self.gravity) * self.hh,
            ti * (self.hh / self.inertia[k]),
        )
    }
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
    let ext = (&p.ext_force[..], &p.ext_torque[..], p.external);
    let kick = Kick::new(&p.mass, &p.inertia, ext, gravity, 0.5 * h);
    let use_ref = reference.len() == p.position.len();
    let (closed, d2, end) = p
        .velocity
        .par_chunks_mut(MIN_LEN)
        .zip(p.omega.par_chunks_mut(MIN_LEN))
        .zip(p.position.par_chunks_mut(MIN_LEN))
        .zip(
            p.force
                .par_chunks_mut(MIN_LEN)
                .zip(p.torque.par_chunks_mut(MIN_LEN)),
        )
        .enumerate()
        .map(|(c, (((v, w), x), (f, t)))| {
            let (a, len) = (c * MIN_LEN, v.len());
            let (w, x, f, t) = (&mut w[..len], &mut x[..len], &mut f[..len], &mut t[..len]);
            let kick = kick.window(a, len);
            let (mut closed, mut d2, mut end) = (0.0f64, 0.0f64, 0.0f64);
            for k in 0..len {
                let (dv, dw) = kick.increments(k, &f[k], &t[k]);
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
    let ext = (&p.ext_force[..], &p.ext_torque[..], p.external);
    let kick = Kick::new(&p.mass, &p.inertia, ext, gravity, hh);
    let (force, torque) = (&p.force, &p.torque);
    let bad = p
        .velocity
        .par_chunks_mut(MIN_LEN)
        .zip(p.omega.par_chunks_mut(MIN_LEN))
        .enumerate()
        .map(|(c, (v, w))| {
            let (a, len) = (c * MIN_LEN, v.len());
            let (w, f, t) = (&mut w[..len], &force[a..a + len], &torque[a..a + len]);
            let kick = kick.window(a, len);
            let mut bad = 0.0;
            for k in 0..len {
                let (dv, dw) = kick.increments(k, &f[k], &t[k]);
                v[k] += dv;
                w[k] += dw;
                bad += screen(&[&v[k], &w[k]]);
            }
            bad
        })
        .sum::<f64>();
    bad != 0.0
}
