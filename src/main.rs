//! The `spinwing` command line: see `spinwing --help` and the README.

use std::process::ExitCode;

fn main() -> ExitCode {
    match spinwing::cli::run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(spinwing::cli::exit_code(&e))
        }
    }
}
