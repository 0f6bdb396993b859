//! `watch [NN]`: the checks again each time the student saves `yours.rs`.

use std::process::{Command, ExitCode};
use std::time::{Duration, SystemTime};

use crate::cli::yours_path;

/// Checks, then again each time `yours.rs` is saved: each run is a fresh `cargo run`, so that
/// it checks the file as saved, rebuilt.
pub fn watch(only: Option<u32>) -> ExitCode {
    let path = yours_path();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    // The workspace found from this package, whatever folder the student runs it in (where
    // `out/` goes).
    let manifest = concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml");
    let mut args = vec!["run", "--release", "--quiet", "--manifest-path", manifest];
    args.extend(["-p", "exercises", "--", "check"]);
    let lesson = only.map(|l| format!("{l:02}"));
    args.extend(lesson.as_deref());
    let mut seen: Option<SystemTime> = None;
    loop {
        let modified = std::fs::metadata(&path).and_then(|m| m.modified()).ok();
        if modified != seen {
            seen = modified;
            let status = Command::new(&cargo).args(&args).status();
            if let Err(err) = status {
                eprintln!("error: cannot run {cargo}: {err}");
                return ExitCode::from(1);
            }
            common::note!(
                "watching {}: save it to check again (Ctrl-C stops)",
                path.display()
            );
        }
        std::thread::sleep(Duration::from_millis(500));
    }
}
