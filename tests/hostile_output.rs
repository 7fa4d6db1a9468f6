//! Outputs a hostile or careless user gives: a full disk behind stdout, a device as a results
//! file, two runs on one file, a results file whose error lines were since fixed. Nothing
//! already written is lost or torn, every failure names the output, and only a closed pipe
//! ends a command quietly.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};

const SWAP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/examples/swap.json");

fn marrt(args: &[&str], dir: &Path, stdout: Stdio) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_marrt"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A directory holding `inst/swap.json`.
fn workdir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("inst")).unwrap();
    std::fs::copy(SWAP, dir.path().join("inst/swap.json")).unwrap();
    dir
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_stdout_is_an_error_naming_it_for_solve_stream_and_gen() {
    let dir = workdir();
    let p = dir.path();
    let full = || Stdio::from(std::fs::File::create("/dev/full").unwrap());
    let (code, _, err) = marrt(&["solve", "inst/swap.json", "-a", "seq"], p, full());
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("stdout") && err.contains("No space left"),
        "{err}"
    );
    let gen_args = [
        "gen",
        "--sizes",
        "10",
        "--agents",
        "1",
        "--per-cell",
        "2",
        "--jsonl",
    ];
    let (code, _, err) = marrt(&gen_args, p, full());
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("stdout") && err.contains("No space left"),
        "{err}"
    );
    // A stream whose input is fine and whose output is full.
    let line = std::fs::read_to_string(SWAP).unwrap().replace('\n', " ");
    let mut child = Command::new(env!("CARGO_BIN_EXE_marrt"))
        .args(["stream", "-a", "seq"])
        .stdin(Stdio::piped())
        .stdout(full())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    writeln!(child.stdin.take().unwrap(), "{line}").unwrap();
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("stdout") && err.contains("No space left"),
        "{err}"
    );
}

#[test]
fn a_closed_stdout_still_ends_quietly() {
    let dir = workdir();
    for args in [
        &["solve", "inst/swap.json", "inst/swap.json", "-a", "seq"][..],
        &[
            "gen",
            "--sizes",
            "10",
            "--agents",
            "1",
            "--per-cell",
            "500",
            "--jsonl",
        ][..],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_marrt"))
            .args(args)
            .current_dir(dir.path())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take()); // the reader is gone (`| head -0`)
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
        assert!(!err.contains("error"), "{args:?}: {err}");
    }
}
