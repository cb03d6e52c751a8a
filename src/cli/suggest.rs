//! "Did you mean": a misspelt command.
//!
//! Without a command carvec compiles (`carvec rope.carve -o rope.traj`), so its first
//! word may be a file. A first word that is neither a command nor an existing file,
//! that does not look like a path (no `.`, `/` or `\`) and is close to a command's name
//! (`compil`, `chek`) is taken for a misspelt command, not for a missing program.

use std::ffi::OsString;
use std::path::Path;

/// The message for a misspelt command in `args` (the process's arguments, the
/// program's name first), or `None` when the first word is fine or unlike any command.
pub fn misspelt_command(args: &[OsString], commands: &[&str]) -> Option<String> {
    let word = args.get(1)?.to_str()?;
    if word.starts_with('-')
        || commands.contains(&word)
        || word.contains(['.', '/', '\\'])
        || Path::new(word).exists()
    {
        return None;
    }
    let close = crate::diag::did_you_mean(word, commands.iter().copied())?;
    Some(format!(
        "error: `{word}` is not a command, and there is no file of that name\n  \
         help: did you mean `carvec {close}`? (`carvec --help` lists the commands)"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(words: &[&str]) -> Vec<OsString> {
        std::iter::once("carvec")
            .chain(words.iter().copied())
            .map(OsString::from)
            .collect()
    }

    #[test]
    fn a_misspelt_command_is_named_and_files_are_not() {
        let commands = ["compile", "check", "preview", "watch"];
        let m = misspelt_command(&args(&["compil", "x.carve"]), &commands).unwrap();
        assert!(
            m.contains("`compil`") && m.contains("`carvec compile`"),
            "{m}"
        );
        let m = misspelt_command(&args(&["previw"]), &commands).unwrap();
        assert!(m.contains("`carvec preview`"), "{m}");
        for fine in [
            &["compile", "x.carve"][..],
            &["rope.carve", "-o", "x.traj"],
            &["-o", "x.traj", "compil"],
            &["dir/compil"],
            &["zzzz"],
            &[],
        ] {
            assert_eq!(misspelt_command(&args(fine), &commands), None, "{fine:?}");
        }
    }
}
