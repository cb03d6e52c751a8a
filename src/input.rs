//! Reading input files within a size limit, and the stack the front end runs on.
//!
//! Every file carvec reads (programs, used files, skill libraries, demonstrations) is
//! read through [`read_bounded`]: the read stops one byte past the limit, so a huge
//! file, `/dev/zero` or an endless pipe is an error after a bounded amount of work and
//! memory, never an abort. The limits are documented in `docs/limits.md`.

use std::fmt;
use std::io::Read;
use std::path::Path;

/// Largest source file (a program or a file it `use`s), and largest document the
/// language server analyses: 4 MiB, some 100,000 lines.
pub const MAX_SOURCE_BYTES: u64 = 4 << 20;

/// The stack of the threads that parse and evaluate programs (the command line's and
/// the language server's): 8 MiB. The nesting limits are tested on a quarter of it.
pub const STACK_BYTES: usize = 8 << 20;

/// Why a file could not be read.
#[derive(Debug)]
pub enum ReadError {
    /// The operating system's error (not found, permission denied, a directory, ...).
    Io(std::io::Error),
    /// The file holds more than `max` bytes.
    TooLarge {
        /// The limit that was passed.
        max: u64,
    },
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadError::Io(e) => write!(f, "{e}"),
            ReadError::TooLarge { max } => {
                write!(f, "it is larger than the limit of {}", size(*max))
            }
        }
    }
}

impl std::error::Error for ReadError {}

/// A byte count as people write it: `4 MiB`, `512 KiB`, `100 bytes`.
pub fn size(bytes: u64) -> String {
    if bytes >= 1 << 20 && bytes % (1 << 20) == 0 {
        format!("{} MiB", bytes >> 20)
    } else if bytes >= 1 << 10 && bytes % (1 << 10) == 0 {
        format!("{} KiB", bytes >> 10)
    } else {
        format!("{bytes} bytes")
    }
}

/// Reads at most `max` bytes of the file at `path`; more is [`ReadError::TooLarge`].
pub fn read_bounded(path: &Path, max: u64) -> Result<Vec<u8>, ReadError> {
    let file = std::fs::File::open(path).map_err(ReadError::Io)?;
    let hint = file.metadata().map(|m| m.len()).unwrap_or(0);
    if hint > max {
        return Err(ReadError::TooLarge { max });
    }
    let mut bytes = Vec::with_capacity(hint.min(max) as usize);
    file.take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    if bytes.len() as u64 > max {
        return Err(ReadError::TooLarge { max });
    }
    Ok(bytes)
}

/// Reads at most `max` bytes of `reader` (standard input); more is
/// [`ReadError::TooLarge`].
pub fn read_bounded_from(reader: impl Read, max: u64) -> Result<Vec<u8>, ReadError> {
    let mut bytes = Vec::new();
    reader
        .take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    if bytes.len() as u64 > max {
        return Err(ReadError::TooLarge { max });
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stops_past_the_limit() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f");
        std::fs::write(&p, b"12345").unwrap();
        assert_eq!(read_bounded(&p, 5).unwrap(), b"12345");
        assert!(matches!(
            read_bounded(&p, 4),
            Err(ReadError::TooLarge { max: 4 })
        ));
        // A device with no end is cut off at the limit.
        assert!(matches!(
            read_bounded(Path::new("/dev/zero"), 1000),
            Err(ReadError::TooLarge { max: 1000 })
        ));
        assert_eq!(size(4 << 20), "4 MiB");
        assert_eq!(size(1000), "1000 bytes");
    }
}
