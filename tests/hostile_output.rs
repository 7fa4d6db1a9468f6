//! Outputs a hostile or careless user gives: a full disk behind stdout, a device as a results
//! file, two runs on one file, a results file whose error lines were since fixed. Nothing
//! already written is lost or torn, every failure names the output, and only a closed pipe
//! ends a command quietly.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};

mod common;
use common::cli::Marrt;

const SWAP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/examples/swap.json");

fn marrt(args: &[&str], dir: &Path, stdout: Stdio) -> (i32, String, String) {
    Marrt::new(args).dir(dir).stdout(stdout).run()
}

/// Runs marrt in `dir` with its standard output's reader gone at once (`| head -0`): the exit
/// code and standard error.
fn with_reader_gone(args: &[&str], dir: &Path) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_marrt"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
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
        let (code, err) = with_reader_gone(args, dir.path());
        assert_eq!(code, Some(0), "{args:?}: {err}");
        assert!(!err.contains("error"), "{args:?}: {err}");
    }
}

fn batch(dir: &Path, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec!["batch", "inst", "-a", "seq", "--out", "r.jsonl"];
    args.extend_from_slice(extra);
    marrt(&args, dir, Stdio::piped())
}

fn keys_and_status(path: &Path) -> Vec<(String, String)> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            (
                v["key"].as_str().unwrap().to_owned(),
                v["status"].as_str().unwrap().to_owned(),
            )
        })
        .collect()
}

#[cfg(target_os = "linux")]
#[test]
fn resume_reads_only_a_regular_file_and_refuses_a_device() {
    let dir = workdir();
    for device in ["/dev/full", "/dev/zero"] {
        let (code, out, err) = marrt(
            &["batch", "inst", "-a", "seq", "--out", device, "--resume"],
            dir.path(),
            Stdio::piped(),
        );
        assert_eq!(code, 1, "{device}: {err}");
        assert!(out.is_empty());
        assert!(
            err.contains(device) && err.contains("not a regular file"),
            "{device}: {err}"
        );
    }
    // Without --resume a full device is a write error naming it.
    let (code, _, err) = marrt(
        &["batch", "inst", "-a", "seq", "--out", "/dev/full"],
        dir.path(),
        Stdio::piped(),
    );
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("/dev/full") && err.contains("No space left"),
        "{err}"
    );
}

#[test]
fn resume_redoes_error_lines_replacing_them_and_says_so() {
    let dir = workdir();
    let p = dir.path();
    std::fs::write(
        p.join("inst/broken.json"),
        "{\"map\": [\"..\"], \"agents\": [}",
    )
    .unwrap();
    let (code, _, err) = batch(p, &[]);
    // The broken file's error line: exit 1.
    assert_eq!(code, 1, "{err}");
    let first = keys_and_status(&p.join("r.jsonl"));
    assert_eq!(first.len(), 2);
    assert!(first.contains(&("inst/broken.json|seq|seed=1".into(), "error".into())));
    // The input is fixed: --resume solves it again, and its error line is gone.
    std::fs::copy(SWAP, p.join("inst/broken.json")).unwrap();
    let (code, _, err) = batch(p, &["--resume"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("1 already done") && err.contains("1 redone"),
        "{err}"
    );
    let after = keys_and_status(&p.join("r.jsonl"));
    assert_eq!(after.len(), 2, "one line per key: {after:?}");
    assert!(after.iter().all(|(_, s)| s != "error"), "{after:?}");
    let (_, _, err) = batch(p, &["--resume"]);
    assert!(
        err.contains("2 already done") && !err.contains("redone"),
        "{err}"
    );
}

#[test]
fn a_second_run_on_one_output_is_refused_while_the_first_holds_it() {
    let dir = workdir();
    let p = dir.path();
    // Tasks that each run to their time limit: MA-RRT* on a swap in a corridor, which has
    // no plan and which it cannot prove has none.
    let corridor = r#"{"map": [".."], "agents": [{"start": [0, 0], "goal": [1, 0]},
        {"start": [1, 0], "goal": [0, 0]}]}"#;
    for i in 0..12 {
        std::fs::write(p.join(format!("inst/c{i:02}.json")), corridor).unwrap();
    }
    let args = [
        "batch",
        "inst",
        "-a",
        "marrt",
        "--out",
        "r.jsonl",
        "--resume",
        "--threads",
        "1",
        "--time-limit",
        "150ms",
        "--progress",
        "off",
    ];
    let mut first = Command::new(env!("CARGO_BIN_EXE_marrt"))
        .args(args)
        .current_dir(p)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for its first line: it holds the lock by then.
    let t = std::time::Instant::now();
    while std::fs::metadata(p.join("r.jsonl")).map_or(0, |m| m.len()) == 0 {
        assert!(t.elapsed().as_secs() < 20, "the first run wrote nothing");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let (code, _, err) = marrt(&args, p, Stdio::piped());
    // The first run has ten or more tasks of 150 ms left.
    assert!(
        first.try_wait().unwrap().is_none(),
        "the first run ended early"
    );
    // The second run waits for the first with --wait, then finds everything done.
    let mut waiting = args.to_vec();
    waiting.push("--wait");
    let (wcode, _, werr) = marrt(&waiting, p, Stdio::piped());
    let out = first.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("r.jsonl") && err.contains("another marrt run"),
        "{err}"
    );
    assert_eq!(wcode, 0, "{werr}");
    assert!(
        werr.contains("waiting") && werr.contains("13 tasks, 13 already done"),
        "{werr}"
    );
    let keys = keys_and_status(&p.join("r.jsonl"));
    let distinct: std::collections::BTreeSet<_> = keys.iter().map(|(k, _)| k).collect();
    assert_eq!(distinct.len(), keys.len(), "a key twice");
    assert_eq!(keys.len(), 13, "every task once");
}

#[test]
fn a_missing_output_directory_is_created_and_said_so_and_a_file_named_twice_is_named() {
    let dir = workdir();
    let p = dir.path();
    let (code, _, err) = marrt(
        &["batch", "inst", "-a", "seq", "--out", "new/sub/r.jsonl"],
        p,
        Stdio::piped(),
    );
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("created the directory new/sub"), "{err}");
    assert!(p.join("new/sub/r.jsonl").exists());
    let (code, _, err) = marrt(
        &[
            "batch",
            "inst/swap.json",
            "inst/swap.json",
            "-a",
            "seq",
            "--out",
            "d.jsonl",
        ],
        p,
        Stdio::piped(),
    );
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("`inst/swap.json` is named twice") && !err.contains("(give the"),
        "{err}"
    );
}

#[test]
fn batch_and_run_write_their_results_to_stdout_with_out_dash() {
    let dir = workdir();
    let p = dir.path();
    std::fs::copy(SWAP, p.join("inst/swap2.json")).unwrap();
    let (code, out, err) = marrt(
        &[
            "batch",
            "inst",
            "-a",
            "pp",
            "--out",
            "-",
            "--progress",
            "off",
        ],
        p,
        Stdio::piped(),
    );
    assert_eq!(code, 0, "{err}");
    let mut keys: Vec<String> = out
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap()["key"].to_string())
        .collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "\"inst/swap.json|pp|seed=1\"",
            "\"inst/swap2.json|pp|seed=1\""
        ],
        "{out}"
    );
    assert!(
        err.contains("2 solved"),
        "the summary stays on stderr: {err}"
    );
    assert!(!p.join("-").exists(), "no file named `-`");

    // CSV to stdout: the header, then one row per task.
    let (code, out, err) = marrt(
        &["batch", "inst", "-a", "pp", "--out", "-", "--format", "csv"],
        p,
        Stdio::piped(),
    );
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 3, "{out}");
    assert!(out.starts_with("map,scen,agents,"), "{out}");

    // A job whose `out` is `-`.
    std::fs::write(
        p.join("job.json"),
        r#"{"sources": [{"files": ["inst/swap.json"]}], "configs": [{"algorithm": "pp"}], "out": "-"}"#,
    )
    .unwrap();
    let (code, out, err) = marrt(&["run", "job.json"], p, Stdio::piped());
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 1, "{out}");
    assert!(out.contains("\"status\":\"solved\""), "{out}");

    // Nothing on stdout can be resumed from: a usage error before anything runs.
    for args in [
        &["batch", "inst", "-a", "pp", "--out", "-", "--resume"][..],
        &["run", "job.json", "--resume"][..],
    ] {
        let (code, out, err) = marrt(args, p, Stdio::piped());
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?}: {out}");
        assert!(err.contains("--out -") && err.contains("resume"), "{err}");
    }
}

#[test]
fn a_batch_or_run_on_stdout_whose_reader_leaves_ends_quietly() {
    let dir = workdir();
    std::fs::write(
        dir.path().join("job.json"),
        r#"{"sources": [{"files": ["inst/swap.json"]}], "configs": [{"algorithm": "pp"}], "repetitions": 100000}"#,
    )
    .unwrap();
    for args in [
        &[
            "batch",
            "inst",
            "-a",
            "pp",
            "--out",
            "-",
            "--progress",
            "off",
        ][..],
        &[
            "run",
            "job.json",
            "--out",
            "-",
            "--threads",
            "1",
            "--progress",
            "off",
        ][..],
    ] {
        let started = std::time::Instant::now();
        let (code, err) = with_reader_gone(args, dir.path());
        assert_eq!(code, Some(0), "{args:?}: {err}");
        assert!(!err.contains("error"), "{args:?}: {err}");
        // It stopped at the closed pipe instead of solving the 100 000 tasks.
        assert!(
            started.elapsed() < std::time::Duration::from_secs(20),
            "{args:?}"
        );
    }
}
