//! The domain box and its uniform grid.

use serde::{Deserialize, Serialize};

use super::check::Checker;

/// The domain box `[origin, origin + size]` and its cell counts. A 2-D scene has
/// `cells.1 == 1` (the y axis is flat).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// Lowest corner (m). Default `(0.0, 0.0, 0.0)`.
    #[serde(default)]
    pub origin: [f64; 3],
    /// Edge lengths along x, y, z (m).
    pub size: [f64; 3],
    /// Cell counts along x, y, z (whole numbers, at least 1).
    pub cells: [usize; 3],
}

impl Domain {
    /// Highest corner (m).
    pub fn max_corner(&self) -> [f64; 3] {
        [0, 1, 2].map(|a| self.origin[a] + self.size[a])
    }

    /// Cell size per axis (m).
    pub fn spacing(&self) -> [f64; 3] {
        [0, 1, 2].map(|a| self.size[a] / self.cells[a].max(1) as f64)
    }

    /// Domain volume (m³).
    pub fn volume(&self) -> f64 {
        self.size.iter().product()
    }

    /// Whether the point lies in the closed box, with a tolerance of 1e-9 of the size.
    pub fn contains(&self, p: [f64; 3]) -> bool {
        let hi = self.max_corner();
        (0..3).all(|a| {
            let tol = 1e-9 * self.size[a].abs().max(1e-300);
            p[a] >= self.origin[a] - tol && p[a] <= hi[a] + tol
        })
    }

    /// Whether the box `[lo, hi]` lies in the domain.
    pub fn contains_box(&self, lo: [f64; 3], hi: [f64; 3]) -> bool {
        self.contains(lo) && self.contains(hi)
    }

    #[allow(clippy::needless_range_loop)] // a indexes three parallel arrays
    pub(crate) fn check(&self, c: &mut Checker) {
        const AXES: [&str; 3] = ["x", "y", "z"];
        c.at("origin", |c| {
            for a in 0..3 {
                c.index(a, |c| {
                    c.finite("", self.origin[a], &format!("{} coordinate in m", AXES[a]))
                });
            }
        });
        c.at("size", |c| {
            for a in 0..3 {
                c.index(a, |c| {
                    c.positive(
                        "",
                        self.size[a],
                        &format!("edge length along {} in m", AXES[a]),
                    )
                });
            }
        });
        c.at("cells", |c| {
            for a in 0..3 {
                if self.cells[a] == 0 {
                    c.index(a, |c| {
                        c.error("", format!("0 cells along {} is not allowed; expected at least 1 (1 makes the axis flat)", AXES[a]))
                    });
                }
            }
        });
        let total = self
            .cells
            .iter()
            .try_fold(1usize, |acc, &n| acc.checked_mul(n));
        match total {
            Some(n) if n > 2_000_000_000 => {
                c.error("cells", format!("{n} cells in all; expected at most 2e9"));
            }
            None => c.error(
                "cells",
                "the cell count overflows; expected at most 2e9 cells",
            ),
            _ => {}
        }
    }
}
