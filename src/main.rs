//! The `spinwing` command line: see `spinwing --help` and the README.

use std::process::ExitCode;

fn main() -> ExitCode {
    // Die quietly like other Unix tools when stdout is a closed pipe (`spinwing … | head`),
    // instead of panicking on the failed print.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    match spinwing::cli::run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(spinwing::cli::exit_code(&e))
        }
    }
}
