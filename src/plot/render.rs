//! Rasterisation: the SVG a chart was drawn into (on a canvas of
//! [`SCALE`](super::SCALE) times its nominal size), written with its
//! nominal size and the canvas as the viewBox, and the same SVG rendered
//! to PNG by resvg with the shipped font.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use plotters::prelude::*;

use super::{px, register, FONT};
use crate::CliError;

/// The font database of the PNG rasteriser: the shipped DejaVu Sans, also
/// as the generic `sans-serif` the SVG asks for.
fn font_database() -> Arc<resvg::usvg::fontdb::Database> {
    static DB: OnceLock<Arc<resvg::usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = resvg::usvg::fontdb::Database::new();
        db.load_font_data(FONT.to_vec());
        db.set_sans_serif_family("DejaVu Sans");
        Arc::new(db)
    })
    .clone()
}

/// Draws with `paint` into an SVG of `size` nominal pixels (a canvas of
/// [`SCALE`] times that), writes `base.svg`, and rasterises the same SVG to
/// `base.png` at twice the nominal size.
pub(super) fn render(
    base: &Path,
    size: (u32, u32),
    paint: impl FnOnce(&DrawingArea<SVGBackend, plotters::coord::Shift>) -> Result<(), String>,
) -> Result<(), CliError> {
    register();
    let png = base.with_extension("png");
    let svg_path = base.with_extension("svg");
    let fail =
        |p: &Path, msg: String| CliError::Input(format!("cannot draw {}: {msg}", p.display()));
    let mut svg = String::new();
    let canvas = (px(size.0), px(size.1));
    {
        let root = SVGBackend::with_string(&mut svg, canvas).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|x| fail(&svg_path, x.to_string()))?;
        paint(&root).map_err(|m| fail(&svg_path, m))?;
        root.present().map_err(|x| fail(&svg_path, x.to_string()))?;
    }
    // The nominal size, the canvas as the viewBox.
    let svg = svg.replacen(
        &format!("<svg width=\"{}\" height=\"{}\"", canvas.0, canvas.1),
        &format!("<svg width=\"{}\" height=\"{}\"", size.0, size.1),
        1,
    );
    let svg = fix_rects(&svg);
    std::fs::write(&svg_path, &svg).map_err(|source| CliError::Write {
        path: svg_path.display().to_string(),
        source,
    })?;
    let mut opt = resvg::usvg::Options {
        font_family: "DejaVu Sans".into(),
        ..Default::default()
    };
    opt.fontdb = font_database();
    let tree = resvg::usvg::Tree::from_str(&svg, &opt).map_err(|x| fail(&png, x.to_string()))?;
    // usvg maps the viewBox onto the nominal size.
    let scale = 2.0;
    let (w, h) = (size.0 * 2, size.1 * 2);
    let mut pixmap = resvg::tiny_skia::Pixmap::new(w, h)
        .ok_or_else(|| fail(&png, format!("cannot allocate {w} x {h} pixels")))?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    write_rgb_png(&png, w, h, pixmap.data()).map_err(|m| fail(&png, m))
}

/// `svg` with its filled rectangles (heat-map cells, colour bars, bars)
/// drawn with crisp edges: they are axis-aligned and tile the plane, and
/// anti-aliased each shared edge would show as a faint seam of the
/// background. Outlined rectangles (legend frames) get a line of one
/// nominal pixel, as the axes have: plotters writes them with no width,
/// a hairline of the finer canvas.
fn fix_rects(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len() + svg.len() / 8);
    let mut rest = svg;
    while let Some(i) = rest.find("<rect ") {
        let (before, from) = rest.split_at(i);
        out.push_str(before);
        let end = from.find('>').map_or(from.len(), |j| j + 1);
        let (element, after) = from.split_at(end);
        if element.contains("stroke=\"none\"") {
            out.push_str("<rect shape-rendering=\"crispEdges\" ");
        } else if element.contains("stroke-width") {
            out.push_str("<rect ");
        } else {
            out.push_str(&format!("<rect stroke-width=\"{}\" ", px(1)));
        }
        out.push_str(&element["<rect ".len()..]);
        rest = after;
    }
    out.push_str(rest);
    out
}

/// Writes opaque RGBA pixels as an RGB PNG at the best compression.
fn write_rgb_png(path: &Path, w: u32, h: u32, rgba: &[u8]) -> Result<(), String> {
    let rgb: Vec<u8> = rgba
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    let file = std::fs::File::create(path).map_err(|e| e.to_string())?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Best);
    enc.set_filter(png::FilterType::Paeth);
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(&rgb).map_err(|e| e.to_string())
}
