//! `cargo xtask compare OLD.json NEW.json [--tol T] [--ignore GLOB]...`: the figures that
//! moved between two validation reports (`target/validation/report.json`), case by case.
//!
//! A metric is matched by its case's name, its own name and, where a case reports
//! several metrics of one name, their order. Its value, reference and window bounds are
//! compared; a figure moved when it differs at all (JSON keeps every bit of an `f64`, so
//! a tolerance of 0 is a bitwise comparison), and moved beyond the tolerance when its
//! relative change |new − old| / |old| exceeds `tol`. A figure that was zero and is not,
//! or that became or stopped being non-finite (written `null`), changed by an infinite
//! amount. The cases' wall times are not figures and are not compared; metrics that are
//! timings (a case's `wall-time`, a solver's seconds) can be left out with `--ignore`,
//! a glob (see `glob.rs`) on `case: metric`, e.g. `--ignore '*wall*'`.

use serde_json::Value;
use std::collections::BTreeMap;

/// One figure that differs between the reports.
#[derive(Clone, Debug, PartialEq)]
pub struct Moved {
    /// `case: metric (field)`, e.g. `mesh/laplacian-order: observed-order (value)`.
    pub what: String,
    /// The old figure (`None`: not finite).
    pub old: Option<f64>,
    /// The new figure (`None`: not finite).
    pub new: Option<f64>,
    /// |new − old| / |old| (infinite when only one is finite, or `old` is 0).
    pub relative: f64,
}

/// What two reports disagree on.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Differences {
    /// Figures that moved, in the order of the old report.
    pub moved: Vec<Moved>,
    /// Cases or metrics in one report only, and verdicts that changed.
    pub unmatched: Vec<String>,
}

impl Differences {
    /// Whether the reports agree within `tol`: nothing unmatched and no figure moved by
    /// more than `tol` relative.
    pub fn within(&self, tol: f64) -> bool {
        self.unmatched.is_empty() && self.moved.iter().all(|m| m.relative <= tol)
    }
}

/// The metrics of each case of a report, keyed by `(metric name, occurrence)`.
type Metrics<'a> = BTreeMap<(String, usize), &'a Value>;

fn cases(report: &Value) -> Result<Vec<(String, &Value)>, String> {
    let cases = report["cases"]
        .as_array()
        .ok_or("not a validation report: no \"cases\" array")?;
    cases
        .iter()
        .map(|c| {
            let name = c["name"].as_str().ok_or("a case without a \"name\"")?;
            Ok((name.to_string(), c))
        })
        .collect()
}

fn metrics(case: &Value) -> Vec<((String, usize), &Value)> {
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    case["metrics"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|m| {
            let name = m["name"].as_str().unwrap_or_default().to_string();
            let n = seen.entry(name.clone()).or_default();
            *n += 1;
            ((name, *n), m)
        })
        .collect()
}

fn label((name, n): &(String, usize)) -> String {
    if *n == 1 {
        name.clone()
    } else {
        format!("{name} #{n}")
    }
}

/// The relative change from `old` to `new`, infinite where only one is finite or `old`
/// is zero and `new` is not; zero where both are equal or both are non-finite.
pub fn relative_change(old: Option<f64>, new: Option<f64>) -> f64 {
    match (old, new) {
        (Some(a), Some(b)) if a == b => 0.0,
        (Some(a), Some(b)) if a != 0.0 => ((b - a) / a).abs(),
        (None, None) => 0.0,
        _ => f64::INFINITY,
    }
}

/// Every difference between the reports `old` and `new`, leaving out the metrics for
/// which `ignored("case: metric")` holds.
pub fn compare(
    old: &Value,
    new: &Value,
    ignored: impl Fn(&str) -> bool,
) -> Result<Differences, String> {
    let old_cases = cases(old).map_err(|e| format!("OLD: {e}"))?;
    let new_cases = cases(new).map_err(|e| format!("NEW: {e}"))?;
    let new_by_name: BTreeMap<&str, &Value> =
        new_cases.iter().map(|(n, c)| (n.as_str(), *c)).collect();
    let mut d = Differences::default();
    for (name, oc) in &old_cases {
        let Some(nc) = new_by_name.get(name.as_str()) else {
            d.unmatched.push(format!("case {name}: in OLD only"));
            continue;
        };
        if oc["pass"] != nc["pass"] {
            d.unmatched
                .push(format!("case {name}: pass {} → {}", oc["pass"], nc["pass"]));
        }
        if oc["error"] != nc["error"] {
            d.unmatched.push(format!(
                "case {name}: error {} → {}",
                oc["error"], nc["error"]
            ));
        }
        let new_metrics: Metrics = metrics(nc).into_iter().collect();
        let old_metrics = metrics(oc);
        for (key, om) in &old_metrics {
            if ignored(&format!("{name}: {}", key.0)) {
                continue;
            }
            let Some(nm) = new_metrics.get(key) else {
                d.unmatched
                    .push(format!("case {name}: metric {} in OLD only", label(key)));
                continue;
            };
            for field in ["value", "reference", "lower", "upper"] {
                let (a, b) = (om[field].as_f64(), nm[field].as_f64());
                if om[field] == nm[field] && a == b {
                    continue;
                }
                d.moved.push(Moved {
                    what: format!("{name}: {} ({field})", label(key)),
                    old: a,
                    new: b,
                    relative: relative_change(a, b),
                });
            }
            if om["pass"] != nm["pass"] {
                d.unmatched.push(format!(
                    "case {name}: metric {} pass {} → {}",
                    label(key),
                    om["pass"],
                    nm["pass"]
                ));
            }
        }
        let old_keys: Vec<&(String, usize)> = old_metrics.iter().map(|(k, _)| k).collect();
        for key in new_metrics
            .keys()
            .filter(|k| !old_keys.contains(k) && !ignored(&format!("{name}: {}", k.0)))
        {
            d.unmatched
                .push(format!("case {name}: metric {} in NEW only", label(key)));
        }
    }
    let old_names: Vec<&str> = old_cases.iter().map(|(n, _)| n.as_str()).collect();
    for (name, _) in new_cases
        .iter()
        .filter(|(n, _)| !old_names.contains(&n.as_str()))
    {
        d.unmatched.push(format!("case {name}: in NEW only"));
    }
    Ok(d)
}

/// Runs `compare OLD.json NEW.json [--tol T]`: prints the differences and returns
/// whether the reports agree within the tolerance.
pub fn run(args: &[String]) -> Result<bool, String> {
    let mut files = Vec::new();
    let mut tol = 0.0;
    let mut ignore = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--tol" => {
                let v = it
                    .next()
                    .ok_or("--tol needs a relative tolerance, e.g. --tol 1e-12")?;
                tol = v
                    .parse::<f64>()
                    .ok()
                    .filter(|t| t.is_finite() && *t >= 0.0)
                    .ok_or_else(|| {
                        format!("--tol {v}: expected a finite relative tolerance ≥ 0, e.g. 1e-12")
                    })?;
            }
            "--ignore" => ignore.push(
                it.next()
                    .ok_or("--ignore needs a glob on 'case: metric', e.g. --ignore '*wall*'")?
                    .clone(),
            ),
            f if !f.starts_with('-') => files.push(f.to_string()),
            other => return Err(format!("compare: unknown argument '{other}'")),
        }
    }
    let [old, new] = files.as_slice() else {
        return Err("compare needs two reports: compare OLD.json NEW.json [--tol T]".into());
    };
    let read = |path: &str| -> Result<Value, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
        serde_json::from_str(&text).map_err(|e| format!("{path}: {e}"))
    };
    let d = compare(&read(old)?, &read(new)?, |m| {
        ignore.iter().any(|g| crate::glob::matches(g, m))
    })?;
    for m in &d.moved {
        let show = |v: Option<f64>| v.map_or("non-finite".to_string(), |v| format!("{v:e}"));
        println!(
            "{}{}: {} → {} (relative change {:.3e})",
            if m.relative > tol { "MOVED " } else { "moved " },
            m.what,
            show(m.old),
            show(m.new),
            m.relative
        );
    }
    for u in &d.unmatched {
        println!("DIFFERS {u}");
    }
    let beyond = d.moved.iter().filter(|m| m.relative > tol).count();
    println!(
        "{} figure(s) moved, {beyond} beyond a relative tolerance of {tol:e}; {} case(s), metric(s) or verdict(s) differ",
        d.moved.len(),
        d.unmatched.len()
    );
    Ok(d.within(tol))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn report(cases: Value) -> Value {
        json!({ "commit": "c", "mode": "quick", "cases": cases })
    }

    #[test]
    fn identical_reports_agree_bitwise_and_wall_times_are_ignored() {
        let a = report(
            json!([{ "name": "mesh/x", "pass": true, "error": null, "wall_s": 1.0,
            "metrics": [{ "name": "order", "value": 1.9812345678901234, "reference": 2.0,
                "lower": 1.9, "upper": null, "pass": true }] }]),
        );
        let mut b = a.clone();
        b["cases"][0]["wall_s"] = json!(7.5);
        let d = compare(&a, &b, |_| false).unwrap();
        assert_eq!(d, Differences::default());
        assert!(d.within(0.0));
    }

    #[test]
    fn a_one_ulp_move_is_reported_and_a_tolerance_admits_it() {
        let v = 0.1f64;
        let next = f64::from_bits(v.to_bits() + 1);
        let case = |x: f64| {
            report(json!([{ "name": "dem/y", "pass": true, "error": null,
                "metrics": [{ "name": "e", "value": x, "reference": null, "lower": null,
                    "upper": 1.0, "pass": true }] }]))
        };
        let d = compare(&case(v), &case(next), |_| false).unwrap();
        assert_eq!(d.moved.len(), 1, "{d:?}");
        assert_eq!(d.moved[0].what, "dem/y: e (value)");
        // One unit in the last place of 0.1 is 2^-56 / 0.1 ≈ 1.39e-16 relative.
        assert!(
            (d.moved[0].relative - 1.3878e-16).abs() < 1e-19,
            "{:e}",
            d.moved[0].relative
        );
        assert!(!d.within(0.0));
        assert!(d.within(1e-15));
        let skipped = compare(&case(v), &case(next), |m| m == "dem/y: e").unwrap();
        assert_eq!(skipped, Differences::default());
    }

    #[test]
    fn cases_metrics_and_verdicts_in_one_report_only_are_listed() {
        let a = report(json!([
            { "name": "a", "pass": true, "error": null,
              "metrics": [{ "name": "m", "value": 1.0, "pass": true },
                          { "name": "m", "value": 2.0, "pass": true }] },
            { "name": "gone", "pass": true, "error": null, "metrics": [] }
        ]));
        let b = report(json!([
            { "name": "a", "pass": false, "error": null,
              "metrics": [{ "name": "m", "value": 1.0, "pass": true },
                          { "name": "k", "value": null, "pass": false }] },
            { "name": "added", "pass": true, "error": null, "metrics": [] }
        ]));
        let d = compare(&a, &b, |_| false).unwrap();
        assert!(d.moved.is_empty(), "{d:?}");
        assert_eq!(
            d.unmatched,
            vec![
                "case a: pass true → false",
                "case a: metric m #2 in OLD only",
                "case a: metric k in NEW only",
                "case gone: in OLD only",
                "case added: in NEW only",
            ]
        );
        assert!(!d.within(f64::INFINITY));
    }

    #[test]
    fn non_finite_and_zero_figures_move_infinitely() {
        assert_eq!(relative_change(Some(0.0), Some(1e-300)), f64::INFINITY);
        assert_eq!(relative_change(None, Some(1.0)), f64::INFINITY);
        assert_eq!(relative_change(None, None), 0.0);
        assert_eq!(relative_change(Some(2.0), Some(2.5)), 0.25);
    }
}
