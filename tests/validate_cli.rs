//! `marrt validate` as a specification: one verdict per line, exit 0 only when all are valid.

use std::path::Path;
use std::process::Command;

mod common;
use common::cli::Marrt;

const INSTANCE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/examples/swap.json");

fn validate(lines: &[String]) -> (i32, String) {
    let dir = tempfile::tempdir().unwrap();
    let results = dir.path().join("r.jsonl");
    std::fs::write(&results, lines.join("\n") + "\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_marrt"))
        .args(["validate", INSTANCE])
        .arg(Path::new(&results))
        .output()
        .unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
    )
}

fn line(paths: &str, cost: u64, status: &str) -> String {
    format!(
        r#"{{"name": "swap", "algorithm": "hand", "status": "{status}", "optimal": false, "cost": {cost},
"soc": null, "makespan": null, "lower_bound": 6, "first_cost": {cost}, "first_solution_ms": 1.0,
"best_solution_ms": 1.0, "time_ms": 2.0, "paths": {paths}, "trace": [[1.0, {cost}]], "seed": 1,
"stats": {{}}, "error": null}}"#
    )
    .replace('\n', " ")
}

/// Agent 0 along the top row; agent 1 around the bottom (the map's (1,1) is blocked).
const GOOD: &str = "[[[0,0],[1,0],[2,0],[3,0]], [[3,0],[3,1],[3,2],[2,2],[1,2],[0,2],[0,1],[0,0]]]";
/// Both along the top row: they swap somewhere.
const CLASH: &str = "[[[0,0],[1,0],[2,0],[3,0]], [[3,0],[2,0],[1,0],[0,0]]]";

#[test]
fn a_valid_plan_is_accepted_with_its_metrics() {
    let (code, out) = validate(&[line(GOOD, 10, "solved")]);
    assert_eq!(code, 0, "{out}");
    assert!(
        out.contains("line 1: swap (hand): valid (cost 10, soc 10, makespan 7)"),
        "{out}"
    );
}

#[test]
fn each_fault_gets_its_own_verdict_and_a_failing_exit() {
    let cases = [
        (line(GOOD, 9, "solved"), "reports cost 9, the paths give 10"),
        (line(CLASH, 6, "solved"), "agents 0 and 1 come"),
        (
            line("[[[1,0],[2,0],[3,0]], [[3,0],[0,0]]]", 3, "solved"),
            "agent 0: the path starts at [1, 0]",
        ),
        (
            line("[[[0,0],[1,0],[2,0]], [[3,0]]]", 3, "solved"),
            "agent 0: the path ends at [2, 0]",
        ),
        (
            line(
                "[[[0,0],[0,1],[1,1],[2,1],[2,0],[3,0]], [[3,0]]]",
                3,
                "solved",
            ),
            "t=2: [1, 1] is a blocked cell",
        ),
        (
            line("[[[0,0],[2,0],[3,0]], [[3,0]]]", 3, "solved"),
            "is not a wait or a unit step",
        ),
        (
            line("[[[0,0],[1,0],[2,0],[3,0]]]", 3, "solved"),
            "the plan has 1 paths for 2 agents",
        ),
        (line("null", 3, "solved"), "status solved but no paths"),
        ("{not json".to_string(), "not a result line"),
        (
            line(GOOD, 10, "solved").replace("\"swap\"", "\"other\""),
            "the line is for `other`",
        ),
    ];
    for (bad, want) in &cases {
        let (code, out) = validate(&[line(GOOD, 10, "solved"), bad.clone()]);
        assert_eq!(code, 1, "{want}: {out}");
        assert!(out.contains("line 1: swap (hand): valid"), "{out}");
        assert!(
            out.contains("line 2: INVALID") && out.contains(want),
            "expected {want:?} in {out}"
        );
    }
}

#[test]
fn a_line_without_a_plan_has_nothing_to_check() {
    let (code, out) =
        validate(&[line("null", 0, "timeout").replace("\"cost\": 0", "\"cost\": null")]);
    assert_eq!(code, 0, "{out}");
    assert!(out.contains("no plan to check (status timeout)"));
}

#[test]
fn a_foreign_line_needs_only_its_paths_and_messages_name_the_file() {
    let foreign = [
        format!(r#"{{"name": "swap", "paths": {GOOD}}}"#),
        format!(r#"{{"paths": {GOOD}, "planner": "other", "runtime": 3}}"#),
        format!(r#"{{"paths": {GOOD}, "cost": 10, "makespan": 7}}"#),
    ];
    let (code, out) = validate(&foreign);
    assert_eq!(code, 0, "{out}");
    assert_eq!(
        out.matches("swap: valid (cost 10, soc 10, makespan 7)")
            .count(),
        3,
        "{out}"
    );
    assert!(out.contains("r.jsonl line 2: swap: valid"), "{out}");
    for (bad, want) in [
        (
            format!(r#"{{"paths": {GOOD}, "cost": 9}}"#),
            "reports cost 9, the paths give 10",
        ),
        (format!(r#"{{"paths": {CLASH}}}"#), "come 0.000 apart"),
        (r#"{"name": "swap"}"#.to_owned(), "no `paths`"),
        (
            format!(r#"{{"paths": {GOOD}, "cost": "ten"}}"#),
            "cost: must be a whole number",
        ),
        ("garbage".to_owned(), "expected a value"),
        ("nonsense".to_owned(), "bare word"),
    ] {
        let (code, out) = validate(&[bad]);
        assert_eq!(code, 1, "{want}: {out}");
        assert!(
            out.contains("r.jsonl line 1: INVALID") && out.contains(want),
            "{want}: {out}"
        );
    }
}

/// `marrt export` then `marrt validate` on the plan file; a tampered file is caught.
#[test]
fn exported_plan_files_validate_and_tampering_is_caught() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    std::fs::write(p.join("r.jsonl"), line(GOOD, 10, "solved") + "\n").unwrap();
    let run = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_marrt"))
            .args(args)
            .current_dir(p)
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout).into_owned()
            + &String::from_utf8_lossy(&out.stderr);
        (out.status.code().unwrap(), text)
    };
    let (code, err) = run(&[
        "export",
        INSTANCE,
        "r.jsonl",
        "--out",
        "plan.txt",
        "--map-out",
        "swap.map",
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(p.join("plan.txt")).unwrap();
    assert!(
        text.contains("map_file=swap.map\n") && text.contains("sum_of_loss=10\n"),
        "{text}"
    );
    assert!(
        text.contains("solution=\n0:(0,0),(3,0),\n1:(1,0),(3,1),\n"),
        "{text}"
    );
    assert!(text.ends_with("7:(3,0),(0,0),\n"), "{text}");
    let map = marrt::format::load_map(&p.join("swap.map")).unwrap();
    assert_eq!(
        map,
        *marrt::load_instance(Path::new(INSTANCE), None)
            .unwrap()
            .grid()
    );
    let (code, out) = run(&["validate", INSTANCE, "plan.txt"]);
    assert_eq!(code, 0, "{out}");
    assert!(
        out.contains("plan.txt: swap (hand): valid (cost 10, soc 10, makespan 7)"),
        "{out}"
    );
    for (from, to, want) in [
        ("sum_of_loss=10", "sum_of_loss=8", "reports cost 8"),
        (
            "3:(3,0),(2,2),",
            "3:(3,0),(0,2),",
            "is not a wait or a unit step",
        ),
        (
            "2:(2,0),(3,2),",
            "2:(2,0),",
            "1 agents at this step, 2 at step 0",
        ),
    ] {
        std::fs::write(p.join("bad.txt"), text.replace(from, to)).unwrap();
        let (code, out) = run(&["validate", INSTANCE, "bad.txt"]);
        assert_eq!(code, 1, "{want}: {out}");
        assert!(
            out.contains("bad.txt") && out.contains(want),
            "{want}: {out}"
        );
    }
}

const MAP: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/data/movingai/random-32-32-10/random-32-32-10.map"
);
const SCEN: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/data/movingai/random-32-32-10/random-32-32-10-random-1.scen"
);

/// Runs the binary with `stdin`; exit code, stdout and stderr.
fn marrt(args: &[&str], stdin: &str) -> (i32, String, String) {
    Marrt::new(args).stdin(stdin).run()
}

/// A plan lacam finds at separation 0.5 on 40 agents of a Moving AI scenario (an iteration
/// cap, so the same plan on any machine), as its result line.
fn solved_at_half(objective: &str) -> String {
    let (code, out, err) = marrt(
        &[
            "solve",
            "--map",
            MAP,
            "--scen",
            SCEN,
            "--agents",
            "40",
            "--separation",
            "0.5",
            "--objective",
            objective,
            "-a",
            "lacam",
            "--max-iterations",
            "100",
        ],
        "",
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains(r#""status":"solved""#), "{out}");
    out.trim().to_owned()
}

fn validate_movingai(extra: &[&str], lines: &str) -> (i32, String, String) {
    let mut args = vec!["validate", "--map", MAP, "--scen", SCEN, "--agents", "40"];
    args.extend_from_slice(extra);
    args.push("-");
    marrt(&args, lines)
}

/// Each line is checked at the separation it records, not at the default: a plan solved at
/// 0.5 passes without `--separation 0.5`, the same plan recorded as 0.8 fails as it should,
/// and a flag that contradicts the line is an error naming both.
#[test]
fn a_line_is_checked_at_its_recorded_separation() {
    let line = solved_at_half("cost");
    let (code, out, err) = validate_movingai(&[], &line);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains("standard input line 1: random-32-32-10-random-1-k40 (lacam): valid")
            && out.contains("at separation 0.5"),
        "{out}"
    );
    assert!(
        err.contains("1 plans checked (1 valid, 0 invalid)"),
        "{err}"
    );
    // The plan needs the classic rule: at 0.8 two of its agents come too close.
    let at_08 = line.replace(r#""separation":0.5"#, r#""separation":0.8"#);
    assert_ne!(at_08, line);
    let (code, out, _) = validate_movingai(&[], &at_08);
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains("INVALID") && out.contains("(separation 0.8)"),
        "{out}"
    );
    let (code, out, err) = validate_movingai(&["--separation", "0.8"], &line);
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains("the line records separation 0.5, --separation says 0.8"),
        "{out}"
    );
    assert!(err.contains("1 whose recorded fields disagree"), "{err}");
    let (code, out, _) = validate_movingai(&["--separation", "0.5"], &line);
    assert_eq!(code, 0, "{out}");
}

/// The trace is checked under the line's objective: a soc line's trace ends at its soc; the
/// same line claiming the paper's cost does not hold up, and `--objective` must agree.
#[test]
fn a_line_is_checked_under_its_recorded_objective() {
    let line = solved_at_half("soc");
    let v: serde_json::Value = serde_json::from_str(&line).unwrap();
    let (cost, soc) = (v["cost"].as_u64().unwrap(), v["soc"].as_u64().unwrap());
    assert_ne!(cost, soc, "the test needs a plan whose soc and cost differ");
    assert_eq!(v["trace"].as_array().unwrap().last().unwrap()[1], soc);
    let (code, out, _) = validate_movingai(&[], &line);
    assert_eq!(code, 0, "{out}");
    let as_cost = line.replace(r#""objective":"soc""#, r#""objective":"cost""#);
    let (code, out, _) = validate_movingai(&[], &as_cost);
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains(&format!(
            "the trace ends at {soc}, but the plan's cost (the line's objective) is {cost}"
        )),
        "{out}"
    );
    let (code, out, _) = validate_movingai(&["--objective", "cost"], &line);
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains("the line records objective soc, --objective says cost"),
        "{out}"
    );
}

/// The verdict counts plans checked, lines without a plan by status, and lines whose
/// recorded fields disagree with the instance; an error line fails the run, timeouts do not.
#[test]
fn the_verdict_counts_plans_lines_without_one_and_disagreements() {
    let good = solved_at_half("cost");
    let v: serde_json::Value = serde_json::from_str(&good).unwrap();
    let set = |field: &str, value: serde_json::Value| {
        let mut w = v.clone();
        w[field] = value;
        w.to_string()
    };
    let timeout = {
        let mut w = v.clone();
        for f in ["paths", "cost", "soc", "makespan", "first_cost"] {
            w[f] = serde_json::Value::Null;
        }
        w["status"] = "timeout".into();
        w["trace"] = serde_json::json!([]);
        w
    };
    let error = {
        let mut w = timeout.clone();
        w["status"] = "error".into();
        w["error"] = "lacam: out of memory".into();
        w.to_string()
    };
    let optimal_timeout = {
        let mut w = timeout.clone();
        w["optimal"] = true.into();
        w.to_string()
    };
    // lacam's first plan is above the bound, and lacam's proof is only when its search ends;
    // `pp` proves nothing: its `optimal: true` cannot be backed.
    assert!(v["cost"].as_u64() > v["lower_bound"].as_u64());
    let unproved = {
        let mut w = v.clone();
        w["algorithm"] = "pp".into();
        w["optimal"] = true.into();
        w.to_string()
    };
    let lines = [
        good.clone(),
        timeout.to_string(),
        error,
        set("num_agents", 39.into()),
        set("width", 31.into()),
        optimal_timeout,
        unproved,
    ];
    let (code, out, err) = validate_movingai(&[], &lines.join("\n"));
    assert_eq!(code, 1, "{out}{err}");
    for want in [
        "line 1: random-32-32-10-random-1-k40 (lacam): valid",
        "line 2: random-32-32-10-random-1-k40 (lacam): no plan to check (status timeout)",
        "line 3: ERROR: random-32-32-10-random-1-k40 (lacam): error line: lacam: out of memory",
        "line 4: INVALID: random-32-32-10-random-1-k40 (lacam): records num_agents 39, the instance has 40",
        "line 5: INVALID: random-32-32-10-random-1-k40 (lacam): records width 31, the instance has 32",
        "line 6: INVALID: random-32-32-10-random-1-k40 (lacam): claims optimal: true with status timeout",
        "line 7: INVALID: random-32-32-10-random-1-k40 (pp): claims optimal: true, but its cost",
    ] {
        assert!(out.contains(want), "{want:?} in {out}");
    }
    assert!(
        err.contains(
            "7 lines: 1 plans checked (1 valid, 0 invalid); 2 without a plan (1 timeout, 1 error); \
             4 whose recorded fields disagree"
        ),
        "{err}"
    );
    // Timeouts are answers: alone, they pass; an error line alone does not.
    let (code, _, err) = validate_movingai(&[], &timeout.to_string());
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("0 plans checked") && err.contains("1 without a plan (1 timeout)"));
    let (code, _, _) = validate_movingai(&[], &lines[2]);
    assert_eq!(code, 1);
}

/// Without `--agents`, each line is checked against the scenario's first `num_agents` agents:
/// a whole ladder in one run (it was a usage error).
#[test]
fn a_ladder_validates_against_each_lines_own_rung() {
    let mut lines = Vec::new();
    for k in ["5", "10"] {
        let (code, out, err) = marrt(
            &[
                "solve",
                "--map",
                MAP,
                "--scen",
                SCEN,
                "--agents",
                k,
                "--separation",
                "0.5",
                "-a",
                "lacam",
                "--max-iterations",
                "100",
            ],
            "",
        );
        assert_eq!(code, 0, "{err}");
        lines.push(out.trim().to_owned());
    }
    let (code, out, err) = marrt(
        &["validate", "--map", MAP, "--scen", SCEN, "-"],
        &lines.join("\n"),
    );
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains("line 1: random-32-32-10-random-1-k5 (lacam): valid"),
        "{out}"
    );
    assert!(
        out.contains("line 2: random-32-32-10-random-1-k10 (lacam): valid"),
        "{out}"
    );
    // A line's count that the scenario cannot give is a disagreement naming it.
    let too_many = lines[0].replace(r#""num_agents":5"#, r#""num_agents":5000"#);
    let (code, out, _) = marrt(&["validate", "--map", MAP, "--scen", SCEN, "-"], &too_many);
    assert_eq!(code, 1);
    assert!(
        out.contains("INVALID: num_agents 5000:") && out.contains("has only"),
        "{out}"
    );
}
