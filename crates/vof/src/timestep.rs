//! Time-step limits: each component reports its own `max_dt`; the simulation takes the
//! minimum, bounded by a maximum and by the growth from the previous step.
//!
//! The flow reports two limits ([`crate::FlowModel::max_dt`]):
//!
//! * advective (Courant): `Δt ≤ C / Σ_a (max|u_a| / h_a)`, `C` = [`FlowParams::cfl`]
//!   (explicit TVD advection with forward Euler is stable for `C ≤ 1/2` per axis sum);
//! * viscous (explicit stress): `Δt ≤ 4S / max_f r_f`, `r_f` the Gershgorin bound of the
//!   viscous operator's row of velocity control volume `f` over its density
//!   ([`crate::momentum::viscous::viscous_rate`]), `S` = [`FlowParams::viscous_safety`]
//!   (`S ≤ 1/2`). For uniform fluid this is the classical `S / (2ν Σ_a h_a⁻²)`,
//!   `ν = μ/ρ`; at an interface between a viscous liquid and a light gas it is set by
//!   the gas control volumes whose edge viscosities carry the liquid's μ, which the
//!   cell-wise ν misses (a glycerol column under air blew up at the cell-wise bound).
//!
//! A step is chosen before it is taken from the state at its start, so a step never
//! breaks a limit it knew of; [`TimeStepControl`] adds the growth bound (Basilisk's
//! `dtnext`: at most ×[`TimeStepControl::growth`] per step).
//!
//! [`FlowParams::cfl`]: crate::FlowParams::cfl
//! [`FlowParams::viscous_safety`]: crate::FlowParams::viscous_safety

/// One component's largest stable time step (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DtLimit {
    /// Which limit, e.g. `"advective"`.
    pub name: &'static str,
    /// The step (s); `f64::INFINITY` when it does not bind (fluid at rest).
    pub dt: f64,
}

/// The flow's limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DtLimits {
    /// Courant limit.
    pub advective: DtLimit,
    /// Explicit viscous limit.
    pub viscous: DtLimit,
}

impl DtLimits {
    /// The limits as a slice-able array.
    pub fn all(&self) -> [DtLimit; 2] {
        [self.advective, self.viscous]
    }

    /// The smallest limit.
    pub fn min(&self) -> f64 {
        self.advective.dt.min(self.viscous.dt)
    }

    /// The binding limit.
    pub fn binding(&self) -> DtLimit {
        if self.advective.dt <= self.viscous.dt {
            self.advective
        } else {
            self.viscous
        }
    }
}

/// Picks each step from the limits of the components, a maximum and a growth bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeStepControl {
    /// Largest step (s).
    pub max_dt: f64,
    /// Largest ratio of a step to the previous one.
    pub growth: f64,
    previous: Option<f64>,
}

impl TimeStepControl {
    /// A controller with a maximum step (s) and growth ratio.
    pub fn new(max_dt: f64, growth: f64) -> TimeStepControl {
        TimeStepControl {
            max_dt,
            growth: growth.max(1.0),
            previous: None,
        }
    }

    /// The next step: the minimum of the limits, `max_dt` and `growth × previous`.
    /// Records it as the previous step.
    pub fn next(&mut self, limits: &[DtLimit]) -> f64 {
        let mut dt = self.max_dt;
        for l in limits {
            dt = dt.min(l.dt);
        }
        if let Some(p) = self.previous {
            dt = dt.min(p * self.growth);
        }
        self.previous = Some(dt);
        dt
    }

    /// The step last returned by [`TimeStepControl::next`].
    pub fn previous(&self) -> Option<f64> {
        self.previous
    }

    /// The controller with `previous` as the step last returned: a run restarted from a
    /// checkpoint keeps the growth bound of the run that wrote it.
    pub fn with_previous(mut self, previous: Option<f64>) -> TimeStepControl {
        self.previous = previous;
        self
    }
}
