//! The centroid, exact-overlap and smoothed void fractions: the solid volume conserved
//! with the floor on random beds, and ε(t) of a bead crossing a face.

use super::*;

pub(super) const METHODS: [(&str, VoidFractionMethod); 3] = [
    ("centroid", VoidFractionMethod::Centroid),
    ("exact overlap", VoidFractionMethod::ExactOverlap),
    ("smoothed", VoidFractionMethod::Smoothed { bandwidth: 2e-3 }),
];

pub(super) fn void_fraction(mode: Mode) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    let h = 1e-3;
    let n = if mode == Mode::Quick { 10 } else { 20 };
    let g = Grid::from_extent([0.0; 3], [n as f64 * h; 3], [n; 3]).map_err(e)?;
    // A dense random bed (solid fraction ≈ 0.5, beads 0.6-1.2 cells, some touching the
    // walls), so the floor ε_min = 0.4 is active in many cells.
    let mut seed = 7;
    let (mut centres, mut radii) = (Vec::new(), Vec::new());
    let target = 0.5 * (n as f64 * h).powi(3);
    let mut solid = 0.0;
    while solid < target {
        let r = (0.3 + 0.3 * uniform(&mut seed)) * h;
        let c = Vec3::new(
            uniform(&mut seed) * n as f64 * h,
            uniform(&mut seed) * n as f64 * h,
            uniform(&mut seed) * n as f64 * h,
        );
        centres.push(c);
        radii.push(r);
        solid += 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    }
    let vc = g.cell_volume();
    for (name, method) in METHODS {
        let mut ex = ParticleExchange::with_method(method, 0.4).map_err(e)?;
        let mut eps = CellField::filled(&g, 1.0);
        let info = ex.update(&centres, &radii, &mut eps).map_err(e)?;
        let held: f64 = eps.par_sum(|_, v| (1.0 - v) * vc);
        let err = (held - info.solid_volume).abs() / info.solid_volume;
        out.metrics.push(
            Metric::new(
                Kind::Conservation,
                format!("{name}: volume error"),
                err,
                "1",
                "Σ(1 − ε)V against the beads' volume in the domain; round-off of O(10⁴) sums",
            )
            .upper(1e-12),
        );
        out.metrics.push(Metric::info(
            format!("{name}: volume moved by the floor"),
            info.moved_volume / info.solid_volume,
            "1",
            "share of the solid the floor ε_min = 0.4 moved to cells with room",
        ));
    }
    // One bead of 0.8 cells crossing the face x = 5h along x in 400 steps of h/200.
    let r = 0.4 * h;
    let steps = 400;
    let vp = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let mut series = Vec::new();
    for (name, method) in METHODS {
        let mut ex = ParticleExchange::with_method(method, 0.3).map_err(e)?;
        let mut eps = CellField::filled(&g, 1.0);
        let mut points = Vec::new();
        let mut largest: f64 = 0.0;
        let mut last = None;
        for s in 0..=steps {
            let x = 4.0 * h + s as f64 * 2.0 * h / steps as f64;
            let c = Vec3::new(x, 5.5 * h, 5.5 * h);
            ex.update(&[c], &[r], &mut eps).map_err(e)?;
            let value = eps.get(4, 5, 5);
            if let Some(prev) = last {
                let jump: f64 = value - prev;
                largest = largest.max(jump.abs());
            }
            last = Some(value);
            points.push((x / h, value));
        }
        // The largest change of ε between positions h/200 apart, in units of the whole
        // bead's share V_p/V_cell: 1 for a jump, about (h/200)·(dε/dx) for a continuous ε.
        let jump = largest / (vp / vc);
        let m = Metric::new(
            Kind::Reference,
            format!("{name}: largest ε step"),
            jump,
            "V_p/V_cell",
            "ε of the cell the bead leaves, between positions h/200 apart",
        );
        out.metrics.push(if name == "centroid" {
            // The centroid method jumps by the whole bead when its centre crosses.
            m.lower(0.999).upper(1.001)
        } else {
            // Continuous: at most the slope of a bead's overlap (≤ 2r·πr²/V_p = 1.5/r
            // per unit length) over h/200: 1.5 h/(200 r) = 0.019 of the bead.
            m.upper(0.02)
        });
        series.push(Series {
            label: name.to_string(),
            points,
            line: true,
        });
    }
    out.charts.push(Chart {
        name: "crossing".into(),
        title: "ε of a cell as a bead of 0.8 cells crosses its face".into(),
        x_label: "bead centre x/h".into(),
        y_label: "ε of cell 4".into(),
        log: false,
        series,
    });
    Ok(out)
}
