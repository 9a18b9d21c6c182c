//! SVG to PNG through resvg (usvg to parse, tiny-skia to draw). Built without resvg's
//! text support, so labels are left out of the PNG; the SVG keeps them.

use thiserror::Error;

/// Why an SVG could not be rasterised.
#[derive(Debug, Error)]
pub enum RenderError {
    /// The SVG does not parse.
    #[error("the SVG does not parse: {0}")]
    Parse(String),
    /// The picture has no area, or is too large for one pixmap.
    #[error("cannot make a {0}×{1} pixel picture")]
    Size(u32, u32),
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Encode(String),
}

/// The PNG of `svg`, `px_per_mm` pixels per SVG unit (one SVG unit is 1 mm here).
pub fn svg_to_png(svg: &str, px_per_mm: f32) -> Result<Vec<u8>, RenderError> {
    let (opts, resolvers) = (
        resvg::usvg::Options::default(),
        resvg::usvg::Resolvers::default(),
    );
    let tree = resvg::usvg::Tree::from_str(svg, &opts, &resolvers)
        .map_err(|e| RenderError::Parse(e.to_string()))?;
    let size = tree.size();
    let (w, h) = (
        (size.width() * px_per_mm).ceil() as u32,
        (size.height() * px_per_mm).ceil() as u32,
    );
    let mut pixmap = resvg::tiny_skia::Pixmap::new(w, h).ok_or(RenderError::Size(w, h))?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    let scale =
        resvg::tiny_skia::Transform::from_scale(w as f32 / size.width(), h as f32 / size.height());
    resvg::render(&tree, scale, &mut pixmap.as_mut());
    pixmap
        .encode_png()
        .map_err(|e| RenderError::Encode(e.to_string()))
}

/// How many distinct colours a PNG has, counting up to `cap` (a blank picture has one).
pub fn png_colours(png: &[u8], cap: usize) -> Result<usize, RenderError> {
    let pixmap =
        resvg::tiny_skia::Pixmap::decode_png(png).map_err(|e| RenderError::Parse(e.to_string()))?;
    let mut seen = std::collections::HashSet::new();
    for p in pixmap.pixels() {
        seen.insert((p.red(), p.green(), p.blue(), p.alpha()));
        if seen.len() >= cap {
            break;
        }
    }
    Ok(seen.len())
}
