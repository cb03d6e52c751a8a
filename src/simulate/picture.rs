//! The carved board as pictures: a shaded relief and a depth map, pixels of the board
//! to scale.
//!
//! [`Raster`] resamples the board's heightmap ([`Heightmap`]) onto a grid of square
//! pixels, `px_per_mm` of them to the millimetre, over a rectangle of the workpiece
//! frame (the board, `workpiece size`), with the workpiece's y-axis up: row 0 is the
//! board's far edge (largest y), column 0 its left edge (x = 0). Each pixel holds the mean
//! height of the cells whose centres lie in it (the one cell under its centre when the
//! pixel is smaller than a cell), or the deepest of them ([`Sample`]): one `f32` a
//! pixel, and the colours are computed as they are written.
//!
//! - [`Raster::relief`] shades the mean heights as cartographers shade terrain
//!   (hillshade): the surface's normal from the heights' slopes (Horn's 3 × 3 gradient,
//!   no vertical exaggeration) lit by a distant light ([`Light`], from the north-west
//!   and 45° up unless asked otherwise, with north the board's +y). Uncarved wood is
//!   flat and all one tone; a groove's wall facing the light is lighter, the wall facing
//!   away darker, and deeper wood a little darker (up to [`DEPTH_TINT`] at the
//!   picture's deepest pixel, as a map tints its valleys: without it a groove lit from
//!   the north-west can read as a ridge). No cast shadows.
//! - [`Raster::depth`] colours each pixel's deepest cell by its depth below the surface
//!   on the preview's depth ramp (light yellow shallow, dark violet deep), from 0 to
//!   the deepest point of the picture; uncarved wood is a pale grey.
//!
//! Same heightmap, same bytes: the resampling and the shading run in a fixed order.

use super::grid::{floor_index, Heightmap};
use super::measure::EPS;

/// A distant light: where it comes from, as cartographers give it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    /// Compass direction the light comes from (degrees clockwise from north, the
    /// board's +y): 315 is the north-west.
    pub azimuth: f64,
    /// Height of the light above the board (degrees).
    pub altitude: f64,
}

impl Default for Light {
    /// The cartographic convention: from the north-west (315°), 45° up.
    fn default() -> Self {
        Light {
            azimuth: 315.0,
            altitude: 45.0,
        }
    }
}

/// Colour of the wood in the relief, fully lit (sRGB).
pub const WOOD: [u8; 3] = [250, 226, 184];
/// Colour of uncarved wood in the depth map.
pub const UNCARVED: [u8; 3] = [236, 236, 232];
/// Share of the wood's colour a wall facing away from the light keeps.
const AMBIENT: f64 = 0.3;
/// How much darker the relief is at its deepest point than on the surface.
pub const DEPTH_TINT: f64 = 0.3;

/// What a pixel holds of the cells in it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sample {
    /// Their mean height (for the relief).
    Mean,
    /// The lowest of them (for the depth map).
    Deepest,
}

/// The board resampled onto pixels (heights in m, 0 at the board's top).
#[derive(Debug, Clone)]
pub struct Raster {
    /// Pixels across (x).
    pub width: usize,
    /// Pixels down (y, from the far edge).
    pub height: usize,
    /// Pixels per millimetre.
    pub px_per_mm: f64,
    /// The pictured rectangle of the workpiece frame, `[x0, y0, x1, y1]` (m).
    pub area: [f64; 4],
    /// What each pixel holds.
    pub sample: Sample,
    /// The height of each pixel, row major from the top row (m).
    pub heights: Vec<f32>,
}

/// The cells `lo..hi` whose centres lie in `[a, b)` (m) at `resolution`, or the cell
/// under the middle of it when none does.
fn cells(a: f64, b: f64, resolution: f64) -> (i32, i32) {
    let ceil = |x: f64| -floor_index(-x);
    // Centre (i + 0.5) r in [a, b).
    let (lo, hi) = (ceil(a / resolution - 0.5), ceil(b / resolution - 0.5));
    if hi > lo {
        (lo, hi)
    } else {
        let c = floor_index((a + b) / 2.0 / resolution);
        (c, c + 1)
    }
}

impl Raster {
    /// Resamples `board` (cells of `resolution`, m) over `area` (`[x0, y0, x1, y1]`, m)
    /// at `px_per_mm`: `round(size × px_per_mm)` pixels along each side (at least 1).
    pub fn new(
        board: &Heightmap,
        resolution: f64,
        area: [f64; 4],
        px_per_mm: f64,
        sample: Sample,
    ) -> Raster {
        let px = 1e-3 / px_per_mm;
        let side = |a: f64, b: f64| (((b - a) / px).round() as usize).max(1);
        let (width, height) = (side(area[0], area[2]), side(area[1], area[3]));
        let columns: Vec<(i32, i32)> = (0..width)
            .map(|c| {
                let x = area[0] + c as f64 * px;
                cells(x, x + px, resolution)
            })
            .collect();
        let rows: Vec<(i32, i32)> = (0..height)
            .map(|r| {
                let y = area[3] - (r + 1) as f64 * px;
                cells(y, y + px, resolution)
            })
            .collect();
        let mut heights = Vec::with_capacity(width * height);
        for &(j0, j1) in &rows {
            for &(i0, i1) in &columns {
                let (mut sum, mut min) = (0.0f64, f32::INFINITY);
                for j in j0..j1 {
                    for i in i0..i1 {
                        let z = board.get(i, j);
                        sum += f64::from(z);
                        min = min.min(z);
                    }
                }
                heights.push(match sample {
                    Sample::Mean => (sum / f64::from((i1 - i0) * (j1 - j0))) as f32,
                    Sample::Deepest => min,
                });
            }
        }
        Raster {
            width,
            height,
            px_per_mm,
            area,
            sample,
            heights,
        }
    }

    /// The deepest pixel below the board's top (m, 0 when uncarved): the picture's
    /// deepest point when it holds [`Sample::Deepest`].
    pub fn depth_max(&self) -> f64 {
        self.heights
            .iter()
            .fold(0.0f64, |d, &z| d.max(-f64::from(z)))
    }

    /// The shaded relief under `light`, RGB row major (of [`Sample::Mean`] heights).
    pub fn relief(&self, light: Light) -> impl Iterator<Item = [u8; 3]> + '_ {
        let (az, alt) = (light.azimuth.to_radians(), light.altitude.to_radians());
        // Towards the light: east (x), north (y), up.
        let l = [az.sin() * alt.cos(), az.cos() * alt.cos(), alt.sin()];
        let (w, h) = (self.width as isize, self.height as isize);
        // Heights in mm; neighbours beyond the picture's edge repeat the edge.
        let z = move |c: isize, r: isize| -> f64 {
            let (c, r) = (c.clamp(0, w - 1), r.clamp(0, h - 1));
            f64::from(self.heights[(r * w + c) as usize]) * 1e3
        };
        let spacing = 1.0 / self.px_per_mm;
        let tint = DEPTH_TINT / self.depth_max().max(EPS) * 1e-3;
        (0..h)
            .flat_map(move |r| (0..w).map(move |c| (c, r)))
            .map(move |(c, r)| {
                // Horn's gradient; rows run south, so north is row r - 1.
                let dzdx = ((z(c + 1, r - 1) + 2.0 * z(c + 1, r) + z(c + 1, r + 1))
                    - (z(c - 1, r - 1) + 2.0 * z(c - 1, r) + z(c - 1, r + 1)))
                    / (8.0 * spacing);
                let dzdy = ((z(c - 1, r - 1) + 2.0 * z(c, r - 1) + z(c + 1, r - 1))
                    - (z(c - 1, r + 1) + 2.0 * z(c, r + 1) + z(c + 1, r + 1)))
                    / (8.0 * spacing);
                let norm = (dzdx * dzdx + dzdy * dzdy + 1.0).sqrt();
                let lit = ((-dzdx * l[0] - dzdy * l[1] + l[2]) / norm).max(0.0);
                let v = (AMBIENT + (1.0 - AMBIENT) * lit) * (1.0 + tint * z(c, r));
                WOOD.map(|k| (f64::from(k) * v).round() as u8)
            })
    }

    /// The depth map, RGB row major: each pixel (of [`Sample::Deepest`] heights) on the
    /// depth ramp from 0 to [`Raster::depth_max`], [`UNCARVED`] where no cell is deeper
    /// than 1 µm.
    pub fn depth(&self) -> impl Iterator<Item = [u8; 3]> + '_ {
        let max = self.depth_max();
        self.heights.iter().map(move |&z| {
            let d = -f64::from(z);
            if d > EPS {
                ramp(d / max)
            } else {
                UNCARVED
            }
        })
    }
}

/// The depth ramp at `t` in [0, 1] (the preview's depth colours).
pub fn ramp(t: f64) -> [u8; 3] {
    let (r, g, b) = crate::preview::svg::ramp_rgb(t);
    [r, g, b]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::grid::TILE;

    /// A board of 1 mm cells with a groove along x at y = 10 mm, 4 mm wide and
    /// `depth` deep (a V).
    fn grooved(depth: f32) -> Heightmap {
        let mut h = Heightmap::new();
        let tile = h.tile_mut((0, 0));
        for j in 6..14 {
            for i in 0..40 {
                tile[j * TILE + i] = -depth * (1.0 - ((j as f32 + 0.5) - 10.0).abs() / 4.0);
            }
        }
        h
    }

    #[test]
    fn pixels_are_the_board_to_scale_y_up() {
        let h = grooved(2e-3);
        let r = Raster::new(&h, 1e-3, [0.0, 0.0, 0.05, 0.02], 2.0, Sample::Deepest);
        assert_eq!((r.width, r.height), (100, 40));
        // The groove is at y = 10 mm: rows 18 to 21 of 40 from the top (y = 20 mm).
        let row_depth = |row: usize| -r.heights[row * r.width + 10];
        assert!(row_depth(19) > 1.5e-3 && row_depth(20) > 1.5e-3);
        assert_eq!(row_depth(5), 0.0);
        assert!((r.depth_max() - 1.75e-3).abs() < 1e-9, "{}", r.depth_max());
        // Beyond x = 40 mm the board is uncarved.
        assert_eq!(r.heights[20 * r.width + 90], 0.0);
        // Finer pixels than cells take the cell under their centre.
        let fine = Raster::new(&h, 1e-3, [0.0, 0.0, 0.05, 0.02], 4.0, Sample::Deepest);
        assert_eq!(fine.depth_max(), r.depth_max());
        // Pixels of two by two cells: their mean, or their deepest.
        let mean = Raster::new(&h, 1e-3, [0.0, 0.0, 0.04, 0.02], 0.5, Sample::Mean);
        let deepest = Raster::new(&h, 1e-3, [0.0, 0.0, 0.04, 0.02], 0.5, Sample::Deepest);
        // Row 4 holds y = 10..12 mm: cells 10 (1.75 mm deep) and 11 (1.25 mm).
        let k = 4 * mean.width + 3;
        assert!((f64::from(mean.heights[k]) + 1.5e-3).abs() < 1e-9);
        assert!((f64::from(deepest.heights[k]) + 1.75e-3).abs() < 1e-9);
    }

    #[test]
    fn the_wall_facing_the_light_is_lighter() {
        let h = grooved(2e-3);
        let r = Raster::new(&h, 1e-3, [0.0, 0.0, 0.04, 0.02], 1.0, Sample::Mean);
        let shade: Vec<[u8; 3]> = r.relief(Light::default()).collect();
        let at = |row: usize| shade[row * r.width + 20][0];
        // Rows 9 and 10 are y = 10..11 and 9..10 mm, as deep as each other: row 10 the
        // groove's south wall (facing north, lit from the north-west), row 9 its north
        // wall (facing south). Uncarved wood is one tone, lighter than the groove's floor.
        assert!(at(10) > at(9), "{} {}", at(10), at(9));
        assert_eq!(at(2), at(18));
        assert!(at(2) > at(9));
        // Light from the south-east swaps the walls.
        let se: Vec<[u8; 3]> = r
            .relief(Light {
                azimuth: 135.0,
                altitude: 45.0,
            })
            .collect();
        assert!(se[10 * r.width + 20][0] < se[9 * r.width + 20][0]);
        let depth: Vec<[u8; 3]> = r.depth().collect();
        assert_eq!(depth[2 * r.width + 20], UNCARVED);
        assert_eq!(depth[9 * r.width + 20], ramp(1.0));
    }
}
