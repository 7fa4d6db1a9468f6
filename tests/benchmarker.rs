//! The benchmarker's workflow through the binary (issue 21): the Moving AI download's layout
//! as it unzips, agent ladders, exit codes that tell the truth.
//!
//! `data/movingai-download/` is a copy of the download's layout with two maps: `mapf-map/`
//! holding the `.map` files beside `scen-random/` holding one scenario per map.

use marrt::{SolveResult, Status};
use std::path::{Path, PathBuf};

mod common;
use common::cli::{Marrt, marrt};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn download() -> PathBuf {
    Path::new(ROOT).join("data/movingai-download")
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Copies the download's layout into `dir` (to add to it).
fn copy_download(dir: &Path) -> PathBuf {
    let root = dir.join("mapf");
    for sub in ["mapf-map", "scen-random"] {
        std::fs::create_dir_all(root.join(sub)).unwrap();
        for e in std::fs::read_dir(download().join(sub)).unwrap() {
            let e = e.unwrap();
            std::fs::copy(e.path(), root.join(sub).join(e.file_name())).unwrap();
        }
    }
    root
}

/// Checks every solved line's plan with the validator against the instance loaded straight
/// from the download's files (not through the front end's map lookup).
fn check_plans(lines: &[SolveResult]) {
    for r in lines.iter().filter(|r| r.status == Status::Solved) {
        let (scen, k) = r.name.rsplit_once("-k").unwrap();
        let map = scen.split("-random-").next().unwrap();
        let d = download();
        let inst = marrt::load_scenario(
            &d.join(format!("mapf-map/{map}.map")),
            &d.join(format!("scen-random/{scen}.scen")),
            k.parse().unwrap(),
            r.separation.unwrap(),
        )
        .unwrap();
        marrt::validate_coords(&inst, r.paths.as_ref().unwrap())
            .unwrap_or_else(|e| panic!("{}: {e}", r.name));
    }
}

#[test]
fn a_ladder_over_the_download_layout_is_one_task_per_scenario_and_rung() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.jsonl");
    let (code, _, err) = marrt(&[
        "batch",
        path(&download()),
        "--agents",
        "10..30:10",
        "-a",
        "lacam",
        "--time-limit",
        "10s",
        "--out",
        path(&out),
    ]);
    assert_eq!(code, 0, "{err}");
    let lines = marrt::engine::read_results(&out).unwrap();
    let mut names: Vec<&str> = lines.iter().map(|r| r.name.as_str()).collect();
    names.sort();
    assert_eq!(
        names,
        [
            "empty-8-8-random-1-k10",
            "empty-8-8-random-1-k20",
            "empty-8-8-random-1-k30",
            "random-32-32-10-random-1-k10",
            "random-32-32-10-random-1-k20",
            "random-32-32-10-random-1-k30",
        ]
    );
    for r in &lines {
        assert_ne!(r.status, Status::Error, "{:?}", r.error);
        assert_eq!(
            Some(r.num_agents.unwrap()),
            r.name.rsplit_once("-k").unwrap().1.parse().ok()
        );
    }
    check_plans(&lines);
}

#[test]
fn a_scenario_naming_a_missing_map_is_an_error_line_and_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let root = copy_download(dir.path());
    let text = std::fs::read_to_string(root.join("scen-random/empty-8-8-random-1.scen")).unwrap();
    std::fs::write(
        root.join("scen-random/lost-8-8-random-1.scen"),
        text.replace("empty-8-8.map", "lost-8-8.map"),
    )
    .unwrap();
    let out = dir.path().join("r.jsonl");
    let (code, _, err) = marrt(&[
        "batch",
        path(&root),
        "--agents",
        "5",
        "-a",
        "pp",
        "--out",
        path(&out),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("1 task ended in error"), "{err}");
    let lines = marrt::engine::read_results(&out).unwrap();
    assert_eq!(lines.len(), 3);
    let bad: Vec<&SolveResult> = lines.iter().filter(|r| r.status == Status::Error).collect();
    assert_eq!(bad.len(), 1, "the other scenarios find their maps");
    let msg = bad[0].error.as_deref().unwrap();
    assert!(
        msg.contains("lost-8-8-random-1.scen: line 2 names the map `lost-8-8.map`"),
        "{msg}"
    );
    assert!(
        msg.contains("mapf-map/") && msg.contains("--maps DIR"),
        "{msg}"
    );
}

#[test]
fn maps_dir_finds_maps_kept_elsewhere() {
    let dir = tempfile::tempdir().unwrap();
    let scens = dir.path().join("mine");
    std::fs::create_dir_all(&scens).unwrap();
    std::fs::copy(
        download().join("scen-random/empty-8-8-random-1.scen"),
        scens.join("a.scen"),
    )
    .unwrap();
    let batch = |extra: &[&str], out: &str| {
        let out = dir.path().join(out);
        let mut args = vec!["batch", path(&scens), "--agents", "3", "-a", "pp", "--out"];
        args.push(path(&out));
        args.extend_from_slice(extra);
        let (code, _, err) = marrt(&args);
        (code, err, marrt::engine::read_results(&out).unwrap())
    };
    let (code, _, lines) = batch(&[], "without.jsonl");
    assert_eq!((code, lines[0].status), (1, Status::Error));
    let maps = download().join("mapf-map");
    let (code, err, lines) = batch(&["--maps", path(&maps)], "with.jsonl");
    assert_eq!(code, 0, "{err}");
    assert_eq!(lines[0].status, Status::Solved);
    check_plans(&[SolveResult {
        name: "empty-8-8-random-1-k3".into(),
        ..lines[0].clone()
    }]);
    let (code, _, err) = marrt(&[
        "batch",
        path(&scens),
        "--agents",
        "3",
        "--maps",
        "/no/such/dir",
        "--out",
        path(&dir.path().join("x.jsonl")),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--maps /no/such/dir: not a directory"),
        "{err}"
    );
}

#[test]
fn ladder_rungs_above_a_scenario_size_are_left_out_and_said() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.jsonl");
    // empty-8-8's scenario has 32 agents: 40 and 50 are left out for it.
    let scen = download().join("scen-random/empty-8-8-random-1.scen");
    let (code, _, err) = marrt(&[
        "batch",
        path(&scen),
        "--agents",
        "30..50:10",
        "-a",
        "pp",
        "--out",
        path(&out),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("left out 2 agent counts"), "{err}");
    let lines = marrt::engine::read_results(&out).unwrap();
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0].num_agents, Some(30));
}

#[test]
fn a_bad_ladder_is_a_usage_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.jsonl");
    for (ladder, says) in [
        ("30..10:10", "the end is below the start"),
        ("0", "at least 1"),
        ("10..20:x", "`x` is not a whole number"),
    ] {
        let (code, _, err) = marrt(&[
            "batch",
            path(&download()),
            "--agents",
            ladder,
            "--out",
            path(&out),
        ]);
        assert_eq!(code, 2, "{ladder}: {err}");
        assert!(err.contains(says), "{ladder}: {err}");
    }
    assert!(!out.exists());
}

#[test]
fn a_job_file_takes_a_ladder_and_the_download_layout() {
    let dir = tempfile::tempdir().unwrap();
    let job = dir.path().join("job.json");
    std::fs::write(
        &job,
        format!(
            r#"{{"sources": [{{"dir": "{}", "agents": "2..4:2"}},
                            {{"files": ["broken.json"]}}],
                "configs": [{{"algorithm": "pp"}}], "out": "r.jsonl"}}"#,
            path(&download())
        ),
    )
    .unwrap();
    std::fs::write(dir.path().join("broken.json"), "{").unwrap();
    let (code, _, err) = marrt(&["run", path(&job)]);
    // Four scenario tasks solved and the broken file's error line: exit 1.
    assert_eq!(code, 1, "{err}");
    let lines = marrt::engine::read_results(dir.path().join("r.jsonl")).unwrap();
    assert_eq!(lines.len(), 5);
    assert_eq!(
        lines.iter().filter(|r| r.status == Status::Solved).count(),
        4,
        "{lines:?}"
    );
    check_plans(&lines);
}

#[test]
fn solve_exits_1_when_a_solve_ends_in_error_and_0_on_a_timeout() {
    let d = download();
    let map = d.join("mapf-map/random-32-32-10.map");
    let scen = d.join("scen-random/random-32-32-10-random-1.scen");
    // `ja` plans at most 255 agents together: 300 is an error line, not a usage error.
    let (code, out, err) = marrt(&[
        "solve",
        "--map",
        path(&map),
        "--scen",
        path(&scen),
        "--agents",
        "300",
        "-a",
        "ja",
    ]);
    assert_eq!(code, 1, "{err}");
    let line = SolveResult::from_json_line(out.trim()).unwrap();
    assert_eq!(line.status, Status::Error);
    assert!(err.contains("1 solve ended in error"), "{err}");
    // A timeout is an answer.
    let (code, out, err) = marrt(&[
        "solve",
        "--map",
        path(&map),
        "--scen",
        path(&scen),
        "--agents",
        "40",
        "-a",
        "ja",
        "--max-iterations",
        "10",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        SolveResult::from_json_line(out.trim()).unwrap().status,
        Status::Timeout
    );
}

#[test]
fn help_states_the_exit_codes() {
    for sub in ["solve", "stream", "batch", "run", "experiment"] {
        let (code, out, _) = marrt(&[sub, "--help"]);
        assert_eq!(code, 0);
        for says in [
            "Exit status:",
            "0  every task ran",
            "1  a task ended in `error`",
            "2  a usage or settings error",
        ] {
            assert!(out.contains(says), "{sub} --help lacks `{says}`:\n{out}");
        }
    }
}

/// Reads CSV text as RFC 4180 writes it (quoted fields may hold commas, quotes, newlines).
fn read_csv(text: &str) -> Vec<Vec<String>> {
    let (mut rows, mut row, mut field) = (Vec::new(), Vec::new(), String::new());
    let (mut quoted, mut chars) = (false, text.chars().peekable());
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            (true, '"') => quoted = false,
            (true, c) => field.push(c),
            (false, '"') => quoted = true,
            (false, ',') => row.push(std::mem::take(&mut field)),
            (false, '\n') => {
                row.push(std::mem::take(&mut field));
                rows.push(std::mem::take(&mut row));
            }
            (false, c) => field.push(c),
        }
    }
    assert!(
        field.is_empty() && row.is_empty(),
        "a row without its newline"
    );
    rows
}

/// The rows of a CSV as maps from column to field.
fn csv_records(text: &str) -> Vec<std::collections::BTreeMap<String, String>> {
    let rows = read_csv(text);
    let header = &rows[0];
    rows[1..]
        .iter()
        .map(|r| {
            assert_eq!(r.len(), header.len(), "{r:?}");
            header.iter().cloned().zip(r.iter().cloned()).collect()
        })
        .collect()
}

#[test]
fn the_download_ladder_as_csv_is_a_header_and_six_rows() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.csv");
    let (code, _, err) = marrt(&[
        "batch",
        path(&download()),
        "--agents",
        "10..30:10",
        "--format",
        "csv",
        "-a",
        "lacam",
        "--time-limit",
        "10s",
        "--out",
        path(&out),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    let header = &read_csv(&text)[0];
    for c in "map,scen,agents,algorithm,status,cost,soc,makespan,lower_bound,first_solution_ms,time_ms,seed".split(',') {
        assert!(header.iter().any(|h| h == c), "no column {c}: {header:?}");
    }
    assert!(!header.iter().any(|h| h == "paths"));
    let rows = csv_records(&text);
    assert_eq!(rows.len(), 6);
    let mut seen: Vec<(String, String, String)> = rows
        .iter()
        .map(|r| (r["map"].clone(), r["scen"].clone(), r["agents"].clone()))
        .collect();
    seen.sort();
    let mut want = Vec::new();
    for m in ["empty-8-8", "random-32-32-10"] {
        for k in ["10", "20", "30"] {
            want.push((m.to_owned(), format!("{m}-random-1"), k.to_owned()));
        }
    }
    want.sort_by(|a, b| (&a.0, a.2.parse::<u32>().unwrap()).cmp(&(&b.0, b.2.parse().unwrap())));
    seen.sort_by(|a, b| (&a.0, a.2.parse::<u32>().unwrap()).cmp(&(&b.0, b.2.parse().unwrap())));
    assert_eq!(seen, want);
    for r in &rows {
        assert_eq!(r["algorithm"], "lacam");
        assert_ne!(r["status"], "error", "{r:?}");
        if r["status"] == "solved" {
            let (cost, lb): (u64, u64) = (
                r["cost"].parse().unwrap(),
                r["lower_bound"].parse().unwrap(),
            );
            assert!(cost >= lb, "{r:?}");
        }
    }
    // CSV rows carry no keys: resuming one is a usage error, before anything is touched.
    let before = std::fs::read_to_string(&out).unwrap();
    let (code, _, err) = marrt(&[
        "batch",
        path(&download()),
        "--agents",
        "10",
        "--format",
        "csv",
        "--resume",
        "--out",
        path(&out),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--resume needs JSON-lines output"), "{err}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), before);
}

#[test]
fn a_csv_field_with_a_comma_is_quoted() {
    // The missing map's message lists the places looked, comma-separated.
    let dir = tempfile::tempdir().unwrap();
    let scen = dir.path().join("lost.scen");
    std::fs::write(&scen, "version 1\n0\tnowhere.map\t8\t8\t1\t4\t4\t7\t4.2\n").unwrap();
    let out = dir.path().join("r.csv");
    let (code, _, err) = marrt(&[
        "batch",
        path(&scen),
        "--agents",
        "1",
        "--format",
        "csv",
        "--out",
        path(&out),
    ]);
    assert_eq!(code, 1, "{err}");
    let rows = csv_records(&std::fs::read_to_string(&out).unwrap());
    assert_eq!(rows.len(), 1);
    assert_eq!(rows[0]["status"], "error");
    assert_eq!(rows[0]["map"], "nowhere");
    assert_eq!(rows[0]["scen"], "lost");
    assert!(
        rows[0]["error"].contains("`nowhere.map`, which is in none of"),
        "{:?}",
        rows[0]
    );
}

#[test]
fn solve_and_stream_print_csv_too() {
    let swap = Path::new(ROOT).join("data/examples/swap.json");
    let (code, out, err) = marrt(&["solve", path(&swap), "-a", "pp", "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    let rows = csv_records(&out);
    assert_eq!(rows.len(), 1);
    assert_eq!(
        (rows[0]["name"].as_str(), rows[0]["status"].as_str()),
        ("swap", "solved")
    );
    let line = std::fs::read_to_string(&swap).unwrap().replace('\n', " ");
    let (code, out, err) = Marrt::new(&["stream", "-a", "pp", "--format", "csv"])
        .stdin(format!("{line}\n{line}\n"))
        .run();
    assert_eq!(code, 0, "{err}");
    let rows = csv_records(&out);
    assert_eq!(rows.len(), 2);
    assert!(rows.iter().all(|r| r["status"] == "solved"));
}

/// A map of two rooms with no way between them, and a scenario whose third agent's goal is
/// in the other room: rungs 1 and 2 are solved, 3 and up are infeasible.
fn two_rooms(dir: &Path) -> PathBuf {
    let root = dir.join("rooms");
    std::fs::create_dir_all(root.join("mapf-map")).unwrap();
    std::fs::create_dir_all(root.join("scen-random")).unwrap();
    std::fs::write(
        root.join("mapf-map/rooms.map"),
        "type octile\nheight 3\nwidth 5\nmap\n..@..\n..@..\n..@..\n",
    )
    .unwrap();
    let mut scen = String::from("version 1\n");
    for (sx, sy, gx, gy) in [
        (0, 0, 0, 2),
        (1, 0, 1, 2),
        (0, 1, 4, 1),
        (3, 0, 3, 2),
        (4, 0, 4, 2),
    ] {
        scen += &format!("0\trooms.map\t5\t3\t{sx}\t{sy}\t{gx}\t{gy}\t1\n");
    }
    std::fs::write(root.join("scen-random/rooms-random-1.scen"), &scen).unwrap();
    std::fs::write(root.join("scen-random/rooms-random-2.scen"), &scen).unwrap();
    root
}

#[test]
fn stop_at_failure_skips_a_scenario_s_larger_rungs_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let root = two_rooms(dir.path());
    let out = dir.path().join("r.jsonl");
    let batch = |extra: &[&str]| {
        let mut args = vec![
            "batch",
            path(&root),
            "--agents",
            "1..5",
            "-a",
            "pp",
            "--threads",
            "2",
        ];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--out", path(&out)]);
        marrt(&args)
    };
    let (code, _, err) = batch(&["--stop-at-failure"]);
    // Infeasible is an answer: exit 0.
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("10 tasks")
            && err.contains("4 skipped after their scenario's first unsolved rung"),
        "{err}"
    );
    let lines = marrt::engine::read_results(&out).unwrap();
    let mut got: Vec<(String, usize, Status)> = lines
        .iter()
        .map(|r| (r.scen.clone().unwrap(), r.num_agents.unwrap(), r.status))
        .collect();
    got.sort_by(|a, b| (&a.0, a.1).cmp(&(&b.0, b.1)));
    let mut want = Vec::new();
    for s in ["rooms-random-1", "rooms-random-2"] {
        want.push((s.to_owned(), 1, Status::Solved));
        want.push((s.to_owned(), 2, Status::Solved));
        want.push((s.to_owned(), 3, Status::Infeasible));
    }
    assert_eq!(got, want);
    check_rooms(&root, &lines);
    // Resumed, the stopped ladders stay stopped: nothing runs, nothing is added.
    let (code, _, err) = batch(&["--stop-at-failure", "--resume"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("6 already done") && err.contains("4 skipped"),
        "{err}"
    );
    assert_eq!(marrt::engine::read_results(&out).unwrap().len(), 6);
    // Without the flag the resumed run does the rest.
    let (code, _, err) = batch(&["--resume"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(marrt::engine::read_results(&out).unwrap().len(), 10);
    // Sharded, a scenario's rungs stay together: the two shares are the whole stopped run.
    let mut union = Vec::new();
    for share in ["0/2", "1/2"] {
        let out = dir.path().join(format!("s{}.jsonl", &share[..1]));
        let mut args = vec!["batch", path(&root), "--agents", "1..5", "-a", "pp"];
        args.extend_from_slice(&["--stop-at-failure", "--shard", share, "--out", path(&out)]);
        let (code, _, err) = marrt(&args);
        assert_eq!(code, 0, "{err}");
        union.extend(marrt::engine::read_results(&out).unwrap());
    }
    let mut keys: Vec<String> = union.iter().map(|r| r.key.clone().unwrap()).collect();
    keys.sort();
    let mut whole: Vec<String> = lines.iter().map(|r| r.key.clone().unwrap()).collect();
    whole.sort();
    assert_eq!(keys, whole);
}

/// Validates the rooms' solved plans against the instance read straight from the files.
fn check_rooms(root: &Path, lines: &[SolveResult]) {
    for r in lines.iter().filter(|r| r.status == Status::Solved) {
        let inst = marrt::load_scenario(
            &root.join("mapf-map/rooms.map"),
            &root.join(format!("scen-random/{}.scen", r.scen.as_ref().unwrap())),
            r.num_agents.unwrap(),
            r.separation.unwrap(),
        )
        .unwrap();
        marrt::validate_coords(&inst, r.paths.as_ref().unwrap()).unwrap();
    }
}

#[test]
fn classic_is_separation_half_and_sum_of_costs() {
    let d = download();
    let (map, scen) = (
        d.join("mapf-map/empty-8-8.map"),
        d.join("scen-random/empty-8-8-random-1.scen"),
    );
    let solve = |extra: &[&str]| {
        let mut args = vec!["solve", "--map", path(&map), "--scen", path(&scen)];
        args.extend_from_slice(&["--agents", "8", "-a", "lacam", "--max-iterations", "1000"]);
        args.extend_from_slice(extra);
        marrt(&args)
    };
    let (code, out, err) = solve(&["--classic"]);
    assert_eq!(code, 0, "{err}");
    let r = SolveResult::from_json_line(out.trim()).unwrap();
    assert_eq!(r.separation, Some(0.5));
    assert_eq!(r.stats["objective"], "soc");
    assert_eq!(
        (r.map.as_deref(), r.scen.as_deref()),
        (Some("empty-8-8"), Some("empty-8-8-random-1"))
    );
    let inst = marrt::load_scenario(&map, &scen, 8, 0.5).unwrap();
    let m = marrt::validate_coords(&inst, r.paths.as_ref().unwrap()).unwrap();
    assert_eq!(Some(m.soc), r.soc);
    // The default is the paper's problem.
    let r = SolveResult::from_json_line(solve(&[]).1.trim()).unwrap();
    assert_eq!(
        (r.separation, &r.stats["objective"]),
        (Some(0.8), &serde_json::json!("cost"))
    );
    for clash in [["--separation", "0.8"], ["--objective", "cost"]] {
        let (code, _, err) = solve(&["--classic", clash[0], clash[1]]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("cannot be used with"), "{err}");
    }
}

#[test]
fn solve_reads_an_instance_from_standard_input() {
    let swap = Path::new(ROOT).join("data/examples/swap.json");
    let (code, out, err) = Marrt::new(&["solve", "-", "-a", "cbs"])
        .stdin(std::fs::read(&swap).unwrap())
        .run();
    assert_eq!(code, 0, "{err}");
    let r = SolveResult::from_json_line(out.trim()).unwrap();
    assert_eq!((r.name.as_str(), r.status), ("swap", Status::Solved));
    let inst = marrt::load_instance(&swap, None).unwrap();
    marrt::validate_coords(&inst, r.paths.as_ref().unwrap()).unwrap();
    // Bad input on stdin is named as such.
    let (code, _, err) = marrt(&["solve", "-"]);
    assert_eq!(code, 1);
    assert!(err.contains("<stdin>"), "{err}");
}

#[test]
fn render_and_export_take_a_scenario_and_the_line_s_separation() {
    let dir = tempfile::tempdir().unwrap();
    let d = download();
    let (map, scen) = (
        d.join("mapf-map/random-32-32-10.map"),
        d.join("scen-random/random-32-32-10-random-1.scen"),
    );
    let results = dir.path().join("r.jsonl");
    let named = ["--map", path(&map), "--scen", path(&scen), "--agents", "20"];
    let mut args = vec!["solve"];
    args.extend_from_slice(&named);
    args.extend_from_slice(&["--classic", "-a", "lacam", "--max-iterations", "1000"]);
    let (code, out, err) = marrt(&args);
    assert_eq!(code, 0, "{err}");
    std::fs::write(&results, &out).unwrap();
    // Drawn without being told 0.5: the line's separation is the instance's.
    let svg = dir.path().join("x.svg");
    let mut args = vec!["render"];
    args.extend_from_slice(&named);
    args.extend_from_slice(&[path(&results), "--out", path(&svg)]);
    let (code, _, err) = marrt(&args);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("INVALID"), "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.starts_with("<svg") || text.starts_with("<?xml"),
        "{}",
        &text[..80]
    );
    assert_eq!(text.matches("<animateTransform").count(), 20);
    assert!(!text.contains("INVALID"));
    // Export takes the same names.
    let mut args = vec!["export"];
    args.extend_from_slice(&named);
    args.push(path(&results));
    let (code, out, err) = marrt(&args);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("agents=20") && out.contains("solution="),
        "{out}"
    );
    // A results file and an instance file with --map is one name too many.
    let mut args = vec!["render"];
    args.extend_from_slice(&named);
    args.extend_from_slice(&["a.json", path(&results)]);
    let (code, _, err) = marrt(&args);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn completions_are_generated_for_three_shells() {
    for (shell, says) in [
        ("bash", "complete -F"),
        ("zsh", "#compdef marrt"),
        ("fish", "complete -c marrt"),
    ] {
        let (code, out, err) = marrt(&["completions", shell]);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains(says), "{shell}: {out}");
        assert!(
            out.contains("stop-at-failure"),
            "{shell}: batch's flags are in it"
        );
    }
    let (code, _, _) = marrt(&["completions", "tcsh"]);
    assert_eq!(code, 2);
}

#[test]
fn the_scale_experiment_reads_the_download_layout() {
    use marrt::experiment::RunOptions;
    use marrt::experiment::scale::ScaleConfig;
    let tmp = tempfile::tempdir().unwrap();
    let run = RunOptions {
        threads: 2,
        progress: marrt::engine::Progress::Off,
        ..RunOptions::new(tmp.path().join("scale"))
    };
    let mut config = ScaleConfig::new(download(), 1, run);
    config.scenarios = vec![1];
    config.ladder = Some(vec![4]);
    config.algorithms = Some(vec!["pp".into()]);
    let plan = marrt::experiment::scale::plan(&config).unwrap();
    assert_eq!(plan.maps, ["empty-8-8", "random-32-32-10"]);
    let outcome = plan.execute().unwrap();
    assert_eq!((outcome.batch.total, outcome.batch.solved), (2, 2));
    let lines = marrt::engine::read_results(&outcome.results).unwrap();
    check_plans(&lines);
}
