//! `carvec simulate FILE -o board.png`: the carved board as a PNG, a shaded relief or a
//! depth map ([`crate::simulate::picture`]), to scale, with a legend strip below it.
//!
//! The picture's top-left `W × H` pixels are the board (`workpiece size`; without one,
//! the carved area and 5 mm around it), `px_per_mm` pixels to the millimetre,
//! `W = round(width × px_per_mm)`, y up. Below it a white strip of [`LEGEND_H`] pixels
//! holds a scale bar and, for the relief, where the light comes from, for the depth map
//! its colour ramp from 0 to the deepest point; the picture is at least [`MIN_WIDTH`]
//! wide for the legend to fit (white to the right of a narrower board). The scale is
//! in the file too: its `pHYs` chunk (pixels per metre) and `tEXt` chunks
//! (`carvec-px-per-mm`, `carvec-area-mm`, and `carvec-light` for the relief,
//! `carvec-depth-max-mm` for the depth map). A pixel takes 8 bytes while it is drawn (its
//! height and its colour): 320 MB at the largest picture, 40 Mpx.
//!
//! Without `--px-per-mm` the scale is [`DEFAULT_PX_PER_MM`], halved until the board fits
//! in [`DEFAULT_MAX_PIXELS`]; asked for, any scale up to [`MAX_PX_PER_MM`] whose picture
//! stays within [`MAX_PIXELS`]. The legend is drawn by resvg, the PNG encoded by the
//! `png` crate (what resvg uses): same board, same bytes on a machine.

use super::output::{is_stdout, write_atomic};
use super::picture::{kind_of, render_onto, Kind};
use crate::preview::svg::{n, ramp, xml};
use crate::simulate::measure::EPS;
use crate::simulate::picture::{Light, Raster, Sample};
use crate::simulate::{Heightmap, Setup};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Pixels per millimetre unless asked: 0.25 mm a pixel.
pub const DEFAULT_PX_PER_MM: f64 = 4.0;
/// Most pixels of the board at the default scale (a larger board gets a coarser one).
pub const DEFAULT_MAX_PIXELS: f64 = 4e6;
/// Most pixels of the board at any scale.
pub const MAX_PIXELS: f64 = 40e6;
/// The finest scale accepted (pixels per millimetre).
pub const MAX_PX_PER_MM: f64 = 100.0;
/// The coarsest scale accepted.
pub const MIN_PX_PER_MM: f64 = 0.05;
/// Height of the legend strip (pixels).
pub const LEGEND_H: u32 = 52;
/// Least width of the picture (pixels), for the legend.
pub const MIN_WIDTH: u32 = 380;
/// Wood around the carved area when the program gives no board size (m).
const UNBOUNDED_MARGIN: f64 = 5e-3;

/// Which picture of the board.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PictureKind {
    /// Shaded relief (hillshade) of the carved board.
    Relief,
    /// Depth below the surface on a colour ramp.
    Depth,
}

/// A picture asked for, its flags checked.
#[derive(Debug, Clone)]
pub struct Request {
    /// Where to write it (a `.png`).
    pub path: PathBuf,
    /// Relief or depth map.
    pub kind: PictureKind,
    /// The scale asked for, if any.
    pub px_per_mm: Option<f64>,
}

impl Request {
    /// Checks the picture flags before anything is simulated; the error is a sentence.
    pub fn new(path: &Path, kind: PictureKind, px_per_mm: Option<f64>) -> Result<Self, String> {
        if is_stdout(path) || kind_of(path) != Kind::Png {
            return Err(format!(
                "`-o {}`: the picture of the board is a PNG: name a `.png` file",
                path.display()
            ));
        }
        if let Some(s) = px_per_mm {
            if !(s.is_finite() && (MIN_PX_PER_MM..=MAX_PX_PER_MM).contains(&s)) {
                return Err(format!(
                    "`--px-per-mm`: the scale must be from {MIN_PX_PER_MM} to {MAX_PX_PER_MM} \
                     pixels per mm, found {s}"
                ));
            }
        }
        Ok(Request {
            path: path.to_path_buf(),
            kind,
            px_per_mm,
        })
    }
}

/// The rectangle pictured (m): the board, or the carved cells and a margin.
fn area(board: &Heightmap, size: Option<[f64; 2]>, resolution: f64) -> Result<[f64; 4], String> {
    if let Some([w, h]) = size {
        return Ok([0.0, 0.0, w, h]);
    }
    let mut b = [i32::MAX, i32::MAX, i32::MIN, i32::MIN];
    for (t, tile) in board.iter() {
        for (k, &z) in tile.iter().enumerate() {
            if f64::from(z) < -EPS {
                let (i, j) = crate::simulate::grid::cell_of(t, k);
                b = [b[0].min(i), b[1].min(j), b[2].max(i + 1), b[3].max(j + 1)];
            }
        }
    }
    if b[0] > b[2] {
        return Err(
            "the program gives no `workpiece size` and no cut reached the wood: \
                    nothing to picture"
                .into(),
        );
    }
    let m = UNBOUNDED_MARGIN;
    let mm = |v: f64| (v * 1e3).round() * 1e-3;
    let [x0, y0, x1, y1] = b.map(|c| f64::from(c) * resolution);
    Ok([mm(x0 - m), mm(y0 - m), mm(x1 + m), mm(y1 + m)])
}

/// The scale: as asked (within [`MAX_PIXELS`]) or the default for the board's size.
fn scale(asked: Option<f64>, area: [f64; 4]) -> Result<f64, String> {
    let (w, h) = ((area[2] - area[0]) * 1e3, (area[3] - area[1]) * 1e3);
    match asked {
        Some(s) => {
            let px = w * s * h * s;
            if px > MAX_PIXELS {
                return Err(format!(
                    "`--px-per-mm {s}`: the board ({w:.0} × {h:.0} mm) would be {:.0} × {:.0} \
                     pixels, more than the {} Mpx carvec draws; ask for at most {:.2}",
                    w * s,
                    h * s,
                    MAX_PIXELS / 1e6,
                    (MAX_PIXELS / (w * h)).sqrt()
                ));
            }
            Ok(s)
        }
        None => {
            let mut s = DEFAULT_PX_PER_MM;
            while w * s * h * s > DEFAULT_MAX_PIXELS && s > MIN_PX_PER_MM {
                s /= 2.0;
            }
            Ok(s)
        }
    }
}

/// The largest 1, 2 or 5 times a power of ten not above `x`.
fn nice_below(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    let m = x / p;
    p * if m >= 5.0 {
        5.0
    } else if m >= 2.0 {
        2.0
    } else {
        1.0
    }
}

/// A millimetre figure as a label: up to two decimals, no trailing zeros.
fn label(v: f64) -> String {
    let s = format!("{v:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The legend strip's SVG (the whole picture's size, drawn below row `top`).
fn legend(kind: PictureKind, size: (u32, u32), top: u32, s: f64, depth_max: f64) -> String {
    let (w, h) = size;
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
         font-family=\"sans-serif\" font-size=\"11\">\n"
    );
    let y = f64::from(top) + 12.0;
    // Scale bar: at most a quarter of the picture, halves black and white.
    let len = nice_below(f64::from(w) / s / 4.0);
    let bar = len * s;
    let _ = writeln!(
        out,
        "<rect x=\"8\" y=\"{y0}\" width=\"{hw}\" height=\"5\" fill=\"#222\"/>\
         <rect x=\"{x1}\" y=\"{y0}\" width=\"{hw}\" height=\"5\" fill=\"white\" stroke=\"#222\" stroke-width=\"0.8\"/>\
         <text x=\"{tx}\" y=\"{ty}\">{} mm ({} px/mm, {} mm/px)</text>",
        label(len),
        label(s),
        label(1.0 / s),
        y0 = n(y - 4.0),
        hw = n(bar / 2.0),
        x1 = n(8.0 + bar / 2.0),
        tx = n(14.0 + bar),
        ty = n(y + 1.0),
    );
    let y = y + 24.0;
    match kind {
        PictureKind::Relief => {
            let _ = writeln!(
                out,
                "<text x=\"8\" y=\"{}\">relief: light from the north-west (azimuth 315°, altitude 45°), y up</text>",
                n(y)
            );
        }
        PictureKind::Depth if depth_max <= 0.0 => {
            let _ = writeln!(out, "<text x=\"8\" y=\"{}\">nothing carved</text>", n(y));
        }
        PictureKind::Depth => {
            let _ = write!(out, "<defs><linearGradient id=\"ramp\">");
            for k in 0..=12 {
                let t = f64::from(k) / 12.0;
                let _ = write!(
                    out,
                    "<stop offset=\"{}\" stop-color=\"{}\"/>",
                    n(t),
                    ramp(t)
                );
            }
            let _ = writeln!(
                out,
                "</linearGradient></defs>\
                 <text x=\"8\" y=\"{ty}\">depth (mm)  0</text>\
                 <rect x=\"96\" y=\"{ry}\" width=\"160\" height=\"10\" fill=\"url(#ramp)\" stroke=\"#555\" stroke-width=\"0.5\"/>\
                 <text x=\"262\" y=\"{ty}\">{}</text>",
                xml(&format!("{:.2}", depth_max * 1e3)),
                ty = n(y),
                ry = n(y - 9.0),
            );
        }
    }
    out.push_str("</svg>\n");
    out
}

/// What was drawn, for the command's message.
#[derive(Debug, Clone)]
pub struct Drawn {
    /// The board's pixels across and down.
    pub board_px: (usize, usize),
    /// The whole picture's pixels.
    pub picture_px: (u32, u32),
    /// Pixels per millimetre.
    pub px_per_mm: f64,
    /// A warning (no fonts for the legend).
    pub warning: Option<String>,
}

/// Draws the picture `req` asks for of `board` and writes it; the error is a sentence.
pub fn write(
    req: &Request,
    board: &Heightmap,
    setup: &Setup,
    size: Option<[f64; 2]>,
) -> Result<Drawn, String> {
    use resvg::tiny_skia::{Color, Pixmap};
    let area = area(board, size, setup.resolution)?;
    let s = scale(req.px_per_mm, area)?;
    let light = Light::default();
    let sample = match req.kind {
        PictureKind::Relief => Sample::Mean,
        PictureKind::Depth => Sample::Deepest,
    };
    let raster = Raster::new(board, setup.resolution, area, s, sample);
    let (bw, bh) = (raster.width as u32, raster.height as u32);
    let size = (bw.max(MIN_WIDTH), bh + LEGEND_H);
    let too_large = || format!("a picture of {} × {} pixels is too large", size.0, size.1);
    let mut pixmap = Pixmap::new(size.0, size.1).ok_or_else(too_large)?;
    pixmap.fill(Color::WHITE);
    let data = pixmap.data_mut();
    let mut put = |k: usize, p: [u8; 3]| {
        let (r, c) = (k / raster.width, k % raster.width);
        let at = (r * size.0 as usize + c) * 4;
        data[at..at + 3].copy_from_slice(&p);
    };
    match req.kind {
        PictureKind::Relief => raster
            .relief(light)
            .enumerate()
            .for_each(|(k, p)| put(k, p)),
        PictureKind::Depth => raster.depth().enumerate().for_each(|(k, p)| put(k, p)),
    }
    let depth_max = raster.depth_max();
    let svg = legend(req.kind, size, bh, s, depth_max);
    let warning = render_onto(&svg, 1.0, &mut pixmap)?;
    let mut text = vec![
        (
            "Title",
            match req.kind {
                PictureKind::Relief => "carvec simulate: shaded relief of the carved board",
                PictureKind::Depth => "carvec simulate: depth map of the carved board",
            }
            .to_string(),
        ),
        ("Software", format!("carvec {}", env!("CARGO_PKG_VERSION"))),
        ("carvec-px-per-mm", label(s)),
        ("carvec-area-mm", area.map(|v| label(v * 1e3)).join(" ")),
    ];
    match req.kind {
        PictureKind::Relief => text.push((
            "carvec-light",
            format!(
                "azimuth {} deg, altitude {} deg",
                light.azimuth, light.altitude
            ),
        )),
        PictureKind::Depth => text.push(("carvec-depth-max-mm", format!("{:.4}", depth_max * 1e3))),
    }
    let png = encode(&pixmap, s, &text).map_err(|e| format!("cannot encode the PNG: {e}"))?;
    write_atomic(&req.path, &png)
        .map_err(|e| format!("cannot write `{}`: {e}", req.path.display()))?;
    Ok(Drawn {
        board_px: (raster.width, raster.height),
        picture_px: size,
        px_per_mm: s,
        warning,
    })
}

/// The PNG of an opaque `pixmap` (RGB, 8 bits), `px_per_mm` in its `pHYs` chunk and
/// `text` as `tEXt` chunks.
fn encode(
    pixmap: &resvg::tiny_skia::Pixmap,
    px_per_mm: f64,
    text: &[(&str, String)],
) -> Result<Vec<u8>, png::EncodingError> {
    let mut bytes = Vec::new();
    let mut e = png::Encoder::new(&mut bytes, pixmap.width(), pixmap.height());
    e.set_color(png::ColorType::Rgb);
    e.set_depth(png::BitDepth::Eight);
    let ppm = (px_per_mm * 1e3).round() as u32;
    e.set_pixel_dims(Some(png::PixelDimensions {
        xppu: ppm,
        yppu: ppm,
        unit: png::Unit::Meter,
    }));
    for (k, v) in text {
        e.add_text_chunk(k.to_string(), v.clone())?;
    }
    let mut w = e.write_header()?;
    {
        // Row by row: the RGB bytes are never all held at once.
        let mut rows = w.stream_writer_with_size(1 << 16)?;
        let mut row = Vec::with_capacity(pixmap.width() as usize * 3);
        for line in pixmap.data().chunks_exact(pixmap.width() as usize * 4) {
            row.clear();
            row.extend(line.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]));
            std::io::Write::write_all(&mut rows, &row)?;
        }
        rows.finish()?;
    }
    w.finish()?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scales_and_flags() {
        let board = |w: f64, h: f64| [0.0, 0.0, w * 1e-3, h * 1e-3];
        assert_eq!(scale(None, board(220.0, 70.0)).unwrap(), 4.0);
        // 600 × 600 mm: 2 px/mm, 1.44 Mpx, not 36.
        assert_eq!(scale(None, board(600.0, 600.0)).unwrap(), 2.0);
        assert_eq!(scale(Some(10.0), board(600.0, 600.0)).unwrap(), 10.0);
        let e = scale(Some(20.0), board(600.0, 600.0)).unwrap_err();
        assert!(e.contains("at most 10.54"), "{e}");
        assert!(Request::new(Path::new("a.svg"), PictureKind::Relief, None).is_err());
        assert!(Request::new(Path::new("-"), PictureKind::Relief, None).is_err());
        assert!(Request::new(Path::new("a.png"), PictureKind::Depth, Some(0.0)).is_err());
        assert!(Request::new(Path::new("a.PNG"), PictureKind::Depth, Some(8.0)).is_ok());
        assert_eq!(nice_below(55.0), 50.0);
        assert_eq!(nice_below(19.9), 10.0);
        assert_eq!(label(0.25), "0.25");
        assert_eq!(label(4.0), "4");
    }

    #[test]
    fn without_a_size_the_carved_area_is_pictured() {
        let mut h = Heightmap::new();
        assert!(area(&h, None, 1e-3).is_err());
        h.tile_mut((0, 0))[3 * crate::simulate::grid::TILE + 10] = -1e-3;
        let a = area(&h, None, 1e-3).unwrap();
        let mm = a.map(|v| (v * 1e3).round());
        assert_eq!(mm, [5.0, -2.0, 16.0, 9.0]);
    }
}
