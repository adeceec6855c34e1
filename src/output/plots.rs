//! SVG plots: a sweep in the style of the seed's figures E.8-E.12 (pressure drops, axial force and
//! damping against relative velocity), the overlay of several sweeps (E.24), and FRF magnitudes on
//! a logarithmic axis (A.3-A.4, B.3-B.5, C.3-C.6). Each file is drawn into a temporary sibling and
//! renamed into place.

use plotters::coord::combinators::{LogCoord, WithKeyPoints};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One named line of (x, y) points.
pub struct Series {
    /// Legend label (empty: no legend entry, a continuation of the series before).
    pub label: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
    /// Per point, true when its solve did not converge (drawn as a large cross); empty when all
    /// did.
    pub unconverged: Vec<bool>,
    /// A line without markers (a fit drawn through many points).
    pub line_only: bool,
    /// No line between neighbouring points on opposite sides of x = 0: a sweep's two
    /// directions, where nothing was solved at rest.
    pub gap_at_zero: bool,
}

const COLOURS: [RGBColor; 6] = [BLUE, RED, GREEN, MAGENTA, CYAN, BLACK];

/// What a plot marks besides its series: vertical lines (the isolation frequency) and ringed
/// points (the notch), each with its legend label.
#[derive(Debug, Clone, Default)]
pub struct Marks {
    /// (x, label) of each vertical line.
    pub lines: Vec<(f64, String)>,
    /// ((x, y), label) of each ringed point.
    pub points: Vec<((f64, f64), String)>,
    /// ([x_start, x_end], label) of each shaded band (an x range where an input is
    /// extrapolated); one legend entry per distinct label.
    pub bands: Vec<([f64; 2], String)>,
}

/// Grey of the shaded bands: light enough that the curves over it stay legible.
const BAND_SHADE: f64 = 0.18;

/// Most numbered ticks on an axis of the 800x560 canvas: about 27 pixels apart on the plot's
/// 440-pixel height, nearly three times the labels' 10-pixel font.
const MAX_LOG_LABELS: usize = 16;

/// A tick label as a reader writes the number: `20000`, not `20000.0`; `0.25`; `2e-5` and `3e6`
/// outside 1e-3..1e5, where a plain number would run to many digits.
pub fn tick_label(v: f64) -> String {
    let a = v.abs();
    let trim = |t: String| {
        if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t
        }
    };
    if v == 0.0 {
        "0".to_string()
    } else if !(1e-3..1e5).contains(&a) {
        let t = format!("{v:.2e}");
        let (m, e) = t.split_once('e').unwrap_or((&t, "0"));
        format!("{}e{e}", trim(m.to_string()))
    } else {
        // Six decimals hold every tick of an axis within 1e-3..1e5 and hide float noise.
        trim(format!("{v:.6}"))
    }
}

/// [`tick_label`] of a tick on a linear axis spanning `span`: a tick a billionth of the span from
/// zero is zero (the axis' own float noise, `6.94e-18` for 0 on a -0.05..0.05 axis).
fn linear_tick_label(v: f64, span: f64) -> String {
    tick_label(if v.abs() < 1e-9 * span.abs() { 0.0 } else { v })
}

/// A logarithmic axis over [lo, hi] with the ticks of [`log_ticks`].
fn log_axis(lo: f64, hi: f64) -> WithKeyPoints<LogCoord<f64>> {
    let (labelled, light) = log_ticks(lo, hi);
    (lo..hi)
        .log_scale()
        .with_key_points(labelled)
        .with_light_points(light)
}

/// Ticks of a logarithmic axis over [lo, hi] (lo > 0): the numbered ones, the densest of the
/// mantissa sets 1-9, 1-2-3-5, 1-2-5, 1-3 and 1 (then every n-th decade) that gives at most
/// [`MAX_LOG_LABELS`] numbers, and a light line at every mantissa 1-9 when those are not too many.
pub fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let within = |v: &f64| *v >= lo * (1.0 - 1e-9) && *v <= hi * (1.0 + 1e-9);
    let decades = |every: i32| -> Vec<f64> {
        let (a, b) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        (a..=b)
            .filter(|e| e.rem_euclid(every) == 0)
            .map(|e| 10f64.powi(e))
            .collect()
    };
    let ticks = |mantissas: &[f64], every: i32| -> Vec<f64> {
        decades(every)
            .iter()
            .flat_map(|d| mantissas.iter().map(move |m| m * d))
            .filter(within)
            .collect()
    };
    let all: Vec<f64> = (1..=9).map(f64::from).collect();
    let sets: [&[f64]; 5] = [
        &all,
        &[1.0, 2.0, 3.0, 5.0],
        &[1.0, 2.0, 5.0],
        &[1.0, 3.0],
        &[1.0],
    ];
    let mut labelled = Vec::new();
    'dense: for every in 1..=100 {
        for set in sets
            .iter()
            .filter(|_| every == 1)
            .chain(std::iter::once(&sets[4]))
        {
            labelled = ticks(set, every);
            if labelled.len() <= MAX_LOG_LABELS {
                break 'dense;
            }
        }
    }
    if labelled.len() < 2 {
        labelled = vec![lo, hi];
    }
    let light = ticks(&all, 1);
    let light = if light.len() <= 8 * MAX_LOG_LABELS {
        light
    } else {
        Vec::new()
    };
    (labelled, light)
}

/// Height of a legend of `entries` lines as a fraction of the plot area (about 440 of the 560
/// pixels; a line of the legend takes about 20, its frame 12).
fn legend_height(entries: usize) -> f64 {
    ((20 * entries + 12) as f64 / 440.0).clamp(0.12, 0.6)
}

/// Lines of the legend of `series` with `marks`: one per labelled series, per mark and per
/// distinct band label, and one for the unconverged points' crosses.
fn legend_entries(series: &[Series], marks: &Marks) -> usize {
    let mut bands: Vec<&str> = marks.bands.iter().map(|b| b.1.as_str()).collect();
    bands.sort_unstable();
    bands.dedup();
    let crosses = series.iter().any(|s| s.unconverged.iter().any(|u| *u));
    let labelled = series.iter().filter(|s| !s.label.is_empty()).count();
    labelled + marks.lines.len() + marks.points.len() + bands.len() + usize::from(crosses)
}

/// Where the legend goes, and the headroom it needs: the corner whose box (40 % of the width,
/// [`legend_height`] of the height) no curve crosses, in the axes' own scaling (`to_unit` maps a
/// point to [0, 1]^2); when every corner holds data, the upper right with the fraction of the
/// height to add above the data so that the box covers none of it.
fn legend_place(
    series: &[Series],
    entries: usize,
    to_unit: impl Fn((f64, f64)) -> Option<(f64, f64)>,
) -> (SeriesLabelPosition, f64) {
    let (w, h) = (0.4, legend_height(entries));
    let corners = [
        (
            SeriesLabelPosition::UpperRight,
            (1.0 - w, 1.0),
            (1.0 - h, 1.0),
        ),
        (SeriesLabelPosition::UpperLeft, (0.0, w), (1.0 - h, 1.0)),
        (SeriesLabelPosition::LowerRight, (1.0 - w, 1.0), (0.0, h)),
        (SeriesLabelPosition::LowerLeft, (0.0, w), (0.0, h)),
    ];
    // Each curve sampled along its segments, so a sparse sweep's line across a corner counts.
    let samples: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| {
            let pts: Vec<(f64, f64)> = s.points.iter().copied().filter_map(&to_unit).collect();
            let segments: Vec<(f64, f64)> = pts
                .windows(2)
                .flat_map(|p| {
                    (0..16).map(move |k| {
                        let t = f64::from(k) / 16.0;
                        (
                            p[0].0 + t * (p[1].0 - p[0].0),
                            p[0].1 + t * (p[1].1 - p[0].1),
                        )
                    })
                })
                .collect();
            pts.into_iter().chain(segments)
        })
        .collect();
    let count = |(x0, x1): (f64, f64), (y0, y1): (f64, f64)| {
        samples
            .iter()
            .filter(|&&(x, y)| (x0..=x1).contains(&x) && (y0..=y1).contains(&y))
            .count()
    };
    match corners.into_iter().find(|(_, xs, ys)| count(*xs, *ys) == 0) {
        Some(c) => (c.0, 0.0),
        // A margin of 3 % between the data and the box.
        None => (SeriesLabelPosition::UpperRight, (h + 0.03).min(0.7)),
    }
}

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

/// Draws on an 800x560 white SVG canvas in a temporary sibling of `path`, then renames it;
/// with `--png` the same plot as a PNG beside it.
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
    super::write_atomic(path, svg.as_bytes())?;
    super::png::write_beside(&svg, &path.with_extension("png"))
}

/// A chart of this module: an SVG canvas with f64 axes, linear or logarithmic.
type Chart<'a, 'b, X, Y> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<X, Y>>;

/// Draws `series` as lines with markers (none for `line_only`), crosses on the unconverged points
/// under one "NOT converged" legend entry, leaving out the points `keep` refuses (log axes).
fn draw_marked_series<X, Y>(
    chart: &mut Chart<'_, '_, X, Y>,
    series: &[Series],
    keep: impl Fn(&(f64, f64)) -> bool,
) -> anyhow::Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    // An unlabelled series continues the one before it, in its colour.
    let mut colour_index = 0;
    for (i, s) in series.iter().enumerate() {
        if i > 0 && !s.label.is_empty() {
            colour_index += 1;
        }
        let colour = COLOURS[colour_index % COLOURS.len()];
        let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(&keep).collect();
        // The line in runs: broken between neighbours on opposite sides of x = 0 when asked.
        let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
        for p in &pts {
            match runs.last_mut() {
                Some(run) if !(s.gap_at_zero && run[run.len() - 1].0 * p.0 < 0.0) => run.push(*p),
                _ => runs.push(vec![*p]),
            }
        }
        for (k, run) in runs.into_iter().enumerate() {
            let drawn = chart.draw_series(LineSeries::new(run, colour.stroke_width(2)))?;
            if k == 0 && !s.label.is_empty() {
                drawn.label(s.label.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
            }
        }
        if !s.line_only {
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, colour.filled())))?;
        }
    }
    let flagged: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().zip(&s.unconverged))
        .filter(|(p, &bad)| bad && keep(p))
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
    Ok(())
}

/// Draws the legend in `corner`, over a translucent white box.
fn draw_legend<'b, X, Y>(
    chart: &mut Chart<'b, 'b, X, Y>,
    corner: SeriesLabelPosition,
) -> anyhow::Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    chart
        .configure_series_labels()
        .position(corner)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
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
    let (corner, head) = legend_place(
        series,
        legend_entries(series, &Marks::default()),
        |(x, y)| Some(((x - xa) / (xb - xa), (y - ya) / (yb - ya))),
    );
    let yb = ya + (yb - ya) / (1.0 - head);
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
            .x_label_formatter(&|v| linear_tick_label(*v, xb - xa))
            .y_label_formatter(&|v| linear_tick_label(*v, yb - ya))
            .draw()?;
        draw_marked_series(&mut chart, series, |_| true)?;
        draw_legend(&mut chart, corner)
    })
}

/// Writes an SVG plot with both axes logarithmic of `series` to `path` (a sweep's |dp| or c
/// against |x'|, where the low speeds would be squashed on linear axes); points with x <= 0 or
/// y <= 0 are left out, unconverged ones crossed.
pub fn loglog_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> anyhow::Result<()> {
    let positive = |p: &(f64, f64)| p.0 > 0.0 && p.1 > 0.0;
    let [x0, x1, y0, y1] = bounds(title, series, positive)?;
    let (xa, xb, ya, yb) = (x0 / 1.5, x1 * 1.5, y0 / 2.0, y1 * 2.0);
    let (lx, ly) = ((xb / xa).ln(), (yb / ya).ln());
    let (corner, head) = legend_place(
        series,
        legend_entries(series, &Marks::default()),
        |(x, y)| (x > 0.0 && y > 0.0).then(|| ((x / xa).ln() / lx, (y / ya).ln() / ly)),
    );
    let yb = ya * (yb / ya).powf(1.0 / (1.0 - head));
    atomic_svg(path, |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(90)
            .build_cartesian_2d(log_axis(xa, xb), log_axis(ya, yb))?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .light_line_style(BLACK.mix(0.06))
            .x_label_formatter(&|v| tick_label(*v))
            .y_label_formatter(&|v| tick_label(*v))
            .draw()?;
        draw_marked_series(&mut chart, series, positive)?;
        draw_legend(&mut chart, corner)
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
    log_plot_marked(path, title, x_label, y_label, series, &Marks::default())
}

/// [`log_plot`] with `marks`: dashed vertical lines and ringed points, in the legend.
pub fn log_plot_marked(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    marks: &Marks,
) -> anyhow::Result<()> {
    let [x0, x1, y0, y1] = bounds(title, series, |p| p.1 > 0.0)?;
    let (ya, yb) = (y0 / 2.0, y1 * 2.0);
    let ly = (yb / ya).ln();
    let (corner, head) = legend_place(series, legend_entries(series, marks), |(x, y)| {
        (y > 0.0).then(|| ((x - x0) / (x1 - x0), (y / ya).ln() / ly))
    });
    let yb = ya * (yb / ya).powf(1.0 / (1.0 - head));
    atomic_svg(path, |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(90)
            .build_cartesian_2d(x0..x1, log_axis(ya, yb))?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .x_labels(12)
            .light_line_style(BLACK.mix(0.06))
            .x_label_formatter(&|v| linear_tick_label(*v, x1 - x0))
            .y_label_formatter(&|v| tick_label(*v))
            .draw()?;
        // Bands first, so the curves lie over them.
        let mut labelled: Vec<&str> = Vec::new();
        for ([a, b], label) in &marks.bands {
            let (a, b) = (a.max(x0), b.min(x1));
            if a >= b {
                continue;
            }
            let shade = BLACK.mix(BAND_SHADE).filled();
            let drawn =
                chart.draw_series(std::iter::once(Rectangle::new([(a, ya), (b, yb)], shade)))?;
            if !labelled.contains(&label.as_str()) {
                labelled.push(label);
                drawn.label(label.clone()).legend(move |(lx, ly)| {
                    Rectangle::new([(lx, ly - 5), (lx + 20, ly + 5)], shade)
                });
            }
        }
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
        for (i, (x, label)) in marks.lines.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()].mix(0.7);
            // Dashes of a tenth of a decade, drawn as segments.
            let decades = (yb / ya).log10();
            let dash = 10f64.powf(decades / 60.0);
            let mut segments = Vec::new();
            let mut y = ya;
            while y < yb {
                segments.push(PathElement::new(
                    vec![(*x, y), (*x, (y * dash).min(yb))],
                    colour.stroke_width(1),
                ));
                y *= dash * dash;
            }
            chart
                .draw_series(segments)?
                .label(label.clone())
                .legend(move |(lx, ly)| {
                    PathElement::new(vec![(lx, ly - 6), (lx, ly + 6)], colour.stroke_width(2))
                });
        }
        for (i, (p, label)) in marks.points.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            chart
                .draw_series(std::iter::once(Circle::new(*p, 8, colour.stroke_width(2))))?
                .label(label.clone())
                .legend(move |(lx, ly)| Circle::new((lx + 10, ly), 5, colour.stroke_width(2)));
        }
        draw_legend(&mut chart, corner)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_written_as_a_reader_writes_the_numbers() {
        for (v, text) in [
            (20000.0, "20000"),
            (0.25, "0.25"),
            (0.1 + 0.2, "0.3"),
            (-0.01, "-0.01"),
            (0.0, "0"),
            (2e-5, "2e-5"),
            (3.5e6, "3.5e6"),
        ] {
            assert_eq!(tick_label(v), text);
        }
    }

    #[test]
    fn log_axes_are_numbered_between_decades_but_never_crowded() {
        // A sweep's 0.005-0.1 m/s: 1-2-5 within each decade at least.
        let (labels, light) = log_ticks(0.0033, 0.15);
        for v in [0.005, 0.01, 0.02, 0.05, 0.1] {
            assert!(
                labels.iter().any(|l| (l / v - 1.0).abs() < 1e-9),
                "{labels:?}"
            );
        }
        assert!(light.len() >= labels.len());
        // An FRF's seven decades: at most MAX_LOG_LABELS numbers, some between decades.
        let (labels, _) = log_ticks(1e-4, 1e3);
        assert!(
            labels.len() <= MAX_LOG_LABELS && labels.len() >= 7,
            "{labels:?}"
        );
        assert!(labels
            .iter()
            .any(|v| (v.log10() - v.log10().round()).abs() > 1e-6));
        // Forty decades: every n-th decade, still numbered.
        let (labels, _) = log_ticks(1e-20, 1e20);
        assert!((3..=MAX_LOG_LABELS).contains(&labels.len()), "{labels:?}");
        // Within one decade: every mantissa.
        assert_eq!(log_ticks(2.5, 8.5).0, vec![3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
    }
}
