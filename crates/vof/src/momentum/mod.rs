//! The momentum equation of Li & Li (2017), equation (3), on the MAC grid:
//!
//! `ρ(∂(εu)/∂t + ∇·(εuu)) = ε(−∇p + ∇·(μ(∇u + ∇uᵀ))) + ρg + F`,
//!
//! ε the fluid (void) fraction (1 without particles), ρ and μ the mixture density and
//! viscosity (kg m⁻³, Pa s), g gravity (m s⁻²), F an external force per unit volume
//! (N m⁻³: surface tension, the particle coupling). Each velocity component lives on
//! the faces normal to its axis; the terms are evaluated on the control volume of each
//! face. [`advection`](mod@advection): the conservative flux `∇·(ε u u_a)` with a bounded TVD (van Leer)
//! reconstruction; [`viscous`](mod@viscous): the full stress `∇·(μ(∇u + ∇uᵀ))` with variable μ. Both
//! read ghosts (fill them first) and write every face sample of their output.

pub mod advection;
pub mod consistent;
pub mod viscous;

pub use advection::{AdvectionScheme, advection};
pub use consistent::{control_volume_mass_change, mass_flux_advection};
pub use viscous::{viscous, viscous_rate};

use sluice_mesh::{Field, Location};

/// Raw read access to a located field by signed sample index.
#[derive(Clone, Copy)]
pub(crate) struct View<'a> {
    d: &'a [f64],
    o: isize,
    s: [isize; 3],
}

impl<'a> View<'a> {
    pub(crate) fn new<L: Location>(f: &'a Field<L>) -> View<'a> {
        let s = f.strides();
        View {
            d: f.data(),
            o: f.index(0, 0, 0) as isize,
            s: [s[0] as isize, s[1] as isize, s[2] as isize],
        }
    }

    #[inline]
    pub(crate) fn at(&self, i: [isize; 3]) -> f64 {
        self.d[self.index(i) as usize]
    }

    /// The position of sample `i` in the storage.
    #[inline]
    pub(crate) fn index(&self, i: [isize; 3]) -> isize {
        self.o + i[0] * self.s[0] + i[1] * self.s[1] + i[2] * self.s[2]
    }

    /// The `len` samples from `(d_x, j + d_y, k + d_z)` along x: the samples at offset
    /// `d` from those of row `(j, k)`, for kernels that walk rows.
    #[inline]
    pub(crate) fn line(&self, d: [isize; 3], j: isize, k: isize, len: usize) -> &'a [f64] {
        let s = self.index([d[0], j + d[1], k + d[2]]) as usize;
        &self.d[s..s + len]
    }
}

/// `i` shifted by `by` along axis `a`.
#[inline]
pub(crate) fn shift(mut i: [isize; 3], a: usize, by: isize) -> [isize; 3] {
    i[a] += by;
    i
}
