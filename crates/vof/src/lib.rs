//! # sluice-vof
//!
//! Two-phase incompressible flow for sluice: the gas–liquid mixture of Li & Li (2017)
//! on the staggered grid of [`sluice_mesh`]. This release provides the mixture
//! properties, equations (4)–(5); interface transport, momentum and the pressure
//! projection are being built (see the issue tracker).
//!
//! ```
//! use sluice_vof::{Fluid, Mixture};
//! let m = Mixture {
//!     liquid: Fluid { density: 1000.0, viscosity: 1e-3 },
//!     gas: Fluid { density: 1.0, viscosity: 1.8e-5 },
//! };
//! assert_eq!(m.density(0.5), 500.5);
//! ```

mod mixture;

pub use mixture::{Fluid, Mixture};
