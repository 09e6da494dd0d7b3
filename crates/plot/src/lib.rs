//! Charts of (x, y) series drawn to PNG: the validation and benchmark reports of
//! `cargo xtask` and the summary of a `sluice` run.
//!
//! A [`Chart`] is plain data (a title, axis labels, linear or log–log axes and its
//! [`Series`]); [`draw`] renders it with plotters into a 900 × 600 PNG. The text uses an
//! embedded font (DejaVu Sans, `assets/DejaVuSans-LICENSE.txt`), so drawing needs no
//! system fontconfig or freetype.
//!
//! ```no_run
//! use sluice_plot::{Chart, Series, draw};
//!
//! let chart = Chart {
//!     name: "front".into(),
//!     title: "surge front".into(),
//!     x_label: "t [s]".into(),
//!     y_label: "x [m]".into(),
//!     log: false,
//!     series: vec![Series {
//!         label: "computed".into(),
//!         points: vec![(0.0, 0.1), (0.1, 0.2), (0.2, 0.35)],
//!         line: true,
//!     }],
//! };
//! draw(&chart, std::path::Path::new("front.png")).unwrap();
//! ```

mod draw;

pub use draw::draw;

use serde::Serialize;

/// A chart: named series of (x, y) points on linear or log–log axes.
#[derive(Clone, Debug, Serialize)]
pub struct Chart {
    /// File stem of the PNG, unique among the charts written into one folder.
    pub name: String,
    /// Chart title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Plot both axes logarithmically (points with x ≤ 0 or y ≤ 0 are left out).
    pub log: bool,
    /// The series: label, points, and whether to draw it as a line (else markers).
    pub series: Vec<Series>,
}

/// One series of a [`Chart`].
#[derive(Clone, Debug, Serialize)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points (x, y); non-finite points are left out when drawing.
    pub points: Vec<(f64, f64)>,
    /// Draw as a line through markers (true) or as crosses only (false, for reference
    /// data).
    pub line: bool,
}
