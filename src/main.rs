//! The `carvec` binary: a thin wrapper over [`carvec::cli`].

fn main() -> std::process::ExitCode {
    carvec::cli::main()
}
