//! The registry of verification and validation cases, and the figures they report.
//!
//! A case is a function that runs a computation and returns [`Metric`]s. Each metric
//! carries its pass window, so the report says at a glance what was compared with what.

use serde::Serialize;

/// Whether the run is the CI subset or the full release set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// The subset that fits in CI (minutes on 2 cores).
    Quick,
    /// Everything, at every resolution.
    Full,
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
}

impl Metric {
    /// A metric with no pass window yet (it passes when finite).
    pub fn new(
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
        Metric::new(name, value, unit, source)
    }

    fn update_pass(&mut self) {
        self.pass = self.value.is_finite()
            && self.lower.is_none_or(|l| self.value >= l)
            && self.upper.is_none_or(|u| self.value <= u);
    }
}

/// A chart a case wants in the report: named series of (x, y) points.
#[derive(Clone, Debug, Serialize)]
pub struct Chart {
    /// File stem of the PNG, unique within the case.
    pub name: String,
    /// Chart title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Plot both axes logarithmically.
    pub log: bool,
    /// The series: label, points, and whether to draw it as a line (else markers).
    pub series: Vec<Series>,
}

/// One series of a [`Chart`].
#[derive(Clone, Debug, Serialize)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Draw as a line (true) or as markers (false, for reference data).
    pub line: bool,
}

/// What a case returns.
#[derive(Clone, Debug, Default)]
pub struct Outcome {
    /// The figures.
    pub metrics: Vec<Metric>,
    /// Charts for the report.
    pub charts: Vec<Chart>,
}

/// A registered case.
pub struct Case {
    /// Name, `group/case`, e.g. `mesh/laplacian-order`.
    pub name: &'static str,
    /// One line on what the case shows.
    pub description: &'static str,
    /// Whether the case belongs to the `--quick` subset.
    pub quick: bool,
    /// Runs the case. An `Err` is a case that could not run (it fails the report).
    pub run: fn(Mode) -> Result<Outcome, String>,
}

/// Every registered case, grouped by crate.
pub fn all_cases() -> Vec<Case> {
    let mut cases = Vec::new();
    cases.extend(crate::cases::mesh::cases());
    cases.extend(crate::cases::dem::cases());
    cases.extend(crate::cases::fluid::cases());
    cases.extend(crate::cases::interface::cases());
    cases.extend(crate::cases::interface_drop::cases());
    cases.extend(crate::cases::interface_bubble::cases());
    cases.extend(crate::cases::coupling::cases());
    cases.extend(crate::cases::coupling_fluidization::cases());
    cases.extend(crate::cases::coupling_settling::cases());
    cases.extend(crate::cases::coupling_stability::cases());
    cases.extend(crate::cases::coupling_wet::cases());
    cases.extend(crate::cases::case_dam_break::cases());
    cases.extend(crate::cases::case_collision::cases());
    cases.extend(crate::cases::case_spout::cases());
    cases
}
