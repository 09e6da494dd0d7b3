//! The figures a case reports: a value, its unit, its reference and its pass window.

use serde::Serialize;

/// What a metric's window rests on, so a reader of the report knows what a pass means.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// Against an analytic solution or published reference data (an experiment, a
    /// benchmark computation, a correlation), within the reference's own uncertainty or
    /// the discretisation error it allows.
    Reference,
    /// A conservation law or an exact invariant (volume, mass, momentum, energy, the
    /// particle count, the bounds of γ), to round-off or to a stated physical budget.
    Conservation,
    /// An observed order of convergence, log(e_coarse / e_fine) / log(h_coarse / h_fine),
    /// against the scheme's formal order.
    Order,
    /// Against this code's own earlier figures (a stored run, a measured value), to catch
    /// a change rather than to validate.
    Regression,
    /// Reported for information only: no window.
    Information,
}

/// One figure of a case, with its reference and pass window.
#[derive(Clone, Debug, Serialize)]
pub struct Metric {
    /// What is measured, e.g. `observed-order` or `rel-error-max`.
    pub name: String,
    /// The measured value.
    pub value: f64,
    /// Unit of `value` (`"1"` for dimensionless).
    pub unit: String,
    /// The reference figure, when there is one.
    pub reference: Option<f64>,
    /// Lowest passing value, if bounded below.
    pub lower: Option<f64>,
    /// Highest passing value, if bounded above.
    pub upper: Option<f64>,
    /// `lower ≤ value ≤ upper` (and `value` finite).
    pub pass: bool,
    /// Citation of the reference, or the formula it comes from.
    pub source: String,
    /// What the window rests on.
    pub kind: Kind,
}

impl Metric {
    /// A metric of `kind` with no pass window yet (it passes when finite).
    pub fn new(
        kind: Kind,
        name: impl Into<String>,
        value: f64,
        unit: impl Into<String>,
        source: impl Into<String>,
    ) -> Metric {
        let mut m = Metric {
            name: name.into(),
            value,
            unit: unit.into(),
            reference: None,
            lower: None,
            upper: None,
            pass: false,
            source: source.into(),
            kind,
        };
        m.update_pass();
        m
    }

    /// Sets the reference figure.
    pub fn reference(mut self, r: f64) -> Metric {
        self.reference = Some(r);
        self
    }

    /// Sets the lowest passing value (an order of convergence, say).
    pub fn lower(mut self, l: f64) -> Metric {
        self.lower = Some(l);
        self.update_pass();
        self
    }

    /// Sets the highest passing value (a relative error, say).
    pub fn upper(mut self, u: f64) -> Metric {
        self.upper = Some(u);
        self.update_pass();
        self
    }

    /// A figure reported for information only: it always passes when finite, and
    /// says so by having no window.
    pub fn info(
        name: impl Into<String>,
        value: f64,
        unit: impl Into<String>,
        source: impl Into<String>,
    ) -> Metric {
        Metric::new(Kind::Information, name, value, unit, source)
    }

    fn update_pass(&mut self) {
        self.pass = self.value.is_finite()
            && self.lower.is_none_or(|l| self.value >= l)
            && self.upper.is_none_or(|u| self.value <= u);
    }
}
