//! The simulation against what is known without it: the groove of a straight cut at
//! constant depth (a circular segment), the same groove on a board turned and moved,
//! finer cells, crossing and repeated cuts, and the same bytes on any thread count.

use super::*;
use crate::compile::adapt::adapt_cut;
use crate::eval::evaluate_source;
use crate::library::builtin::builtin_model;
use crate::motion::Pose;
use nalgebra::{Matrix3, Point3, Rotation3, UnitQuaternion, Vector3};

const MM: f64 = 1e-3;

fn settings(header: &str) -> Settings {
    let src = format!("units mm\n{header}\ncut line from (10, 10) to (40, 10)\n");
    let ev = evaluate_source("t.carve", &src, None);
    assert!(ev.diagnostics.is_empty(), "{:?}", ev.diagnostics);
    ev.drawing.expect("evaluates").settings
}

/// A straight cut in the workpiece frame from `a` to `b` with the TCP `depth` below the
/// surface all the way and the edge upright across it (shaft horizontal, along the cut):
/// every cross-section of the groove is the edge's own.
fn line(settings: &Settings, a: [f64; 2], b: [f64; 2], depth: f64) -> CutPath {
    let d = Vector3::new(b[0] - a[0], b[1] - a[1], 0.0).normalize();
    // Tool x across (to the left), tool y up, tool z along the cut.
    let m = Matrix3::from_columns(&[Vector3::z().cross(&d), Vector3::z(), d]);
    let local = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
    let place = workpiece_frame(settings);
    CutPath::from_phase(0, 3.0, 101, (0.0, 1.0), |z| {
        let p = Point3::new(a[0] + (b[0] - a[0]) * z, a[1] + (b[1] - a[1]) * z, -depth);
        Pose::new((place * p).coords, place.rotation * local)
    })
}

/// [`line`] along the workpiece x from `(x0, y)` to `(x1, y)`.
fn straight(settings: &Settings, x0: f64, x1: f64, y: f64, depth: f64) -> CutPath {
    line(settings, [x0, y], [x1, y], depth)
}

fn run(settings: &Settings, paths: &[&CutPath], resolution: f64) -> Simulation {
    simulate(paths, &Setup::new(settings, resolution).expect("valid"))
}

/// The groove of the one cut `path`.
fn first(settings: &Settings, path: &CutPath, resolution: f64) -> Groove {
    run(settings, &[path], resolution).grooves.remove(0)
}

/// The circular segment a gouge of radius `r` cuts at depth `d`: its chord and area.
fn segment(r: f64, d: f64) -> (f64, f64) {
    let chord = 2.0 * (2.0 * r * d - d * d).sqrt();
    let area = r * r * ((r - d) / r).acos() - (r - d) * (0.5 * chord);
    (chord, area)
}

#[test]
fn a_straight_cut_at_constant_depth_is_the_edge_s_circular_segment() {
    let s = settings("workpiece origin=(400, -60)");
    let res = 0.1 * MM;
    for d in [0.3 * MM, 1.0 * MM, 2.5 * MM] {
        let path = straight(&s, 10.0 * MM, 40.0 * MM, 20.03 * MM, d);
        let g = &first(&s, &path, res);
        let (chord, area) = segment(7.5 * MM, d);
        assert!(
            (g.width_mean - chord).abs() < res,
            "d {d}: {} vs {chord}",
            g.width_mean
        );
        assert!(
            (g.width_max - chord).abs() < res,
            "d {d}: {} vs {chord}",
            g.width_max
        );
        assert!(
            (g.depth_max - d).abs() < 0.01 * res,
            "{} vs {d}",
            g.depth_max
        );
        assert!(
            (g.depth_mean - d).abs() < 0.01 * res,
            "{} vs {d}",
            g.depth_mean
        );
        assert!((g.length - 30.0 * MM).abs() < 2.0 * res, "{}", g.length);
        let v = area * 30.0 * MM;
        assert!((g.volume - v).abs() < 0.01 * v, "{} vs {v}", g.volume);
        assert!(g.corners_in_wood.is_empty(), "{:?}", g.corners_in_wood);
        // The edges: one run, left of the path (+y, the cut runs along +x) and right of
        // it, half the chord either side of y = 20.03 mm, from x = 10 to 40 mm.
        assert_eq!(g.edges.len(), 1, "d {d}");
        let run = &g.edges[0];
        for [l, r] in run {
            assert!((l[1] - (20.03 * MM + chord / 2.0)).abs() < res, "{l:?}");
            assert!((r[1] - (20.03 * MM - chord / 2.0)).abs() < res, "{r:?}");
        }
        let (a, b) = (run[0][0][0], run[run.len() - 1][0][0]);
        assert!((a - 10.0 * MM).abs() < 2.0 * res && (b - 40.0 * MM).abs() < 2.0 * res);
    }
}

#[test]
fn chisels_and_v_tools_cut_their_own_cross_sections_and_buried_corners_are_found() {
    let res = 0.1 * MM;
    let chisel = settings("tool edge=chisel edge_width=6mm");
    let path = straight(&chisel, 10.0 * MM, 30.0 * MM, 20.0 * MM, 0.5 * MM);
    let g = &first(&chisel, &path, res);
    assert!(
        (g.width_max - 6.0 * MM).abs() <= 1.01 * res,
        "{}",
        g.width_max
    );
    // A chisel below the surface has both corners in the wood all along.
    assert_eq!(g.corners_in_wood.len(), 1, "{:?}", g.corners_in_wood);
    let c = &g.corners_in_wood[0];
    assert!(c.from < res && (c.to - 20.0 * MM).abs() < res, "{c:?}");
    let v = settings("tool edge=vtool edge_width=10mm edge_angle=90deg");
    let path = straight(&v, 10.0 * MM, 30.0 * MM, 20.0 * MM, 2.0 * MM);
    let g = &first(&v, &path, res);
    assert!((g.width_mean - 4.0 * MM).abs() < res, "{}", g.width_mean);
    assert!(g.corners_in_wood.is_empty());
    // A gouge deeper than its corners: the groove is as wide as the tool, corners torn.
    let gouge = settings("tool edge=gouge edge_width=10mm edge_radius=8mm");
    let path = straight(&gouge, 10.0 * MM, 30.0 * MM, 20.0 * MM, 3.0 * MM);
    let g = &first(&gouge, &path, res);
    assert!(
        (g.width_max - 10.0 * MM).abs() <= 1.01 * res,
        "{}",
        g.width_max
    );
    assert!(!g.corners_in_wood.is_empty());
}

/// The first cut of a one-cut program, adapted with the built-in library.
fn adapted(header: &str, cut: &str) -> (Settings, CutPath) {
    let src = format!("units mm\n{header}\n{cut}\n");
    let ev = evaluate_source("t.carve", &src, None);
    let d = ev.drawing.expect("evaluates");
    let a = adapt_cut(&d.cuts[0], 0, &d.settings, builtin_model()).expect("adapts");
    (d.settings, a.path)
}

fn close(a: &Groove, b: &Groove, cell: f64, what: &str) {
    let tol = cell * (1.0 + 1e-9);
    assert!(
        (a.width_max - b.width_max).abs() <= tol,
        "{what} width {a:?} {b:?}"
    );
    assert!(
        (a.width_mean - b.width_mean).abs() <= tol,
        "{what} width {a:?} {b:?}"
    );
    assert!(
        (a.length - b.length).abs() < 2.0 * cell,
        "{what} length {a:?} {b:?}"
    );
    assert!(
        (a.depth_max - b.depth_max).abs() < 0.1 * cell,
        "{what} depth {a:?} {b:?}"
    );
    assert!(
        (a.depth_mean - b.depth_mean).abs() < 0.1 * cell,
        "{what} depth {a:?} {b:?}"
    );
    assert!(
        (a.volume - b.volume).abs() < 0.02 * a.volume,
        "{what} volume {a:?} {b:?}"
    );
}

#[test]
fn a_board_turned_and_moved_gives_the_same_groove() {
    let cut = "cut arc center (40, 10) radius 30 from 150deg to 100deg cw with plane_offset=-1";
    let (a, pa) = adapted("workpiece origin=(400, -60)", cut);
    let (b, pb) = adapted("workpiece origin=(350, 20) heading=37deg", cut);
    let res = 0.1 * MM;
    let (ga, gb) = (&first(&a, &pa, res), &first(&b, &pb, res));
    assert!(ga.volume > 0.0 && ga.width_max > 3.0 * MM, "{ga:?}");
    close(ga, gb, res, "turned");
}

/// Stated in `docs/simulation.md`: halving the cell from 0.1 to 0.05 mm moves width
/// (mean and max) by at most 0.1 mm, depth by less than 0.01 mm, volume by less than 2%.
#[test]
fn halving_the_cells_changes_the_groove_by_less_than_the_stated_tolerance() {
    for cut in [
        "cut line from (10, 10) to (40, 10) with plane_offset=-5",
        "cut arc center (40, 10) radius 30 from 150deg to 100deg cw with plane_offset=-1",
    ] {
        let (s, p) = adapted("workpiece origin=(400, -60)", cut);
        let coarse = &first(&s, &p, 0.1 * MM);
        let fine = &first(&s, &p, 0.05 * MM);
        assert!(coarse.depth_max > 0.2 * MM, "{coarse:?}");
        close(coarse, fine, 0.1 * MM, cut);
    }
}

#[test]
fn crossing_cuts_remove_less_together_and_a_repeated_cut_removes_nothing() {
    let s = settings("workpiece origin=(400, -60)");
    let a = straight(&s, 10.0 * MM, 40.0 * MM, 20.0 * MM, 1.0 * MM);
    // Across `a`, through its middle.
    let b = line(&s, [25.0 * MM, 5.0 * MM], [25.0 * MM, 35.0 * MM], 1.0 * MM);
    let res = 0.1 * MM;
    let va = run(&s, &[&a], res).grooves[0].volume;
    let vb = run(&s, &[&b], res).grooves[0].volume;
    let both = run(&s, &[&a, &b], res);
    let together: f64 = both.grooves.iter().map(|g| g.volume).sum();
    assert!(together < va + vb - 0.01 * va, "{together} vs {va} + {vb}");
    assert_eq!(both.grooves[0].volume, va, "the first cut is carved alone");
    let twice = run(&s, &[&a, &a], res);
    assert_eq!(twice.grooves[0].volume, va);
    assert_eq!(twice.grooves[1].volume, 0.0, "{:?}", twice.grooves[1]);
    assert_eq!(twice.grooves[1].width_max, 0.0);
}

#[test]
fn the_same_bytes_on_one_thread_and_on_many() {
    let cuts = [
        "cut line from (10, 10) to (40, 10) with plane_offset=-5",
        "cut arc center (40, 10) radius 30 from 150deg to 100deg cw with plane_offset=-1",
        "cut line from (20, 0) to (25, 30) with plane_offset=-4",
    ];
    let (s, paths): (Vec<Settings>, Vec<CutPath>) = cuts
        .iter()
        .map(|c| adapted("workpiece origin=(400, -60)", c))
        .unzip();
    let refs: Vec<&CutPath> = paths.iter().collect();
    let setup = Setup::new(&s[0], 0.1 * MM).expect("valid");
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a pool");
        pool.install(|| simulate(&refs, &setup))
    };
    let (one, many) = (on(1), on(3));
    assert_eq!(one.grooves, many.grooves);
    let tiles = |s: &Simulation| -> Vec<((i32, i32), Vec<u32>)> {
        s.board
            .iter()
            .map(|(t, v)| (t, v.iter().map(|z| z.to_bits()).collect()))
            .collect()
    };
    assert_eq!(tiles(&one), tiles(&many));
    assert!(one.board.tiles() > 0);
}

#[test]
fn resolutions_out_of_range_are_refused_with_the_range() {
    let s = settings("");
    let e = Setup::new(&s, 0.0).unwrap_err();
    assert!(e.contains("from 0.01 to 2 mm"), "{e}");
    assert!(Setup::new(&s, f64::NAN).is_err());
}
