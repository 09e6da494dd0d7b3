//! What a run writes, where and how often.

use serde::{Deserialize, Serialize};

use super::check::Checker;
use super::domain::Domain;

/// A cell field that can be written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum FieldName {
    /// Liquid fraction γ (1).
    LiquidFraction,
    /// Fluid velocity u (m/s), interpolated to cell centres.
    Velocity,
    /// Pressure p (Pa).
    Pressure,
    /// Void (fluid) fraction ε (1).
    VoidFraction,
    /// Mixture density ρ (kg/m³).
    Density,
    /// Mixture viscosity μ (Pa s).
    Viscosity,
    /// Interface curvature κ (1/m).
    Curvature,
    /// Fluid–particle force per unit volume on the fluid (N/m³).
    ParticleForce,
    /// Vorticity ∇×u (1/s).
    Vorticity,
}

impl FieldName {
    /// Name of the array in output files, e.g. `"liquid_fraction"`.
    pub fn array_name(self) -> &'static str {
        match self {
            FieldName::LiquidFraction => "liquid_fraction",
            FieldName::Velocity => "velocity",
            FieldName::Pressure => "pressure",
            FieldName::VoidFraction => "void_fraction",
            FieldName::Density => "density",
            FieldName::Viscosity => "viscosity",
            FieldName::Curvature => "curvature",
            FieldName::ParticleForce => "particle_force",
            FieldName::Vorticity => "vorticity",
        }
    }
}

/// A point where fields are sampled into a CSV series.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Probe {
    /// Name (a CSV column prefix): unique among the probes, without commas, double
    /// quotes or control characters (line breaks), which would break `probes.csv`.
    pub name: String,
    /// Location (m).
    pub point: [f64; 3],
}

fn default_dir() -> String {
    "output".into()
}
fn default_fields() -> Vec<FieldName> {
    vec![
        FieldName::LiquidFraction,
        FieldName::Velocity,
        FieldName::Pressure,
        FieldName::VoidFraction,
    ]
}

/// Output settings. Every field has a default.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Output directory; a relative path is relative to the directory of the scene
    /// file ([`crate::Scene::resolve_path`]). Default `"output"`.
    #[serde(default = "default_dir")]
    pub directory: String,
    /// Simulated time between outputs (s). Default 0.01.
    #[serde(default = "default_interval")]
    pub interval: f64,
    /// Cell fields to write. Default `[LiquidFraction, Velocity, Pressure,
    /// VoidFraction]`; fields a scene lacks (no liquid, no particles) are skipped.
    #[serde(default = "default_fields")]
    pub fields: Vec<FieldName>,
    /// Probes. Default none.
    #[serde(default)]
    pub probes: Vec<Probe>,
    /// Whether particle files are written. Default `true`.
    #[serde(default = "yes")]
    pub particles: bool,
    /// Simulated time between checkpoints (s). Default: none. Every run (particles, one
    /// fluid or two, or both coupled) writes `DIRECTORY/checkpoint/flow.ckpt`
    /// ([`crate::checkpoint`]) at the first output time at or after each multiple of it,
    /// and at the end, replacing the previous one atomically; `sluice run SCENE
    /// --restart` continues from it bit for bit.
    #[serde(default)]
    pub checkpoint_interval: Option<f64>,
    /// Whether VTK arrays are zlib-compressed. Default `true`.
    #[serde(default = "yes")]
    pub compress: bool,
}

fn default_interval() -> f64 {
    0.01
}
fn yes() -> bool {
    true
}

impl Default for Output {
    fn default() -> Self {
        Output {
            directory: default_dir(),
            interval: default_interval(),
            fields: default_fields(),
            probes: Vec::new(),
            particles: true,
            checkpoint_interval: None,
            compress: true,
        }
    }
}

/// Whether `ch` may stand in a CSV header name unquoted (RFC 4180: a comma, a double
/// quote or a line break would need quoting, which the series do not do).
fn csv_safe(ch: char) -> bool {
    !(ch == ',' || ch == '"' || ch.is_control())
}

impl Output {
    pub(crate) fn check(&self, c: &mut Checker, domain: &Domain) {
        if self.directory.trim().is_empty() {
            c.error("directory", "an empty path; expected an output directory");
        }
        c.positive("interval", self.interval, "output interval in s");
        if let Some(ci) = self.checkpoint_interval {
            c.positive("checkpoint_interval", ci, "checkpoint interval in s");
        }
        for (n, f) in self.fields.iter().enumerate() {
            if let Some(m) = self.fields[..n].iter().position(|g| g == f) {
                c.at("fields", |c| {
                    c.index(n, |c| {
                        c.error(
                            "",
                            format!("{f:?} also appears at fields[{m}]; expected each field once"),
                        )
                    })
                });
            }
        }
        c.at("probes", |c| {
            for (n, p) in self.probes.iter().enumerate() {
                c.index(n, |c| {
                    if p.name.trim().is_empty() {
                        c.error("name", "an empty name; expected a probe name");
                    } else if let Some(bad) = p.name.chars().find(|&ch| !csv_safe(ch)) {
                        c.error(
                            "name",
                            format!(
                                "{:?} holds {bad:?}, which would split or break its columns in probes.csv; expected a name without commas, quotes or control characters",
                                p.name
                            ),
                        );
                    }
                    if let Some(m) = self.probes[..n].iter().position(|q| q.name == p.name) {
                        c.error(
                            "name",
                            format!(
                                "{:?} is also the name of probes[{m}]; expected unique probe names (they name the columns of probes.csv)",
                                p.name
                            ),
                        );
                    }
                    if !domain.contains(p.point) {
                        c.error(
                            "point",
                            format!(
                                "{:?} m is outside the domain {:?}..{:?} m; expected a probe inside the domain",
                                p.point,
                                domain.origin,
                                domain.max_corner()
                            ),
                        );
                    }
                });
            }
        });
    }
}
