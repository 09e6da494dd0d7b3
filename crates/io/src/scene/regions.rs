//! Initial liquid regions: where the domain starts full of liquid, built in order from
//! shapes that add liquid and `Gas(shape)` entries that carve gas out of it.

use serde::{Deserialize, Serialize};

use super::check::Checker;
use super::domain::Domain;

/// One entry of `liquid_regions`: a shape filled with liquid (γ = 1), or `Gas(shape)`,
/// a shape filled with gas (γ = 0) carved out of the liquid the entries before it placed.
///
/// The entries apply in order, as OpenFOAM's `setFields` applies its regions: a point
/// starts as gas, each shape makes the points inside it liquid, each `Gas` shape makes
/// them gas again. A gas bubble in a liquid column (Hysing et al. 2009, Int. J. Numer.
/// Meth. Fluids 60:1259) is `[Below(height: 2.0), Gas(Sphere(centre: (0.5, 0.0125,
/// 0.5), radius: 0.25))]`; the liquid set is the Boolean difference, as Basilisk's
/// `fraction(f, max(-phi_bubble, phi_column))` writes it with distance functions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum LiquidRegion {
    /// The axis-aligned box `[min, max]` (m).
    Box {
        /// Lowest corner (m).
        min: [f64; 3],
        /// Highest corner (m).
        max: [f64; 3],
    },
    /// A sphere (a drop), m.
    Sphere {
        /// Centre (m).
        centre: [f64; 3],
        /// Radius (m).
        radius: f64,
    },
    /// Everything below a flat free surface: liquid where z < `height` (m).
    Below {
        /// Height of the free surface (m, absolute z).
        height: f64,
    },
    /// A shape (`Box`, `Sphere` or `Below`) of gas carved out of the liquid placed by
    /// the entries before it (a bubble).
    Gas(std::boxed::Box<LiquidRegion>),
}

/// Whether the point `p` (m) starts in the liquid under `regions`, applied in order
/// (see [`LiquidRegion`]): liquid after the last entry whose shape holds `p` if that
/// entry adds liquid, gas if it is a `Gas` entry or if no shape holds `p`.
pub fn is_liquid_at(regions: &[LiquidRegion], p: [f64; 3]) -> bool {
    regions
        .iter()
        .rev()
        .find(|r| r.contains(p))
        .is_some_and(|r| !r.is_gas())
}

impl LiquidRegion {
    /// Whether the point `p` (m) is inside the region's shape (for `Gas(shape)`, inside
    /// `shape`).
    pub fn contains(&self, p: [f64; 3]) -> bool {
        match self {
            LiquidRegion::Box { min, max } => (0..3).all(|a| p[a] >= min[a] && p[a] <= max[a]),
            LiquidRegion::Sphere { centre, radius } => {
                (0..3).map(|a| (p[a] - centre[a]).powi(2)).sum::<f64>() <= radius * radius
            }
            LiquidRegion::Below { height } => p[2] < *height,
            LiquidRegion::Gas(shape) => shape.contains(p),
        }
    }

    /// Whether the entry carves gas (`Gas(shape)`) rather than adding liquid.
    pub fn is_gas(&self) -> bool {
        matches!(self, LiquidRegion::Gas(_))
    }

    pub(crate) fn check(&self, c: &mut Checker, domain: &Domain) {
        match self {
            LiquidRegion::Box { min, max } => {
                for a in 0..3 {
                    if !(min[a].is_finite() && max[a].is_finite() && min[a] < max[a]) {
                        c.at("max", |c| {
                            c.index(a, |c| {
                                c.error(
                                    "",
                                    format!(
                                        "{} is not above min {}; expected max > min",
                                        max[a], min[a]
                                    ),
                                )
                            })
                        });
                    }
                }
                if !domain.contains_box(*min, *max) {
                    c.error(
                        "",
                        format!(
                            "box {:?}..{:?} m is not inside the domain {:?}..{:?} m; expected an initial region inside the domain",
                            min,
                            max,
                            domain.origin,
                            domain.max_corner()
                        ),
                    );
                }
            }
            LiquidRegion::Sphere { centre, radius } => {
                c.positive("radius", *radius, "radius in m");
                if !domain.contains(*centre) {
                    c.error(
                        "centre",
                        format!(
                            "{:?} m is outside the domain {:?}..{:?} m; expected an initial region inside the domain",
                            centre,
                            domain.origin,
                            domain.max_corner()
                        ),
                    );
                }
            }
            LiquidRegion::Below { height } => {
                let (z0, z1) = (domain.origin[2], domain.max_corner()[2]);
                if !(*height > z0 && *height <= z1) {
                    c.error(
                        "height",
                        format!(
                            "{height} m is outside the domain; expected a free-surface height in ({z0}, {z1}] m"
                        ),
                    );
                }
            }
            LiquidRegion::Gas(shape) => {
                if shape.is_gas() {
                    c.error(
                        "",
                        "Gas(Gas(..)); expected one shape inside Gas: Box, Sphere or Below",
                    );
                } else {
                    shape.check(c, domain);
                }
            }
        }
    }
}

/// Checks the `liquid_regions` list as a whole (each entry is checked on its own by
/// [`LiquidRegion::check`]): a `Gas` entry needs a liquid entry before it to carve.
pub(crate) fn check_order(c: &mut Checker, regions: &[LiquidRegion]) {
    if let Some(n) = regions.iter().position(|r| !r.is_gas()) {
        for k in 0..n {
            c.index(k, |c| {
                c.error(
                    "",
                    format!("a Gas region before any liquid region carves nothing, since the domain starts as gas; expected a liquid region (Box, Sphere, Below) before it, e.g. liquid_regions[{n}]"),
                )
            });
        }
    } else {
        for k in 0..regions.len() {
            c.index(k, |c| {
                c.error(
                    "",
                    "a Gas region but no liquid region, and the domain starts as gas; expected a liquid region (Box, Sphere, Below) before it",
                )
            });
        }
    }
}
