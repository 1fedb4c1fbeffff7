//! The `spinwing` command line: see `spinwing --help` and the README.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    // Die quietly like other Unix tools when stdout is a closed pipe (`spinwing … | head`),
    // instead of panicking on the failed print.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // Mesa's EGL complains on stderr ("XDG_RUNTIME_DIR is invalid or not set") on headless
    // machines; give it a private runtime folder, as a desktop session would. Done before any
    // thread starts, so changing the environment is sound.
    #[cfg(unix)]
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        let dir =
            std::env::temp_dir().join(format!("spinwing-runtime-{}", unsafe { libc::getuid() }));
        if std::fs::create_dir_all(&dir).is_ok() {
            #[cfg(unix)]
            {
                use std::os::unix::fs::PermissionsExt;
                let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
            }
            std::env::set_var("XDG_RUNTIME_DIR", &dir);
        }
    }
    match cli::run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(cli::exit_code(&e))
        }
    }
}
