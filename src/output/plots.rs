//! SVG plots: a sweep in the style of the seed's figures E.8-E.12 (pressure drops, axial force and
//! damping against relative velocity), the overlay of several sweeps (E.24), and FRF magnitudes on
//! a logarithmic axis (A.3-A.4, B.3-B.5, C.3-C.6). Each file is drawn into a temporary sibling and
//! renamed into place.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One named line of (x, y) points.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
    /// Per point, true when its solve did not converge (drawn as a large cross); empty when all
    /// did.
    pub unconverged: Vec<bool>,
}

const COLOURS: [RGBColor; 6] = [BLUE, RED, GREEN, MAGENTA, CYAN, BLACK];

/// [x_min, x_max, y_min, y_max] of the points kept by `keep`; an error when there are none or one
/// is not finite.
fn bounds(
    title: &str,
    series: &[Series],
    keep: impl Fn(&(f64, f64)) -> bool,
) -> anyhow::Result<[f64; 4]> {
    let all: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().copied())
        .filter(|p| keep(p))
        .collect();
    if all.is_empty() || all.iter().any(|p| !(p.0.is_finite() && p.1.is_finite())) {
        anyhow::bail!("plot {title}: no points or a non-finite point");
    }
    Ok(all.iter().fold(
        [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, p| [b[0].min(p.0), b[1].max(p.0), b[2].min(p.1), b[3].max(p.1)],
    ))
}

/// Draws on an 800x560 white SVG canvas in a temporary sibling of `path`, then renames it.
fn atomic_svg(
    path: &Path,
    draw: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 560)).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    super::write_atomic(path, svg.as_bytes())
}

/// Writes an SVG line plot with markers of `series` to `path`.
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> anyhow::Result<()> {
    let [x0, x1, y0, y1] = bounds(title, series, |_| true)?;
    let pad = |lo: f64, hi: f64| {
        let span = (hi - lo).abs().max(1e-12 * hi.abs().max(1.0));
        (lo.min(0.0).min(lo - 0.05 * span), hi + 0.05 * span)
    };
    let (xa, xb) = pad(x0, x1);
    let (ya, yb) = pad(y0, y1);
    atomic_svg(path, |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(80)
            .build_cartesian_2d(xa..xb, ya..yb)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .draw()?;
        for (i, s) in series.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            chart
                .draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    colour.stroke_width(2),
                ))?
                .label(s.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
            chart.draw_series(s.points.iter().map(|&p| Circle::new(p, 4, colour.filled())))?;
        }
        let flagged: Vec<(f64, f64)> = series
            .iter()
            .flat_map(|s| s.points.iter().zip(&s.unconverged))
            .filter(|(_, &bad)| bad)
            .map(|(p, _)| *p)
            .collect();
        if !flagged.is_empty() {
            chart
                .draw_series(
                    flagged
                        .iter()
                        .map(|&p| Cross::new(p, 9, BLACK.stroke_width(3))),
                )?
                .label("NOT converged")
                .legend(|(x, y)| Cross::new((x + 10, y), 6, BLACK.stroke_width(3)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })
}

/// Writes an SVG plot with a logarithmic y axis (FRF magnitudes) of `series` to `path`; points
/// with y <= 0 are left out.
pub fn log_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> anyhow::Result<()> {
    let [x0, x1, y0, y1] = bounds(title, series, |p| p.1 > 0.0)?;
    atomic_svg(path, |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(90)
            .build_cartesian_2d(x0..x1, (y0 / 2.0..y1 * 2.0).log_scale())?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()?;
        for (i, s) in series.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(|p| p.1 > 0.0).collect();
            chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(2)))?
                .label(s.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })
}
