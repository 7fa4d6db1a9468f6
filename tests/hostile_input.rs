//! Inputs a hostile or careless user gives: a line without end, devices and loops where files
//! are expected, counts beyond memory, a time limit in the wrong unit. Each is refused or
//! answered with a message naming it, in bounded memory and time, never a crash.

use std::path::Path;
use std::process::{Command, Stdio};

const SWAP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/examples/swap.json");

fn marrt(args: &[&str], dir: &Path) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_marrt"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_bare_time_limit_above_an_hour_is_warned_about_naming_seconds() {
    let dir = tempfile::tempdir().unwrap();
    let args = |limit: &'static str| {
        [
            "solve",
            SWAP,
            "-a",
            "seq",
            "--max-iterations",
            "1000",
            "--time-limit",
            limit,
        ]
    };
    let (code, out, err) = marrt(&args("5000"), dir.path());
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("\"time_limit_ms\":5000000.0"), "{out}");
    assert!(
        err.contains("warning") && err.contains("seconds") && err.contains("5000ms"),
        "{err}"
    );
    for quiet in ["3600", "5000s", "5000ms"] {
        let (code, _, err) = marrt(&args(quiet), dir.path());
        assert_eq!(code, 0, "{err}");
        assert!(!err.contains("warning"), "{quiet}: {err}");
    }
}

#[test]
fn a_restart_count_beyond_memory_is_refused_before_anything_is_allocated() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = marrt(
        &["solve", SWAP, "-a", "marrt", "--restarts", "1000000000"],
        dir.path(),
    );
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(
        err.contains("restarts") && err.contains("MAX_RESTARTS"),
        "{err}"
    );
}
