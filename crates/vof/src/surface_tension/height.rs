//! Height-function curvature (Popinet 2009, "An accurate adaptive solver for
//! surface-tension-driven interfacial flows", J. Comput. Phys. 228:5838–5866, § 3;
//! Cummins, Francois & Kothe 2005, Comput. Struct. 83:425).
//!
//! In an interface cell `c` (`ε < γ_c < 1 − ε`, `ε` = [`INTERFACE_TOLERANCE`]) the
//! interface is locally a graph `x_a = H(x_b, x_c)` over the plane normal to the axis `a`
//! of the largest component of the normal (Youngs' 3×3(×3) gradient of γ). The height
//! of the column through the cell `c + t` (`t` a tangential offset) is the sum of γ over
//! the column,
//!
//! `H_t = h_a (Σ_{j=1−J₋}^{J₊−1} γ'_{t,j} + 1 − J₋ − ½)`, `γ'_{t,j} = γ(c + t + u j e_a)`,
//!
//! measured from the centre of the cell level of `c` towards the gas (`u = ±1`, the
//! side where γ decreases). The column is *bounded* (Popinet 2009, § 3.2): `j = −J₋` is
//! the first full cell towards the liquid and `j = J₊` the first empty cell towards the
//! gas, each searched up to [`COLUMN_HALF_MAX`] = 5 cells; the column is *consistent*
//! when both ends exist and it crosses the interface once (no empty cell on the liquid
//! side after a non-empty one, no full cell on the gas side after a non-full one). The
//! sum is that of the classic 7-cell column (`J₋ = J₊ = 3`) wherever that one is
//! consistent, but cells past the ends are never read, so a drop 1–3 cells from a wall
//! keeps its heights although the wall's ghosts hold its mirror image (with 7-cell
//! columns half of the interface cells of a D/h = 12.8 drop in the unit box lost their
//! heights, and the drop broke up). Beyond the ghost layer the column reads the
//! outermost ghost (zero gradient, the wall rule of γ).
//!
//! With the heights of the 3 (2-D) or 3×3 (3-D) columns around `c`, centred
//! differences give `H_b = (H_{+b} − H_{−b})/(2h_b)`, `H_bb = (H_{+b} − 2H_0 +
//! H_{−b})/h_b²`, `H_bc = (H_{++} − H_{+−} − H_{−+} + H_{−−})/(4h_b h_c)`, and the
//! curvature (positive for a liquid drop, as CSF's `−∇·n̂`)
//!
//! * 2-D: `κ = −H_bb / (1 + H_b²)^{3/2}`;
//! * 3-D (twice the mean curvature): `κ = −[(1 + H_c²) H_bb + (1 + H_b²) H_cc −
//!   2 H_b H_c H_bc] / (1 + H_b² + H_c²)^{3/2}`.
//!
//! One code path serves both: the tangential axes are the active axes other than `a`.
//! The heights are second-order accurate, so `κ` converges in the max norm (second
//! order in 2-D for a circle; see `tests/surface_tension.rs` for the measured errors).
//!
//! Fallback where the heights are not defined (a column is not consistent within 5
//! cells, e.g. under-resolved interfaces with `R ≲ 2h`, or near corners of the normal):
//! first the other active axes in decreasing order of `|n_a|` (Popinet 2009, § 3.3);
//! then the mean curvature of the cells of the 3×3(×3) block around it that have
//! heights, or of the 5×5(×5) block where none in the smaller one has; where none has
//! (an interface under-resolved all around, `R ≲ 2h`), a paraboloid or sphere fitted to
//! the PLIC fragments of the 3×3(×3) block (`fit`, Popinet 2009, § 3.3); where neither
//! fit is defined, the CSF curvature of that cell ([`super::CsfCurvature`], 4 passes of
//! 1-2-1 smoothing).
//! In 3-D the cells that need it are the corner cells with a small γ where a
//! neighbouring column misses the drop (1–10 % of the interface cells at R/h = 16–8);
//! in 2-D none at R/h ≥ 8. [`HeightStats`] counts how many cells took each route.
//!
//! At a wall the 3 (3×3) columns of a cell next to it reach past the wall face. The
//! column beyond is not read from the ghosts but extrapolated from the adjacent one
//! with the wall's static contact angle θ: `H_ghost = H + h cot θ` (Afkhami & Bussmann
//! 2008, Int. J. Numer. Meth. Fluids 57:453; 2009, 61:827), which for θ = 90° is what
//! the mirror ghosts give ([`HeightCurvature::with_contact_angles`]).
//!
//! Curvature is defined in interface cells only. Cells next to them (face neighbours
//! along active axes) get the mean `κ` of their interface neighbours, so that
//! [`HeightCurvature::curvature`] is meaningful there; the face force uses only the
//! interface cells' values, as Basilisk's `tension.h` does (Popinet 2009, § 4): the mean
//! of the two cells where both are interface cells, the one interface cell's value where
//! only one is, and the mean of the two extended values across a face between a full and
//! an empty cell.

use rayon::prelude::*;
use sluice_mesh::par::SERIAL_SAMPLES;
use sluice_mesh::{
    Axis, Boundaries, CellField, Grid, MeshError, PatchKind, Side, fill_ghosts, liquid_fraction_bc,
};

use super::ContactAngles;
use super::curvature::CsfCurvature;
use super::fit;

/// The default interface tolerance `ε`: `γ` in `(ε, 1 − ε)` marks an interface cell,
/// `γ ≤ ε` is empty, `γ ≥ 1 − ε` full ([`HeightCurvature::with_tolerance`]; the
/// geometric scheme uses a smaller one, `SHARP_INTERFACE_TOLERANCE`).
pub const INTERFACE_TOLERANCE: f64 = 1e-6;

/// How far from the cell a bounded column's ends are searched: 11 cells at most.
pub const COLUMN_HALF_MAX: usize = 5;

/// How far (in cells) the fallback looks for cells with heights: the 3×3(×3) block
/// first, then the 5×5(×5) block.
const NEIGHBOUR_REACH: usize = 2;

/// CSF smoothing passes of the fallback.
const FALLBACK_PASSES: usize = 4;

/// Whether `g` is an interface value (`ε < γ < 1 − ε`, `ε` = `tolerance`).
#[inline]
pub fn is_interface(g: f64, tolerance: f64) -> bool {
    g > tolerance && g < 1.0 - tolerance
}

/// How the curvature of the interface cells of the last computation was obtained.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HeightStats {
    /// Interface cells (`ε < γ < 1 − ε`).
    pub interface_cells: usize,
    /// Cells whose heights along the dominant normal axis were consistent.
    pub dominant_axis: usize,
    /// Cells that took the heights of another axis.
    pub other_axis: usize,
    /// Cells without heights on any axis that took the mean of their neighbours with
    /// heights (3×3(×3) block, then 5×5(×5)).
    pub neighbour_mean: usize,
    /// Cells without heights on any axis or in their 5×5(×5) block whose curvature came
    /// from a paraboloid or sphere fitted to the interface fragments of the 3×3(×3)
    /// block.
    pub surface_fit: usize,
    /// Cells without heights, without neighbours with heights and without a fit: the
    /// CSF value.
    pub csf_fallback: usize,
}

/// Work fields of the height-function curvature and its result.
#[derive(Debug, Clone)]
pub struct HeightCurvature {
    /// `cot θ` of the static contact angle of the walls of each side (0 for 90°).
    cot: [f64; 6],
    /// `(patch name, cot θ)` of the wall patches with their own angle.
    patch_cot: Vec<(String, f64)>,
    gamma: CellField,
    kappa: CellField,
    csf: CsfCurvature,
    route: Vec<(f64, u8)>,
    stats: HeightStats,
    tolerance: f64,
}

/// The route codes of `route`.
const NOT_INTERFACE: u8 = 0;
const DOMINANT: u8 = 1;
const OTHER: u8 = 2;
const FAILED: u8 = 3;
const NEIGHBOURS: u8 = 4;
const FITTED: u8 = 5;

impl HeightCurvature {
    /// Work fields for `grid`, with neutral (90°) walls.
    pub fn new(grid: &Grid) -> HeightCurvature {
        HeightCurvature::with_contact_angles(grid, ContactAngles::neutral())
    }

    /// Work fields for `grid` with the static contact angles `angles` (radians, through
    /// the liquid) at the wall faces of each side and named patch. A height
    /// stencil that crosses a wall face (no-slip or free-slip) takes for the column
    /// beyond it the adjacent interior column's height plus `h cot θ` (Afkhami &
    /// Bussmann 2008, Int. J. Numer. Meth. Fluids 57:453), θ measured through the
    /// liquid; with θ = 90° that is the mirror ghosts' height. Angles must lie in
    /// (0, π); [`super::SurfaceTension::validate`] checks them.
    pub fn with_contact_angles(grid: &Grid, angles: ContactAngles) -> HeightCurvature {
        let cot = |t: f64| {
            if t == std::f64::consts::FRAC_PI_2 {
                0.0
            } else {
                1.0 / t.tan()
            }
        };
        HeightCurvature {
            cot: angles.sides.map(cot),
            patch_cot: angles
                .patches
                .iter()
                .map(|(n, t)| (n.clone(), cot(*t)))
                .collect(),
            gamma: CellField::zeros(grid),
            kappa: CellField::zeros(grid),
            csf: CsfCurvature::new(grid),
            route: Vec::with_capacity(grid.cell_count()),
            stats: HeightStats::default(),
            tolerance: INTERFACE_TOLERANCE,
        }
    }

    /// The same with the interface tolerance `tolerance` (default
    /// [`INTERFACE_TOLERANCE`]): `γ ≤ ε` counts as empty and `γ ≥ 1 − ε` as full in the
    /// columns, and only cells in between get a curvature. A scheme states its own
    /// ([`crate::InterfaceScheme::interface_tolerance`]).
    pub fn with_tolerance(mut self, tolerance: f64) -> HeightCurvature {
        self.set_tolerance(tolerance);
        self
    }

    /// Sets the interface tolerance in place ([`HeightCurvature::with_tolerance`]).
    pub fn set_tolerance(&mut self, tolerance: f64) {
        self.tolerance = tolerance;
    }

    /// The interface tolerance.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The liquid fraction of the last [`HeightCurvature::compute`], ghosts filled.
    pub fn liquid_fraction(&self) -> &CellField {
        &self.gamma
    }

    /// The curvature `κ` (m⁻¹) of the liquid fraction `gamma` (interior samples read;
    /// ghosts are filled here with the liquid-fraction rule of `boundaries` at `time`):
    /// heights in interface cells, other axes then CSF where they are not defined, and
    /// the mean of the interface neighbours in the cells next to the interface (0
    /// elsewhere). The result's ghosts are not filled.
    pub fn compute(
        &mut self,
        gamma: &CellField,
        boundaries: &Boundaries,
        time: f64,
    ) -> Result<&CellField, MeshError> {
        self.gamma.copy_from(gamma)?;
        fill_ghosts(&mut self.gamma, boundaries, time, liquid_fraction_bc)?;
        let grid = gamma.grid().clone();
        let g = &self.gamma;
        let walls = Walls {
            boundaries,
            cot: self.cot,
            patch_cot: &self.patch_cot,
            tolerance: self.tolerance,
        };
        self.route.clear();
        (0..grid.cell_count())
            .into_par_iter()
            .with_min_len(SERIAL_SAMPLES)
            .map(|l| {
                let [i, j, k] = grid.ijk(l);
                cell_curvature(g, &walls, [i as isize, j as isize, k as isize])
            })
            .collect_into_vec(&mut self.route);
        let mut stats = HeightStats::default();
        for &(_, r) in &self.route {
            match r {
                DOMINANT => stats.dominant_axis += 1,
                OTHER => stats.other_axis += 1,
                FAILED => stats.csf_fallback += 1,
                _ => continue,
            }
            stats.interface_cells += 1;
        }
        if stats.csf_fallback > 0 {
            // The mean of the neighbours with heights (3×3(×3) block, then 5×5(×5)),
            // else a surface fitted to the fragments, else CSF.
            let n = grid.cells();
            let mut csf: Option<&CellField> = None;
            for l in 0..self.route.len() {
                if self.route[l].1 != FAILED {
                    continue;
                }
                let [i, j, k] = grid.ijk(l);

                let (mut sum, mut count) = (0.0, 0.0);
                for reach in 1..=NEIGHBOUR_REACH {
                    let span = |a: usize, c: usize| {
                        if grid.is_active(Axis::ALL[a]) {
                            c.saturating_sub(reach)..=(c + reach).min(n[a] - 1)
                        } else {
                            c..=c
                        }
                    };
                    for kk in span(2, k) {
                        for jj in span(1, j) {
                            for ii in span(0, i) {
                                let (kq, rq) = self.route[grid.linear([ii, jj, kk])];
                                if rq == DOMINANT || rq == OTHER {
                                    sum += kq;
                                    count += 1.0;
                                }
                            }
                        }
                    }
                    if count > 0.0 {
                        break;
                    }
                }
                if count > 0.0 {
                    self.route[l] = (sum / count, NEIGHBOURS);
                    stats.neighbour_mean += 1;
                    stats.csf_fallback -= 1;
                } else if let Some(kappa) =
                    fit::curvature(g, [i as isize, j as isize, k as isize], self.tolerance)
                {
                    self.route[l] = (kappa, FITTED);
                    stats.surface_fit += 1;
                    stats.csf_fallback -= 1;
                } else {
                    let field = match csf {
                        Some(f) => f,
                        None => {
                            let f =
                                self.csf
                                    .compute(&self.gamma, boundaries, time, FALLBACK_PASSES)?;
                            csf = Some(f);
                            f
                        }
                    };
                    self.route[l].0 = field.get(i as isize, j as isize, k as isize);
                }
            }
        }
        self.stats = stats;
        let route = &self.route;
        let active: Vec<usize> = Axis::ALL
            .into_iter()
            .filter(|a| grid.is_active(*a))
            .map(|a| a.index())
            .collect();
        let n = grid.cells();
        self.kappa.par_set_interior(|ijk| {
            let at =
                |c: [isize; 3]| route[grid.linear([c[0] as usize, c[1] as usize, c[2] as usize])];
            let (kap, r) = at(ijk);
            if r != NOT_INTERFACE {
                return kap;
            }
            let (mut sum, mut count) = (0.0, 0.0);
            for &a in &active {
                for d in [-1, 1] {
                    let mut q = ijk;
                    q[a] += d;
                    if q[a] < 0 || q[a] >= n[a] as isize {
                        continue;
                    }
                    let (kq, rq) = at(q);
                    if rq != NOT_INTERFACE {
                        sum += kq;
                        count += 1.0;
                    }
                }
            }
            if count > 0.0 { sum / count } else { 0.0 }
        });
        Ok(&self.kappa)
    }

    /// The curvature of the last [`HeightCurvature::compute`] (m⁻¹).
    pub fn curvature(&self) -> &CellField {
        &self.kappa
    }

    /// How the interface cells of the last computation got their curvature.
    pub fn stats(&self) -> HeightStats {
        self.stats
    }
}

/// γ at `c`, indices clamped to the storage (beyond the ghosts: the outermost ghost).
#[inline]
pub(crate) fn gamma_at(g: &CellField, mut c: [isize; 3]) -> f64 {
    for a in Axis::ALL {
        let r = g.extended(a);
        c[a.index()] = c[a.index()].clamp(r.start, r.end - 1);
    }
    g.get(c[0], c[1], c[2])
}

/// The curvature of cell `c` and how it was found (`NOT_INTERFACE` with 0 outside the
/// interface, `FAILED` with NaN where no axis has consistent heights).
fn cell_curvature(g: &CellField, walls: &Walls, c: [isize; 3]) -> (f64, u8) {
    if !is_interface(g.get(c[0], c[1], c[2]), walls.tolerance) {
        return (0.0, NOT_INTERFACE);
    }
    let grid = g.grid();
    let active: Vec<Axis> = Axis::ALL
        .into_iter()
        .filter(|a| grid.is_active(*a))
        .collect();
    // Youngs' gradient: centred differences along `a`, weighted 1-2-1 across.
    let mut normal = [0.0; 3];
    for &a in &active {
        let tang: Vec<usize> = active
            .iter()
            .filter(|b| **b != a)
            .map(|b| b.index())
            .collect();
        let mut sum = 0.0;
        for_offsets(&tang, |t, w| {
            let mut hi = c;
            let mut lo = c;
            for (b, d) in t {
                hi[b] += d;
                lo[b] += d;
            }
            hi[a.index()] += 1;
            lo[a.index()] -= 1;
            sum += w * (gamma_at(g, hi) - gamma_at(g, lo));
        });
        normal[a.index()] = sum / grid.h(a);
    }
    let mut order: Vec<Axis> = active
        .iter()
        .copied()
        .filter(|a| normal[a.index()] != 0.0)
        .collect();
    order.sort_by(|a, b| normal[b.index()].abs().total_cmp(&normal[a.index()].abs()));
    for (rank, &a) in order.iter().enumerate() {
        let u = if normal[a.index()] < 0.0 { 1 } else { -1 };
        if let Some(k) = height_curvature(g, walls, c, a, u, &active) {
            return (k, if rank == 0 { DOMINANT } else { OTHER });
        }
    }
    (f64::NAN, FAILED)
}

/// Calls `f(offset, weight)` for the 3 (one tangential axis) or 3×3 (two) offsets,
/// `offset` as `(axis index, shift)` pairs and the 1-2-1 weights.
fn for_offsets(tang: &[usize], mut f: impl FnMut([(usize, isize); 2], f64)) {
    let w = |d: isize| if d == 0 { 2.0 } else { 1.0 };
    match tang {
        [] => f([(0, 0), (0, 0)], 1.0),
        [b] => {
            for d in -1..=1 {
                f([(*b, d), (*b, 0)], w(d));
            }
        }
        [b, cc] => {
            for d in -1..=1 {
                for e in -1..=1 {
                    f([(*b, d), (*cc, e)], w(d) * w(e));
                }
            }
        }
        _ => unreachable!("at most two tangential axes"),
    }
}

/// The walls a height stencil may cross: the boundaries, `cot θ` per side and per
/// named patch; and the interface tolerance its columns read γ with.
struct Walls<'a> {
    boundaries: &'a Boundaries,
    cot: [f64; 6],
    patch_cot: &'a [(String, f64)],
    tolerance: f64,
}

impl Walls<'_> {
    /// `cot θ` of the wall face of `side` at tangential cell `t`.
    fn cot_at(&self, side: Side, t: [usize; 2]) -> f64 {
        if !self.patch_cot.is_empty()
            && let Some(p) = self.boundaries.patch_at(side, t)
            && let Some((_, c)) = self.patch_cot.iter().find(|(n, _)| *n == p.name)
        {
            return *c;
        }
        self.cot[side as usize]
    }
}

/// The height (m) along axis `a` of the column through `q`, a cell of the stencil that
/// may lie one cell outside the domain across the sides normal to the tangential axes.
///
/// Across a wall (no-slip or free-slip face) the column is not read from the ghosts but
/// extrapolated from the adjacent interior column with the slope of the static contact
/// angle θ (Afkhami & Bussmann 2008, Int. J. Numer. Meth. Fluids 57:453; 2009, 61:827):
///
/// `H_ghost = H_adjacent + h_b cot θ`,
///
/// θ measured through the liquid, heights towards the gas: a wetting wall (θ < 90°)
/// lifts the interface at the wall. With θ = 90° this is the height the mirror ghosts
/// give. Across other patches (inlets, outlets, periodic sides) the ghosts are read.
fn wall_height(g: &CellField, walls: &Walls, q: [isize; 3], a: Axis, u: isize) -> Option<f64> {
    let grid = g.grid();
    let n = grid.cells();
    let mut inside = q;
    let mut lift = 0.0;
    for b in Axis::ALL {
        let i = b.index();
        if i == a.index() || !grid.is_active(b) || (0..n[i] as isize).contains(&q[i]) {
            continue;
        }
        let max = q[i] >= n[i] as isize;
        let side = Side::new(b, max);
        inside[i] = q[i].clamp(0, n[i] as isize - 1);
        let [ub, vb] = b.others();
        let t = [ub, vb].map(|x| inside[x.index()].clamp(0, n[x.index()] as isize - 1) as usize);
        match walls.boundaries.kind_at(side, t) {
            PatchKind::NoSlipWall | PatchKind::FreeSlipWall => {
                lift += grid.h(b) * walls.cot_at(side, t);
            }
            _ => inside[i] = q[i],
        }
    }
    column_height(g, inside, a.index(), u, walls.tolerance).map(|y| y * grid.h(a) + lift)
}

/// The height (in cells, from the centre of the level of `c`, towards `u e_a`) of the
/// column through `c`, or `None` when it is not consistent within [`COLUMN_HALF_MAX`].
///
/// The column is bounded: it runs from the first full cell towards the liquid to the
/// first empty cell towards the gas, each end searched no further than
/// [`COLUMN_HALF_MAX`] cells from `c`. On the liquid side empty cells may come first
/// (a neighbouring column whose interface lies below the level of `c`), but an empty
/// cell after a non-empty one means a second crossing; likewise full cells on the gas
/// side. Cells beyond the ends are not read, so a second interface just past them —
/// another drop, or the mirror image of this one in a wall's ghosts when the interface
/// is within three cells of the wall — does not spoil the height (Basilisk's bounded
/// columns, Popinet 2009, § 3.2). The sum equals that of any longer column of full
/// cells below and empty cells above, e.g. the 7-cell column of the same paper.
fn column_height(g: &CellField, c: [isize; 3], a: usize, u: isize, tol: f64) -> Option<f64> {
    let at = |j: isize| {
        let mut q = c;
        q[a] += u * j;
        gamma_at(g, q)
    };
    let full = |v: f64| v >= 1.0 - tol;
    let empty = |v: f64| v <= tol;
    let g0 = at(0);
    // Towards the liquid: the first full cell; an empty one only before any liquid.
    let (mut lo, mut wet) = (0, !empty(g0));
    loop {
        lo += 1;
        if lo > COLUMN_HALF_MAX as isize {
            return None;
        }
        let v = at(-lo);
        if full(v) {
            break;
        }
        if empty(v) {
            if wet {
                return None;
            }
        } else {
            wet = true;
        }
    }
    // Towards the gas: the first empty cell; a full one only before any gas.
    let (mut hi, mut dry) = (0, !full(g0));
    loop {
        hi += 1;
        if hi > COLUMN_HALF_MAX as isize {
            return None;
        }
        let v = at(hi);
        if empty(v) {
            break;
        }
        if full(v) {
            if dry {
                return None;
            }
        } else {
            dry = true;
        }
    }
    // The full end (cell −lo) contributes 1, the empty end 0: the height of the top of
    // the liquid above the centre of level 0 is Σ_{1−lo}^{hi−1} γ + (1 − lo) − ½.
    let sum: f64 = (1 - lo..hi).map(at).sum();
    Some(sum + (1 - lo) as f64 - 0.5)
}

/// The height-function curvature of `c` along axis `a` with gas towards `u e_a`, or
/// `None` when a column is not consistent.
fn height_curvature(
    g: &CellField,
    walls: &Walls,
    c: [isize; 3],
    a: Axis,
    u: isize,
    active: &[Axis],
) -> Option<f64> {
    let grid = g.grid();
    let tang: Vec<Axis> = active.iter().copied().filter(|b| *b != a).collect();
    let height = |t: &[(Axis, isize)]| {
        let mut q = c;
        for (b, d) in t {
            q[b.index()] += d;
        }
        wall_height(g, walls, q, a, u)
    };
    match tang.as_slice() {
        [] => None,
        [b] => {
            let hb = grid.h(*b);
            let hm = height(&[(*b, -1)])?;
            let h0 = height(&[])?;
            let hp = height(&[(*b, 1)])?;
            let d1 = (hp - hm) / (2.0 * hb);
            let d2 = (hp - 2.0 * h0 + hm) / (hb * hb);
            Some(-d2 / (1.0 + d1 * d1).powf(1.5))
        }
        [b, cc] => {
            let (hb, hc) = (grid.h(*b), grid.h(*cc));
            let mut hh = [[0.0; 3]; 3];
            for (x, row) in hh.iter_mut().enumerate() {
                for (y, v) in row.iter_mut().enumerate() {
                    *v = height(&[(*b, x as isize - 1), (*cc, y as isize - 1)])?;
                }
            }
            let hx = (hh[2][1] - hh[0][1]) / (2.0 * hb);
            let hy = (hh[1][2] - hh[1][0]) / (2.0 * hc);
            let hxx = (hh[2][1] - 2.0 * hh[1][1] + hh[0][1]) / (hb * hb);
            let hyy = (hh[1][2] - 2.0 * hh[1][1] + hh[1][0]) / (hc * hc);
            let hxy = (hh[2][2] - hh[2][0] - hh[0][2] + hh[0][0]) / (4.0 * hb * hc);
            let num = (1.0 + hy * hy) * hxx + (1.0 + hx * hx) * hyy - 2.0 * hx * hy * hxy;
            Some(-num / (1.0 + hx * hx + hy * hy).powf(1.5))
        }
        _ => unreachable!("at most two tangential axes"),
    }
}
