//! `carvec fmt`: in place (only files that change, permissions kept), `--check`, `-`
//! from stdin, and a file with syntax errors refused with its diagnostics.

use super::common::{carvec, carvec_with};

const MESSY: &str = "units mm\nlet   w=50mm // width\ncut line from (8,7) to (8+w,7)\n";
const TIDY: &str = "units mm\nlet w = 50mm // width\ncut line from (8, 7) to (8 + w, 7)\n";

#[test]
fn formats_in_place_and_check_lists_what_would_change() {
    let dir = tempfile::tempdir().unwrap();
    let messy = dir.path().join("messy.carve");
    let tidy = dir.path().join("tidy.carve");
    std::fs::write(&messy, MESSY).unwrap();
    std::fs::write(&tidy, TIDY).unwrap();
    let (m, t) = (messy.to_str().unwrap(), tidy.to_str().unwrap());

    let (code, out, err) = carvec(&["fmt", "--check", m, t]);
    assert_eq!(
        (code, out.as_str()),
        (1, format!("{m}\n").as_str()),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(&messy).unwrap(),
        MESSY,
        "--check writes nothing"
    );

    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&messy, std::fs::Permissions::from_mode(0o640)).unwrap();
    }
    let (code, _, err) = carvec(&["fmt", m, t]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(std::fs::read_to_string(&messy).unwrap(), TIDY);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(&messy).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o640, "the file keeps its permissions");
    }
    let (code, out, _) = carvec(&["fmt", "--check", m, t]);
    assert_eq!((code, out.as_str()), (0, ""));
    // Nothing but the two files in the folder: no temporary left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
}

#[test]
fn a_file_with_syntax_errors_is_refused_with_its_diagnostics() {
    let dir = tempfile::tempdir().unwrap();
    let broken = dir.path().join("broken.carve");
    let text = "let w = (1,\ncut line from (0, 0) to (1, 1)\n";
    std::fs::write(&broken, text).unwrap();
    let (code, _, err) = carvec(&["fmt", broken.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("E0103") && err.contains("not formatted"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&broken).unwrap(), text);
    let (code, _, err) = carvec(&["fmt", dir.path().join("missing.carve").to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("cannot read"), "{err}");
}

#[test]
fn a_dash_formats_standard_input_to_standard_output() {
    let (code, out, _) = carvec_with(&["fmt", "-"], MESSY, &[]);
    assert_eq!(code, 0);
    assert_eq!(String::from_utf8(out).unwrap(), TIDY);
}
