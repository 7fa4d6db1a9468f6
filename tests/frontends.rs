//! The batch front ends through the binary: `solve`, `stream`, `batch`, `run`, with the
//! `seq` baseline (instant and deterministic, so every assertion is about the front end).

use std::collections::{BTreeMap, BTreeSet};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use marrt::format::instance_to_json_line;
use marrt::generate::SetSpec;
use marrt::{SolveResult, Status};
use serde_json::Value;

mod common;
use common::cli::{BIN, Marrt, result_lines};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn marrt(args: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.args(args);
    c
}

/// Runs to completion, feeding `stdin`; returns (exit code, stdout, stderr).
fn run(cmd: Command, stdin: &str) -> (i32, String, String) {
    Marrt::from_command(cmd).stdin(stdin).run()
}

/// The paper generator's small instances as JSON lines.
fn paper_lines(sizes: &[u32], agents: &[usize], per_cell: usize) -> Vec<String> {
    let spec = SetSpec {
        sizes: sizes.to_vec(),
        agents: agents.to_vec(),
        per_cell,
        ..SetSpec::paper(per_cell, 7)
    };
    spec.generate()
        .unwrap()
        .iter()
        .map(instance_to_json_line)
        .collect()
}

/// Writes the paper generator's instances as files into `dir`.
fn paper_dir(dir: &Path, sizes: &[u32], agents: &[usize], per_cell: usize) -> usize {
    std::fs::create_dir_all(dir).unwrap();
    let spec = SetSpec {
        sizes: sizes.to_vec(),
        agents: agents.to_vec(),
        per_cell,
        ..SetSpec::paper(per_cell, 7)
    };
    let set = spec.generate().unwrap();
    for inst in &set {
        std::fs::write(
            dir.join(format!("{}.json", inst.name())),
            marrt::format::instance_to_json_pretty(inst),
        )
        .unwrap();
    }
    set.len()
}

/// What a result says apart from timing: must not depend on threads or shards.
type Essence = (String, Status, Option<u64>, Option<Vec<Vec<[i64; 2]>>>);

fn essence(r: &SolveResult) -> Essence {
    (r.name.clone(), r.status, r.cost, r.paths.clone())
}

fn by_key(results: &[SolveResult]) -> BTreeMap<String, SolveResult> {
    let mut m = BTreeMap::new();
    for r in results {
        let k = r.key.clone().expect("batch lines carry their key");
        assert!(
            m.insert(k.clone(), r.clone()).is_none(),
            "duplicate key {k}"
        );
    }
    m
}

#[test]
fn stream_of_200_lines_with_5_bad_answers_each_in_order() {
    let good = paper_lines(&[10, 12], &[1, 2, 3, 4, 5], 20);
    assert!(good.len() >= 195);
    let bad: BTreeMap<usize, &str> = [
        (3, "this is not json"),
        (50, "[1, 2, 3]"),
        (
            99,
            r#"{"map": ["..."], "agents": [{"start": [0, 0], "goal": [7, 0]}]}"#,
        ),
        (
            140,
            r#"{"map": ["..."], "agents": [{"start": [0, 0], "goal": [2, 0]}], "time_limit_ms": "soon"}"#,
        ),
        (
            199,
            r#"{"map": ["..."], "agents": [{"start": [0, 0], "goal": [2, 0]}], "colour": 3}"#,
        ),
    ]
    .into();
    let mut input = String::new();
    let mut good_iter = good.iter();
    for i in 0..200 {
        match bad.get(&i) {
            Some(b) => input.push_str(b),
            None => {
                // Tag every good line with its position as its `id`.
                let mut v: Value = serde_json::from_str(good_iter.next().unwrap()).unwrap();
                v["id"] = Value::from(i);
                input.push_str(&v.to_string());
            }
        }
        input.push('\n');
    }
    let (code, out, err) = run(marrt(&["stream", "-a", "seq", "--threads", "2"]), &input);
    // The stream went on past every bad line; its exit says there were some.
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("5 of them errors"), "{err}");
    let results = result_lines(&out);
    assert_eq!(results.len(), 200);
    for (i, r) in results.iter().enumerate() {
        match bad.get(&i) {
            Some(_) => {
                assert_eq!(r.status, Status::Error, "line {}", i + 1);
                let msg = r.error.as_deref().unwrap();
                assert!(msg.contains(&format!("line {}", i + 1)), "{msg}");
            }
            None => {
                assert_eq!(r.id, Some(Value::from(i)), "results out of order at {i}");
                assert_ne!(r.status, Status::Error, "{:?}", r.error);
            }
        }
    }
    let errors: Vec<String> = results.iter().filter_map(|r| r.error.clone()).collect();
    assert_eq!(errors.len(), 5);
    assert!(
        errors[0].contains("not a JSON instance object"),
        "{}",
        errors[0]
    );
    assert!(errors[0].contains("bare word"), "{}", errors[0]);
    assert!(errors[2].contains("agents[0].goal"), "{}", errors[2]);
    assert!(errors[3].contains("time_limit_ms"), "{}", errors[3]);
    assert!(errors[4].contains("colour: unknown field"), "{}", errors[4]);
}

#[test]
fn stream_echoes_ids_and_applies_line_overrides() {
    let line = |extra: &str| {
        format!(
            r#"{{"map": ["....", "...."], "agents": [{{"start": [0, 0], "goal": [3, 1]}}]{extra}}}"#
        )
    };
    let input = [
        line(r#", "id": "a-1""#),
        line(r#", "id": {"run": 3, "tag": [1, 2]}, "seed": 9"#),
        line(r#", "id": 5, "algorithm": "nosuch""#),
        line(r#", "time_limit_ms": 250, "seed": 4"#),
    ]
    .join("\n");
    let (code, out, err) = run(marrt(&["stream", "-a", "seq", "--seed", "2"]), &input);
    // The unknown algorithm's line is an error line: the stream goes on, and exits 1.
    assert_eq!(code, 1, "{err}");
    let r = result_lines(&out);
    assert_eq!(r.len(), 4);
    assert_eq!(r[0].id, Some(Value::from("a-1")));
    assert_eq!((r[0].status, r[0].seed), (Status::Solved, 2));
    assert_eq!(r[1].id, Some(serde_json::json!({"run": 3, "tag": [1, 2]})));
    assert_eq!(r[1].seed, 9);
    assert_eq!(
        (r[2].id.clone(), r[2].status),
        (Some(Value::from(5)), Status::Error)
    );
    assert!(
        r[2].error
            .as_deref()
            .unwrap()
            .contains("unknown algorithm `nosuch`")
    );
    assert_eq!((r[3].id.clone(), r[3].seed), (None, 4));
    assert_eq!(r[3].stats["time_limit_ms"], 250.0);
    assert!(r.iter().all(|r| r.key.is_none()));
}

#[test]
fn a_closed_stdout_ends_a_stream_quietly() {
    let input = paper_lines(&[10], &[1, 2], 200).join("\n");
    let mut child = marrt(&["stream", "-a", "seq", "--threads", "2", "--in-flight", "4"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let feeder = std::thread::spawn(move || {
        let _ = stdin.write_all(input.as_bytes());
    });
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    // The reader is dropped here: stdout is closed after one line, like `| head -1`.
    assert!(SolveResult::from_json_line(first.trim()).is_ok());
    let out = child.wait_with_output().unwrap();
    feeder.join().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        !String::from_utf8_lossy(&out.stderr).contains("error"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn solve_prints_in_argument_order_with_any_threads() {
    let dir = tempfile::tempdir().unwrap();
    paper_dir(dir.path(), &[10, 14], &[1, 3], 3);
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files.reverse(); // Not alphabetical: the output must follow the arguments.
    let swap = PathBuf::from(ROOT).join("data/examples/swap.json");
    files.insert(2, swap.clone());
    files.push(swap); // Named twice: solved twice.
    let mut outs = Vec::new();
    for threads in ["1", "2"] {
        let mut cmd = marrt(&["solve", "-a", "seq", "--threads", threads]);
        cmd.args(&files);
        let (code, out, err) = run(cmd, "");
        assert_eq!(code, 0, "{err}");
        let r = result_lines(&out);
        let names: Vec<String> = r.iter().map(|r| r.name.clone()).collect();
        let want: Vec<String> = files
            .iter()
            .map(|f| f.file_stem().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, want);
        outs.push(r.iter().map(essence).collect::<Vec<_>>());
    }
    assert_eq!(outs[0], outs[1], "results depend on the thread count");
}

#[test]
fn batch_answers_an_unreadable_file_and_refuses_to_duplicate() {
    let dir = tempfile::tempdir().unwrap();
    let inst = dir.path().join("inst");
    let n = paper_dir(&inst.join("sub"), &[10], &[1, 2], 2);
    std::fs::write(inst.join("broken.json"), "{\"map\": [").unwrap();
    std::fs::write(inst.join("notes.txt"), "not an instance").unwrap();
    let out = dir.path().join("r.jsonl");
    let batch = || {
        let mut c = marrt(&["batch", "-a", "seq", "--out"]);
        c.arg(&out).arg(&inst);
        c
    };
    let (code, _, err) = run(batch(), "");
    // Every task ran, but one ended in `error`: exit 1, said on stderr.
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("1 task ended in error"), "{err}");
    let r = marrt::engine::read_results(&out).unwrap();
    assert_eq!(r.len(), n + 1);
    let broken: Vec<&SolveResult> = r.iter().filter(|r| r.status == Status::Error).collect();
    assert_eq!(broken.len(), 1);
    assert_eq!(broken[0].name, "broken");
    assert!(broken[0].error.as_deref().unwrap().contains("broken.json"));
    assert_eq!(
        broken[0].key.as_deref(),
        Some("inst/broken.json|seq|seed=1")
    );
    // A second run without --resume would duplicate every line: it is refused.
    let (code, _, err) = run(batch(), "");
    assert_ne!(code, 0);
    assert!(err.contains("--resume"), "{err}");
    assert_eq!(marrt::engine::read_results(&out).unwrap().len(), n + 1);
}

/// Writes `count` corridor swaps, which `seq` can never solve: with a huge `orderings` each
/// solve takes exactly its time limit.
fn corridor_swaps(dir: &Path, count: usize) {
    std::fs::create_dir_all(dir).unwrap();
    for i in 0..count {
        std::fs::write(
            dir.join(format!("swap-{i:03}.json")),
            r#"{"map": ["......"], "agents": [{"start": [0, 0], "goal": [5, 0]}, {"start": [5, 0], "goal": [0, 0]}]}"#,
        )
        .unwrap();
    }
}

#[test]
fn a_batch_killed_half_way_and_resumed_has_each_result_once() {
    let dir = tempfile::tempdir().unwrap();
    let inst = dir.path().join("inst");
    let total = 40;
    corridor_swaps(&inst, total);
    let out = dir.path().join("r.jsonl");
    let batch = |resume: bool| {
        let mut c = marrt(&[
            "batch",
            "-a",
            "seq",
            "-P",
            "orderings=1000000000000",
            "--time-limit",
            "40ms",
            "--threads",
            "2",
            "--progress",
            "plain",
            "--out",
        ]);
        c.arg(&out).arg(&inst);
        if resume {
            c.arg("--resume");
        }
        c
    };
    let mut child = batch(false)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    loop {
        let lines = std::fs::read_to_string(&out).map_or(0, |t| t.lines().count());
        if lines >= 6 {
            break;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "the batch never started"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL: no chance to clean up.
    child.wait().unwrap();
    let before = marrt::engine::read_results(&out).unwrap();
    assert!(
        before.len() >= 6 && before.len() < total,
        "killed after {} of {total}",
        before.len()
    );
    // As if the kill had landed mid-write: a torn last line.
    let mut f = std::fs::OpenOptions::new().append(true).open(&out).unwrap();
    f.write_all(br#"{"name":"swap-039","key":"inst/swap-03"#)
        .unwrap();
    drop(f);

    let (code, _, err) = run(batch(true), "");
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("already done"), "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.ends_with('\n'));
    let after = result_lines(&text); // Every line parses: the torn one is gone.
    let keys = by_key(&after); // Panics on a duplicate.
    assert_eq!(keys.len(), total);
    for r in &after {
        assert_eq!(r.status, Status::Timeout);
        // The limit is per solve, not per batch. (Only a sanity bound here: on a loaded
        // shared box a descheduled thread overshoots; the 10 ms target is the solvers'.)
        assert!(r.time_ms < 40.0 + 200.0, "{} took {} ms", r.name, r.time_ms);
    }
    // The lines written before the kill are kept as they were.
    assert_eq!(&after[..before.len()], &before[..]);
}

#[test]
fn two_shards_together_are_the_whole_run() {
    let dir = tempfile::tempdir().unwrap();
    let inst = dir.path().join("inst");
    let n = paper_dir(&inst, &[10, 12], &[1, 2, 4], 4);
    let whole = dir.path().join("whole.jsonl");
    let batch = |out: &Path, extra: &[&str]| {
        let mut c = marrt(&["batch", "-a", "seq", "--progress", "off", "--out"]);
        c.arg(out).arg(&inst).args(extra);
        let (code, _, err) = run(c, "");
        assert_eq!(code, 0, "{err}");
        marrt::engine::read_results(out).unwrap()
    };
    let all = by_key(&batch(&whole, &["--threads", "2"]));
    assert_eq!(all.len(), n);
    let s0 = by_key(&batch(
        &dir.path().join("s0.jsonl"),
        &["--shard", "0/2", "--threads", "1"],
    ));
    // The other share in latency mode: one task at a time, all threads on it.
    let s1 = by_key(&batch(
        &dir.path().join("s1.jsonl"),
        &["--shard", "1/2", "--threads", "2", "--parallel", "restarts"],
    ));
    assert!(
        !s0.is_empty() && !s1.is_empty(),
        "{} + {}",
        s0.len(),
        s1.len()
    );
    let k0: BTreeSet<&String> = s0.keys().collect();
    let k1: BTreeSet<&String> = s1.keys().collect();
    assert!(k0.is_disjoint(&k1));
    let mut merged = s0.clone();
    merged.extend(s1);
    assert_eq!(merged.len(), all.len());
    for (k, r) in &all {
        assert_eq!(essence(r), essence(&merged[k]), "{k}");
    }
}

#[test]
fn the_example_job_runs_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("job.jsonl");
    let job = format!("{ROOT}/data/jobs/example.json");
    let mut c = marrt(&["run", &job, "--progress", "off", "--out"]);
    c.arg(&out);
    let (code, _, err) = run(c, "");
    assert_eq!(code, 0, "{err}");
    let r = marrt::engine::read_results(&out).unwrap();
    // 4 generated + 1 example instance, 3 configurations, 2 seeds.
    assert_eq!(r.len(), 30);
    let keys = by_key(&r);
    assert_eq!(keys.len(), 30);
    let labels: BTreeSet<&str> = r.iter().filter_map(|r| r.label.as_deref()).collect();
    assert_eq!(labels, BTreeSet::from(["cbs", "ismarrt-pp", "pp"]));
    assert!(r.iter().all(|r| r.status != Status::Error), "{r:?}");
    assert!(r.iter().any(|r| r.status == Status::Solved));
    assert_eq!(
        BTreeSet::from_iter(r.iter().map(|r| r.seed)),
        BTreeSet::from([1, 2])
    );
    // Run from another working directory with --resume: the same keys, nothing to do.
    let mut c = marrt(&[
        "run",
        "example.json",
        "--resume",
        "--progress",
        "off",
        "--out",
    ]);
    c.arg(&out).current_dir(format!("{ROOT}/data/jobs"));
    let (code, _, err) = run(c, "");
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("30 already done"), "{err}");
    assert_eq!(marrt::engine::read_results(&out).unwrap().len(), 30);
}

#[test]
fn a_job_with_an_unknown_field_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let write = |text: &str| {
        let p = dir.path().join("job.json");
        std::fs::write(&p, text).unwrap();
        let (code, _, err) = run(marrt(&["run", p.to_str().unwrap(), "--out", "x.jsonl"]), "");
        assert_ne!(code, 0);
        err
    };
    let err = write(
        r#"{"sources": [{"files": ["a.json"]}], "configs": [{"algorithm": "seq"}], "repetition": 2}"#,
    );
    assert!(err.contains("unknown field `repetition`"), "{err}");
    let err = write(
        r#"{"sources": [{"files": ["a.json"]}], "configs": [{"algorithm": "seq", "parms": {}}]}"#,
    );
    assert!(err.contains("unknown field `parms`"), "{err}");
    let err = write(
        r#"{"sources": [{"files": ["a.json"]}], "configs": [{"algorithm": "seq", "params": {"speed": 1}}]}"#,
    );
    assert!(
        err.contains("configs[0]") && err.contains("no parameter `speed`"),
        "{err}"
    );
    let err =
        write(r#"{"sources": [{"dir": "x", "files": []}], "configs": [{"algorithm": "seq"}]}"#);
    assert!(
        err.contains("sources[0]") && err.contains("exactly one"),
        "{err}"
    );
}

#[test]
fn version_prints_the_crate_version() {
    let (code, out, err) = run(marrt(&["--version"]), "");
    assert_eq!(code, 0, "{err}");
    assert_eq!(out, format!("marrt {}\n", env!("CARGO_PKG_VERSION")));
}
