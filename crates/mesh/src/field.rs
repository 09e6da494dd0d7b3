//! Fields whose staggered location is part of their type.
//!
//! A [`Field<L>`] stores one real number per sample point of location `L`:
//! [`Cell`] (cell centres), or [`XFace`], [`YFace`], [`ZFace`] (centres of the faces
//! normal to x, y, z, where the MAC grid keeps the normal velocity components). Along
//! its own axis a face field has `n + 1` samples (face `f` is the low face of cell
//! `f`); along the other axes it is centred like a cell field.
//!
//! Storage is one `Vec<f64>` with a ghost (halo) layer of width [`GHOST`] = 2 along every
//! active axis and none along flat axes, so a 2-D field (`ny = 1`) costs no extra memory
//! in y. Indices are signed so ghosts are addressable: along an active axis a cell field
//! runs `-2..n+2`, a face field normal to it `-2..n+3`. The layout is x fastest, so a
//! z-slab (fixed `k`, ghosts in x and y included) is one contiguous chunk: the unit of
//! rayon parallelism in [`Field::par_set_interior`] and friends. Each sample is computed
//! independently and reductions are summed per slab then in slab order, so results do
//! not depend on the number of threads.

use std::marker::PhantomData;
use std::ops::Range;

use rayon::prelude::*;

use crate::{Axis, Grid, MeshError, Real, Vec3};

/// Width of the ghost (halo) layer along an active axis.
pub const GHOST: usize = 2;

mod sealed {
    pub trait Sealed {}
    impl Sealed for super::Cell {}
    impl Sealed for super::XFace {}
    impl Sealed for super::YFace {}
    impl Sealed for super::ZFace {}
}

/// Where on the staggered grid a field lives (sealed: [`Cell`], [`XFace`], [`YFace`],
/// [`ZFace`]).
pub trait Location:
    sealed::Sealed + Copy + Default + std::fmt::Debug + Send + Sync + 'static
{
    /// The axis the sample points are staggered along (faces normal to it), `None` for
    /// cell centres.
    const STAGGERED: Option<Axis>;
    /// Name used in messages: `"cell"`, `"x-face"`, …
    const NAME: &'static str;
}

/// A face location: samples on the faces normal to [`FaceLocation::AXIS`].
pub trait FaceLocation: Location {
    /// The face normal.
    const AXIS: Axis;

    /// The component of `v` on these faces.
    fn of(v: &StaggeredVector) -> &Field<Self>;

    /// The component of `v` on these faces, mutable.
    fn of_mut(v: &mut StaggeredVector) -> &mut Field<Self>;
}

/// A computation on the components along one axis of several staggered vectors (a zip
/// of them, each picked with [`FaceLocation::of`] or [`FaceLocation::of_mut`]), written
/// once for the three component types and run by [`StaggeredVector::visit_axes`].
pub trait AxisVisitor {
    /// Runs on the components normal to the faces `L`.
    fn visit<L: FaceLocation>(&mut self);
}

/// Cell centres.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Cell;
/// Centres of the faces normal to x (the MAC `u` points).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct XFace;
/// Centres of the faces normal to y (the MAC `v` points).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct YFace;
/// Centres of the faces normal to z (the MAC `w` points).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ZFace;

impl Location for Cell {
    const STAGGERED: Option<Axis> = None;
    const NAME: &'static str = "cell";
}
impl Location for XFace {
    const STAGGERED: Option<Axis> = Some(Axis::X);
    const NAME: &'static str = "x-face";
}
impl Location for YFace {
    const STAGGERED: Option<Axis> = Some(Axis::Y);
    const NAME: &'static str = "y-face";
}
impl Location for ZFace {
    const STAGGERED: Option<Axis> = Some(Axis::Z);
    const NAME: &'static str = "z-face";
}
impl FaceLocation for XFace {
    const AXIS: Axis = Axis::X;

    #[inline]
    fn of(v: &StaggeredVector) -> &Field<Self> {
        &v.x
    }

    #[inline]
    fn of_mut(v: &mut StaggeredVector) -> &mut Field<Self> {
        &mut v.x
    }
}
impl FaceLocation for YFace {
    const AXIS: Axis = Axis::Y;

    #[inline]
    fn of(v: &StaggeredVector) -> &Field<Self> {
        &v.y
    }

    #[inline]
    fn of_mut(v: &mut StaggeredVector) -> &mut Field<Self> {
        &mut v.y
    }
}
impl FaceLocation for ZFace {
    const AXIS: Axis = Axis::Z;

    #[inline]
    fn of(v: &StaggeredVector) -> &Field<Self> {
        &v.z
    }

    #[inline]
    fn of_mut(v: &mut StaggeredVector) -> &mut Field<Self> {
        &mut v.z
    }
}

/// A cell-centred scalar field (pressure, liquid fraction γ, void fraction ε).
pub type CellField = Field<Cell>;
/// A face-normal field on the faces normal to the axis of `L` (a velocity component,
/// a flux, a face coefficient).
pub type FaceField<L> = Field<L>;

/// A scalar field at location `L` with a ghost layer; see the module docs for layout.
#[derive(Clone, Debug, PartialEq)]
pub struct Field<L: Location> {
    grid: Grid,
    /// Interior sample counts per axis (`n` or `n + 1` along the staggered axis).
    n: [usize; 3],
    /// Ghost width per axis: [`GHOST`] on active axes, 0 on flat ones.
    g: [usize; 3],
    /// Linear strides per axis (x: 1).
    stride: [usize; 3],
    /// Linear position of sample `(0, 0, 0)`.
    offset: usize,
    data: Vec<Real>,
    _loc: PhantomData<L>,
}

impl<L: Location> Field<L> {
    /// A field of zeros (ghosts included) on `grid`.
    pub fn zeros(grid: &Grid) -> Field<L> {
        Field::filled(grid, 0.0)
    }

    /// A field with every sample (ghosts included) equal to `value`.
    pub fn filled(grid: &Grid, value: Real) -> Field<L> {
        let mut n = grid.cells();
        let mut g = [0; 3];
        for a in Axis::ALL {
            let i = a.index();
            if L::STAGGERED == Some(a) {
                n[i] += 1;
            }
            if grid.is_active(a) {
                g[i] = GHOST;
            }
        }
        let ext = [0, 1, 2].map(|a| n[a] + 2 * g[a]);
        let stride = [1, ext[0], ext[0] * ext[1]];
        let offset = g[0] * stride[0] + g[1] * stride[1] + g[2] * stride[2];
        Field {
            grid: grid.clone(),
            n,
            g,
            stride,
            offset,
            data: vec![value; ext[0] * ext[1] * ext[2]],
            _loc: PhantomData,
        }
    }

    /// A field whose interior samples are `f(position)`; ghosts are zero until filled.
    pub fn from_fn(grid: &Grid, f: impl Fn(Vec3) -> Real + Sync) -> Field<L> {
        let mut field = Field::zeros(grid);
        let g = field.grid.clone();
        field.par_set_interior(|ijk| f(sample_position::<L>(&g, ijk)));
        field
    }

    /// The grid the field lives on.
    #[inline]
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Interior sample counts per axis: the cell counts, plus one along the staggered
    /// axis of a face field.
    #[inline]
    pub fn dims(&self) -> [usize; 3] {
        self.n
    }

    /// Ghost width per axis ([`GHOST`] on active axes, 0 on flat ones).
    #[inline]
    pub fn ghosts(&self) -> [usize; 3] {
        self.g
    }

    /// Linear strides of the storage per axis (x is 1).
    #[inline]
    pub fn strides(&self) -> [usize; 3] {
        self.stride
    }

    /// Interior index range along `axis`: `0..n` (cells) or `0..n+1` (normal faces).
    #[inline]
    pub fn interior(&self, axis: Axis) -> Range<isize> {
        0..self.n[axis.index()] as isize
    }

    /// Full index range along `axis`, ghosts included.
    #[inline]
    pub fn extended(&self, axis: Axis) -> Range<isize> {
        let a = axis.index();
        -(self.g[a] as isize)..(self.n[a] + self.g[a]) as isize
    }

    /// Linear storage index of sample `(i, j, k)` (ghost indices negative or past the
    /// interior). The caller keeps the index within [`Field::extended`]; use
    /// [`Field::try_get`] for a checked read.
    #[inline]
    pub fn index(&self, i: isize, j: isize, k: isize) -> usize {
        (self.offset as isize + i + j * self.stride[1] as isize + k * self.stride[2] as isize)
            as usize
    }

    /// Whether `(i, j, k)` is inside the storage (interior or ghost).
    #[inline]
    pub fn in_bounds(&self, ijk: [isize; 3]) -> bool {
        (0..3).all(|a| ijk[a] >= -(self.g[a] as isize) && ijk[a] < (self.n[a] + self.g[a]) as isize)
    }

    /// Sample `(i, j, k)`. Panics (slice bounds) outside [`Field::extended`].
    #[inline]
    pub fn get(&self, i: isize, j: isize, k: isize) -> Real {
        self.data[self.index(i, j, k)]
    }

    /// Sample `(i, j, k)`, or `None` outside the storage.
    pub fn try_get(&self, ijk: [isize; 3]) -> Option<Real> {
        self.in_bounds(ijk)
            .then(|| self.get(ijk[0], ijk[1], ijk[2]))
    }

    /// Mutable sample `(i, j, k)`. Panics (slice bounds) outside [`Field::extended`].
    #[inline]
    pub fn get_mut(&mut self, i: isize, j: isize, k: isize) -> &mut Real {
        let idx = self.index(i, j, k);
        &mut self.data[idx]
    }

    /// Sets sample `(i, j, k)`.
    #[inline]
    pub fn set(&mut self, i: isize, j: isize, k: isize, value: Real) {
        let idx = self.index(i, j, k);
        self.data[idx] = value;
    }

    /// The raw storage, ghosts included (layout: [`Field::strides`], sample `(0,0,0)` at
    /// `index(0, 0, 0)`).
    #[inline]
    pub fn data(&self) -> &[Real] {
        &self.data
    }

    /// The raw storage, mutable.
    #[inline]
    pub fn data_mut(&mut self) -> &mut [Real] {
        &mut self.data
    }

    /// Position (m) of sample `(i, j, k)`: a cell centre or a face centre. Ghost indices
    /// give positions outside the domain.
    #[inline]
    pub fn position(&self, ijk: [isize; 3]) -> Vec3 {
        sample_position::<L>(&self.grid, ijk)
    }

    /// Sets every sample, ghosts included, to `value`.
    pub fn fill(&mut self, value: Real) {
        self.data.fill(value);
    }

    /// Copies all samples of `other` (same grid).
    pub fn copy_from(&mut self, other: &Field<L>) -> Result<(), MeshError> {
        self.check_same_grid(other.grid())?;
        self.data.copy_from_slice(&other.data);
        Ok(())
    }

    /// Errors unless the field was built on a grid equal to `grid`.
    pub fn check_same_grid(&self, grid: &Grid) -> Result<(), MeshError> {
        if &self.grid == grid {
            Ok(())
        } else {
            Err(MeshError::Mismatch(format!(
                "{} field built for a {:?} grid used with a {:?} grid",
                L::NAME,
                self.grid.cells(),
                grid.cells()
            )))
        }
    }

    /// The `len` samples `(i, j, k) … (i + len − 1, j, k)` of one row along x, as a
    /// slice: kernels that walk a row read their neighbours through such lines, shifted
    /// by one sample (or one row) each, and index them all with the same `i`. Panics
    /// (slice bounds) outside the storage.
    #[inline]
    pub fn line(&self, i: isize, j: isize, k: isize, len: usize) -> &[Real] {
        let s = self.index(i, j, k);
        &self.data[s..s + len]
    }

    /// [`Field::line`] from `(by e_axis) + (0, j, k)`: the row `(j, k)` moved by `by`
    /// samples along `axis` (x: along the row itself).
    #[inline]
    pub fn line_shifted(&self, axis: Axis, by: isize, j: isize, k: isize, len: usize) -> &[Real] {
        let mut c = [0, j, k];
        c[axis.index()] += by;
        self.line(c[0], c[1], c[2], len)
    }

    /// Calls `f(j, k, row)` with the interior samples of every row along x (in x order),
    /// in parallel over z-slabs. Ghosts are left as they are.
    pub fn par_rows_mut(&mut self, f: impl Fn(isize, isize, &mut [Real]) + Sync) {
        let (n, g, stride) = (self.n, self.g, self.stride);
        // The interior slabs sliced out first: rayon's `skip` would spawn a task (and
        // wake a sleeping worker) on every call to drop the skipped ghost slabs.
        self.data[g[2] * stride[2]..(g[2] + n[2]) * stride[2]]
            .par_chunks_mut(stride[2])
            .with_min_len(crate::par::min_slabs(n[0] * n[1]))
            .enumerate()
            .for_each(|(c, chunk)| {
                let k = c as isize;
                for j in 0..n[1] {
                    let row = (j + g[1]) * stride[1] + g[0];
                    f(j as isize, k, &mut chunk[row..row + n[0]]);
                }
            });
    }

    /// Sets every interior sample to `f([i, j, k])`, in parallel over z-slabs. Ghosts
    /// are left as they are. `f` may read other fields (not this one).
    pub fn par_set_interior(&mut self, f: impl Fn([isize; 3]) -> Real + Sync) {
        self.par_for_each_interior_mut(|ijk, v| *v = f(ijk));
    }

    /// Calls `f([i, j, k], &mut sample)` for every interior sample, in parallel over
    /// z-slabs (each slab in x-fastest order).
    pub fn par_for_each_interior_mut(&mut self, f: impl Fn([isize; 3], &mut Real) + Sync) {
        self.par_rows_mut(|j, k, row| {
            for (i, v) in row.iter_mut().enumerate() {
                f([i as isize, j, k], v);
            }
        });
    }

    /// Calls `f([i, j, k], sample)` for every interior sample, serially, k slowest.
    pub fn for_each_interior(&self, mut f: impl FnMut([isize; 3], Real)) {
        for k in self.interior(Axis::Z) {
            for j in self.interior(Axis::Y) {
                let base = self.index(0, j, k);
                for (i, &v) in self.data[base..base + self.n[0]].iter().enumerate() {
                    f([i as isize, j, k], v);
                }
            }
        }
    }

    /// The first interior sample (in the order of [`Field::for_each_interior`]) for
    /// which `pred(sample)` holds, with its index; `None` when none does. For the
    /// checks of a step (non-finite or non-positive values): each row is one scan of a
    /// slice, so the common case, no such sample, costs a comparison or two a sample
    /// (`pred` should be free of side effects: a matching row is scanned twice).
    pub fn find_interior(&self, pred: impl Fn(Real) -> bool) -> Option<([isize; 3], Real)> {
        for k in self.interior(Axis::Z) {
            for j in self.interior(Axis::Y) {
                let base = self.index(0, j, k);
                let row = &self.data[base..base + self.n[0]];
                // A fold without early exit, which the compiler can vectorise; the
                // position only where the row holds a match.
                if row.iter().fold(false, |any, &v| any | pred(v))
                    && let Some(i) = row.iter().position(|&v| pred(v))
                {
                    return Some(([i as isize, j, k], row[i]));
                }
            }
        }
        None
    }

    /// `fold` over the interior rows along x of each z-slab in parallel (each slab's
    /// rows in order from `init`, `fold(acc, j, k, row)`), the slab results in slab
    /// order.
    fn par_slab_fold_rows(
        &self,
        init: Real,
        fold: impl Fn(Real, isize, isize, &[Real]) -> Real + Sync,
    ) -> Vec<Real> {
        let (n, g, stride) = (self.n, self.g, self.stride);
        // Interior slabs sliced out first, as in `par_rows_mut`.
        self.data[g[2] * stride[2]..(g[2] + n[2]) * stride[2]]
            .par_chunks(stride[2])
            .with_min_len(crate::par::min_slabs(n[0] * n[1]))
            .enumerate()
            .map(|(c, chunk)| {
                let k = c as isize;
                let mut acc = init;
                for j in 0..n[1] {
                    let row = (j + g[1]) * stride[1] + g[0];
                    acc = fold(acc, j as isize, k, &chunk[row..row + n[0]]);
                }
                acc
            })
            .collect()
    }

    /// `fold` over the interior samples of each z-slab in parallel (each slab in
    /// x-fastest order from `init`), the slab results in slab order.
    fn par_slab_fold(
        &self,
        init: Real,
        fold: impl Fn(Real, [isize; 3], Real) -> Real + Sync,
    ) -> Vec<Real> {
        self.par_slab_fold_rows(init, |mut acc, j, k, row| {
            for (i, &v) in row.iter().enumerate() {
                acc = fold(acc, [i as isize, j, k], v);
            }
            acc
        })
    }

    /// The largest of `f(j, k, row)` over the interior rows along x (`row` the row's
    /// interior samples), in parallel over z-slabs (−∞ for an empty field; NaNs are
    /// skipped, as `f64::max` does): for kernels that walk rows.
    pub fn par_max_rows(&self, f: impl Fn(isize, isize, &[Real]) -> Real + Sync) -> Real {
        self.par_slab_fold_rows(Real::NEG_INFINITY, |m, j, k, row| m.max(f(j, k, row)))
            .into_iter()
            .fold(Real::NEG_INFINITY, Real::max)
    }

    /// Deterministic parallel sum of `f([i, j, k], sample)` over interior samples:
    /// summed per z-slab, then the slab sums in order, so the result does not depend on
    /// the number of threads.
    pub fn par_sum(&self, f: impl Fn([isize; 3], Real) -> Real + Sync) -> Real {
        self.par_slab_fold(0.0, |s, ijk, v| s + f(ijk, v))
            .iter()
            .sum()
    }

    /// Largest `f([i, j, k], sample)` over the interior samples, in parallel over
    /// z-slabs (−∞ for an empty field; a NaN from `f` is skipped, as `f64::max` does).
    pub fn par_max(&self, f: impl Fn([isize; 3], Real) -> Real + Sync) -> Real {
        self.par_slab_fold(Real::NEG_INFINITY, |m, ijk, v| m.max(f(ijk, v)))
            .into_iter()
            .fold(Real::NEG_INFINITY, Real::max)
    }

    /// Sum of the interior samples (deterministic, see [`Field::par_sum`]).
    pub fn interior_sum(&self) -> Real {
        self.par_sum(|_, v| v)
    }

    /// Largest |sample| over the interior (0 for an empty field).
    pub fn interior_max_abs(&self) -> Real {
        let mut m: Real = 0.0;
        self.for_each_interior(|_, v| m = m.max(v.abs()));
        m
    }
}

/// Position of sample `ijk` of location `L` on `grid`.
#[inline]
pub(crate) fn sample_position<L: Location>(grid: &Grid, ijk: [isize; 3]) -> Vec3 {
    let o = grid.origin();
    let h = grid.spacing();
    let c = |a: usize| {
        let shift = if L::STAGGERED.map(Axis::index) == Some(a) {
            0.0
        } else {
            0.5
        };
        o[a] + (ijk[a] as Real + shift) * h[a]
    };
    Vec3::new(c(0), c(1), c(2))
}

/// A cell-centred vector field: three [`CellField`] components.
#[derive(Clone, Debug, PartialEq)]
pub struct CellVectorField {
    /// x component.
    pub x: CellField,
    /// y component.
    pub y: CellField,
    /// z component.
    pub z: CellField,
}

impl CellVectorField {
    /// A zero vector field on `grid`.
    pub fn zeros(grid: &Grid) -> CellVectorField {
        CellVectorField {
            x: Field::zeros(grid),
            y: Field::zeros(grid),
            z: Field::zeros(grid),
        }
    }

    /// A vector field whose interior values are `f(cell centre)`.
    pub fn from_fn(grid: &Grid, f: impl Fn(Vec3) -> Vec3 + Sync) -> CellVectorField {
        CellVectorField {
            x: Field::from_fn(grid, |p| f(p).x),
            y: Field::from_fn(grid, |p| f(p).y),
            z: Field::from_fn(grid, |p| f(p).z),
        }
    }

    /// The component along `axis`.
    pub fn component(&self, axis: Axis) -> &CellField {
        match axis {
            Axis::X => &self.x,
            Axis::Y => &self.y,
            Axis::Z => &self.z,
        }
    }

    /// The component along `axis`, mutable.
    pub fn component_mut(&mut self, axis: Axis) -> &mut CellField {
        match axis {
            Axis::X => &mut self.x,
            Axis::Y => &mut self.y,
            Axis::Z => &mut self.z,
        }
    }

    /// The vector at cell `(i, j, k)`.
    #[inline]
    pub fn get(&self, i: isize, j: isize, k: isize) -> Vec3 {
        Vec3::new(
            self.x.get(i, j, k),
            self.y.get(i, j, k),
            self.z.get(i, j, k),
        )
    }
}

/// A staggered (MAC) vector field: the normal component on the faces of each axis.
#[derive(Clone, Debug, PartialEq)]
pub struct StaggeredVector {
    /// Component normal to the x faces (`u`).
    pub x: Field<XFace>,
    /// Component normal to the y faces (`v`; unused in a 2-D scene).
    pub y: Field<YFace>,
    /// Component normal to the z faces (`w`).
    pub z: Field<ZFace>,
}

/// The face-normal velocity of the MAC grid (m/s).
pub type FaceVelocity = StaggeredVector;

impl StaggeredVector {
    /// A zero staggered vector on `grid`.
    pub fn zeros(grid: &Grid) -> StaggeredVector {
        StaggeredVector::filled(grid, 0.0)
    }

    /// Every component (ghosts included) equal to `value` (a constant face coefficient).
    pub fn filled(grid: &Grid, value: Real) -> StaggeredVector {
        StaggeredVector {
            x: Field::filled(grid, value),
            y: Field::filled(grid, value),
            z: Field::filled(grid, value),
        }
    }

    /// Components sampled from `f(face centre)`: the x component of `f` on x faces, …
    pub fn from_fn(grid: &Grid, f: impl Fn(Vec3) -> Vec3 + Sync) -> StaggeredVector {
        StaggeredVector {
            x: Field::from_fn(grid, |p| f(p).x),
            y: Field::from_fn(grid, |p| f(p).y),
            z: Field::from_fn(grid, |p| f(p).z),
        }
    }

    /// The grid of the components.
    pub fn grid(&self) -> &Grid {
        self.x.grid()
    }

    /// Runs `visitor` on the x, then the y, then the z components.
    pub fn visit_axes(visitor: &mut impl AxisVisitor) {
        visitor.visit::<XFace>();
        visitor.visit::<YFace>();
        visitor.visit::<ZFace>();
    }
}
