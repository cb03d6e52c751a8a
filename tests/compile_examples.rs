//! Every example compiles through the `carvec` binary with the built-in library; the written
//! `.traj` is parsed back and checked; a failing compile leaves an existing output
//! untouched; two compiles are byte-identical. (`tests/compile_snapshots.rs` checks the
//! compiled `.traj` of every example and standard pattern in more detail, in process.)

use carvec::motion::format::Format;
use std::path::Path;
use std::process::Command;

fn carvec() -> Command {
    Command::new(env!("CARGO_BIN_EXE_carvec"))
}

fn compile_to(example: &str, out: &Path) -> std::process::Output {
    carvec()
        .arg(format!("examples/{example}.carve"))
        .arg("-o")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn examples_compile_and_read_back_sane() {
    let dir = tempfile::tempdir().unwrap();
    for example in ["rope", "naguri", "naguri_arcs", "flower", "tour"] {
        let out = dir.path().join(format!("{example}.traj"));
        let run = compile_to(example, &out);
        assert!(
            run.status.success(),
            "{example}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        // The examples are what makers copy: no warnings (every cut reaches the wood,
        // none is unlike the demonstrations).
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!stderr.contains("Warning"), "{example}: {stderr}");
        let text = std::fs::read_to_string(&out).unwrap();
        let parsed = Format::Traj.dialect().parse(&text).unwrap();
        let period = parsed.period.unwrap();
        assert!((period - 0.01).abs() < 1e-12);
        let s = &parsed.samples;
        for (i, w) in s.windows(2).enumerate() {
            assert!(
                (w[1].t - w[0].t - period).abs() < 1e-5,
                "{example}: sample {i} time step {}",
                w[1].t - w[0].t
            );
            let (a, b) = (w[0].pose.orientation, w[1].pose.orientation);
            assert!(
                a.coords.dot(&b.coords) > 0.0,
                "{example}: quaternion sign flip at {i}"
            );
        }
        for x in s {
            assert!((x.pose.orientation.norm() - 1.0).abs() < 1e-6);
            if !x.kind.is_cut_path() {
                // Travel and home moves stay above the surface (-18.2 mm) plus clearance.
                assert!(
                    x.pose.position.z > -0.0182 + 1e-3,
                    "{example}: travel at {}",
                    x.pose.position.z
                );
            }
        }
        // Rest at start and end.
        let v = |a: &carvec::motion::Sample, b: &carvec::motion::Sample| {
            (b.pose.position - a.pose.position).norm() / (b.t - a.t)
        };
        assert!(v(&s[0], &s[1]) < 1e-3 && v(&s[s.len() - 2], &s[s.len() - 1]) < 1e-3);
    }
}

#[test]
fn a_failed_compile_writes_nothing_and_keeps_the_old_output() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rope.traj");
    std::fs::write(&out, "previous output\n").unwrap();
    let bad = dir.path().join("deep.carve");
    std::fs::write(
        &bad,
        "units mm\ncut line from (0, 0) to (30, 0) with plane_offset=-7.5\n",
    )
    .unwrap();
    let run = carvec().arg(&bad).arg("-o").arg(&out).output().unwrap();
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("E0711") && stderr.contains("deeper than the limit"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "previous output\n");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        2,
        "no stray files"
    );
}

#[test]
fn two_compiles_are_byte_identical() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.traj"), dir.path().join("b.traj"));
    assert!(compile_to("naguri_arcs", &a).status.success());
    assert!(compile_to("naguri_arcs", &b).status.success());
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

#[test]
fn unknown_skill_is_an_error_listing_the_skills() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("s.carve");
    std::fs::write(
        &src,
        "units mm\ncut line from (0, 0) to (30, 0) with skill=straight_shrt\n",
    )
    .unwrap();
    let run = carvec()
        .arg(&src)
        .arg("-o")
        .arg(dir.path().join("s.traj"))
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("unknown skill `straight_shrt`"), "{stderr}");
    assert!(stderr.contains("did you mean `straight_short`"), "{stderr}");
    assert!(!dir.path().join("s.traj").exists());
}
