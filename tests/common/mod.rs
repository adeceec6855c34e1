//! Shared helpers of the integration tests: load shipped cases; measurements come from the
//! library's validation module so tests and `portdamp validate` measure the same way.
#![allow(dead_code)]

use portdamp::case::Case;
#[allow(unused_imports)]
pub use portdamp::validate::measure::{axis_cells, axis_pressure_gradient};

/// Reads and validates a shipped case file from `cases/`.
pub fn case(file: &str) -> Case {
    let path = format!("{}/cases/{file}", env!("CARGO_MANIFEST_DIR"));
    Case::from_toml(&std::fs::read_to_string(&path).expect("case file")).expect("valid case")
}

/// Relative difference `(a - b) / b`.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b) / b
}

/// A fresh, empty scratch directory for one test of `suite`, unique to this process.
pub fn scratch(suite: &str, tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("portdamp-{suite}-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The file names `manifest.json` of the set in `dir` lists, and whether it says complete.
pub fn manifest_names(dir: &std::path::Path) -> (bool, Vec<String>) {
    let text = std::fs::read_to_string(dir.join("manifest.json")).expect("manifest.json");
    let m: serde_json::Value = serde_json::from_str(&text).expect("manifest JSON");
    let names = m["files"]
        .as_array()
        .expect("files")
        .iter()
        .map(|f| f["name"].as_str().expect("name").to_string())
        .collect();
    (m["complete"] == true, names)
}

/// The value of attribute `name` in the tag text `tag` (`<rect x="1" .../>`).
fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
    tag[start..].split('"').next()
}

/// The tags `<kind .../>` or `<kind ...>` of an SVG text, each as its text up to `>`.
fn tags<'a>(svg: &'a str, kind: &str) -> Vec<&'a str> {
    svg.match_indices(&format!("<{kind} "))
        .filter_map(|(i, _)| svg[i..].find('>').map(|e| &svg[i..i + e]))
        .collect()
}

/// Every `<text>` of a plotters SVG plot: (x, y, text), in pixels.
pub fn svg_texts(svg: &str) -> Vec<(f64, f64, String)> {
    svg.match_indices("<text ")
        .filter_map(|(i, _)| {
            let open = &svg[i..i + svg[i..].find('>')?];
            let body = svg[i + open.len() + 1..].split("</text>").next()?.trim();
            let x = attribute(open, "x")?.parse().ok()?;
            let y = attribute(open, "y")?.parse().ok()?;
            Some((x, y, body.to_string()))
        })
        .collect()
}

/// The numbered tick labels of a plotters SVG plot: the [`svg_texts`] that parse as numbers.
pub fn svg_numbers(svg: &str) -> Vec<(f64, f64, String)> {
    svg_texts(svg)
        .into_iter()
        .filter(|t| t.2.parse::<f64>().is_ok())
        .collect()
}

/// The legend box of a plotters SVG plot (its translucent white rectangle, `[x0, y0, x1, y1]`
/// pixels) and the data curves (polylines of stroke width 2 or more that do not lie wholly inside
/// the box, where the legend's own samples are).
pub fn svg_legend_and_curves(svg: &str) -> (Option<[f64; 4]>, Vec<Curve>) {
    let number = |t: &str, k: &str| attribute(t, k).and_then(|v| v.parse::<f64>().ok());
    let legend = tags(svg, "rect").into_iter().find_map(|t| {
        (attribute(t, "opacity") == Some("0.8") && attribute(t, "fill") == Some("#FFFFFF"))
            .then(|| {
                let (x, y) = (number(t, "x")?, number(t, "y")?);
                Some([x, y, x + number(t, "width")?, y + number(t, "height")?])
            })
            .flatten()
    });
    let inside = |p: &(f64, f64)| {
        legend.is_some_and(|b| p.0 >= b[0] && p.0 <= b[2] && p.1 >= b[1] && p.1 <= b[3])
    };
    let curves = tags(svg, "polyline")
        .into_iter()
        .filter(|t| number(t, "stroke-width").is_some_and(|w| w >= 2.0))
        .filter_map(|t| {
            let pts: Vec<(f64, f64)> = attribute(t, "points")?
                .split_whitespace()
                .filter_map(|p| {
                    let (x, y) = p.split_once(',')?;
                    Some((x.parse().ok()?, y.parse().ok()?))
                })
                .collect();
            (!pts.iter().all(inside)).then_some(pts)
        })
        .collect();
    (legend, curves)
}

/// A polyline of an SVG plot, pixels.
pub type Curve = Vec<(f64, f64)>;

/// Whether any of `curves` passes through `legend` (each segment sampled at a pixel's spacing).
pub fn crosses(legend: [f64; 4], curves: &[Curve]) -> bool {
    curves.iter().any(|c| {
        c.windows(2).any(|s| {
            let n = ((s[1].0 - s[0].0).hypot(s[1].1 - s[0].1)).ceil().max(1.0) as usize;
            (0..=n).any(|k| {
                let t = k as f64 / n as f64;
                let (x, y) = (
                    s[0].0 + t * (s[1].0 - s[0].0),
                    s[0].1 + t * (s[1].1 - s[0].1),
                );
                x > legend[0] && x < legend[2] && y > legend[1] && y < legend[3]
            })
        })
    })
}
