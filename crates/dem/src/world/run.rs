//! Stepping: `run` and its sub-steps (kick–drift, list rebuilds, forces, closing kick),
//! the checks of the inputs, and the start of a run (initial forces, overlaps, walls).

use super::World;
use super::params::{INITIAL_OVERLAP_TOLERANCE, OverlapPolicy};
use crate::integrate::{first_non_finite, kick_check, kick_drift};
use crate::{DemError, Vec3};

impl World {
    /// Advances by one step ([`World::time_step`]), in [`World::substeps`] sub-steps.
    pub fn step(&mut self) -> Result<(), DemError> {
        self.run(1)
    }

    /// Runs `n` steps.
    ///
    /// Between two sub-steps the closing half kick of the one and the opening half kick
    /// and drift of the next are made in one pass over the particles: the same
    /// operations in the same order (both kicks use the same forces; with fluid terms the
    /// implicit half kick is applied twice in sequence), so the result is bitwise that of
    /// `n` calls of [`World::step`], with one pass less per sub-step. Fluid terms, when
    /// set, are checked first: c and m_a finite and ≥ 0, u_f finite.
    pub fn run(&mut self, n: usize) -> Result<(), DemError> {
        if self.dt <= 0.0 {
            return Err(DemError::InvalidParameter {
                name: "time step",
                value: self.dt,
                reason: "call set_time_step first",
            });
        }
        if n == 0 {
            return Ok(());
        }
        if self.particles.fluid {
            self.check_fluid_terms()?;
        }
        if self.wet.is_some() {
            self.check_wet_fluid()?;
        }
        if self.needs_init {
            self.plan_substeps()?;
            self.initialize()?;
        }
        self.last_substeps = self.substeps;
        let h = self.dt / self.substeps as f64;
        let total = n * self.substeps;
        for k in 0..total {
            self.substep(h, k > 0, k + 1 == total)?;
        }
        Ok(())
    }

    /// One sub-step of size `h`. With `fused`, the previous sub-step left its closing
    /// half kick to this one; with `close`, this one makes its own.
    fn substep(&mut self, h: f64, fused: bool, close: bool) -> Result<(), DemError> {
        let g = self.params.gravity;
        let (reference, margin) = self.nlist.reference();
        let (closed_bad, d2, bad) = kick_drift(&mut self.particles, reference, g, h, fused);
        if closed_bad {
            self.non_finite()?;
        }
        // Since the contact-list build; plus the drift, a bound since the Verlet build.
        let moved = if reference.len() == self.particles.len() && self.nlist.builds() > 0 {
            d2.sqrt() + margin
        } else {
            f64::INFINITY
        };
        for w in &mut self.walls {
            w.displacement += w.velocity * h;
        }
        self.step += 1;
        self.time += h;
        if bad {
            self.non_finite()?;
        }
        if self.needs_rebuild(self.nlist.drift() + moved) {
            self.rebuild();
        } else if 2.0 * moved > self.nlist.contact_skin() {
            let p = &self.particles;
            self.nlist
                .build_contacts(&p.position, &p.radius, &p.id, moved);
        }
        self.compute_forces(h);
        if close && kick_check(&mut self.particles, g, 0.5 * h) {
            self.non_finite()?;
        }
        Ok(())
    }

    /// The wet fluid properties' check of [`World::run`].
    fn check_wet_fluid(&self) -> Result<(), DemError> {
        let p = &self.particles;
        for (name, values) in [
            ("fluid viscosity", &p.fluid_viscosity),
            ("fluid density", &p.fluid_density),
        ] {
            if let Some(&v) = values.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
                return Err(DemError::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be finite and ≥ 0",
                });
            }
        }
        Ok(())
    }

    /// The fluid terms' check of [`World::run`].
    fn check_fluid_terms(&self) -> Result<(), DemError> {
        let p = &self.particles;
        let bad = |name: &'static str, value: f64| DemError::InvalidParameter {
            name,
            value,
            reason: "must be finite and ≥ 0",
        };
        for i in 0..p.len() {
            let (c, ma, uf) = (p.drag[i], p.added_mass[i], p.fluid_velocity[i]);
            if !(c.is_finite() && c >= 0.0) {
                return Err(bad("drag coefficient", c));
            }
            if !(ma.is_finite() && ma >= 0.0) {
                return Err(bad("added mass", ma));
            }
            if !uf.iter().all(|u| u.is_finite()) {
                return Err(DemError::NonFinite {
                    id: p.id[i],
                    field: "fluid velocity",
                    step: self.step,
                });
            }
        }
        Ok(())
    }

    fn non_finite(&self) -> Result<(), DemError> {
        match first_non_finite(&self.particles) {
            Some((i, field)) => Err(DemError::NonFinite {
                id: self.particles.id[i],
                field,
                step: self.step,
            }),
            None => Ok(()),
        }
    }

    fn initialize(&mut self) -> Result<(), DemError> {
        if let Some((i, field)) = first_non_finite(&self.particles) {
            return Err(DemError::NonFinite {
                id: self.particles.id[i],
                field,
                step: self.step,
            });
        }
        self.check_walls()?;
        self.rebuild();
        if let OverlapPolicy::Relax { iterations } = self.params.overlap_policy {
            self.relax(iterations);
            self.rebuild();
        }
        self.check_overlaps()?;
        // Forces at the current state; the tangential springs are not advanced (Δt = 0).
        let p = &mut self.particles;
        p.force.iter_mut().for_each(|f| *f = Vec3::zeros());
        p.torque.iter_mut().for_each(|t| *t = Vec3::zeros());
        self.compute_forces(0.0);
        self.needs_init = false;
        Ok(())
    }

    fn check_walls(&self) -> Result<(), DemError> {
        let p = &self.particles;
        for (&id, x) in p.id.iter().zip(&p.position) {
            self.inside_walls(id, x, &self.walls)?;
        }
        Ok(())
    }

    fn check_overlaps(&self) -> Result<(), DemError> {
        let p = &self.particles;
        let mut first = Vec::new();
        let mut count = 0;
        for (i, j) in self.nlist.pairs() {
            let d = (p.position[i] - p.position[j]).norm();
            let rel = (p.radius[i] + p.radius[j] - d) / p.radius[i].min(p.radius[j]);
            if rel > INITIAL_OVERLAP_TOLERANCE {
                count += 1;
                if first.len() < 5 {
                    first.push((p.id[i], p.id[j], rel));
                }
            }
        }
        if count > 0 {
            return Err(DemError::InitialOverlap { count, first });
        }
        Ok(())
    }

    /// Jacobi sweeps that move each overlapping pair apart by half its overlap each, and
    /// particles out of walls.
    fn relax(&mut self, iterations: usize) {
        let n = self.particles.len();
        let mut shift = vec![Vec3::zeros(); n];
        for _ in 0..iterations {
            shift.iter_mut().for_each(|s| *s = Vec3::zeros());
            let p = &self.particles;
            let mut worst: f64 = 0.0;
            for (i, j) in self.nlist.pairs() {
                let d = p.position[i] - p.position[j];
                let dist = d.norm();
                let ov = p.radius[i] + p.radius[j] - dist;
                if ov > 0.0 && dist > 0.0 {
                    worst = worst.max(ov / p.radius[i].min(p.radius[j]));
                    let u = d / dist * (0.5 * ov);
                    shift[i] += u;
                    shift[j] -= u;
                }
            }
            for (i, s) in shift.iter_mut().enumerate() {
                for w in &self.walls {
                    if let Some((g, nrm)) = w.gap(&(p.position[i] + *s), p.radius[i]) {
                        *s += nrm * (p.radius[i] - g);
                    }
                }
            }
            for (x, s) in self.particles.position.iter_mut().zip(&shift) {
                *x += s;
            }
            if worst <= 0.5 * INITIAL_OVERLAP_TOLERANCE {
                break;
            }
        }
    }
}
