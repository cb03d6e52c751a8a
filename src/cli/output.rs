//! Writing output files atomically: a temporary file in the same folder, then a rename,
//! so a failed or interrupted run never leaves a partial file or clobbers an existing one.
//!
//! What the output path names decides how it is written ([`Target`]):
//!
//! - a regular file, or nothing yet: written atomically as above;
//! - a symbolic link: its target is what gets replaced (atomically, beside the target),
//!   the link stays;
//! - a device, a FIFO or a socket (`/dev/null`, `/dev/stdout`, a named pipe): written
//!   to directly, in place, since it cannot be replaced (and must not be);
//! - a read-only file: refused, left as it is.
//!
//! A missing folder is named in the error (`the folder `out` does not exist`), not the
//! temporary file that could not be made in it. `-o -` is standard output
//! ([`is_stdout`]): the commands write their text there in one piece, after the checks.
//!
//! Temporary files are named `.NAME.carvec-XXXXXX.tmp` beside the output `NAME`; one
//! left behind by a killed run (older than [`STALE`]) is removed by the next write of
//! the same output.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Age after which a temporary file of an output is taken as left by a killed run.
pub const STALE: Duration = Duration::from_secs(3600);

/// How an output path is written.
#[derive(Debug, PartialEq)]
enum Target {
    /// Replace this regular file (or create it) atomically.
    Replace(PathBuf),
    /// Write into this special file in place.
    InPlace(PathBuf),
}

/// Where writing `path` goes, or why it must not be written.
fn target(path: &Path) -> std::io::Result<Target> {
    let resolved = match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => std::fs::canonicalize(path).or_else(|_| {
            // A dangling link: create its target.
            let link = std::fs::read_link(path)?;
            Ok::<_, std::io::Error>(match path.parent() {
                Some(dir) => dir.join(link),
                None => link,
            })
        })?,
        _ => path.to_path_buf(),
    };
    match std::fs::metadata(&resolved) {
        Ok(m) if m.is_dir() => Err(std::io::Error::other("it is a folder")),
        Ok(m) if !m.is_file() => Ok(Target::InPlace(resolved)),
        Ok(m) if m.permissions().readonly() => Err(std::io::Error::new(
            std::io::ErrorKind::PermissionDenied,
            "the file is read-only (carvec does not replace it)",
        )),
        _ => Ok(Target::Replace(resolved)),
    }
}

/// True for the output name `-`: standard output.
pub fn is_stdout(path: &Path) -> bool {
    path == Path::new("-")
}

/// Writes `bytes` to standard output in one piece; a closed pipe is not an error.
pub fn write_stdout(bytes: &[u8]) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|_| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => r,
    }
}

/// The folder an output goes in (`.` for a bare name), checked to exist: the error
/// names the folder, where creating the temporary file would name that file.
fn folder_of(path: &Path) -> std::io::Result<&Path> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => Ok(dir),
        Ok(_) => Err(std::io::Error::other(format!(
            "`{}` is not a folder",
            dir.display()
        ))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(std::io::Error::new(
            e.kind(),
            format!("the folder `{}` does not exist", dir.display()),
        )),
        Err(e) => Err(in_folder(dir, e)),
    }
}

/// An error about a file made in `dir`, told about the folder (without the name of
/// the temporary file the error may carry).
fn in_folder(dir: &Path, e: std::io::Error) -> std::io::Error {
    let kind = e.kind();
    let why = match kind {
        std::io::ErrorKind::Other => e.to_string(),
        _ => std::io::Error::from(kind).to_string(),
    };
    std::io::Error::new(
        kind,
        format!(
            "cannot create a file in the folder `{}`: {why}",
            dir.display()
        ),
    )
}

/// Writes `bytes` to `path` atomically (temp file + rename in the same directory).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Writes to `path` atomically through `write`, which gets a buffered writer on a
/// temporary file in the same directory; the file is renamed over `path` only when `write`
/// succeeds, so an error (or a caller that decides not to keep the output) leaves an
/// existing file untouched and no stray file behind. A device or FIFO is written in
/// place instead (see the module documentation).
pub fn write_atomic_with<F>(path: &Path, write: F) -> std::io::Result<()>
where
    F: FnOnce(&mut std::io::BufWriter<&std::fs::File>) -> std::io::Result<()>,
{
    let path = match target(path)? {
        Target::InPlace(special) => {
            let file = std::fs::OpenOptions::new().write(true).open(special)?;
            let mut w = std::io::BufWriter::with_capacity(1 << 20, &file);
            write(&mut w)?;
            return w.flush();
        }
        Target::Replace(path) => path,
    };
    let dir = folder_of(&path)?;
    let prefix = temp_prefix(&path);
    remove_stale(dir, &prefix);
    let tmp = tempfile::Builder::new()
        .prefix(&prefix)
        .suffix(".tmp")
        .tempfile_in(dir)
        .map_err(|e| in_folder(dir, e))?;
    {
        let mut w = std::io::BufWriter::with_capacity(1 << 20, tmp.as_file());
        write(&mut w)?;
        w.flush()?;
    }
    finish(tmp, &path)
}

/// `.NAME.carvec-`: the start of the name of every temporary file of output `NAME`.
fn temp_prefix(path: &Path) -> String {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    format!(".{name}.carvec-")
}

/// Removes temporary files of the same output older than [`STALE`] (left by a run that
/// was killed). Errors are ignored: this is tidying, the write does not depend on it.
fn remove_stale(dir: &Path, prefix: &str) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let name = name.to_string_lossy();
        if !(name.starts_with(prefix) && name.ends_with(".tmp")) {
            continue;
        }
        let old = entry
            .metadata()
            .ok()
            .filter(|m| m.is_file())
            .and_then(|m| m.modified().ok())
            .and_then(|t| t.elapsed().ok())
            .is_some_and(|age| age > STALE);
        if old {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Writes several files atomically together: every file to a temporary file beside it
/// first, and only when all were written each is renamed over its path (a robot program
/// of several files is never left half old, half new by a failed write).
pub fn write_atomic_all(files: &[(std::path::PathBuf, &[u8])]) -> std::io::Result<()> {
    let mut temps = Vec::with_capacity(files.len());
    for (path, bytes) in files {
        let dir = folder_of(path)?;
        let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(|e| in_folder(dir, e))?;
        tmp.write_all(bytes)?;
        temps.push(tmp);
    }
    for (tmp, (path, _)) in temps.into_iter().zip(files) {
        finish(tmp, path)?;
    }
    Ok(())
}

/// Permissions, sync and rename of a written temporary file.
fn finish(tmp: tempfile::NamedTempFile, path: &Path) -> std::io::Result<()> {
    // A temporary file is private (0600); the output gets the permissions of the file
    // it replaces, or ordinary ones (0644 before the umask) when it is new.
    match std::fs::metadata(path) {
        Ok(m) => tmp.as_file().set_permissions(m.permissions())?,
        Err(_) => set_new_file_permissions(tmp.as_file())?,
    }
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

#[cfg(unix)]
fn set_new_file_permissions(file: &std::fs::File) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    file.set_permissions(std::fs::Permissions::from_mode(0o644))
}

#[cfg(not(unix))]
fn set_new_file_permissions(_file: &std::fs::File) -> std::io::Result<()> {
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_atomically_and_keeps_permissions() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.traj");
        write_atomic(&path, b"one").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"one");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
            assert_eq!(mode, 0o644);
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o600)).unwrap();
        }
        write_atomic(&path, b"two").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
            assert_eq!(mode, 0o600);
        }
        // Nothing but the output is left in the folder.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn special_files_are_written_in_place_and_links_through() {
        let dir = tempfile::tempdir().unwrap();
        // A device stays a device.
        write_atomic(Path::new("/dev/null"), b"gone").unwrap();
        assert!(!std::fs::metadata("/dev/null").unwrap().is_file());
        let full = write_atomic(Path::new("/dev/full"), b"no room");
        assert!(full.is_err(), "a full device is an error");
        assert!(!std::fs::metadata("/dev/full").unwrap().is_file());
        // A link's target is replaced; the link stays a link.
        let real = dir.path().join("real.traj");
        std::fs::write(&real, b"old").unwrap();
        let link = dir.path().join("link.traj");
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(&real, &link).unwrap();
            write_atomic(&link, b"new").unwrap();
            assert!(std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink());
            assert_eq!(std::fs::read(&real).unwrap(), b"new");
        }
        // A read-only file is refused and left as it is.
        let ro = dir.path().join("ro.traj");
        std::fs::write(&ro, b"keep").unwrap();
        let mut perms = std::fs::metadata(&ro).unwrap().permissions();
        perms.set_readonly(true);
        std::fs::set_permissions(&ro, perms).unwrap();
        let err = write_atomic(&ro, b"replace").unwrap_err();
        assert!(err.to_string().contains("read-only"), "{err}");
        assert_eq!(std::fs::read(&ro).unwrap(), b"keep");
    }

    #[test]
    fn a_missing_folder_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("nowhere").join("o.traj");
        let err = write_atomic(&out, b"x").unwrap_err().to_string();
        let folder = dir.path().join("nowhere");
        assert_eq!(
            err,
            format!("the folder `{}` does not exist", folder.display())
        );
        let err = write_atomic_all(&[(out, b"x".as_slice())])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("nowhere") && !err.contains(".carvec-"),
            "{err}"
        );
    }

    #[test]
    fn stale_temporaries_of_the_output_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("o.traj");
        let stale = dir.path().join(".o.traj.carvec-abc123.tmp");
        let fresh = dir.path().join(".o.traj.carvec-def456.tmp");
        let other = dir.path().join(".p.traj.carvec-abc123.tmp");
        for p in [&stale, &fresh, &other] {
            std::fs::write(p, b"partial").unwrap();
        }
        let old = std::time::SystemTime::now() - STALE - Duration::from_secs(60);
        for p in [&stale, &other] {
            std::fs::File::options()
                .write(true)
                .open(p)
                .unwrap()
                .set_modified(old)
                .unwrap();
        }
        write_atomic(&out, b"done").unwrap();
        assert!(
            !stale.exists(),
            "a stale temporary of this output is removed"
        );
        assert!(fresh.exists(), "a fresh one may be another run's");
        assert!(other.exists(), "another output's is not touched");
    }
}
