//! Contact laws composed of stateless sub-models.
//!
//! [`ContactLaw`] = [`NormalModel`] (Hertz, linear) + [`DampingModel`] (Tsuji 1992,
//! linear dashpot) + [`TangentialModel`] (Mindlin & Deresiewicz 1953 with history and a
//! Coulomb cap, Cundall & Strack 1979) + [`RollingModel`] (constant directional torque).
//! Each sub-model is picked from a keyword once; the kernels take every input explicitly
//! and hold no state (the tangential spring is passed in and out).

pub(crate) mod block;
pub mod damping;
pub mod law;
pub mod normal;
pub mod rolling;
pub mod tangential;
pub mod wet;

pub use damping::DampingModel;
pub use law::{ContactInput, ContactLaw, ContactOutput};
pub use normal::NormalModel;
pub use rolling::RollingModel;
pub use tangential::{TangentialModel, tangential_force};
pub use wet::WetCollisions;
