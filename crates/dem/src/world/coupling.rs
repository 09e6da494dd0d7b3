//! The coupling hooks: external forces and torques, the fluid terms and their drag
//! impulse, and the wet-collision model with the fluid around each particle.

use super::World;
use crate::contact::wet::{CoefficientTable, NOT_STARTED, WetCollisions, WetModel};
use crate::particles::{FluidTermsMut, WetFluidMut};
use crate::{DemError, Vec3};

impl World {
    /// External forces, mutable (N), without forcing a list rebuild: the coupling hook.
    pub fn external_forces_mut(&mut self) -> &mut [Vec3] {
        self.particles.external_forces_mut()
    }

    /// External torques, mutable (N m), without forcing a list rebuild.
    pub fn external_torques_mut(&mut self) -> &mut [Vec3] {
        self.particles.external_torques_mut()
    }

    /// The fluid terms, mutable, by storage index, without forcing a list rebuild: the
    /// drag coefficient c ≥ 0 (kg/s), the fluid velocity u_f (m/s) and the added mass
    /// m_a ≥ 0 (kg) of each particle, held over the sub-steps until changed (see
    /// [`crate::Particles::fluid_terms_mut`] and [`crate::world`], *Coupling to a fluid*). The first call allocates them
    /// (zero) and switches the kicks to the implicit drag; [`World::run`] checks them.
    pub fn fluid_terms_mut(&mut self) -> FluidTermsMut<'_> {
        self.particles.fluid_terms_mut()
    }

    /// Copies the drag impulse J of each particle (N s, by storage index, see
    /// [`crate::Particles::fluid_impulse`]) into `out` and resets it to zero; `out` must hold
    /// one vector a particle. Without fluid terms `out` is zeroed. The fluid is owed −J.
    pub fn take_fluid_impulse(&mut self, out: &mut [Vec3]) -> Result<(), DemError> {
        let p = &mut self.particles;
        if out.len() != p.len() {
            return Err(DemError::InvalidParameter {
                name: "impulse buffer length",
                value: out.len() as f64,
                reason: "must equal the particle count",
            });
        }
        if p.fluid {
            out.copy_from_slice(&p.fluid_impulse);
            p.reset_fluid_impulse();
        } else {
            out.iter_mut().for_each(|j| *j = Vec3::zeros());
        }
        Ok(())
    }

    /// Switches the wet-collision model of Legendre et al. (2006) on (`Some`) or off
    /// (see [`crate::contact::wet`]): each contact that starts takes the restitution
    /// e_dry exp(−β/St) of its impact Stokes number, none below St_c, and keeps it until
    /// it ends (a contact touching when the model is switched on takes it from its
    /// approach speed at the next step). The fluid around each particle is set with
    /// [`World::wet_fluid_mut`] (allocated here, zero: dry, until set). Switching it on
    /// tabulates the damping coefficient against the restitution (64 integrations of
    /// the contact oscillator, about 0.1 s) unless the model is on already; refused for
    /// damping `none` or a parameter out of range.
    pub fn set_wet_collisions(&mut self, model: Option<WetCollisions>) -> Result<(), DemError> {
        match model {
            None => self.wet = None,
            Some(params) => {
                params.validate()?;
                match &mut self.wet {
                    Some(w) => w.params = params,
                    None => {
                        let table = CoefficientTable::new(self.law.damping)?;
                        self.wet = Some(WetModel { params, table });
                        self.particles.wet_fluid_mut();
                    }
                }
            }
        }
        // The lists take their slots now (a contact already touching starts its wet
        // restitution at the next step) and carry them from their next builds on,
        // without re-initialising the world.
        let on = self.wet.is_some();
        self.nlist = std::mem::take(&mut self.nlist).with_wet(on);
        let slots = |n: usize| if on { vec![NOT_STARTED; n] } else { Vec::new() };
        if self.nlist.contacts.wet.len() != self.nlist.contacts.spring.len() || !on {
            self.nlist.contacts.wet = slots(self.nlist.contacts.spring.len());
        }
        if self.wlists.wet.len() != self.wlists.history.len() || !on {
            self.wlists.wet = slots(self.wlists.history.len());
        }
        Ok(())
    }

    /// The wet-collision parameters, when the model is on.
    pub fn wet_collisions(&self) -> Option<&WetCollisions> {
        self.wet.as_ref().map(|w| &w.params)
    }

    /// The viscosity and density of the fluid around each particle, mutable, by storage
    /// index, without forcing a list rebuild: the wet-collision model's inputs, set by a
    /// coupling once per fluid step (a bead may be in air or in water). Read only while
    /// the model is on ([`World::set_wet_collisions`]); checked at the next
    /// [`World::run`] (finite, ≥ 0).
    pub fn wet_fluid_mut(&mut self) -> WetFluidMut<'_> {
        self.particles.wet_fluid_mut()
    }

    /// Resets the drag impulse of every particle to zero, without forcing a list rebuild.
    pub fn reset_fluid_impulse(&mut self) {
        self.particles.reset_fluid_impulse();
    }
}
