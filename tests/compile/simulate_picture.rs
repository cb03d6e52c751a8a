//! `carvec simulate FILE -o board.png`: the relief and the depth map decoded back, their
//! size the board's at the stated scale, the grooves where the study's Table 1 cuts are
//! (`tests/fixtures/simulate/table1.carve`: straight cuts along x at y = 10, 30, 50, …
//! mm), lit from the north-west, the depth map's colours the simulated depths; bad flags
//! write nothing; and the rope's relief, its board and its grooves.

use std::path::Path;

use crate::common::carvec;
use crate::simulate::{num, simulate_json};

const TABLE1: &str = "tests/fixtures/simulate/table1.carve";

/// A decoded PNG: size, RGB pixels, pixels per metre and its text chunks.
struct Png {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
    per_metre: Option<u32>,
    text: Vec<(String, String)>,
}

impl Png {
    fn read(path: &Path) -> Png {
        let bytes = std::fs::read(path).expect("the picture is written");
        let mut r = png::Decoder::new(std::io::Cursor::new(bytes))
            .read_info()
            .expect("a PNG");
        let mut buf = vec![0; r.output_buffer_size().unwrap()];
        let frame = r.next_frame(&mut buf).expect("one frame");
        assert_eq!(frame.color_type, png::ColorType::Rgb);
        let info = r.info();
        Png {
            width: frame.width as usize,
            height: frame.height as usize,
            rgb: buf[..frame.buffer_size()].to_vec(),
            per_metre: info.pixel_dims.map(|d| {
                assert_eq!(d.unit, png::Unit::Meter);
                assert_eq!(d.xppu, d.yppu);
                d.xppu
            }),
            text: info
                .uncompressed_latin1_text
                .iter()
                .map(|t| (t.keyword.clone(), t.text.clone()))
                .collect(),
        }
    }

    fn text(&self, key: &str) -> &str {
        &self.text.iter().find(|(k, _)| k == key).expect(key).1
    }

    /// The pixel at `(x, y)` mm of the board at `s` px/mm (y up from the board's near
    /// edge, `h` mm the board's depth).
    fn at(&self, (x, y): (f64, f64), s: f64, h: f64) -> [u8; 3] {
        let (c, r) = ((x * s) as usize, ((h - y) * s) as usize);
        let k = (r * self.width + c) * 3;
        [self.rgb[k], self.rgb[k + 1], self.rgb[k + 2]]
    }
}

fn draw(args: &[&str], out: &Path) -> String {
    let mut all = vec!["simulate", TABLE1, "-o", out.to_str().unwrap()];
    all.extend_from_slice(args);
    let (code, _, err) = carvec(&all);
    assert_eq!(code, 0, "{err}");
    err
}

#[test]
fn the_relief_is_the_board_to_scale_lit_from_the_north_west() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("relief.png");
    let said = draw(&[], &out);
    assert!(said.contains("240 × 960 px at 4 px/mm"), "{said}");
    let png = Png::read(&out);
    // The board, 60 × 240 mm at the default 4 px/mm, above the legend strip; the
    // picture is at least 380 px wide for the legend.
    assert_eq!((png.width, png.height), (380, 960 + 52));
    assert_eq!(png.per_metre, Some(4000));
    assert_eq!(png.text("carvec-px-per-mm"), "4");
    assert_eq!(png.text("carvec-area-mm"), "0 0 60 240");
    assert!(png.text("carvec-light").contains("azimuth 315"));
    let at = |x: f64, y: f64| png.at((x, y), 4.0, 240.0);
    // Uncarved wood is one tone: between Rep 2 (y = 30) and Rep 3 (y = 50), and beside
    // the cuts.
    let wood = at(28.0, 40.0);
    assert_eq!(at(20.0, 40.0), wood);
    assert_eq!(at(55.0, 200.0), wood);
    // Rep 3, 14.4 mm wide along x at y = 50: its north wall faces away from the light
    // (darker than the wood), its south wall towards it (lighter than the north wall),
    // its floor darker than the wood.
    let (north, south, floor) = (at(28.0, 53.0), at(28.0, 47.0), at(28.0, 50.0));
    let grey = |p: [u8; 3]| p.iter().map(|&v| u32::from(v)).sum::<u32>();
    assert!(grey(north) < grey(wood), "{north:?} {wood:?}");
    assert!(grey(south) > grey(north) + 30, "{south:?} {north:?}");
    assert!(grey(floor) < grey(wood), "{floor:?} {wood:?}");
    // The legend strip is white where nothing is written, right of the board.
    let k = (970 * png.width + 379) * 3;
    assert_eq!(&png.rgb[k..k + 3], &[255, 255, 255]);
    // Same program, same bytes.
    let again = dir.path().join("again.png");
    draw(&[], &again);
    assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&again).unwrap());
}

#[test]
fn the_depth_map_shows_the_simulated_depths_and_widths() {
    let sim = simulate_json(TABLE1);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("depth.png");
    draw(&["--picture", "depth", "--px-per-mm", "5"], &out);
    let png = Png::read(&out);
    assert_eq!((png.width, png.height), (380, 1200 + 52));
    assert_eq!(png.per_metre, Some(5000));
    let max = num(&sim["board"]["depth_max"]) * 1e3;
    let legend: f64 = png.text("carvec-depth-max-mm").parse().unwrap();
    assert!((legend - max).abs() < 1e-3, "{legend} vs {max}");
    // A colour back to a depth: the nearest colour of the ramp, 0 to the legend's max.
    let ramp: Vec<[u8; 3]> = (0..=1000)
        .map(|k| {
            let (r, g, b) = carvec::preview::svg::ramp_rgb(f64::from(k) / 1000.0);
            [r, g, b]
        })
        .collect();
    let mut known = std::collections::HashMap::new();
    let mut depth = |p: [u8; 3]| -> Option<f64> {
        if p == carvec::simulate::picture::UNCARVED {
            return None;
        }
        let t = *known.entry(p).or_insert_with(|| {
            let d2 = |q: &[u8; 3]| {
                q.iter()
                    .zip(p)
                    .map(|(&a, b)| (i32::from(a) - i32::from(b)).pow(2))
                    .sum::<i32>()
            };
            (0..ramp.len()).min_by_key(|&k| d2(&ramp[k])).unwrap()
        });
        Some(t as f64 / 1000.0 * legend)
    };
    let board = &png.rgb[..1200 * png.width * 3];
    let deepest = board
        .chunks_exact(3)
        .filter_map(|p| depth([p[0], p[1], p[2]]))
        .fold(0.0, f64::max);
    assert!((deepest - max).abs() < 0.02 * max, "{deepest} vs {max}");
    let cuts = sim["cuts"].as_array().unwrap();
    // Each of Rep 1 to 5 along x at y = 10, 30, …, 90 mm: its deepest pixel is its
    // simulated depth, its carved pixels across the middle of the cut its width.
    for (k, c) in cuts.iter().take(5).enumerate() {
        let y0 = 10.0 + 20.0 * k as f64;
        let column: Vec<Option<f64>> = (0..100)
            .map(|m| depth(png.at((28.0, y0 - 10.0 + (m as f64 + 0.5) * 0.2), 5.0, 240.0)))
            .collect();
        // Its deepest pixel, anywhere along it (the cuts are 20 mm apart).
        let d = (0..300 * 95)
            .filter_map(|m| {
                let (x, y) = ((m % 300) as f64 * 0.2 + 0.1, (m / 300) as f64 * 0.2 + 0.1);
                depth(png.at((x, y0 - 9.5 + y), 5.0, 240.0))
            })
            .fold(0.0f64, f64::max);
        let want = num(&c["depth_max"]) * 1e3;
        assert!(
            (d - want).abs() < 0.03 * max,
            "Rep {}: {d} vs {want}",
            k + 1
        );
        let carved = column.iter().filter(|v| v.is_some()).count() as f64 * 0.2;
        // Across the middle the groove is between its mean and its largest width
        // (pixels count as carved from the first µm, a pixel's worth wider).
        let (mean, widest) = (num(&c["width_mean"]) * 1e3, num(&c["width_max"]) * 1e3);
        assert!(
            carved > mean - 0.4 && carved < widest + 0.4,
            "Rep {}: {carved} vs {mean} to {widest}",
            k + 1
        );
    }
}

#[test]
fn bad_picture_flags_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("b.png");
    let svg = dir.path().join("b.svg");
    let p = png.to_str().unwrap();
    let cases: [(&[&str], &str); 6] = [
        (&["-o", svg.to_str().unwrap()], "name a `.png` file"),
        (&["-o", "-"], "name a `.png` file"),
        (&["-o", p, "--px-per-mm", "0"], "from 0.05 to 100"),
        (&["-o", p, "--px-per-mm", "nan"], "from 0.05 to 100"),
        (&["-o", p, "--px-per-mm", "90"], "more than the 40 Mpx"),
        (&["--picture", "depth"], "--output"),
    ];
    for (args, says) in cases {
        let mut all = vec!["simulate", TABLE1];
        all.extend_from_slice(args);
        let (code, out, err) = carvec(&all);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        if args.len() > 2 && args[2] == "--px-per-mm" && args[3] == "90" {
            assert!(out.is_empty(), "no table after a refused picture");
        }
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            0,
            "{args:?}"
        );
    }
    let missing = dir.path().join("nowhere").join("b.png");
    let (code, _, err) = carvec(&["simulate", TABLE1, "-o", missing.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("does not exist"), "{err}");
}

#[test]
fn the_rope_s_relief_is_its_board_with_its_grooves() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rope.png");
    let (code, _, err) = carvec(&[
        "simulate",
        "examples/rope.carve",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let png = Png::read(&out);
    // 220 × 70 mm at 4 px/mm, the legend below.
    assert_eq!((png.width, png.height), (880, 280 + 52));
    assert_eq!(png.text("carvec-area-mm"), "0 0 220 70");
    let at = |x: f64, y: f64| png.at((x, y), 4.0, 70.0);
    let wood = at(200.0, 35.0);
    assert_eq!(at(190.0, 60.0), wood, "uncarved wood is one tone");
    // The fillets along y = 7 and 63 mm, 7 mm deep: their north walls in shade.
    for y in [7.0, 63.0] {
        let north = at(80.0, y + 4.0);
        assert!(
            north.iter().zip(wood).all(|(&a, b)| a < b),
            "{y}: {north:?} {wood:?}"
        );
    }
    // Each of the nine strands crosses y = 50 mm, wood between them.
    let row: Vec<bool> = (0..880)
        .map(|k| at(k as f64 * 0.25, 50.0) != wood)
        .collect();
    let grooves = row.windows(2).filter(|w| w[1] && !w[0]).count();
    assert_eq!(grooves, 9, "{grooves} grooves across y = 50 mm");
}
