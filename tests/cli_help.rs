//! The command line explains itself: every subcommand's help has an example, and
//! `marrt algorithms` lists every registered solver with its parameters.

use std::process::Command;

mod common;
use common::cli::marrt;

#[test]
fn every_subcommand_help_has_an_example() {
    for sub in [
        "solve",
        "stream",
        "batch",
        "run",
        "gen",
        "validate",
        "experiment",
        "report",
        "render",
        "algorithms",
    ] {
        let (code, out, _) = marrt(&[sub, "--help"]);
        assert_eq!(code, 0, "{sub}");
        assert!(
            out.contains("Example"),
            "{sub} --help has no example:\n{out}"
        );
        assert!(
            out.contains(&format!("marrt {sub}")),
            "{sub}: the example uses the subcommand"
        );
    }
}

#[test]
fn algorithms_lists_the_registry() {
    let (code, out, _) = marrt(&["algorithms"]);
    assert_eq!(code, 0);
    for s in marrt::algorithms::REGISTRY {
        assert!(
            out.lines().any(|l| l.starts_with(s.name())),
            "{} missing",
            s.name()
        );
        for p in s.declaration().params {
            assert!(
                out.contains(&format!("-P {}={}", p.name, p.default)),
                "{}: {}",
                s.name(),
                p.name
            );
        }
    }
    // An unknown name is a usage error.
    let (code, _, err) = marrt(&["algorithms", "nonesuch"]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown algorithm `nonesuch`"), "{err}");
}

/// A reader that stops early (`marrt algorithms | head -1`) closes the pipe: the commands that
/// print to stdout end quietly with success, never with a panic (exit 101).
#[test]
fn a_closed_stdout_ends_printing_commands_quietly() {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader); // every write now fails with a broken pipe
    let out = Command::new(env!("CARGO_BIN_EXE_marrt"))
        .arg("algorithms")
        .stdout(writer)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
