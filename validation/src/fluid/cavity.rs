//! The lid-driven cavity at Re 100 (and 1000) to steady state, against the centre-line
//! velocities of Ghia, Ghia & Shin (1982).

use super::*;

/// The table of Ghia, Ghia & Shin (1982), see the file's header.
pub(super) const GHIA: &str = include_str!("../../ghia1982_cavity.csv");

/// Ghia's points for a component (`"u"` or `"v"`) and Reynolds number: (coordinate, value).
pub(super) fn ghia(component: &str, re: u32) -> Result<Vec<(f64, f64)>, String> {
    let table = Table::parse("ghia1982_cavity.csv", GHIA)?;
    let re = re.to_string();
    let out = table
        .rows()
        .iter()
        .filter(|r| r[0] == component && r[1] == re)
        .map(|r| table.point(r, 2, 3))
        .collect::<Result<Vec<_>, _>>()?;
    if out.is_empty() {
        return Err(format!("no Ghia data for {component} at Re {re}"));
    }
    Ok(out)
}

pub(super) struct CavityRun {
    u_line: Vec<(f64, f64)>,
    w_line: Vec<(f64, f64)>,
    steps: u64,
    time: f64,
    residual: f64,
    seconds: f64,
}

/// Unit cavity, lid speed 1 m/s along +x at z = 1, ν = 1/Re; runs to steady state.
pub(super) fn run_cavity(n: usize, re: f64) -> Result<CavityRun, String> {
    let g = Grid::from_extent([0.0; 3], [1.0, 1.0 / n as f64, 1.0], [n, 1, n])
        .map_err(|e| e.to_string())?;
    let b = Boundaries::walls(&g);
    let mut wall = [[0.0; 3]; 6];
    wall[Side::ZMax as usize] = [1.0, 0.0, 0.0];
    let params = FlowParams {
        wall_velocity: wall,
        pressure: SolveParams {
            rel_tolerance: 1e-8,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    };
    let fluid = Fluid {
        density: 1.0,
        viscosity: 1.0 / re,
    };
    let mut flow = FlowModel::new(&g, b, fluid, params).map_err(|e| e.to_string())?;
    let start = Instant::now();
    let tolerance = 1e-5;
    let mut residual = f64::INFINITY;
    let t_max = 400.0;
    while flow.time() < t_max {
        let dt = flow.max_dt().min().min(0.05);
        let info = flow
            .step(dt, &Forcing::default())
            .map_err(|e| e.to_string())?;
        // Steady: the largest acceleration, in units of U²/L, below the tolerance.
        residual = info.max_acceleration;
        if flow.time() > 1.0 && residual < tolerance {
            break;
        }
    }
    if residual >= tolerance {
        return Err(format!(
            "cavity {n}² Re {re} not steady at t = {t_max}: residual {residual:e}"
        ));
    }
    let u = &flow.velocity().x;
    let w = &flow.velocity().z;
    let mid = (n / 2) as isize;
    let mut u_line = vec![(0.0, 0.0)];
    for k in 0..n {
        u_line.push((g.centre_coordinate(Axis::Z, k), u.get(mid, 0, k as isize)));
    }
    u_line.push((1.0, 1.0));
    let mut w_line = vec![(0.0, 0.0)];
    for i in 0..n {
        w_line.push((g.centre_coordinate(Axis::X, i), w.get(i as isize, 0, mid)));
    }
    w_line.push((1.0, 0.0));
    Ok(CavityRun {
        u_line,
        w_line,
        steps: flow.steps(),
        time: flow.time(),
        residual,
        seconds: start.elapsed().as_secs_f64(),
    })
}

pub(super) fn cavity(mode: Mode) -> Result<Outcome, String> {
    // 0.02 of the lid speed at 128² (the project's target window); the quick 64² run meets it too.
    let runs: &[(usize, u32, f64)] = match mode {
        Mode::Quick => &[(64, 100, 0.02)],
        Mode::Full => &[(128, 100, 0.02), (128, 1000, 0.02)],
    };
    let mut metrics = Vec::new();
    let mut charts = Vec::new();
    let source = "Ghia, Ghia & Shin (1982), J. Comput. Phys. 48:387, Tables I–II";
    for &(n, re, window) in runs {
        let run = run_cavity(n, re as f64)?;
        let mut reference_u = ghia("u", re)?;
        let mut reference_v = ghia("v", re)?;
        reference_u.sort_by(|a, b| a.0.total_cmp(&b.0));
        reference_v.sort_by(|a, b| a.0.total_cmp(&b.0));
        let dev_u = reference_u
            .iter()
            .map(|&(z, v)| (interp(&run.u_line, z) - v).abs())
            .fold(0.0, f64::max);
        let dev_w = reference_v
            .iter()
            .map(|&(x, v)| (interp(&run.w_line, x) - v).abs())
            .fold(0.0, f64::max);
        let tag = format!("re{re}-{n}");
        metrics.push(
            Metric::new(
                Kind::Reference,
                format!("{tag}-max-dev-u"),
                dev_u,
                "U_lid",
                source,
            )
            .reference(0.0)
            .upper(window),
        );
        metrics.push(
            Metric::new(
                Kind::Reference,
                format!("{tag}-max-dev-v"),
                dev_w,
                "U_lid",
                source,
            )
            .reference(0.0)
            .upper(window),
        );
        metrics.push(Metric::info(
            format!("{tag}-steps"),
            run.steps as f64,
            "1",
            "steps to steady state",
        ));
        metrics.push(Metric::info(
            format!("{tag}-time"),
            run.time,
            "L/U",
            "time to steady state",
        ));
        metrics.push(Metric::info(
            format!("{tag}-residual"),
            run.residual,
            "U²/L",
            "max |Δu|/Δt at the last step",
        ));
        metrics.push(Metric::info(
            format!("{tag}-wall"),
            run.seconds,
            "s",
            "wall time",
        ));
        charts.push(Chart {
            name: format!("cavity-{tag}-u"),
            title: format!("cavity Re {re}, {n}²: u along x = 0.5"),
            x_label: "z/L".into(),
            y_label: "u/U".into(),
            log: false,
            series: vec![
                Series {
                    label: "sluice-vof".into(),
                    points: run.u_line.clone(),
                    line: true,
                },
                Series {
                    label: "Ghia et al. 1982".into(),
                    points: reference_u.clone(),
                    line: false,
                },
            ],
        });
        charts.push(Chart {
            name: format!("cavity-{tag}-v"),
            title: format!("cavity Re {re}, {n}²: w along z = 0.5"),
            x_label: "x/L".into(),
            y_label: "w/U".into(),
            log: false,
            series: vec![
                Series {
                    label: "sluice-vof".into(),
                    points: run.w_line.clone(),
                    line: true,
                },
                Series {
                    label: "Ghia et al. 1982".into(),
                    points: reference_v.clone(),
                    line: false,
                },
            ],
        });
    }
    Ok(Outcome { metrics, charts })
}
