//! Initial liquid regions: where the domain starts full of liquid.

use serde::{Deserialize, Serialize};

use super::check::Checker;
use super::domain::Domain;

/// A region initially filled with liquid (γ = 1). Regions add up (union); outside
/// every region the domain starts full of gas.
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
}

impl LiquidRegion {
    /// Whether the point `p` (m) is inside the region.
    pub fn contains(&self, p: [f64; 3]) -> bool {
        match self {
            LiquidRegion::Box { min, max } => (0..3).all(|a| p[a] >= min[a] && p[a] <= max[a]),
            LiquidRegion::Sphere { centre, radius } => {
                (0..3).map(|a| (p[a] - centre[a]).powi(2)).sum::<f64>() <= radius * radius
            }
            LiquidRegion::Below { height } => p[2] < *height,
        }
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
        }
    }
}
