//! The `spinwing` command line: see `spinwing --help` and the README.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    // Die quietly like other Unix tools when stdout is a closed pipe (`spinwing … | head`),
    // instead of panicking on the failed print. Every command writes its files before it prints,
    // so nothing is lost. (The video encoder's thread blocks SIGPIPE for itself, so a broken pipe
    // to ffmpeg is an error it reports, not a silent death.)
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // Mesa's EGL complains on stderr ("XDG_RUNTIME_DIR is invalid or not set") on headless
    // machines; give it a private runtime folder, as a desktop session would, when the variable is
    // unset or names no usable folder. Done before any thread starts, so changing the environment
    // is sound.
    #[cfg(unix)]
    {
        let usable = std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|d| {
            use std::os::unix::fs::MetadataExt;
            std::fs::metadata(&d).is_ok_and(|m| {
                // SAFETY: getuid has no preconditions.
                m.is_dir() && m.uid() == unsafe { libc::getuid() } && m.mode() & 0o077 == 0
            })
        });
        if !usable {
            // SAFETY: getuid has no preconditions.
            let uid = unsafe { libc::getuid() };
            let dir = std::env::temp_dir().join(format!("spinwing-runtime-{uid}"));
            if std::fs::create_dir_all(&dir).is_ok() {
                use std::os::unix::fs::PermissionsExt;
                let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
                // SAFETY: no other thread exists yet.
                unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
            }
        }
    }
    // SIGINT and SIGTERM: remove every temporary file and staging folder, then exit as the
    // signal would have (128 + its number).
    #[cfg(unix)]
    if let Ok(mut signals) = signal_hook::iterator::Signals::new([
        signal_hook::consts::SIGINT,
        signal_hook::consts::SIGTERM,
    ]) {
        std::thread::spawn(move || {
            if let Some(sig) = signals.forever().next() {
                spinwing::output::remove_temporaries();
                eprintln!("interrupted: temporary files removed, nothing half-written left");
                // _exit: no atexit handlers or static destructors run while other threads (the
                // renderer's, the encoder's) are still at work.
                signal_hook::low_level::exit(128 + sig);
            }
        });
    }
    match cli::run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", error_text(&e));
            ExitCode::from(cli::exit_code(&e))
        }
    }
}

/// The error and its causes joined by ": ", each cause left out where the text before it already
/// says it (an error that quotes its source in its own message would otherwise print it twice).
fn error_text(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let part = cause.to_string();
        if text.contains(&part) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&part);
    }
    text
}
