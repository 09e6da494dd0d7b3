//! PNG charts with plotters, rendered with an embedded font so they need no system
//! fontconfig or freetype (DejaVu Sans, see `assets/DejaVuSans-LICENSE.txt`).

use crate::Chart;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The font is a fixed, known-good asset; a failure here would be a broken
        // build, reported when drawing text.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

const COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// Draws `chart` into the PNG file `path` (900 × 600 pixels).
///
/// The axes span the finite points of every series with a margin of 5 % (x) and 8 % (y)
/// of the range on linear axes, and a factor of 1.5 (x) and 2 (y) on log axes; line series
/// are drawn with a marker at each point, the others as crosses. An `Err` says why the
/// chart could not be drawn: no plottable point, or the backend's error (the file could
/// not be written).
pub fn draw(chart: &Chart, path: &Path) -> Result<(), String> {
    register_font();
    let points = chart.series.iter().flat_map(|s| s.points.iter());
    let finite: Vec<(f64, f64)> = points
        .filter(|(x, y)| x.is_finite() && y.is_finite() && (!chart.log || (*x > 0.0 && *y > 0.0)))
        .copied()
        .collect();
    if finite.is_empty() {
        return Err(format!("chart {} has no plottable points", chart.name));
    }
    let (mut x0, mut x1, mut y0, mut y1) = finite.iter().fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), &(x, y)| (a.min(x), b.max(x), c.min(y), d.max(y)),
    );
    if chart.log {
        x0 /= 1.5;
        x1 *= 1.5;
        y0 /= 2.0;
        y1 *= 2.0;
    } else {
        let px = 0.05 * (x1 - x0).max(1e-12 * x1.abs().max(1.0));
        let py = 0.08 * (y1 - y0).max(1e-12 * y1.abs().max(1.0));
        x0 -= px;
        x1 += px;
        y0 -= py;
        y1 += py;
    }
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    if chart.log {
        let mut c = ChartBuilder::on(&root)
            .caption(&chart.title, ("sans-serif", 24))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(80)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(|e| e.to_string())?;
        c.configure_mesh()
            .x_desc(&chart.x_label)
            .y_desc(&chart.y_label)
            .y_label_formatter(&|v| format!("{v:.1e}"))
            .x_label_formatter(&|v| format!("{v:.2e}"))
            .draw()
            .map_err(|e| e.to_string())?;
        draw_series(&mut c, chart)?;
    } else {
        let mut c = ChartBuilder::on(&root)
            .caption(&chart.title, ("sans-serif", 24))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        c.configure_mesh()
            .x_desc(&chart.x_label)
            .y_desc(&chart.y_label)
            .draw()
            .map_err(|e| e.to_string())?;
        draw_series(&mut c, chart)?;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

fn draw_series<'a, DB, CT>(c: &mut ChartContext<'a, DB, CT>, chart: &Chart) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate<From = (f64, f64)>,
{
    for (n, s) in chart.series.iter().enumerate() {
        let colour = COLOURS[n % COLOURS.len()];
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .filter(|(x, y)| {
                x.is_finite() && y.is_finite() && (!chart.log || (*x > 0.0 && *y > 0.0))
            })
            .copied()
            .collect();
        if s.line {
            c.draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(&s.label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
            c.draw_series(pts.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                .map_err(|e| e.to_string())?;
        } else {
            c.draw_series(
                pts.iter()
                    .map(|&p| Cross::new(p, 5, colour.stroke_width(2))),
            )
            .map_err(|e| e.to_string())?
            .label(&s.label)
            .legend(move |(x, y)| Cross::new((x + 10, y), 5, colour.stroke_width(2)));
        }
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Series;

    #[test]
    fn draws_a_log_chart_with_the_embedded_font() {
        let dir = std::env::temp_dir().join(format!("sluice-chart-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.png");
        let chart = Chart {
            name: "c".into(),
            title: "error against h".into(),
            x_label: "h [m]".into(),
            y_label: "L2 error [1]".into(),
            log: true,
            series: vec![Series {
                label: "second order".into(),
                points: vec![(0.1, 1e-2), (0.05, 2.5e-3), (0.025, 6.25e-4)],
                line: true,
            }],
        };
        draw(&chart, &path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        assert!(
            bytes.len() > 5_000,
            "a chart with text and lines, got {} bytes",
            bytes.len()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
