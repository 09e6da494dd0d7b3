//! Interface normals for the PLIC reconstruction, from the 3 × 3 (× 3) block of γ
//! around a cell, over the grid's active axes only (a flat axis contributes no offset
//! and no component, so one code path serves 2-D and 3-D).
//!
//! Normals are in index space (differences of γ per cell), which is the normal in the
//! cell's unit cube of [`super::plane`]; they point from the liquid into the gas,
//! `m ≈ −∇γ`.
//!
//! * **Youngs** (Youngs 1982, in the form of Aulisa et al. 2007, J. Comput. Phys.
//!   225:2301, section 3): the mean of the cell-corner gradients,
//!   `m_a = −Σ_o o_a w_a(o) γ(c + o)` over the block offsets `o`, with weights
//!   `w_a(o) = Π_{b≠a} (2 − |o_b|)` over the other active axes (1-2-1 in 2-D, 1-2-4 in
//!   3-D).
//! * **Centred columns** (CC, Aulisa et al. 2007, section 3.1): for a column axis `d`,
//!   `m_d = ±1` (the side with more liquid, from the cross of cells in the two outer
//!   layers) and `m_t = ½(S_t⁻ − S_t⁺)` with `S_t^±` the column sums along `d` at
//!   offset ±1 in `t`. Exact for a plane that crosses the three columns.
//! * **Mixed Youngs–centred** (MYC, Aulisa et al. 2007, section 3.2): of the CC
//!   candidates (normalised to `|m|₁ = 1`) the one with the largest `|m_d|`; it is kept
//!   unless its `|m_d|` exceeds the largest component of the normalised Youngs normal,
//!   in which case Youngs' is used.
//! * **ELVIRA** (Pilliod & Puckett 2004, J. Comput. Phys. 199:465, section 4.2; 2-D
//!   only): the slopes from backward, central and forward differences of the column
//!   sums in both directions (six), each with both orientations of the liquid (twelve
//!   lines; Pilliod & Puckett take the orientation from the block, which is ambiguous
//!   across a thin filament); each line is placed in the centre cell to match its γ and
//!   extended over the block, and the one with the least squared error in the nine
//!   volume fractions wins. Reproduces any line exactly.

use super::plane::{plane_alpha, plane_volume};

/// How the interface normal of a cell is estimated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum NormalMethod {
    /// Youngs' (1982) weighted finite differences.
    Youngs,
    /// Centred columns (height differences of the best-aligned column direction).
    CentredColumns,
    /// Mixed Youngs–centred (Aulisa et al. 2007), 2-D and 3-D; the default.
    #[default]
    Mixed,
    /// ELVIRA (Pilliod & Puckett 2004), 2-D grids only.
    Elvira,
    /// LVIRA (Puckett 1991; Pilliod & Puckett 2004), 2-D grids only: the normal angle
    /// that minimises the same 3 × 3 volume error as ELVIRA, searched continuously
    /// (golden section) around ELVIRA's best candidate, never worse than it.
    Lvira,
}

/// The 3 × 3 × 3 block of γ around a cell, `v[o₀ + 1][o₁ + 1][o₂ + 1]` for offsets
/// `o`; along a flat axis only offset 0 is read (the other entries copy it).
#[derive(Clone, Copy, Debug)]
pub struct Block {
    /// The samples.
    pub v: [[[f64; 3]; 3]; 3],
    /// Which axes are active.
    pub active: [bool; 3],
}

impl Block {
    /// A block from `get(offset)` (called only with zero offsets on flat axes).
    pub fn gather(active: [bool; 3], get: impl Fn([isize; 3]) -> f64) -> Block {
        let mut v = [[[0.0; 3]; 3]; 3];
        for (i, vi) in v.iter_mut().enumerate() {
            for (j, vj) in vi.iter_mut().enumerate() {
                for (k, vk) in vj.iter_mut().enumerate() {
                    let mut o = [i as isize - 1, j as isize - 1, k as isize - 1];
                    for a in 0..3 {
                        if !active[a] {
                            o[a] = 0;
                        }
                    }
                    *vk = get(o);
                }
            }
        }
        Block { v, active }
    }

    fn at(&self, o: [isize; 3]) -> f64 {
        self.v[(o[0] + 1) as usize][(o[1] + 1) as usize][(o[2] + 1) as usize]
    }

    /// Offsets of the block over the active axes.
    fn offsets(&self) -> impl Iterator<Item = [isize; 3]> + '_ {
        let r = |a: usize| if self.active[a] { -1..=1 } else { 0..=0 };
        r(0).flat_map(move |i| r(1).flat_map(move |j| r(2).map(move |k| [i, j, k])))
    }
}

/// The normal of the centre cell of `block` by `method` (any magnitude; zero when the
/// block gives no direction, e.g. an isolated cell). ELVIRA on a block that does not
/// have exactly two active axes falls back to the mixed normal (the scheme refuses
/// such a grid at construction).
pub fn normal(block: &Block, method: NormalMethod) -> [f64; 3] {
    match method {
        NormalMethod::Youngs => youngs(block),
        NormalMethod::CentredColumns => best_column(block).map_or([0.0; 3], |(m, _)| m),
        NormalMethod::Mixed => mixed(block),
        NormalMethod::Elvira | NormalMethod::Lvira
            if block.active.iter().filter(|a| **a).count() != 2 =>
        {
            mixed(block)
        }
        NormalMethod::Elvira => elvira(block),
        NormalMethod::Lvira => lvira(block),
    }
}

/// Youngs' normal: `m_a = −Σ_o o_a w_a(o) γ(c + o)`.
pub fn youngs(block: &Block) -> [f64; 3] {
    let mut m = [0.0; 3];
    for o in block.offsets() {
        let g = block.at(o);
        for (a, ma) in m.iter_mut().enumerate() {
            if !block.active[a] || o[a] == 0 {
                continue;
            }
            let w: f64 = (0..3)
                .filter(|&b| b != a && block.active[b])
                .map(|b| (2 - o[b].abs()) as f64)
                .product();
            *ma -= o[a] as f64 * w * g;
        }
    }
    m
}

/// The centred-columns candidate for column axis `d`, normalised to `|m|₁ = 1`.
fn column(block: &Block, d: usize) -> [f64; 3] {
    let mut m = [0.0; 3];
    // Cross sums of the outer layers o_d = ∓1 (centre and its direct neighbours).
    let cross = |s: isize| {
        block
            .offsets()
            .filter(|o| o[d] == s && (0..3).filter(|&b| b != d && o[b] != 0).count() <= 1)
            .map(|o| block.at(o))
            .sum::<f64>()
    };
    m[d] = if cross(-1) > cross(1) { 1.0 } else { -1.0 };
    for t in 0..3 {
        if t == d || !block.active[t] {
            continue;
        }
        let sum = |s: isize| {
            (-1..=1)
                .map(|od| {
                    let mut o = [0; 3];
                    o[d] = od;
                    o[t] = s;
                    block.at(o)
                })
                .sum::<f64>()
        };
        m[t] = 0.5 * (sum(-1) - sum(1));
    }
    normalise(m)
}

/// The best-aligned centred-columns candidate and its dominant component `|m_d|`.
fn best_column(block: &Block) -> Option<([f64; 3], f64)> {
    let mut best: Option<([f64; 3], f64)> = None;
    for d in 0..3 {
        if !block.active[d] {
            continue;
        }
        let m = column(block, d);
        if best.is_none_or(|(_, t)| m[d].abs() > t) {
            best = Some((m, m[d].abs()));
        }
    }
    best
}

/// The mixed Youngs–centred normal (Aulisa et al. 2007, section 3.2).
pub fn mixed(block: &Block) -> [f64; 3] {
    let y = normalise(youngs(block));
    let ymax = y.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if ymax == 0.0 {
        return [0.0; 3];
    }
    match best_column(block) {
        Some((m, t)) if t <= ymax => m,
        _ => y,
    }
}

/// ELVIRA's measure: the squared error, over the block, of the volume fractions of the
/// line with normal `m` placed in the centre cell to match its γ; `None` when `m` gives
/// no line.
fn block_error(block: &Block, m: [f64; 3]) -> Option<f64> {
    let alpha = plane_alpha(m, block.at([0; 3]))?;
    let mut err = 0.0;
    for o in block.offsets() {
        let shift: f64 = (0..3).map(|a| m[a] * o[a] as f64).sum();
        let e = plane_volume(m, alpha - shift) - block.at(o);
        err += e * e;
    }
    Some(err)
}

/// ELVIRA in the two active axes of `block`.
pub fn elvira(block: &Block) -> [f64; 3] {
    let axes: Vec<usize> = (0..3).filter(|&a| block.active[a]).collect();
    let mut best = ([0.0; 3], f64::INFINITY);
    for (di, &d) in axes.iter().enumerate() {
        let t = axes[1 - di];
        // Column sums along d at offsets −1, 0, 1 along t.
        let s: [f64; 3] = std::array::from_fn(|j| {
            (-1..=1)
                .map(|od| {
                    let mut o = [0; 3];
                    o[d] = od;
                    o[t] = j as isize - 1;
                    block.at(o)
                })
                .sum()
        });
        let orient = column(block, d)[d].signum();
        for (slope, sign) in [0.5 * (s[2] - s[0]), s[1] - s[0], s[2] - s[1]]
            .into_iter()
            .flat_map(|sl| [(sl, orient), (sl, -orient)])
        {
            let mut m = [0.0; 3];
            m[d] = sign;
            m[t] = -slope;
            let Some(err) = block_error(block, m) else {
                continue;
            };
            if err < best.1 {
                best = (m, err);
            }
        }
    }
    best.0
}

/// Golden-section steps of [`lvira`]: the bracket of ±[`LVIRA_BRACKET`] rad shrinks
/// to 0.618²⁴ of itself, ≈ 3·10⁻⁶ rad.
const LVIRA_STEPS: usize = 24;

/// Half-width (rad) of the angle bracket [`lvira`] searches around ELVIRA's normal: the
/// gap between ELVIRA's neighbouring candidates on a smooth interface is far smaller.
const LVIRA_BRACKET: f64 = 0.25;

/// LVIRA in the two active axes of `block`: the angle θ of `m = (cos θ, sin θ)` in
/// those axes that minimises ELVIRA's 3 × 3 volume error `Σ_o (V(m, α − m·o) − γ_o)²`
/// (α from the centre cell), by golden section over
/// θ_E ± 0.25 rad from ELVIRA's θ_E (24 steps, to ≈ 3·10⁻⁶ rad); ELVIRA's normal when the search finds
/// nothing better.
pub fn lvira(block: &Block) -> [f64; 3] {
    let start = elvira(block);
    let axes: Vec<usize> = (0..3).filter(|&a| block.active[a]).collect();
    let (a, b) = (axes[0], axes[1]);
    let Some(e0) = block_error(block, start) else {
        return start;
    };
    let at = |theta: f64| {
        let mut m = [0.0; 3];
        m[a] = theta.cos();
        m[b] = theta.sin();
        m
    };
    let err = |theta: f64| block_error(block, at(theta)).unwrap_or(f64::INFINITY);
    let theta0 = start[b].atan2(start[a]);
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (theta0 - LVIRA_BRACKET, theta0 + LVIRA_BRACKET);
    let (mut x1, mut x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
    let (mut f1, mut f2) = (err(x1), err(x2));
    for _ in 0..LVIRA_STEPS {
        if f1 < f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - r * (hi - lo);
            f1 = err(x1);
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + r * (hi - lo);
            f2 = err(x2);
        }
    }
    let (theta, best) = if f1 < f2 { (x1, f1) } else { (x2, f2) };
    if best < e0 { at(theta) } else { start }
}

fn normalise(m: [f64; 3]) -> [f64; 3] {
    let s = m[0].abs() + m[1].abs() + m[2].abs();
    if s > 0.0 { m.map(|x| x / s) } else { [0.0; 3] }
}
