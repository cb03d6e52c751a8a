//! Writing a picture: SVG as drawn, PNG rasterised with resvg, or SVG text to standard
//! output for `-o -`.
//!
//! `carvec preview` and `carvec skills plot` draw SVG; an output named `*.png` is
//! rendered from that SVG by resvg (tiny-skia) at [`PNG_SCALE`] times its size, on
//! white, with the system's fonts for the labels (a machine without any fonts gets a
//! PNG without text, and a warning). Both are written atomically. A PNG never goes to
//! standard output (`-o -` is refused for it: it is not text, and has no name to ask for
//! it by).

use super::output::{is_stdout, write_atomic, write_stdout};
use std::path::Path;

/// Pixels per SVG unit in a PNG: the preview is drawn for a screen, twice as many
/// pixels keep its thin lines and small labels readable.
pub const PNG_SCALE: f32 = 2.0;

/// What a picture is written as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// The SVG text.
    Svg,
    /// A PNG rendered from it.
    Png,
}

/// The kind an output name asks for: PNG for a `.png` name (any case), else SVG.
pub fn kind_of(path: &Path) -> Kind {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("png") => Kind::Png,
        _ => Kind::Svg,
    }
}

/// Writes `svg` to `path` as its name asks (SVG, PNG, or SVG to stdout for `-`).
/// The error is a sentence without `error:`; a warning, if any, is returned on success.
pub fn write(path: &Path, svg: &str) -> Result<Option<String>, String> {
    if is_stdout(path) {
        return write_stdout(svg.as_bytes())
            .map(|()| None)
            .map_err(|e| format!("cannot write to standard output: {e}"));
    }
    let cannot = |e: &dyn std::fmt::Display| format!("cannot write `{}`: {e}", path.display());
    match kind_of(path) {
        Kind::Svg => write_atomic(path, svg.as_bytes())
            .map(|()| None)
            .map_err(|e| cannot(&e)),
        Kind::Png => {
            let (png, warning) = to_png(svg).map_err(|e| cannot(&e))?;
            write_atomic(path, &png).map_err(|e| cannot(&e))?;
            Ok(warning)
        }
    }
}

/// Rasterises `svg` into PNG bytes, and a warning when there were no fonts for its text.
pub fn to_png(svg: &str) -> Result<(Vec<u8>, Option<String>), String> {
    use resvg::tiny_skia;
    let (tree, warning) = parse(svg)?;
    let size = tree.size().to_int_size().scale_by(PNG_SCALE);
    let size = size.ok_or("the picture is too large for a PNG")?;
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or("the picture is too large for a PNG")?;
    pixmap.fill(tiny_skia::Color::WHITE);
    draw(&tree, PNG_SCALE, &mut pixmap);
    let png = pixmap
        .encode_png()
        .map_err(|e| format!("cannot encode the PNG: {e}"))?;
    Ok((png, warning))
}

/// Draws `svg` over `pixmap`, `scale` pixels per SVG unit; returns a warning when it has
/// text and the system has no fonts for it.
pub fn render_onto(
    svg: &str,
    scale: f32,
    pixmap: &mut resvg::tiny_skia::Pixmap,
) -> Result<Option<String>, String> {
    let (tree, warning) = parse(svg)?;
    draw(&tree, scale, pixmap);
    Ok(warning)
}

/// Parses `svg` with the system's fonts (`sans-serif` set to a sans-serif face the
/// system has), and a warning when it has text and there are no fonts.
fn parse(svg: &str) -> Result<(resvg::usvg::Tree, Option<String>), String> {
    let mut opt = resvg::usvg::Options::default();
    let fonts = opt.fontdb_mut();
    fonts.load_system_fonts();
    // `sans-serif` is Arial to fontdb; use a sans-serif face the system has.
    let sans = fonts
        .faces()
        .flat_map(|f| f.families.iter().map(|(name, _)| name.clone()))
        .filter(|name| name.contains("Sans") && !name.contains("Mono"))
        .min();
    if let Some(family) = sans {
        fonts.set_sans_serif_family(family);
    }
    let warning = (fonts.is_empty() && svg.contains("<text"))
        .then(|| "warning: no fonts found on this system: the PNG has no text".to_string());
    let tree = resvg::usvg::Tree::from_str(svg, &opt).map_err(|e| format!("the picture: {e}"))?;
    Ok((tree, warning))
}

fn draw(tree: &resvg::usvg::Tree, scale: f32, pixmap: &mut resvg::tiny_skia::Pixmap) {
    let t = resvg::tiny_skia::Transform::from_scale(scale, scale);
    resvg::render(tree, t, &mut pixmap.as_mut());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_is_a_png_of_the_drawing() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="10"><rect x="10" y="0" width="10" height="10" fill="black"/></svg>"#;
        let (png, _) = to_png(svg).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let pixmap = resvg::tiny_skia::Pixmap::decode_png(&png).unwrap();
        assert_eq!((pixmap.width(), pixmap.height()), (40, 20));
        let at = |x: u32, y: u32| pixmap.pixel(x, y).unwrap();
        assert_eq!(at(5, 5).red(), 255, "left half white");
        assert_eq!(at(35, 5).red(), 0, "right half black");
        assert_eq!(kind_of(Path::new("a.PNG")), Kind::Png);
        assert_eq!(kind_of(Path::new("a.svg")), Kind::Svg);
    }
}
