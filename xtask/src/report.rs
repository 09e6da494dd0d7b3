//! The validation report: `report.json` (machine-readable) and `report.md`.

use serde::Serialize;
use sluice_validation::{Kind, Metric, Mode};
use std::fmt::Write as _;
use std::path::Path;

/// The result of one case.
#[derive(Clone, Debug, Serialize)]
pub struct CaseReport {
    /// `group/case`.
    pub name: String,
    /// What the case shows.
    pub description: String,
    /// Wall-clock time of the case (s).
    pub wall_s: f64,
    /// Whether every metric passed and the case ran.
    pub pass: bool,
    /// Why the case could not run, if it could not.
    pub error: Option<String>,
    /// The figures.
    pub metrics: Vec<Metric>,
    /// Chart files, relative to the report folder.
    pub charts: Vec<String>,
}

/// The whole report.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// The commit measured.
    pub commit: String,
    /// `quick` or `full`.
    pub mode: Mode,
    /// Every case run.
    pub cases: Vec<CaseReport>,
}

impl Report {
    /// Whether every case passed.
    pub fn pass(&self) -> bool {
        self.cases.iter().all(|c| c.pass)
    }

    /// Writes `report.json` and `report.md` into `dir` (each to a temporary name, then
    /// renamed, so a reader never sees half a report).
    pub fn write(&self, dir: &Path) -> Result<(), String> {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let json = serde_json::to_string_pretty(self).map_err(|e| e.to_string())?;
        write_atomic(&dir.join("report.json"), json.as_bytes())?;
        write_atomic(&dir.join("report.md"), self.markdown().as_bytes())?;
        Ok(())
    }

    /// The Markdown page.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let passed = self.cases.iter().filter(|c| c.pass).count();
        let _ = writeln!(s, "# sluice validation report\n");
        let _ = writeln!(
            s,
            "Commit `{}`, mode `{}`: **{passed} of {} cases pass**.\n",
            self.commit,
            match self.mode {
                Mode::Quick => "quick",
                Mode::Full => "full",
            },
            self.cases.len()
        );
        let _ = writeln!(s, "| case | result | wall [s] |\n|---|---|---|");
        for c in &self.cases {
            let _ = writeln!(
                s,
                "| `{}` | {} | {:.2} |",
                c.name,
                verdict(c.pass),
                c.wall_s
            );
        }
        for c in &self.cases {
            let _ = writeln!(
                s,
                "\n## `{}` — {}\n\n{}\n",
                c.name,
                verdict(c.pass),
                c.description
            );
            if let Some(e) = &c.error {
                let _ = writeln!(s, "**The case could not run:** {e}\n");
            }
            if !c.metrics.is_empty() {
                let _ = writeln!(
                    s,
                    "| metric | value | unit | reference | window | kind | pass | source |\n|---|---|---|---|---|---|---|---|"
                );
                for m in &c.metrics {
                    let _ = writeln!(
                        s,
                        "| {} | {} | {} | {} | {} | {} | {} | {} |",
                        m.name,
                        num(m.value),
                        m.unit,
                        m.reference.map(num).unwrap_or_else(|| "—".into()),
                        window(m.lower, m.upper),
                        kind(m.kind),
                        if m.pass { "yes" } else { "**no**" },
                        m.source.replace('|', "\\|")
                    );
                }
            }
            for chart in &c.charts {
                let _ = writeln!(s, "\n![{chart}]({chart})");
            }
        }
        s
    }
}

fn verdict(pass: bool) -> &'static str {
    if pass { "pass" } else { "**FAIL**" }
}

fn kind(k: Kind) -> &'static str {
    match k {
        Kind::Reference => "reference",
        Kind::Conservation => "conservation",
        Kind::Order => "order",
        Kind::Regression => "regression",
        Kind::Information => "information",
    }
}

fn num(v: f64) -> String {
    if v == 0.0 || (1e-3..1e5).contains(&v.abs()) {
        format!("{v:.6}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    } else {
        format!("{v:.4e}")
    }
}

fn window(lower: Option<f64>, upper: Option<f64>) -> String {
    match (lower, upper) {
        (Some(l), Some(u)) => format!("[{}, {}]", num(l), num(u)),
        (Some(l), None) => format!("≥ {}", num(l)),
        (None, Some(u)) => format!("≤ {}", num(u)),
        (None, None) => "info".into(),
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let tmp = path.with_extension(format!(
        "{}.tmp{}",
        path.extension().and_then(|e| e.to_str()).unwrap_or(""),
        std::process::id()
    ));
    std::fs::write(&tmp, bytes).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_has_the_documented_shape() {
        let report = Report {
            commit: "abc".into(),
            mode: Mode::Quick,
            cases: vec![CaseReport {
                name: "mesh/x".into(),
                description: "d".into(),
                wall_s: 0.5,
                pass: false,
                error: None,
                metrics: vec![
                    Metric::new(Kind::Order, "order", 1.95, "1", "formula").lower(1.9),
                    Metric::new(Kind::Reference, "rel-error", 2e-9, "1", "ref")
                        .reference(0.0)
                        .upper(1e-9),
                ],
                charts: vec![],
            }],
        };
        let v: serde_json::Value =
            serde_json::from_str(&serde_json::to_string(&report).unwrap()).unwrap();
        assert_eq!(v["commit"], "abc");
        assert_eq!(v["mode"], "quick");
        let m = &v["cases"][0]["metrics"];
        assert_eq!(v["cases"][0]["wall_s"], 0.5);
        assert_eq!(m[0]["pass"], true);
        assert_eq!(m[0]["lower"], 1.9);
        assert!(m[0]["upper"].is_null());
        assert!(m[0]["reference"].is_null());
        assert_eq!(m[1]["pass"], false);
        assert_eq!(m[1]["unit"], "1");
        assert_eq!(m[1]["source"], "ref");
        assert_eq!(m[0]["kind"], "order");
        assert_eq!(m[1]["kind"], "reference");
        assert!(
            report
                .markdown()
                .contains("| order | 1.95 | 1 | — | ≥ 1.9 | order | yes | formula |"),
            "{}",
            report.markdown()
        );
        assert!(!report.pass());
        assert!(report.markdown().contains("**FAIL**"));
    }

    #[test]
    fn non_finite_values_fail() {
        assert!(
            !Metric::new(Kind::Reference, "x", f64::NAN, "1", "s")
                .upper(1.0)
                .pass
        );
        assert_eq!(Metric::info("x", 3.0, "1", "s").kind, Kind::Information);
        assert!(!Metric::info("x", f64::INFINITY, "1", "s").pass);
        assert!(Metric::info("x", 3.0, "1", "s").pass);
    }
}
