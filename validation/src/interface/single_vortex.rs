//! The single vortex (LeVeque 1996; T = 8, disc R = 0.15 at (0.5, 0.75)): the shape
//! error E1 after the flow reverses, against isoAdvector's (Scheufler & Roenby 2019).

use super::*;

/// isoAdvector's single-vortex shape errors (E1 = Σ|α − α_exact|V, T = 8, max Courant
/// 0.5): `validation/vof_single_vortex_T8_isoAdvector_TwoPhaseFlow.csv`, from
/// repository DLR-RY/TwoPhaseFlow, `testsuite/advection/test-vortexShearedDisc/
/// expected_results.csv` (regression values of that code; Roenby et al. 2016,
/// Scheufler & Roenby 2019, J. Comput. Phys. 383:1–23; source in the file's header).
pub(super) const ISO_ADVECTOR: &str =
    include_str!("../../vof_single_vortex_T8_isoAdvector_TwoPhaseFlow.csv");

pub(super) const ISO_SOURCE: &str = "isoAdvector (DLR-RY/TwoPhaseFlow test-vortexShearedDisc expected_results.csv; Scheufler & Roenby 2019 JCP 383)";

pub(super) fn iso_advector(reconstruction: &str) -> Result<Vec<(f64, f64)>, String> {
    let table = Table::parse(
        "vof_single_vortex_T8_isoAdvector_TwoPhaseFlow.csv",
        ISO_ADVECTOR,
    )?;
    table
        .rows()
        .iter()
        .filter(|r| r[0] == reconstruction)
        .map(|r| table.point(r, 1, 2))
        .collect()
}

/// The single vortex (T = 8, disc R = 0.15 at (0.5, 0.75), Courant 0.5) on `n × n`
/// cells, run with each scheme of [`schemes`] in its order (geometric, algebraic).
/// The single vortex's time stepping: the reference's (TwoPhaseFlow's
/// `test-vortexShearedDisc`: `adjustTimeStep yes`, `maxAlphaCo 0.5`, `maxDeltaT 0.05`).
/// The flux follows cos(πt/T), so the steps lengthen as it slows.
pub(crate) const VORTEX_STEPPING: Stepping = Stepping::Adaptive { max_dt: 0.05 };

/// The single-vortex runs at N = `n`: `(label, result)` for the geometric scheme with
/// ELVIRA normals (`geometric`), with LVIRA normals (`geometric-lvira`) and the algebraic
/// scheme (`algebraic`), each with [`VORTEX_STEPPING`].
pub(crate) fn single_vortex_runs(n: usize) -> Result<Vec<(&'static str, RunResult)>, String> {
    let period = 8.0;
    let psi = |x: f64, z: f64| (PI * x).sin().powi(2) * (PI * z).sin().powi(2) / PI;
    let g = grid(n)?;
    let b = Boundaries::walls(&g);
    let base = stream_flux(&g, psi);
    let gamma0 = disc(&g, [0.5, 0.75], 0.15);
    let [geo, alg] = schemes(&g)?;
    let lvira = GeometricScheme::new(
        &g,
        GeometricParams {
            normal: NormalMethod::Lvira,
            ..GeometricParams::default()
        },
    )
    .map_err(|e| e.to_string())?;
    let mut ss: [(&'static str, Box<dyn InterfaceScheme>); 3] = [
        ("geometric", geo),
        ("geometric-lvira", Box::new(lvira)),
        ("algebraic", alg),
    ];
    let dt = step_limit(&base, 0.5, &[ss[0].1.as_ref(), ss[2].1.as_ref()]);
    let mut out = Vec::new();
    for (label, scheme) in ss.iter_mut() {
        let r = run(
            scheme.as_mut(),
            &gamma0,
            &b,
            &base,
            |t| (PI * t / period).cos(),
            period,
            dt,
            VORTEX_STEPPING,
        )?;
        out.push((*label, r));
    }
    Ok(out)
}

pub(super) fn single_vortex(mode: Mode) -> Result<Outcome, String> {
    let sizes: &[usize] = match mode {
        Mode::Quick => &[32, 64],
        Mode::Full => &[32, 64, 128],
    };
    let iso = iso_advector("isoAlpha")?;
    let rdf = iso_advector("plicRDF")?;
    let at = |v: &[(f64, f64)], n: usize| v.iter().find(|p| p.0 == n as f64).map(|p| p.1);
    let mut metrics = Vec::new();
    let mut series: [Vec<(f64, f64)>; 3] = [Vec::new(), Vec::new(), Vec::new()];
    for &n in sizes {
        for (s, (name, r)) in single_vortex_runs(n)?.into_iter().enumerate() {
            let tag = format!("{name}-{n}");
            let source = format!(
                "E1 = Σ|γ(T) − γ(0)|h², T = 8, the reference's steps (Courant ½Σ|φ|Δt/V ≤ 0.5, Δt ≤ 0.05, ×1.2 at most: {} steps); {}",
                r.steps,
                match s {
                    0 => "PLIC with ELVIRA normals (2-D), Weymouth–Yue split".to_string(),
                    1 => "PLIC with LVIRA normals (2-D), Weymouth–Yue split".to_string(),
                    _ => "compression C_γ = 1 + MULES".to_string(),
                }
            );
            let reference = match (at(&iso, n), at(&rdf, n)) {
                (Some(a), Some(b)) => Some(a.min(b)),
                _ => None,
            };
            // The project's target: E1 ≤ min(isoAlpha, plicRDF) at 64² and 128², on the
            // reference's time stepping. LVIRA meets it (7.81e-3 against 8.16e-3 at 64²,
            // 1.395e-3 against 1.469e-3 at 128²); the margin at 64² is of the order of
            // the figure's sensitivity — a 12-step instead of 24-step LVIRA search moves
            // it by 4 % — so the window is the target itself, not a tighter one. ELVIRA
            // (8.12e-3, 1.551e-3: 6 % over isoAlpha at 128²) keeps its regression guard
            // of 1.1 × isoAlpha. On uniform steps (the 1,329 and 2,660 steps of the
            // Courant limit at t = 0) ELVIRA gave 9.64e-3 and 1.558e-3.
            let target = s == 1 && n >= 64;
            let guard = s == 0 && n >= 64;
            let iso_n = at(&iso, n);
            let source = match reference {
                Some(_) if target => format!(
                    "{source}; reference and window: min(isoAlpha, plicRDF) (the target); {ISO_SOURCE}"
                ),
                Some(_) if guard => format!(
                    "{source}; reference: min(isoAlpha, plicRDF) (the target); window: ≤ 1.1 × isoAlpha at this N; {ISO_SOURCE}"
                ),
                Some(_) => format!("{source}; reference: min(isoAlpha, plicRDF), {ISO_SOURCE}"),
                None => source,
            };
            let mut m = Metric::new(Kind::Reference, format!("{tag}-E1"), r.e1, "1", source);
            if let Some(r) = reference {
                m = m.reference(r);
                if target {
                    m = m.upper(r);
                }
            }
            if let (true, Some(a)) = (guard, iso_n) {
                m = m.upper(1.1 * a);
            }
            metrics.push(m);
            metrics.extend(run_metrics(&tag, &r));
            series[s].push((n as f64, r.e1));
        }
    }
    for (s, name) in ["geometric", "geometric-lvira", "algebraic"]
        .iter()
        .enumerate()
    {
        for w in series[s].windows(2) {
            let order = (w[0].1 / w[1].1).ln() / (w[1].0 / w[0].0).ln();
            let mut m = Metric::new(
                Kind::Order,
                format!("{name}-order-{}-{}", w[0].0, w[1].0),
                order,
                "1",
                "observed order log(E1 coarse / E1 fine) / log 2",
            );
            if s < 2 && w[0].0 >= 64.0 {
                // isoAdvector's own orders are 2.7 (isoAlpha) and 1.8 (plicRDF) there.
                m = m.lower(1.0);
            }
            metrics.push(m);
        }
    }
    let max_n = *sizes.last().unwrap_or(&64) as f64;
    let refs = |v: &[(f64, f64)]| v.iter().filter(|p| p.0 <= max_n).copied().collect();
    let chart = Chart {
        name: "single-vortex-e1".into(),
        title: "single vortex, T = 8: E1 against N".into(),
        x_label: "cells across the domain N".into(),
        y_label: "E1 = Σ|γ − γ_exact| h²".into(),
        log: true,
        series: [
            scheme_series(&[series[0].clone(), series[2].clone()]),
            vec![
                Series {
                    label: "geometric (PLIC, Lvira, WY split)".into(),
                    points: series[1].clone(),
                    line: true,
                },
                Series {
                    label: "isoAdvector isoAlpha".into(),
                    points: refs(&iso),
                    line: false,
                },
                Series {
                    label: "isoAdvector plicRDF".into(),
                    points: refs(&rdf),
                    line: false,
                },
            ],
        ]
        .concat(),
    };
    Ok(Outcome {
        metrics,
        charts: vec![chart],
    })
}
