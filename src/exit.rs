//! How both binaries end: Ctrl-C stops at once with the shell's status, a closed stdout pipe
//! (`eqln show m.json | head -1`) is not an error, and every other error is printed once with
//! its chain of causes.

use std::process::ExitCode;

/// Exit status after Ctrl-C (128 + SIGINT), as shells report it.
pub const INTERRUPTED: i32 = 130;

/// Makes Ctrl-C print `PROGRAM: interrupted` and exit with [`INTERRUPTED`].
///
/// Every output is written to a temporary file and renamed into place, so stopping at any
/// moment leaves the old file or the complete new one; nothing needs cleaning up.
pub fn stop_on_interrupt(program: &'static str) {
    // Without a handler (e.g. one is already installed) Ctrl-C still stops the process.
    let _ = ctrlc::set_handler(move || {
        tell(&format!("\n{program}: interrupted"));
        std::process::exit(INTERRUPTED);
    });
}

/// The exit status of a finished command, printing its error (if any) as `PROGRAM: error: …`.
pub fn status(program: &str, result: anyhow::Result<ExitCode>) -> ExitCode {
    match result {
        Ok(code) => code,
        Err(err) if is_broken_pipe(&err) => ExitCode::SUCCESS,
        Err(err) => {
            tell(&format!("{program}: error: {err:#}"));
            ExitCode::FAILURE
        }
    }
}

/// The command line parsed, or the exit status after clap's message: help and version go to
/// stdout as clap prints them; a usage error goes through [`tell`], so that a value the user
/// typed cannot put control characters on the terminal and a closed stderr cannot panic.
pub fn parse_args<T: clap::Parser>() -> Result<T, ExitCode> {
    match T::try_parse() {
        Ok(args) => Ok(args),
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            tell(e.render().to_string().trim_end());
            Err(ExitCode::from(2))
        }
    }
}

/// Writes one message line to stderr: never panics (a closed or full stderr loses the
/// message, not the exit status), and every control or formatting character that a
/// user-supplied string may have carried into it is escaped
/// ([`eqln_core::names::terminal_safe`]); a message's own line breaks stay.
pub fn tell(message: &str) {
    use std::io::Write;
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "{}", eqln_core::names::terminal_safe(message));
    let _ = err.flush();
}

/// Writing to a closed pipe (`eqln eval … | head`) is not an error.
pub fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|cause| {
        cause
            .downcast_ref::<std::io::Error>()
            .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_broken_pipe_anywhere_in_the_chain_is_recognised() {
        let pipe = std::io::Error::new(std::io::ErrorKind::BrokenPipe, "closed");
        let err = anyhow::Error::new(pipe).context("writing the equations");
        assert!(is_broken_pipe(&err));
        let other = std::io::Error::new(std::io::ErrorKind::NotFound, "gone");
        assert!(!is_broken_pipe(&anyhow::Error::new(other)));
    }
}
