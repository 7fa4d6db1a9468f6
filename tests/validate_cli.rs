//! `marrt validate` as a specification: one verdict per line, exit 0 only when all are valid.

use std::path::Path;
use std::process::Command;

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
