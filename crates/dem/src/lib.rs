//! # sluice-dem — discrete element method for spheres
//!
//! Newton–Euler for each sphere, m dv/dt = Σ F_c + m g + F_ext, I dω/dt = Σ T_c + T_ext
//! (SI units), with soft contacts (Cundall & Strack 1979, Géotechnique 29:47): Hertz or a
//! linear spring, the dashpot of Tsuji, Tanaka & Ishida (1992, Powder Technol. 71:239)
//! with the exact α(e), Mindlin tangential stiffness with history and a Coulomb cap
//! (Mindlin & Deresiewicz 1953, J. Appl. Mech. 20:327), and optional
//! rolling resistance; walls via parry3d-f64; a Verlet cell list; velocity-Verlet
//! integration; results independent of the thread count. It knows nothing of fluids: a
//! coupling sets [`World::external_forces_mut`] and the drag and added mass of
//! [`World::fluid_terms_mut`] (taken implicitly in each half kick, [`integrate`]), calls
//! [`World::step`] and reads the drag impulse back with [`World::take_fluid_impulse`]
//! (see [`world`], *Coupling to a fluid*). Contacts in a liquid may take the wet
//! restitution of their impact Stokes number ([`contact::wet`], off by default), from
//! the fluid a coupling sets with [`World::wet_fluid_mut`].
//!
//! The stable step ([`World::step_limits`]) resolves impacts up to
//! [`TimeStepPolicy::max_impact_speed`], 1 m/s by default. The crate's README has a
//! complete first program (an oblique impact read back as velocity and spin).
//!
//! ```
//! use sluice_dem::*;
//! let law = ContactLaw::hertz_mindlin();
//! let materials = MaterialTable::for_law(vec![Material::glass()], &law)?;
//! let mut world = World::new(materials, law, WorldParams::default())?;
//! for w in Wall::box_inside(Vec3::zeros(), Vec3::new(0.02, 0.02, 0.02), 0)? {
//!     world.add_wall(w)?;
//! }
//! world.add_particle(ParticleSpec::at_rest(Vec3::new(0.01, 0.01, 0.005), 1.25e-3, 0))?;
//! let dt = world.step_limits().stable;
//! world.set_time_step(dt, SubCycling::Refuse)?;
//! world.run(2000)?;
//! // The bead fell onto the floor and bounced (e = 0.97): it is still above z = R − δ.
//! assert!(world.particles().positions()[0].z > 1.2e-3);
//! # Ok::<(), DemError>(())
//! ```

/// The README's program, run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

pub mod contact;
pub mod error;
pub mod insert;
pub mod integrate;
pub mod material;
pub mod neighbour;
mod pair_pass;
pub mod particles;
mod remap;
pub mod state_io;
pub mod stl;
pub mod timestep;
pub mod walls;
pub mod world;

/// The scalar type.
pub type Real = f64;
/// The vector type of positions, velocities, forces (nalgebra).
pub type Vec3 = nalgebra::Vector3<f64>;

pub use contact::{
    ContactInput, ContactLaw, ContactOutput, DampingModel, NormalModel, RollingModel,
    TangentialModel, WetCollisions,
};
pub use error::DemError;
pub use material::{Material, MaterialTable, PairOverride, PairProperties};
pub use neighbour::NeighbourList;
pub use particles::{FluidTermsMut, ParticleSpec, Particles, WetFluidMut};
pub use timestep::{StepLimits, SubCycling, TimeStepPolicy};
pub use walls::{Wall, WallShape};
pub use world::{OverlapPolicy, WallContacts, World, WorldParams};
