//! `file://` URIs and paths.
//!
//! lsp-types 0.97 carries URIs as `fluent_uri` values without path conversions, so the
//! two directions are written here (by hand, a few lines each): a path becomes
//! `file://` plus its bytes, percent-encoded outside the unreserved set and `/`; a
//! `file` URI with an empty or `localhost` authority becomes its percent-decoded path.
//! Other schemes (`untitled:`, `vscode-notebook-cell:`) have no path: such documents are
//! analysed with `use` paths relative to the server's working directory.

use lsp_types::Uri;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// The `file://` URI of an absolute path; `None` for a relative path or one that is not
/// UTF-8 after all.
pub fn file_uri(path: &Path) -> Option<Uri> {
    if !path.is_absolute() {
        return None;
    }
    let mut s = String::from("file://");
    for b in path.to_str()?.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    Uri::from_str(&s).ok()
}

/// The path of a `file` URI on this machine; `None` for other schemes, remote hosts
/// or a malformed escape.
pub fn uri_path(uri: &Uri) -> Option<PathBuf> {
    if !uri.scheme()?.as_str().eq_ignore_ascii_case("file") {
        return None;
    }
    if let Some(auth) = uri.authority() {
        let host = auth.host().as_str();
        if !host.is_empty() && !host.eq_ignore_ascii_case("localhost") {
            return None;
        }
    }
    let bytes = percent_decode(uri.path().as_str())?;
    let path = PathBuf::from(String::from_utf8(bytes).ok()?);
    path.is_absolute().then_some(path)
}

fn percent_decode(s: &str) -> Option<Vec<u8>> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = std::str::from_utf8(b.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_with_spaces_and_unicode() {
        let p = Path::new("/home/me/my boards/rosé #1.carve");
        let uri = file_uri(p).expect("absolute");
        assert_eq!(
            uri.as_str(),
            "file:///home/me/my%20boards/ros%C3%A9%20%231.carve"
        );
        assert_eq!(uri_path(&uri).as_deref(), Some(p));
    }

    #[test]
    fn other_uris_have_no_path() {
        for s in [
            "untitled:Untitled-1",
            "file://server/share/a.carve",
            "https://example.com/a.carve",
        ] {
            let uri = Uri::from_str(s).expect("valid uri");
            assert_eq!(uri_path(&uri), None, "{s}");
        }
        assert!(file_uri(Path::new("relative.carve")).is_none());
        let local = Uri::from_str("file://localhost/tmp/a.carve").expect("valid");
        assert_eq!(uri_path(&local), Some(PathBuf::from("/tmp/a.carve")));
    }
}
