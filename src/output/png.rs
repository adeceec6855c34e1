//! A PNG beside each SVG plot (`--png`), for reports and slides: the SVG as written, rasterised
//! by resvg at twice its size, its text set in a system sans-serif font.

use anyhow::Context;
use resvg::{tiny_skia, usvg};
use std::path::Path;
use std::sync::OnceLock;

/// The rasteriser's options with the system fonts, set once by [`enable`] before any plot.
static OPTIONS: OnceLock<usvg::Options<'static>> = OnceLock::new();

/// Pixels per SVG unit: the 800x560 plots become 1600x1120 PNGs, sharp on a slide.
const SCALE: f32 = 2.0;

/// Sans-serif families taken for the plots' `font-family="sans-serif"`, first found first.
const SANS: [&str; 6] = [
    "DejaVu Sans",
    "Liberation Sans",
    "Noto Sans",
    "Arial",
    "Helvetica",
    "FreeSans",
];

/// Loads the system fonts so that every plot is also written as PNG; an error when the machine
/// has no font to set the plots' text in (said before any solve starts).
pub fn enable() -> anyhow::Result<()> {
    let mut options = usvg::Options::default();
    let db = options.fontdb_mut();
    db.load_system_fonts();
    let families: Vec<String> = db
        .faces()
        .flat_map(|f| f.families.iter().map(|(name, _)| name.clone()))
        .collect();
    let family = SANS
        .iter()
        .map(|s| s.to_string())
        .find(|s| families.contains(s))
        .or_else(|| families.first().cloned())
        .context(
            "--png: no system font was found to set the plots' text in (install one, e.g. \
             Debian's fonts-dejavu-core), or leave --png out for the SVGs alone",
        )?;
    db.set_sans_serif_family(family);
    let _ = OPTIONS.set(options);
    Ok(())
}

/// True when [`enable`] has run.
pub fn wanted() -> bool {
    OPTIONS.get().is_some()
}

/// Writes `svg` rasterised to `path` (atomically), when PNGs are wanted.
pub fn write_beside(svg: &str, path: &Path) -> anyhow::Result<()> {
    let Some(options) = OPTIONS.get() else {
        return Ok(());
    };
    let tree = usvg::Tree::from_str(svg, options)
        .with_context(|| format!("rasterising {}", path.display()))?;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(SCALE)
        .context("empty plot")?;
    let mut pixmap =
        tiny_skia::Pixmap::new(size.width(), size.height()).context("plot too large for PNG")?;
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(SCALE, SCALE),
        &mut pixmap.as_mut(),
    );
    let bytes = pixmap
        .encode_png()
        .with_context(|| format!("encoding {}", path.display()))?;
    super::write_atomic(path, &bytes)
}
