//! Inputs a hostile or careless user gives: a line without end, devices and loops where files
//! are expected, counts beyond memory, a time limit in the wrong unit. Each is refused or
//! answered with a message naming it, in bounded memory and time, never a crash.

use std::path::Path;
use std::process::{Command, Stdio};

mod common;
use common::cli::marrt_in;

const SWAP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/examples/swap.json");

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
    let (code, out, err) = marrt_in(&args("5000"), dir.path());
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("\"time_limit_ms\":5000000.0"), "{out}");
    assert!(
        err.contains("warning") && err.contains("seconds") && err.contains("5000ms"),
        "{err}"
    );
    for quiet in ["3600", "5000s", "5000ms"] {
        let (code, _, err) = marrt_in(&args(quiet), dir.path());
        assert_eq!(code, 0, "{err}");
        assert!(!err.contains("warning"), "{quiet}: {err}");
    }
}

#[test]
fn a_restart_count_beyond_memory_is_refused_before_anything_is_allocated() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = marrt_in(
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

/// Runs `marrt args` in `dir` with `stdin`, ending it after `limit` (a hang is a failure).
fn marrt_within(args: &[&str], dir: &Path, limit: std::time::Duration) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_marrt"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            let out = child.wait_with_output().unwrap();
            panic!(
                "{args:?} did not end within {limit:?}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[cfg(target_os = "linux")]
#[test]
fn a_stream_line_without_end_is_an_error_line_at_the_cap_not_an_abort() {
    use std::io::BufRead;
    let mut child = Command::new(env!("CARGO_BIN_EXE_marrt"))
        .args(["stream", "-a", "seq"])
        .stdin(Stdio::from(std::fs::File::open("/dev/zero").unwrap()))
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut first = String::new();
    std::io::BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    let still_running = child.try_wait().unwrap().is_none();
    let _ = child.kill();
    let _ = child.wait();
    let v: serde_json::Value = serde_json::from_str(&first).expect("a result line");
    assert_eq!(v["status"], "error", "{first}");
    let e = v["error"].as_str().unwrap();
    assert!(e.contains("line 1") && e.contains("MAX_LINE_BYTES"), "{e}");
    assert!(still_running, "the stream goes on reading");
}

#[test]
fn an_over_long_stream_line_is_skipped_and_the_next_line_is_solved() {
    let line = std::fs::read_to_string(SWAP).unwrap().replace('\n', " ");
    let mut child = Command::new(env!("CARGO_BIN_EXE_marrt"))
        .args(["stream", "-a", "lacam"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let feeder = std::thread::spawn(move || {
        use std::io::Write;
        let chunk = vec![b' '; 1 << 20];
        for _ in 0..=(marrt::limits::MAX_LINE_BYTES >> 20) {
            stdin.write_all(&chunk).unwrap();
        }
        writeln!(stdin, "x\n{line}").unwrap();
    });
    let out = child.wait_with_output().unwrap();
    feeder.join().unwrap();
    let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    // The over-long line's error line: the stream went on, and exits 1.
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(lines.len(), 2, "{lines:?}");
    assert_eq!(lines[0]["status"], "error");
    assert!(
        lines[0]["error"]
            .as_str()
            .unwrap()
            .contains("MAX_LINE_BYTES")
    );
    assert_eq!(lines[1]["status"], "solved", "{}", lines[1]);
}

#[test]
fn input_files_above_the_size_cap_or_not_regular_are_refused_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    // Sparse: above the cap without using the disk.
    for name in ["big.json", "big.map"] {
        let f = std::fs::File::create(p.join(name)).unwrap();
        f.set_len(marrt::limits::MAX_FILE_BYTES + 1).unwrap();
    }
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/data/examples/swap.json"),
        p.join("ok.json"),
    )
    .unwrap();
    let (code, out, err) = marrt_in(&["solve", "big.json", "ok.json", "-a", "seq"], p);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("big.json") && err.contains("MAX_FILE_BYTES"),
        "{err}"
    );
    assert_eq!(
        out.lines().count(),
        1,
        "the good file is still solved: {out}"
    );
    let scen = "version 1\n0\tbig.map\t4\t4\t0\t0\t1\t1\t2\n";
    std::fs::write(p.join("s.scen"), scen).unwrap();
    let args = [
        "solve", "--map", "big.map", "--scen", "s.scen", "--agents", "1",
    ];
    let (code, _, err) = marrt_in(&args, p);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("big.map") && err.contains("MAX_FILE_BYTES"),
        "{err}"
    );
    let (code, _, err) = marrt_in(&["solve", ".", "-a", "seq"], p);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("not a regular file (it is a directory)"),
        "{err}"
    );
}

#[cfg(unix)]
#[test]
fn a_directory_with_symlink_loops_is_walked_once_and_the_loops_reported() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    std::fs::create_dir_all(p.join("inst/sub")).unwrap();
    std::fs::copy(SWAP, p.join("inst/swap.json")).unwrap();
    std::os::unix::fs::symlink("..", p.join("inst/loop")).unwrap();
    std::os::unix::fs::symlink("../..", p.join("inst/sub/up")).unwrap();
    std::os::unix::fs::symlink("..", p.join("inst/sub/back")).unwrap();
    let args = [
        "batch",
        "inst",
        "-a",
        "seq",
        "--out",
        "r.jsonl",
        "--progress",
        "off",
    ];
    let (code, _, err) = marrt_within(&args, p, std::time::Duration::from_secs(20));
    assert_eq!(code, 0, "{err}");
    let lines = std::fs::read_to_string(p.join("r.jsonl")).unwrap();
    assert_eq!(
        lines.lines().count(),
        1,
        "one instance, solved once: {lines}"
    );
    assert!(err.contains("not followed"), "{err}");
}

/// A solve whose deadline comes while its distance tables are grown to the agents' starts
/// (here at once: a time limit of 0 on a large map) is a timeout, and its solver never runs:
/// a solver's first read of an ungrown table would grow it on, past the deadline, as 5.5–9.4 s
/// of a 2 s limit did on a 4096×4096 map.
#[test]
fn a_deadline_during_the_set_up_ends_the_solve_before_the_solver_runs() {
    use std::sync::Arc;
    let grid = Arc::new(marrt::Grid::new(1024, 1024, |_, _| true));
    let agents: Vec<([i64; 2], [i64; 2])> = (0..50)
        .map(|i| ([i * 7, 3], [1023 - i * 11, 1020]))
        .collect();
    let inst = marrt::Instance::from_coords("open1024", grid, &agents, 0.8).unwrap();
    let problem = marrt::Problem::new(inst);
    for algorithm in ["lacam", "pp", "marrt", "auto"] {
        let settings = marrt::Settings {
            time_limit: std::time::Duration::ZERO,
            ..marrt::Settings::default()
        };
        let r = marrt::solve_by_name(&problem, algorithm, &settings).unwrap();
        assert_eq!(
            r.status,
            marrt::Status::Timeout,
            "{algorithm}: {:?}",
            r.error
        );
        assert_eq!(r.lower_bound, None, "{algorithm}");
        // Only the settings' own stats: no solver counted anything.
        let settings_keys = settings.to_stats().len();
        assert_eq!(r.stats.len(), settings_keys, "{algorithm}: {:?}", r.stats);
    }
    // Not one table was grown past its first chunk.
    assert!((0..50).all(|i| !problem.has_distance(i) || !problem.distance(i).is_complete()));
}
