//! The benchmarker's workflow through the binary (issue 21): the Moving AI download's layout
//! as it unzips, agent ladders, exit codes that tell the truth.
//!
//! `data/movingai-download/` is a copy of the download's layout with two maps: `mapf-map/`
//! holding the `.map` files beside `scen-random/` holding one scenario per map.

use std::path::{Path, PathBuf};
use std::process::Command;

use marrt::{SolveResult, Status};

const BIN: &str = env!("CARGO_BIN_EXE_marrt");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn download() -> PathBuf {
    Path::new(ROOT).join("data/movingai-download")
}

/// Runs the binary; returns (exit code, stdout, stderr).
fn marrt(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(BIN).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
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
