//! Velocity Verlet for translation and rotation (Swope, Andersen, Berens & Wilson 1982,
//! J. Chem. Phys. 76:637): v ← v + (h/2) a; x ← x + h v; forces; v ← v + (h/2) a, with
//! a = (F_c + F_ext)/m + g (m/s²) and dω/dt = (T_c + T_ext)/I (rad/s²; spheres have an
//! isotropic inertia, so no gyroscopic term). Second order and symplectic for
//! conservative forces; velocity-dependent contact forces see the half-step velocity.
//!
//! # Fluid terms
//!
//! Once a coupling has set fluid terms ([`crate::Particles::fluid_terms_mut`]: drag
//! coefficient c (kg/s), fluid velocity u_f (m/s), added mass m_a (kg)), the particle
//! momentum equation is that of Li & Li 2017, Particuology, eq. (9), with the drag F_d = c (u_f − v) of
//! eq. (11)–(14) and the added-mass force of eq. (15) split into its fluid-acceleration
//! part (in F_ext, set by the coupling) and −m_a dv/dt:
//!
//! (m + m_a) dv/dt = F_c + F_ext + m g + c (u_f − v).
//!
//! A drag held over sub-steps and taken explicitly is unstable once the relaxation time
//! τ = m_eff/c (m_eff = m + m_a) falls below the step, so each half kick of length
//! h/2 is implicit (backward Euler) in the drag:
//!
//! v' = v + (h/2) [F_c + F_ext + m g + c (u_f − v')]/m_eff
//!    = (v + (h/2)(F_c + F_ext + m g + c u_f)/m_eff) / (1 + (h/2) c/m_eff),
//!
//! stable and monotone for any h c/m_eff (it relaxes to u_f + (F_c + F_ext + m g)/c), and
//! first order in h for the drag: the forces of the contacts stay those of velocity
//! Verlet. The weight m g is divided by m_eff, not by m. Each half kick adds its drag
//! impulse (h/2) c (u_f − v') to the particle's sum J, so that over any run
//! m_eff Δv = Σ (h/2)(F_c + F_ext + m g) + J for each particle, and −J is exactly what
//! the fluid is owed. Rotation has no fluid term. Without fluid terms the kicks are the
//! plain ones above and read none of these arrays.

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
/// increments Δv = (h/2)((F + F_ext)/m + g) and Δω = (h/2)(T + T_ext)/I, or, with fluid
/// terms, the implicit drag and added mass of the module docs.
#[derive(Clone, Copy)]
struct Kick<'a> {
    mass: &'a [f64],
    inertia: &'a [f64],
    ext_force: &'a [Vec3],
    ext_torque: &'a [Vec3],
    external: bool,
    drag: &'a [f64],
    fluid_velocity: &'a [Vec3],
    added_mass: &'a [f64],
    gravity: Vec3,
    hh: f64,
}

/// The fluid terms the kicks read: drag coefficients, fluid velocities, added masses.
type FluidInputs<'a> = (&'a [f64], &'a [Vec3], &'a [f64]);

impl<'a> Kick<'a> {
    /// From the masses, inertias, external force and torque with whether a coupling wrote
    /// them, the fluid terms (empty without a fluid), gravity and h/2 (the particles'
    /// fields one by one: a function taking the particles would borrow the velocities
    /// the kick writes).
    fn new(
        mass: &'a [f64],
        inertia: &'a [f64],
        (ext_force, ext_torque, external): (&'a [Vec3], &'a [Vec3], bool),
        (drag, fluid_velocity, added_mass): FluidInputs<'a>,
        gravity: Vec3,
        hh: f64,
    ) -> Kick<'a> {
        Kick {
            mass,
            inertia,
            ext_force,
            ext_torque,
            external,
            drag,
            fluid_velocity,
            added_mass,
            gravity,
            hh,
        }
    }

    /// The inputs of particles `a..a + len`, cut to that length (no bounds checks in the
    /// loops; the external arrays are read only once a coupling wrote them, the fluid
    /// terms only with `FLUID`).
    #[inline(always)]
    fn window<const FLUID: bool>(&self, a: usize, len: usize) -> Kick<'a> {
        let ext = |v: &'a [Vec3]| {
            if self.external {
                &v[a..a + len]
            } else {
                &v[..0]
            }
        };
        fn cut<T>(on: bool, v: &[T], a: usize, len: usize) -> &[T] {
            if on { &v[a..a + len] } else { &v[..0] }
        }
        Kick {
            mass: &self.mass[a..a + len],
            inertia: &self.inertia[a..a + len],
            ext_force: ext(self.ext_force),
            ext_torque: ext(self.ext_torque),
            drag: cut(FLUID, self.drag, a, len),
            fluid_velocity: cut(FLUID, self.fluid_velocity, a, len),
            added_mass: cut(FLUID, self.added_mass, a, len),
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

    /// The implicit half kick of particle `k` of a window with fluid terms, from its
    /// contact force and torque: (a, d, hc, Δω) such that the half kick is
    /// v' = (v + a) d, J ← J + hc (u_f − v'), ω' = ω + Δω, with
    /// a = (h/2)(F + F_ext + m g + c u_f)/m_eff, d = 1/(1 + (h/2) c/m_eff), hc = (h/2) c.
    #[inline(always)]
    fn implicit(&self, k: usize, f: &Vec3, t: &Vec3) -> (Vec3, f64, f64, Vec3) {
        let (fi, ti) = if self.external {
            (*f + self.ext_force[k], *t + self.ext_torque[k])
        } else {
            (*f, *t)
        };
        let m = self.mass[k];
        let c = self.drag[k];
        let inv = 1.0 / (m + self.added_mass[k]);
        let hc = self.hh * c;
        let a = ((fi + self.fluid_velocity[k] * c) * inv + self.gravity * (m * inv)) * self.hh;
        (
            a,
            1.0 / (1.0 + hc * inv),
            hc,
            ti * (self.hh / self.inertia[k]),
        )
    }
}

/// One implicit half kick of a particle with fluid terms, from the coefficients of
/// [`Kick::implicit`]: v ← (v + a) d, J ← J + hc (u_f − v).
#[inline(always)]
fn implicit_half_kick(v: &mut Vec3, j: &mut Vec3, uf: &Vec3, (a, d, hc): (Vec3, f64, f64)) {
    *v = (*v + a) * d;
    *j += (*uf - *v) * hc;
}

/// What [`kick_drift`] does besides the kicks: the drift of length `h` after them, and
/// the displacement from `reference` when `use_ref`; `closing` makes the previous
/// sub-step's closing half kick first.
#[derive(Clone, Copy)]
struct Drift<'r> {
    reference: &'r [[f32; 3]],
    use_ref: bool,
    h: f64,
    closing: bool,
}

/// The rows of one chunk that [`kick_drift`] writes: velocities, angular velocities,
/// positions, contact forces and torques.
type Rows<'c> = (
    &'c mut [Vec3],
    &'c mut [Vec3],
    &'c mut [Vec3],
    &'c mut [Vec3],
    &'c mut [Vec3],
);

/// [`kick_drift`] on the chunk of particles starting at `a`; `j` is the chunk's drag
/// impulse with `FLUID` (and empty without). Returns the screening sums after the
/// closing kick and at the end, and the largest squared displacement.
#[inline(always)]
fn kick_drift_chunk<const FLUID: bool>(
    kick: &Kick,
    dr: &Drift,
    a: usize,
    (v, w, x, f, t): Rows,
    j: &mut [Vec3],
) -> (f64, f64, f64) {
    let len = v.len();
    let (w, x, f, t) = (&mut w[..len], &mut x[..len], &mut f[..len], &mut t[..len]);
    let kick = kick.window::<FLUID>(a, len);
    let (h, closing, use_ref, reference) = (dr.h, dr.closing, dr.use_ref, dr.reference);
    let (mut closed, mut d2, mut end) = (0.0f64, 0.0f64, 0.0f64);
    if FLUID {
        let j = &mut j[..len];
        let uf = &kick.fluid_velocity[..len];
        for k in 0..len {
            let (acc, d, hc, dw) = kick.implicit(k, &f[k], &t[k]);
            if closing {
                implicit_half_kick(&mut v[k], &mut j[k], &uf[k], (acc, d, hc));
                w[k] += dw;
                closed += screen(&[&v[k], &w[k]]);
            }
            implicit_half_kick(&mut v[k], &mut j[k], &uf[k], (acc, d, hc));
            w[k] += dw;
            x[k] += v[k] * h;
            f[k] = Vec3::zeros();
            t[k] = Vec3::zeros();
            if use_ref {
                d2 = d2.max(displacement2(&x[k], &reference[a + k]));
            }
            end += screen(&[&x[k], &v[k], &w[k]]);
        }
    } else {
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
    }
    (closed, d2, end)
}

/// The first half kick and the drift in one pass, which also zeroes the contact force and
/// torque for the coming force pass: v ← v + (h/2) a, ω ← ω + (h/2) α, x ← x + h v. With
/// `closing`, the previous sub-step's closing half kick is made first, in the same pass:
/// without fluid terms it has the same forces, so the same increment, which is added
/// twice; with them the increment depends on v, and the implicit half kick is applied
/// twice in sequence (each adding its drag impulse). Returns whether a velocity or
/// angular velocity may be non-finite after the closing kick (false without one), the
/// largest squared displacement from `reference` (0 when its length differs) and whether
/// any position, velocity or angular velocity may be non-finite at the end. The screening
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
    let fluid = (&p.drag[..], &p.fluid_velocity[..], &p.added_mass[..]);
    let kick = Kick::new(&p.mass, &p.inertia, ext, fluid, gravity, 0.5 * h);
    let dr = Drift {
        reference,
        use_ref: reference.len() == p.position.len(),
        h,
        closing,
    };
    let rows = p
        .velocity
        .par_chunks_mut(MIN_LEN)
        .zip(p.omega.par_chunks_mut(MIN_LEN))
        .zip(p.position.par_chunks_mut(MIN_LEN))
        .zip(
            p.force
                .par_chunks_mut(MIN_LEN)
                .zip(p.torque.par_chunks_mut(MIN_LEN)),
        );
    let sum = |a: (f64, f64, f64), b: (f64, f64, f64)| (a.0 + b.0, a.1.max(b.1), a.2 + b.2);
    let (closed, d2, end) = if p.fluid {
        rows.zip(p.fluid_impulse.par_chunks_mut(MIN_LEN))
            .enumerate()
            .map(|(c, ((((v, w), x), (f, t)), j))| {
                kick_drift_chunk::<true>(&kick, &dr, c * MIN_LEN, (v, w, x, f, t), j)
            })
            .reduce(|| (0.0, 0.0, 0.0), sum)
    } else {
        rows.enumerate()
            .map(|(c, (((v, w), x), (f, t)))| {
                kick_drift_chunk::<false>(&kick, &dr, c * MIN_LEN, (v, w, x, f, t), &mut [])
            })
            .reduce(|| (0.0, 0.0, 0.0), sum)
    };
    (closed != 0.0, d2, end != 0.0)
}

/// The second half kick, v ← v + (h/2) a, ω ← ω + (h/2) α (implicit in the drag with
/// fluid terms, adding its drag impulse); returns whether a velocity or angular velocity
/// may be non-finite (the positions, unchanged since the drift, were checked there; the
/// screening is that of [`kick_drift`]).
pub(crate) fn kick_check(p: &mut Particles, gravity: Vec3, hh: f64) -> bool {
    let ext = (&p.ext_force[..], &p.ext_torque[..], p.external);
    let fluid = (&p.drag[..], &p.fluid_velocity[..], &p.added_mass[..]);
    let kick = Kick::new(&p.mass, &p.inertia, ext, fluid, gravity, hh);
    let (force, torque) = (&p.force, &p.torque);
    let rows = p
        .velocity
        .par_chunks_mut(MIN_LEN)
        .zip(p.omega.par_chunks_mut(MIN_LEN));
    let bad = if p.fluid {
        rows.zip(p.fluid_impulse.par_chunks_mut(MIN_LEN))
            .enumerate()
            .map(|(c, ((v, w), j))| {
                let (a, len) = (c * MIN_LEN, v.len());
                let (w, j) = (&mut w[..len], &mut j[..len]);
                let (f, t) = (&force[a..a + len], &torque[a..a + len]);
                let kick = kick.window::<true>(a, len);
                let uf = &kick.fluid_velocity[..len];
                let mut bad = 0.0;
                for k in 0..len {
                    let (acc, d, hc, dw) = kick.implicit(k, &f[k], &t[k]);
                    implicit_half_kick(&mut v[k], &mut j[k], &uf[k], (acc, d, hc));
                    w[k] += dw;
                    bad += screen(&[&v[k], &w[k]]);
                }
                bad
            })
            .sum::<f64>()
    } else {
        rows.enumerate()
            .map(|(c, (v, w))| {
                let (a, len) = (c * MIN_LEN, v.len());
                let (w, f, t) = (&mut w[..len], &force[a..a + len], &torque[a..a + len]);
                let kick = kick.window::<false>(a, len);
                let mut bad = 0.0;
                for k in 0..len {
                    let (dv, dw) = kick.increments(k, &f[k], &t[k]);
                    v[k] += dv;
                    w[k] += dw;
                    bad += screen(&[&v[k], &w[k]]);
                }
                bad
            })
            .sum::<f64>()
    };
    bad != 0.0
}
