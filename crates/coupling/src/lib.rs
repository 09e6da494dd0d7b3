//! # sluice-coupling
//!
//! Fluid–particle coupling for sluice: the void fraction of Li & Li (2017) equation (6),
//! drag laws (equations (11)–(14)), and the momentum exchange between the fluid of
//! `sluice-vof` and the spheres of `sluice-dem`. This release provides the drag laws as
//! pure functions behind the [`drag::DragLaw`] trait; the `Coupler` follows in the
//! coupling issue.
//!
//! ```
//! use sluice_coupling::drag::{terminal_velocity, DragInput, DuPlessisMasliyah};
//! let water = DragInput { void_fraction: 1.0, density: 998.2, viscosity: 1.0e-3, diameter: 2e-3, slip: 0.0 };
//! let u = terminal_velocity(&DuPlessisMasliyah, 2500.0, 9.81, water);
//! assert!((u - 0.172).abs() < 1e-3); // the porous-media law's known low settling speed
//! ```

pub mod drag;
