//! Time-step limits and the sub-steps of a requested step ([`crate::timestep`]).

use super::World;
use super::params::check_policy;
use crate::timestep::{StepLimits, SubCycling, TimeStepPolicy, hertz_contact_time, rayleigh_time};
use crate::{DemError, NormalModel};

impl World {
    /// Changes the time-step policy (e.g. the largest expected impact speed from a
    /// scene's jet speed) and re-plans the sub-steps of the step set by
    /// [`World::set_time_step`], if one was set. An invalid policy, or one under which
    /// that step is refused ([`SubCycling::Refuse`]), is an error and leaves the policy
    /// unchanged.
    pub fn set_time_step_policy(&mut self, policy: TimeStepPolicy) -> Result<(), DemError> {
        check_policy(&policy)?;
        let old = std::mem::replace(&mut self.params.time_step, policy);
        if self.dt > 0.0 {
            let substeps = self.substeps;
            if let Err(e) = self.plan_substeps() {
                self.params.time_step = old;
                self.substeps = substeps;
                return Err(e);
            }
        }
        Ok(())
    }

    /// Time-step limits of the current particles, walls and materials: the Rayleigh time
    /// of the smallest sphere of each material and the Hertz contact time of each
    /// material and size pair (and sphere–wall pair) at the policy's largest impact speed
    /// [`TimeStepPolicy::max_impact_speed`] (1 m/s by default: raise it when the spheres
    /// hit faster, the contact time falls as v^(−1/5)). With no particles yet every
    /// limit is infinite: add the particles before asking.
    pub fn step_limits(&self) -> StepLimits {
        let p = &self.particles;
        let nm = self.materials.len();
        let mut r_min = vec![f64::INFINITY; nm];
        for (r, &m) in p.radius.iter().zip(&p.material) {
            r_min[m as usize] = r_min[m as usize].min(*r);
        }
        let v = self.params.time_step.max_impact_speed;
        let (mut t_r, mut t_c) = (f64::INFINITY, f64::INFINITY);
        let contact = |pp: &crate::PairProperties, m_star: f64, r_star: f64| match self.law.normal {
            NormalModel::Hertz => hertz_contact_time(m_star, r_star, pp.e_star, v),
            NormalModel::Linear { stiffness } => std::f64::consts::PI * (m_star / stiffness).sqrt(),
        };
        let mass = |a: usize, r: f64| {
            self.materials.material(a).map_or(0.0, |m| m.density) * 4.0 / 3.0
                * std::f64::consts::PI
                * r.powi(3)
        };
        for a in 0..nm {
            if !r_min[a].is_finite() {
                continue;
            }
            let Some(ma) = self.materials.material(a) else {
                continue;
            };
            t_r = t_r.min(rayleigh_time(
                r_min[a],
                ma.density,
                ma.youngs_modulus,
                ma.poisson_ratio,
            ));
            for b in 0..nm {
                if r_min[b].is_finite() {
                    let (m1, m2) = (mass(a, r_min[a]), mass(b, r_min[b]));
                    let (r1, r2) = (r_min[a], r_min[b]);
                    t_c = t_c.min(contact(
                        self.materials.pair(a, b),
                        m1 * m2 / (m1 + m2),
                        r1 * r2 / (r1 + r2),
                    ));
                }
            }
            for w in &self.walls {
                t_c = t_c.min(contact(
                    self.materials.pair(a, w.material),
                    mass(a, r_min[a]),
                    r_min[a],
                ));
            }
        }
        let tp = self.params.time_step;
        StepLimits {
            rayleigh: t_r,
            contact: t_c,
            stable: (tp.rayleigh_fraction * t_r).min(tp.contact_fraction * t_c),
        }
    }

    /// Sets the step of [`World::step`] (s); returns the sub-step used. A step above the
    /// stable one ([`World::step_limits`]) is refused unless `sub_cycling` is
    /// [`SubCycling::Allow`]. The stable step resolves impacts up to the policy's
    /// [`TimeStepPolicy::max_impact_speed`], 1 m/s by default: faster impacts need
    /// [`World::set_time_step_policy`] with their speed: the Hertz contact time falls as
    /// v^(−1/5), so an impact at v gets (v / v_max)^(1/5) times fewer than the policy's 25
    /// steps a contact (twice fewer at 32 m/s), and its contact time and peak overlap are
    /// no longer within the 1 % those 25 steps give.
    /// Set the step after adding the particles: with none the limits are infinite, and an
    /// infinite step is refused with that reason.
    pub fn set_time_step(&mut self, dt: f64, sub_cycling: SubCycling) -> Result<f64, DemError> {
        if !dt.is_finite() && self.particles.is_empty() {
            return Err(DemError::InvalidParameter {
                name: "time step",
                value: dt,
                reason: "must be finite; the world has no particles yet, so step_limits() is \
                         infinite: add the particles before setting the step",
            });
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(DemError::InvalidParameter {
                name: "time step",
                value: dt,
                reason: "must be finite and > 0",
            });
        }
        self.dt = dt;
        self.sub_cycling = sub_cycling;
        self.plan_substeps()?;
        Ok(self.dt / self.substeps as f64)
    }

    pub(super) fn plan_substeps(&mut self) -> Result<(), DemError> {
        let lim = self.step_limits();
        if self.dt <= lim.stable {
            self.substeps = 1;
            return Ok(());
        }
        match self.sub_cycling {
            SubCycling::Allow => {
                self.substeps = (self.dt / lim.stable).ceil() as usize;
                Ok(())
            }
            SubCycling::Refuse => Err(DemError::TimeStepTooLarge {
                requested: self.dt,
                stable: lim.stable,
                rayleigh: lim.rayleigh,
                hertz: lim.contact,
                speed: self.params.time_step.max_impact_speed,
            }),
        }
    }
}
