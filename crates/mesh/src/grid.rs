//! The uniform Cartesian grid: origin, cell counts and spacing per axis.
//!
//! Cells are numbered `(i, j, k)` along `x, y, z` with `x` fastest in memory, so a
//! z-slab (`k` fixed) is one contiguous block: that is the unit of rayon parallelism.
//! An axis with a single cell is *flat* (inactive), like OpenFOAM's `empty` patches: a
//! 2-D scene is a grid with `ny = 1`, and every stencil skips flat axes, so one code
//! path serves 2-D and 3-D.

use crate::{MeshError, Real, Vec3};

/// A coordinate axis. Gravity acts along −z; y is the depth axis of a 2-D scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Axis {
    /// Horizontal axis.
    X = 0,
    /// Depth axis (flat in a 2-D scene).
    Y = 1,
    /// Vertical axis, gravity along −z.
    Z = 2,
}

impl Axis {
    /// The three axes in order.
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

    /// The axis as an index 0, 1, 2.
    #[inline]
    pub const fn index(self) -> usize {
        self as usize
    }

    /// Lower-case name, `"x"`, `"y"` or `"z"`.
    pub const fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
        }
    }

    /// The two other axes, in cyclic order (for `X`: `Y`, `Z`).
    pub const fn others(self) -> [Axis; 2] {
        match self {
            Axis::X => [Axis::Y, Axis::Z],
            Axis::Y => [Axis::Z, Axis::X],
            Axis::Z => [Axis::X, Axis::Y],
        }
    }
}

/// One of the six faces of the domain box.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Side {
    /// The face at the lowest x.
    XMin,
    /// The face at the highest x.
    XMax,
    /// The face at the lowest y.
    YMin,
    /// The face at the highest y.
    YMax,
    /// The bottom face (lowest z).
    ZMin,
    /// The top face (highest z).
    ZMax,
}

impl Side {
    /// The six sides in order.
    pub const ALL: [Side; 6] = [
        Side::XMin,
        Side::XMax,
        Side::YMin,
        Side::YMax,
        Side::ZMin,
        Side::ZMax,
    ];

    /// The side normal to `axis` at its low (`max = false`) or high end.
    pub const fn new(axis: Axis, max: bool) -> Side {
        match (axis, max) {
            (Axis::X, false) => Side::XMin,
            (Axis::X, true) => Side::XMax,
            (Axis::Y, false) => Side::YMin,
            (Axis::Y, true) => Side::YMax,
            (Axis::Z, false) => Side::ZMin,
            (Axis::Z, true) => Side::ZMax,
        }
    }

    /// The axis this side is normal to.
    pub const fn axis(self) -> Axis {
        match self {
            Side::XMin | Side::XMax => Axis::X,
            Side::YMin | Side::YMax => Axis::Y,
            Side::ZMin | Side::ZMax => Axis::Z,
        }
    }

    /// Whether this is the high end of its axis.
    pub const fn is_max(self) -> bool {
        matches!(self, Side::XMax | Side::YMax | Side::ZMax)
    }

    /// Sign of the outward normal along [`Side::axis`]: −1 at a low side, +1 at a high one.
    pub const fn outward_sign(self) -> Real {
        if self.is_max() { 1.0 } else { -1.0 }
    }

    /// The side across the domain (the partner of a periodic pair).
    pub const fn opposite(self) -> Side {
        Side::new(self.axis(), !self.is_max())
    }

    /// Name as written in scene files, e.g. `"ZMin"`.
    pub const fn name(self) -> &'static str {
        match self {
            Side::XMin => "XMin",
            Side::XMax => "XMax",
            Side::YMin => "YMin",
            Side::YMax => "YMax",
            Side::ZMin => "ZMin",
            Side::ZMax => "ZMax",
        }
    }
}

/// A uniform Cartesian grid of `n[0] × n[1] × n[2]` cells of size `h[0] × h[1] × h[2]`
/// whose lowest corner is `origin`.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    origin: [Real; 3],
    n: [usize; 3],
    h: [Real; 3],
}

impl Grid {
    /// A grid from its lowest corner, cell counts and cell spacing (m) per axis.
    ///
    /// Errors when a count is zero or a spacing or coordinate is not a positive finite
    /// number.
    pub fn new(
        origin: [Real; 3],
        cells: [usize; 3],
        spacing: [Real; 3],
    ) -> Result<Grid, MeshError> {
        for axis in Axis::ALL {
            let a = axis.index();
            if cells[a] == 0 {
                return Err(MeshError::InvalidGrid(format!(
                    "cell count along {} is 0; expected at least 1",
                    axis.name()
                )));
            }
            if !(spacing[a].is_finite() && spacing[a] > 0.0) {
                return Err(MeshError::InvalidGrid(format!(
                    "cell spacing along {} is {}; expected a positive finite length in m",
                    axis.name(),
                    spacing[a]
                )));
            }
            if !origin[a].is_finite() {
                return Err(MeshError::InvalidGrid(format!(
                    "origin {} coordinate is {}; expected a finite number",
                    axis.name(),
                    origin[a]
                )));
            }
        }
        Ok(Grid {
            origin,
            n: cells,
            h: spacing,
        })
    }

    /// A grid covering the box `[origin, origin + size]` with `cells` cells per axis.
    pub fn from_extent(
        origin: [Real; 3],
        size: [Real; 3],
        cells: [usize; 3],
    ) -> Result<Grid, MeshError> {
        let mut h = [0.0; 3];
        for a in 0..3 {
            if cells[a] == 0 {
                return Err(MeshError::InvalidGrid(format!(
                    "cell count along {} is 0; expected at least 1",
                    Axis::ALL[a].name()
                )));
            }
            h[a] = size[a] / cells[a] as Real;
        }
        Grid::new(origin, cells, h)
    }

    /// Lowest corner of the domain (m).
    #[inline]
    pub fn origin(&self) -> [Real; 3] {
        self.origin
    }

    /// Cell counts per axis.
    #[inline]
    pub fn cells(&self) -> [usize; 3] {
        self.n
    }

    /// Cell count along `axis`.
    #[inline]
    pub fn n(&self, axis: Axis) -> usize {
        self.n[axis.index()]
    }

    /// Cell spacing per axis (m).
    #[inline]
    pub fn spacing(&self) -> [Real; 3] {
        self.h
    }

    /// Cell spacing along `axis` (m).
    #[inline]
    pub fn h(&self, axis: Axis) -> Real {
        self.h[axis.index()]
    }

    /// Domain size per axis (m).
    pub fn size(&self) -> [Real; 3] {
        [0, 1, 2].map(|a| self.h[a] * self.n[a] as Real)
    }

    /// Highest corner of the domain (m).
    pub fn max_corner(&self) -> [Real; 3] {
        [0, 1, 2].map(|a| self.origin[a] + self.h[a] * self.n[a] as Real)
    }

    /// Whether `axis` is active. An axis with one cell is flat: no gradient, no flux
    /// and no ghost layers along it.
    #[inline]
    pub fn is_active(&self, axis: Axis) -> bool {
        self.n[axis.index()] > 1
    }

    /// Number of active axes (2 for a 2-D scene).
    pub fn dimension(&self) -> usize {
        Axis::ALL.iter().filter(|&&a| self.is_active(a)).count()
    }

    /// Total number of cells.
    #[inline]
    pub fn cell_count(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    /// Volume of one cell (m³).
    #[inline]
    pub fn cell_volume(&self) -> Real {
        self.h[0] * self.h[1] * self.h[2]
    }

    /// Area of a face normal to `axis` (m²).
    #[inline]
    pub fn face_area(&self, axis: Axis) -> Real {
        let [b, c] = axis.others();
        self.h[b.index()] * self.h[c.index()]
    }

    /// Linear index of cell `(i, j, k)`, x fastest.
    #[inline]
    pub fn linear(&self, [i, j, k]: [usize; 3]) -> usize {
        i + self.n[0] * (j + self.n[1] * k)
    }

    /// Cell `(i, j, k)` of a linear index.
    #[inline]
    pub fn ijk(&self, linear: usize) -> [usize; 3] {
        let i = linear % self.n[0];
        let r = linear / self.n[0];
        [i, r % self.n[1], r / self.n[1]]
    }

    /// Centre of cell `(i, j, k)` (m).
    #[inline]
    pub fn cell_centre(&self, ijk: [usize; 3]) -> Vec3 {
        Vec3::new(
            self.origin[0] + (ijk[0] as Real + 0.5) * self.h[0],
            self.origin[1] + (ijk[1] as Real + 0.5) * self.h[1],
            self.origin[2] + (ijk[2] as Real + 0.5) * self.h[2],
        )
    }

    /// Coordinate along `axis` of the face with index `f` (face `f` is the low face of
    /// cell `f`; faces run `0..=n`).
    #[inline]
    pub fn face_coordinate(&self, axis: Axis, f: usize) -> Real {
        let a = axis.index();
        self.origin[a] + f as Real * self.h[a]
    }

    /// Centre coordinate along `axis` of cell index `c`.
    #[inline]
    pub fn centre_coordinate(&self, axis: Axis, c: usize) -> Real {
        let a = axis.index();
        self.origin[a] + (c as Real + 0.5) * self.h[a]
    }

    /// The cell containing point `p`, or `None` outside the domain. A point on the
    /// highest face belongs to the last cell.
    pub fn locate(&self, p: Vec3) -> Option<[usize; 3]> {
        let mut ijk = [0usize; 3];
        for a in 0..3 {
            let s = (p[a] - self.origin[a]) / self.h[a];
            if !(s >= 0.0 && s <= self.n[a] as Real) {
                return None;
            }
            ijk[a] = (s.floor() as usize).min(self.n[a] - 1);
        }
        Some(ijk)
    }

    /// Every cell `(i, j, k)`, x fastest (the storage order).
    pub fn cell_indices(&self) -> impl Iterator<Item = [usize; 3]> + use<> {
        let n = self.n;
        (0..n[2]).flat_map(move |k| (0..n[1]).flat_map(move |j| (0..n[0]).map(move |i| [i, j, k])))
    }

    /// Every face normal to `axis` as `(i, j, k)` with the index along `axis` running
    /// `0..=n` (face `f` is the low face of cell `f`), x fastest.
    pub fn face_indices(&self, axis: Axis) -> impl Iterator<Item = [usize; 3]> + use<> {
        let mut n = self.n;
        n[axis.index()] += 1;
        (0..n[2]).flat_map(move |k| (0..n[1]).flat_map(move |j| (0..n[0]).map(move |i| [i, j, k])))
    }

    /// Whether point `p` lies in the closed domain box.
    pub fn contains(&self, p: Vec3) -> bool {
        self.locate(p).is_some()
    }
}
