//! Settings are built by one builder for the command line and job files: the same input is
//! accepted or rejected the same way by both.

use std::process::Command;

use marrt::engine::job::parse_job;

fn cli(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_marrt"))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn job(config: &str) -> Result<usize, String> {
    let text = format!(
        r#"{{"sources": [{{"paper": {{"sizes": [10], "agents": [1]}}}}], "configs": [{config}]}}"#
    );
    parse_job(&text, std::path::Path::new("."))
        .map(|j| j.tasks.len())
        .map_err(|e| e.to_string())
}

const SWAP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/examples/swap.json");

#[test]
fn zero_restarts_is_rejected_by_both_front_ends_with_one_message() {
    let (ok, stderr) = cli(&["solve", SWAP, "-a", "seq", "--restarts", "0"]);
    assert!(!ok);
    assert!(stderr.contains("restarts: must be at least 1"), "{stderr}");
    let err = job(r#"{"algorithm": "seq", "restarts": 0}"#).unwrap_err();
    assert!(err.contains("restarts: must be at least 1"), "{err}");
    // One restart is fine in both.
    assert!(cli(&["solve", SWAP, "-a", "seq", "--restarts", "1"]).0);
    assert_eq!(job(r#"{"algorithm": "seq", "restarts": 1}"#), Ok(1));
}

#[test]
fn the_objective_is_read_by_one_parser() {
    let (ok, stderr) = cli(&["solve", SWAP, "-a", "seq", "--objective", "makespan"]);
    assert!(!ok);
    let err = job(r#"{"algorithm": "seq", "objective": "makespan"}"#).unwrap_err();
    let message = "`makespan` is not an objective (write `cost` or `soc`)";
    assert!(stderr.contains(message), "{stderr}");
    assert!(err.contains(message), "{err}");
    // An objective the solver does not minimise is refused by both, before anything runs.
    let (ok, stderr) = cli(&["solve", SWAP, "-a", "ja", "--objective", "soc"]);
    assert!(
        !ok && stderr.contains("does not minimise `soc`"),
        "{stderr}"
    );
    let err = job(r#"{"algorithm": "ja", "objective": "soc"}"#).unwrap_err();
    assert!(err.contains("does not minimise `soc`"), "{err}");
}

#[test]
fn unknown_parameters_and_zero_node_caps_are_rejected_by_both() {
    let (ok, stderr) = cli(&["solve", SWAP, "-a", "seq", "-P", "bogus=1"]);
    assert!(!ok && stderr.contains("no parameter `bogus`"), "{stderr}");
    let err = job(r#"{"algorithm": "seq", "params": {"bogus": 1}}"#).unwrap_err();
    assert!(err.contains("no parameter `bogus`"), "{err}");
    let (ok, stderr) = cli(&["solve", SWAP, "-a", "seq", "--max-nodes", "0"]);
    assert!(
        !ok && stderr.contains("max_nodes: must be at least 1"),
        "{stderr}"
    );
    let err = job(r#"{"algorithm": "seq", "max_nodes": 0}"#).unwrap_err();
    assert!(err.contains("max_nodes: must be at least 1"), "{err}");
}
