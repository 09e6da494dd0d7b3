//! Boundary patches: each of the six sides of the domain box is divided into
//! rectangular patches, each of one kind.
//!
//! A side is covered by its patches plus a default kind for whatever they leave
//! uncovered (a jet inlet is a small `VelocityInlet` patch on a `NoSlipWall` bottom).
//! Patch rectangles are given in cell indices of the two tangential axes, so a patch
//! always covers whole boundary faces.

use crate::{Axis, Grid, MeshError, Real, Side};

/// A scalar function of time: the normal speed of an inlet, for example.
#[derive(Clone, Debug, PartialEq)]
pub enum TimeFunction {
    /// The same value at every time.
    Constant(Real),
    /// `on` for `t0 ≤ t < t1`, `off` otherwise (a jet pulse over a background flow).
    Pulse {
        /// Start of the pulse (s).
        t0: Real,
        /// End of the pulse (s).
        t1: Real,
        /// Value during the pulse.
        on: Real,
        /// Value outside the pulse.
        off: Real,
    },
    /// Piecewise-linear interpolation of `(t, value)` points sorted by `t`, held
    /// constant beyond the first and last point.
    Table(Vec<(Real, Real)>),
}

impl TimeFunction {
    /// The largest magnitude the function takes at any time.
    pub fn max_abs(&self) -> Real {
        match self {
            TimeFunction::Constant(v) => v.abs(),
            TimeFunction::Pulse { on, off, .. } => on.abs().max(off.abs()),
            TimeFunction::Table(points) => points.iter().map(|p| p.1.abs()).fold(0.0, Real::max),
        }
    }

    /// The value at time `t`.
    pub fn eval(&self, t: Real) -> Real {
        match self {
            TimeFunction::Constant(v) => *v,
            TimeFunction::Pulse { t0, t1, on, off } => {
                if t >= *t0 && t < *t1 {
                    *on
                } else {
                    *off
                }
            }
            TimeFunction::Table(points) => {
                let Some(first) = points.first() else {
                    return 0.0;
                };
                if t <= first.0 {
                    return first.1;
                }
                for w in points.windows(2) {
                    let (ta, va) = w[0];
                    let (tb, vb) = w[1];
                    if t <= tb {
                        let s = if tb > ta { (t - ta) / (tb - ta) } else { 1.0 };
                        return va + s * (vb - va);
                    }
                }
                points[points.len() - 1].1
            }
        }
    }

    /// Checks the function is well formed: finite values, `t0 < t1`, a non-empty table
    /// with strictly increasing times.
    pub fn validate(&self) -> Result<(), String> {
        let finite = |v: Real, what: &str| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(format!("{what} is {v}; expected a finite number"))
            }
        };
        match self {
            TimeFunction::Constant(v) => finite(*v, "constant value"),
            TimeFunction::Pulse { t0, t1, on, off } => {
                finite(*t0, "pulse t0")?;
                finite(*t1, "pulse t1")?;
                finite(*on, "pulse on")?;
                finite(*off, "pulse off")?;
                if t1 <= t0 {
                    return Err(format!(
                        "pulse t1 = {t1} is not after t0 = {t0}; expected t0 < t1"
                    ));
                }
                Ok(())
            }
            TimeFunction::Table(points) => {
                if points.is_empty() {
                    return Err("table is empty; expected at least one (t, value) point".into());
                }
                for (n, &(t, v)) in points.iter().enumerate() {
                    finite(t, &format!("table point {n} time"))?;
                    finite(v, &format!("table point {n} value"))?;
                }
                for (n, w) in points.windows(2).enumerate() {
                    if w[1].0 <= w[0].0 {
                        return Err(format!(
                            "table times must increase strictly; point {} (t = {}) follows t = {}",
                            n + 1,
                            w[1].0,
                            w[0].0
                        ));
                    }
                }
                Ok(())
            }
        }
    }
}

/// What a boundary patch does to the flow.
#[derive(Clone, Debug, PartialEq)]
pub enum PatchKind {
    /// Velocity zero (a fixed wall): normal and tangential components vanish.
    NoSlipWall,
    /// Zero normal velocity, zero tangential stress.
    FreeSlipWall,
    /// Prescribed normal speed into the domain (m/s), tangential velocity zero.
    VelocityInlet {
        /// Speed along the inward normal as a function of time (m/s). A flow with a
        /// void fraction ε reads it as superficial, the volume flux per area, and gives
        /// the face the interstitial speed / ε.
        speed: TimeFunction,
        /// Liquid fraction γ of the inflowing fluid (0 = gas, 1 = liquid).
        liquid_fraction: Real,
    },
    /// Fixed (gauge) pressure outside; the normal velocity follows from it and backflow
    /// is allowed. Where the fluid leaves, the face holds the static pressure `p₀` and
    /// the tangential velocity has zero normal gradient; where fluid flows back in, it
    /// enters from rest at `p₀`, so the face holds the total-pressure value
    /// `p₀ − ½ρu_n²` (ρ of the backflow fluid) and the inflow has no tangential
    /// velocity (OpenFOAM's `totalPressure` and `pressureInletOutletVelocity`; the flow
    /// solver applies the face-wise part, the mesh rules give the kind-wise one).
    PressureOutlet {
        /// Pressure `p₀` of the fluid outside the patch, at rest (Pa).
        pressure: Real,
        /// Liquid fraction γ of fluid that flows back in (0 = gas).
        backflow_liquid_fraction: Real,
    },
    /// The side is joined to its opposite side; both must be periodic in full.
    Periodic,
}

impl PatchKind {
    /// Short name as written in scene files.
    pub fn name(&self) -> &'static str {
        match self {
            PatchKind::NoSlipWall => "NoSlipWall",
            PatchKind::FreeSlipWall => "FreeSlipWall",
            PatchKind::VelocityInlet { .. } => "VelocityInlet",
            PatchKind::PressureOutlet { .. } => "PressureOutlet",
            PatchKind::Periodic => "Periodic",
        }
    }
}

/// A rectangle of boundary faces on one side, in cell indices of the side's two
/// tangential axes (in the order of [`Axis::others`]): `lo[t] ≤ index < hi[t]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Patch {
    /// Name used in messages and output.
    pub name: String,
    /// The side the patch lies on.
    pub side: Side,
    /// First covered cell index along each tangential axis.
    pub lo: [usize; 2],
    /// One past the last covered cell index along each tangential axis.
    pub hi: [usize; 2],
    /// What the patch does.
    pub kind: PatchKind,
}

impl Patch {
    /// A patch covering the whole of `side`.
    pub fn whole(grid: &Grid, name: impl Into<String>, side: Side, kind: PatchKind) -> Patch {
        let [a, b] = side.axis().others();
        Patch {
            name: name.into(),
            side,
            lo: [0, 0],
            hi: [grid.n(a), grid.n(b)],
            kind,
        }
    }

    /// Whether the boundary face at tangential cell indices `t` belongs to the patch.
    #[inline]
    pub fn covers(&self, t: [usize; 2]) -> bool {
        t[0] >= self.lo[0] && t[0] < self.hi[0] && t[1] >= self.lo[1] && t[1] < self.hi[1]
    }

    /// Number of boundary faces covered.
    pub fn face_count(&self) -> usize {
        (self.hi[0] - self.lo[0]) * (self.hi[1] - self.lo[1])
    }

    /// Area of the patch (m²).
    pub fn area(&self, grid: &Grid) -> Real {
        self.face_count() as Real * grid.face_area(self.side.axis())
    }
}

/// The boundary of a grid: a default kind per side plus patches that override it.
#[derive(Clone, Debug, PartialEq)]
pub struct Boundaries {
    defaults: [PatchKind; 6],
    patches: Vec<Patch>,
    /// For each side, the face-indexed map to a patch number (`None`: side default).
    lookup: [Vec<Option<u32>>; 6],
    dims: [[usize; 2]; 6],
}

impl Boundaries {
    /// Every side a no-slip wall.
    pub fn walls(grid: &Grid) -> Boundaries {
        Boundaries::new(
            grid,
            std::array::from_fn(|_| PatchKind::NoSlipWall),
            Vec::new(),
        )
        .expect("plain walls are always valid")
    }

    /// Boundaries from a default kind for each side (in [`Side::ALL`] order) and a list
    /// of patches. Errors when a patch lies outside its side, two patches overlap, a
    /// periodic side is not matched by a periodic opposite side, a patch sits on a
    /// periodic side. The sides of a flat axis take any kind: no stencil reaches them.
    pub fn new(
        grid: &Grid,
        defaults: [PatchKind; 6],
        patches: Vec<Patch>,
    ) -> Result<Boundaries, MeshError> {
        let mut lookup: [Vec<Option<u32>>; 6] = Default::default();
        let mut dims = [[0usize; 2]; 6];
        for side in Side::ALL {
            let [a, b] = side.axis().others();
            let d = [grid.n(a), grid.n(b)];
            dims[side as usize] = d;
            lookup[side as usize] = vec![None; d[0] * d[1]];
        }
        for side in Side::ALL {
            let periodic = matches!(defaults[side as usize], PatchKind::Periodic);
            let opposite = matches!(defaults[side.opposite() as usize], PatchKind::Periodic);
            if periodic != opposite {
                return Err(MeshError::InvalidBoundary(format!(
                    "side {} is periodic but {} is not; expected both sides of a periodic pair periodic",
                    if periodic {
                        side.name()
                    } else {
                        side.opposite().name()
                    },
                    if periodic {
                        side.opposite().name()
                    } else {
                        side.name()
                    },
                )));
            }
        }
        for (p, patch) in patches.iter().enumerate() {
            let s = patch.side as usize;
            let d = dims[s];
            if matches!(patch.kind, PatchKind::Periodic) {
                return Err(MeshError::InvalidBoundary(format!(
                    "patch '{}' is Periodic; periodicity applies to whole sides, set the default of {} and {} to Periodic instead",
                    patch.name,
                    patch.side.name(),
                    patch.side.opposite().name()
                )));
            }
            if matches!(defaults[s], PatchKind::Periodic) {
                return Err(MeshError::InvalidBoundary(format!(
                    "patch '{}' ({}) lies on the periodic side {}; expected no patches on a periodic side",
                    patch.name,
                    patch.kind.name(),
                    patch.side.name()
                )));
            }
            for (t, &dt) in d.iter().enumerate() {
                if patch.lo[t] >= patch.hi[t] || patch.hi[t] > dt {
                    let axis = patch.side.axis().others()[t];
                    return Err(MeshError::InvalidBoundary(format!(
                        "patch '{}' spans cells {}..{} along {} on side {}; expected a non-empty range within 0..{}",
                        patch.name,
                        patch.lo[t],
                        patch.hi[t],
                        axis.name(),
                        patch.side.name(),
                        dt
                    )));
                }
            }
            for u in patch.lo[0]..patch.hi[0] {
                for v in patch.lo[1]..patch.hi[1] {
                    let slot = &mut lookup[s][u + d[0] * v];
                    if let Some(q) = *slot {
                        return Err(MeshError::InvalidBoundary(format!(
                            "patches '{}' and '{}' overlap on side {}; expected disjoint patches",
                            patches[q as usize].name,
                            patch.name,
                            patch.side.name()
                        )));
                    }
                    *slot = Some(p as u32);
                }
            }
            if let PatchKind::VelocityInlet { speed, .. } = &patch.kind {
                speed.validate().map_err(|e| {
                    MeshError::InvalidBoundary(format!("patch '{}' speed: {e}", patch.name))
                })?;
            }
        }
        Ok(Boundaries {
            defaults,
            patches,
            lookup,
            dims,
        })
    }

    /// Whether these boundaries were built for a grid with the cell counts of `grid`.
    pub fn fits(&self, grid: &Grid) -> bool {
        Side::ALL.iter().all(|&side| {
            let [a, b] = side.axis().others();
            self.dims[side as usize] == [grid.n(a), grid.n(b)]
        })
    }

    /// The patches, in the order given.
    pub fn patches(&self) -> &[Patch] {
        &self.patches
    }

    /// The default kind of `side`.
    pub fn default_kind(&self, side: Side) -> &PatchKind {
        &self.defaults[side as usize]
    }

    /// Whether `side` (and so its opposite) is periodic.
    pub fn is_periodic(&self, side: Side) -> bool {
        matches!(self.defaults[side as usize], PatchKind::Periodic)
    }

    /// Whether the axis is periodic.
    pub fn is_periodic_axis(&self, axis: Axis) -> bool {
        self.is_periodic(Side::new(axis, false))
    }

    /// The kind of the boundary face of `side` at tangential cell indices `t`.
    #[inline]
    pub fn kind_at(&self, side: Side, t: [usize; 2]) -> &PatchKind {
        let s = side as usize;
        match self.lookup[s][t[0] + self.dims[s][0] * t[1]] {
            Some(p) => &self.patches[p as usize].kind,
            None => &self.defaults[s],
        }
    }

    /// The patch of the boundary face of `side` at tangential indices `t`, if any.
    #[inline]
    pub fn patch_at(&self, side: Side, t: [usize; 2]) -> Option<&Patch> {
        let s = side as usize;
        self.lookup[s][t[0] + self.dims[s][0] * t[1]].map(|p| &self.patches[p as usize])
    }
}
