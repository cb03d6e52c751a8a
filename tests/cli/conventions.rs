//! The command line's conventions: `-` reads the program from stdin, `-o -` writes to
//! stdout (and refuses what is not one text), a byte order mark is accepted, `--color`
//! and `NO_COLOR`, `preview -o x.png` writes a real PNG, a misspelt command gets "did you
//! mean", a missing output folder is named, `--message-format json` on every command
//! that reports diagnostics.

use crate::common::{carvec, carvec_with};

/// A small program that compiles.
const PROGRAM: &str = "units mm\ncut line from (0, 0) to (30, 0)\n";

#[test]
fn dash_reads_the_program_from_stdin_and_writes_to_stdout() {
    let (code, out, err) = carvec_with(&["-", "-o", "-"], PROGRAM, &[]);
    assert_eq!(code, 0, "{err}");
    let text = String::from_utf8(out).unwrap();
    assert!(text.starts_with('#'), "a .traj on stdout: {text:.200}");
    assert!(err.contains("<stdin>: 1 cuts"), "{err}");
    // The same bytes as the file compile writes.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("p.carve");
    std::fs::write(&file, PROGRAM).unwrap();
    let traj = dir.path().join("p.traj");
    let (code, _, err) = carvec(&[file.to_str().unwrap(), "-o", traj.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let written = std::fs::read_to_string(&traj).unwrap();
    let strip = |t: &str| {
        t.lines()
            .filter(|l| !l.contains("source"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(strip(&written), strip(&text), "same trajectory");
    // CSV by name, and the other commands read stdin too.
    let (code, out, err) = carvec_with(
        &["compile", "-", "-o", "-", "--format", "csv"],
        PROGRAM,
        &[],
    );
    assert_eq!(code, 0, "{err}");
    assert!(String::from_utf8(out).unwrap().starts_with("t,"), "csv");
    let (code, _, err) = carvec_with(&["check", "-", "--front-end"], PROGRAM, &[]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("<stdin>: ok, 1 cut"), "{err}");
    let (code, out, _) = carvec_with(&["cuts", "-"], PROGRAM, &[]);
    assert_eq!(code, 0);
    assert!(String::from_utf8(out).unwrap().contains("1 cut"));
    let (code, out, err) = carvec_with(&["preview", "-", "-o", "-"], PROGRAM, &[]);
    assert_eq!(code, 0, "{err}");
    assert!(String::from_utf8(out).unwrap().starts_with("<svg"), "svg");
    // Errors in a program from stdin are placed in `<stdin>`.
    let (code, _, err) = carvec_with(&["check", "-"], "cut line from (0, 0) to (0, 0)\n", &[]);
    assert_eq!(code, 1);
    assert!(err.contains("<stdin>:1:"), "{err}");
}

#[test]
fn dash_output_refuses_what_is_not_one_text() {
    let (code, out, err) = carvec_with(&["-", "-o", "-", "--format", "krl"], PROGRAM, &[]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert!(
        err.contains("two files") && err.contains("-o rope.src"),
        "{err}"
    );
    let (code, _, err) = carvec(&["demos", "synth", "--seed", "1", "-o", "-"]);
    assert_eq!(code, 2);
    assert!(err.contains("folder of files"), "{err}");
    let (code, _, err) = carvec(&["watch", "examples/rope.carve", "-o", "-"]);
    assert_eq!(code, 2);
    assert!(err.contains("give a file name"), "{err}");
    let (code, _, err) = carvec(&["watch", "-", "-o", "x.svg"]);
    assert_eq!(code, 2);
    assert!(err.contains("standard input"), "{err}");
}

#[test]
fn a_byte_order_mark_is_accepted() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bom.carve");
    std::fs::write(&file, format!("\u{feff}{PROGRAM}")).unwrap();
    let (code, _, err) = carvec(&["check", file.to_str().unwrap(), "--front-end"]);
    assert_eq!(code, 0, "{err}");
    // A mistake's column is still counted from the text after it.
    std::fs::write(&file, "\u{feff}cut line from (0, 0) to (0, 0)\n").unwrap();
    let (code, _, err) = carvec(&["check", file.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("E0302"), "{err}");
}

#[test]
fn color_follows_the_flag_and_no_color() {
    let bad = "cut line from (0, 0) to (0, 0)\n";
    let esc = |s: &str| s.contains('\u{1b}');
    let (_, _, err) = carvec_with(&["check", "-"], bad, &[]);
    assert!(!esc(&err), "no colour into a pipe");
    let (_, _, err) = carvec_with(&["check", "-", "--color", "always"], bad, &[]);
    assert!(esc(&err), "--color always colours: {err}");
    let (_, _, err) = carvec_with(
        &["--color", "always", "check", "-"],
        bad,
        &[("NO_COLOR", "1")],
    );
    assert!(esc(&err), "an explicit flag wins over NO_COLOR");
    let (_, _, err) = carvec_with(&["check", "-", "--color", "never"], bad, &[]);
    assert!(!esc(&err));
    let (code, _, err) = carvec(&["check", "x.carve", "--color", "sometimes"]);
    assert_eq!(code, 2);
    assert!(err.contains("auto") && err.contains("always"), "{err}");
}

#[test]
fn preview_writes_a_real_png() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("rope.PNG");
    let (code, _, err) = carvec(&[
        "preview",
        "examples/rope.carve",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "a PNG signature");
    // Width and height (IHDR) are twice the SVG's.
    let svg = dir.path().join("rope.svg");
    let (code, _, _) = carvec(&[
        "preview",
        "examples/rope.carve",
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let attr = |n: &str| -> u32 {
        doc.root_element()
            .attribute(n)
            .unwrap()
            .parse::<f64>()
            .unwrap()
            .round() as u32
    };
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    assert_eq!(&bytes[12..16], b"IHDR");
    assert_eq!(be(&bytes[16..20]), 2 * attr("width"));
    assert_eq!(be(&bytes[20..24]), 2 * attr("height"));
    let plot = dir.path().join("skills.png");
    let (code, _, err) = carvec(&["skills", "plot", "default", "-o", plot.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(&std::fs::read(&plot).unwrap()[..4], b"\x89PNG");
}

#[test]
fn a_misspelt_command_gets_did_you_mean() {
    let (code, _, err) = carvec(&["compil", "examples/rope.carve", "-o", "x.traj"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("`compil` is not a command") && err.contains("did you mean `carvec compile`?"),
        "{err}"
    );
    let (code, _, err) = carvec(&["previw", "examples/rope.carve"]);
    assert_eq!(code, 2);
    assert!(err.contains("`carvec preview`"), "{err}");
    // A missing file that is like no command is a missing file.
    let (code, _, err) = carvec(&["nothing_here.carve", "-o", "x.traj"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read `nothing_here.carve`"), "{err}");
}

#[test]
fn a_missing_output_folder_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("no_such_folder");
    for out in [
        "rope.traj",
        "rope.json",
        "rope.script",
        "rope.svg",
        "rope.png",
    ] {
        let path = folder.join(out);
        let cmd: &[&str] = if out.ends_with(".svg") || out.ends_with(".png") {
            &["preview"]
        } else {
            &[]
        };
        let args: Vec<&str> = cmd
            .iter()
            .copied()
            .chain(["examples/rope.carve", "-o", path.to_str().unwrap()])
            .collect();
        let (code, _, err) = carvec(&args);
        assert_eq!(code, 2, "{out}: {err}");
        assert!(
            err.contains(&format!("the folder `{}` does not exist", folder.display())),
            "{out}: {err}"
        );
        assert!(!err.contains(".carvec-"), "no temporary file named: {err}");
    }
}

#[test]
fn message_format_json_on_every_command_with_diagnostics() {
    let bad = "cut line from (0, 0) to (0, 0)\n";
    let json_lines = |text: &str| -> Vec<serde_json::Value> {
        text.lines()
            .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
            .collect()
    };
    // Commands without an output of their own on stdout: JSON on stdout.
    for args in [
        &["check", "-", "--message-format", "json"][..],
        &[
            "compile",
            "-",
            "-o",
            "/dev/null",
            "--format",
            "traj",
            "--message-format",
            "json",
        ],
        &[
            "preview",
            "-",
            "-o",
            "/dev/null",
            "--message-format",
            "json",
        ],
    ] {
        let (code, out, _) = carvec_with(args, bad, &[]);
        assert_eq!(code, 1, "{args:?}");
        let lines = json_lines(&String::from_utf8(out).unwrap());
        assert_eq!(lines.len(), 1, "{args:?}");
        assert_eq!(lines[0]["code"], "E0302", "{args:?}");
    }
    // Commands whose stdout carries their output: JSON on stderr.
    for args in [
        &["cuts", "-", "--message-format", "json"][..],
        &["explain", "-", "--message-format", "json"],
        &["compile", "-", "-o", "-", "--message-format", "json"],
    ] {
        let (code, out, err) = carvec_with(args, bad, &[]);
        assert_eq!(code, 1, "{args:?}");
        assert!(out.is_empty(), "{args:?}");
        let lines = json_lines(&err);
        assert_eq!(lines[0]["code"], "E0302", "{args:?}: {err}");
    }
}
