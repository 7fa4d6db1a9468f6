//! `marrt experiment` end to end on a tiny set with the `seq` baseline, and its report checked
//! against the result lines it came from (every number recomputed here, independently);
//! `marrt render` from the experiment's files.

use std::collections::HashMap;
use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

fn marrt(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_marrt"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

const TINY: &[&str] = &[
    "experiment",
    "--algorithms",
    "seq",
    "--sizes",
    "10,30",
    "--agents",
    "1,3",
    "--per-cell",
    "3",
    "--time-limit",
    "200ms",
    "--threads",
    "2",
    "--seed",
    "7",
    "--progress",
    "off",
    "--out",
    "exp",
];

fn read_lines(path: &Path) -> Vec<Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    (n > 0).then(|| {
        if n % 2 == 1 {
            v[n / 2]
        } else {
            (v[n / 2 - 1] + v[n / 2]) / 2.0
        }
    })
}

fn close(a: &Value, b: Option<f64>) -> bool {
    match (a.as_f64(), b) {
        (Some(a), Some(b)) => (a - b).abs() < 1e-9,
        (None, None) => a.is_null(),
        _ => false,
    }
}

#[test]
fn a_tiny_experiment_writes_a_report_that_matches_its_results() {
    let tmp = tempfile::tempdir().unwrap();
    let out = marrt(TINY, tmp.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let exp = tmp.path().join("exp");
    for f in [
        "results.jsonl",
        "summary.md",
        "summary.json",
        "performance-curve.svg",
        "suboptimality.svg",
    ] {
        assert!(exp.join(f).is_file(), "{f} missing; {stderr}");
    }
    let lines = read_lines(&exp.join("results.jsonl"));
    assert_eq!(
        lines.len(),
        12,
        "2 sizes × 2 agent counts × 3 instances × 1 algorithm"
    );
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(exp.join("summary.json")).unwrap()).unwrap();
    let algs = summary["algorithms"].as_array().unwrap();
    assert_eq!(algs.len(), 1);
    let a = &algs[0];
    assert_eq!(a["key"], "seq");

    // Shares, overall and per group, from the lines.
    let solved = |l: &&Value| l["status"] == "solved";
    let n_solved = lines.iter().filter(solved).count();
    assert!(n_solved > 0, "seq solves some of these sparse instances");
    assert_eq!(a["attempted"], 12);
    assert_eq!(a["solved"], n_solved);
    assert!(close(&a["share_solved"], Some(n_solved as f64 / 12.0)));
    for (field, groups) in [("by_size", ["10x10", "30x30"]), ("by_agents", ["1", "3"])] {
        let got = a[field].as_array().unwrap();
        assert_eq!(got.len(), 2);
        for (g, want) in got.iter().zip(groups) {
            assert_eq!(g["group"], want);
            let mine: Vec<&Value> = lines
                .iter()
                .filter(|l| {
                    let name = l["name"].as_str().unwrap();
                    if field == "by_size" {
                        name.contains(&format!("-{want}-"))
                    } else {
                        l["num_agents"] == want.parse::<u64>().unwrap()
                    }
                })
                .collect();
            assert_eq!(g["attempted"], mine.len());
            assert_eq!(
                g["solved"],
                mine.iter().filter(|l| l["status"] == "solved").count()
            );
        }
    }
    // First-solution times.
    let times: Vec<f64> = lines
        .iter()
        .filter(solved)
        .map(|l| l["first_solution_ms"].as_f64().unwrap())
        .collect();
    assert!(close(
        &a["first_solution"]["median_ms"],
        median(times.clone())
    ));
    let mut sorted = times.clone();
    sorted.sort_by(f64::total_cmp);
    let rank = (0.9 * sorted.len() as f64).ceil() as usize;
    assert!(close(
        &a["first_solution"]["p90_ms"],
        Some(sorted[rank - 1])
    ));
    // Proved optima and suboptimality.
    let optima: HashMap<&str, f64> = lines
        .iter()
        .filter(|l| l["optimal"] == true)
        .map(|l| (l["name"].as_str().unwrap(), l["cost"].as_f64().unwrap()))
        .collect();
    assert_eq!(summary["optimum"]["instances"], optima.len());
    assert_eq!(a["proved_optimal"], optima.len());
    let sub: Vec<f64> = lines
        .iter()
        .filter(solved)
        .filter_map(|l| {
            let opt = optima.get(l["name"].as_str().unwrap())?;
            (*opt > 0.0).then(|| (l["cost"].as_f64().unwrap() / opt - 1.0) * 100.0)
        })
        .collect();
    assert_eq!(a["suboptimality"]["instances"], sub.len());
    assert!(close(&a["suboptimality"]["best"]["median"], median(sub)));

    // The printed table and the Markdown carry the same share.
    let share = format!("{:.1} %", n_solved as f64 / 12.0 * 100.0);
    assert!(String::from_utf8_lossy(&out.stdout).contains(&share));
    assert!(
        std::fs::read_to_string(exp.join("summary.md"))
            .unwrap()
            .contains(&share)
    );

    // A second run of the same settings reuses the results (re-solving nothing); so does
    // one with --resume.
    let again = marrt(TINY, tmp.path());
    assert!(again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("reusing its finished results"));
    assert_eq!(read_lines(&exp.join("results.jsonl")).len(), 12);
    let mut resume: Vec<&str> = TINY.to_vec();
    resume.push("--resume");
    let resumed = marrt(&resume, tmp.path());
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    assert_eq!(read_lines(&exp.join("results.jsonl")).len(), 12);
    let summary2: Value =
        serde_json::from_str(&std::fs::read_to_string(exp.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary2, summary);

    // `marrt report` over the same file writes the same numbers.
    let rep = marrt(&["report", "exp/results.jsonl", "--out", "rep"], tmp.path());
    assert!(rep.status.success());
    let summary3: Value = serde_json::from_str(
        &std::fs::read_to_string(tmp.path().join("rep/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary3, summary);

    // The experiment drew its most crowded solved instance; `marrt render` redraws it.
    let example = std::fs::read_to_string(exp.join("example-plan.svg")).unwrap();
    let inst: Value =
        serde_json::from_str(&std::fs::read_to_string(exp.join("example-instance.json")).unwrap())
            .unwrap();
    let agents = inst["agents"].as_array().unwrap().len();
    assert_eq!(example.matches("<animateTransform").count(), agents);
    let r = marrt(
        &[
            "render",
            "exp/example-instance.json",
            "exp/results.jsonl",
            "--out",
            "plan.svg",
        ],
        tmp.path(),
    );
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let svg = std::fs::read_to_string(tmp.path().join("plan.svg")).unwrap();
    assert_eq!(svg.matches("<animateTransform").count(), agents);
    assert_eq!(svg.matches("<polyline").count(), agents);
}

#[test]
fn unregistered_algorithms_are_named() {
    let tmp = tempfile::tempdir().unwrap();
    let out = marrt(
        &[
            "experiment",
            "--algorithms",
            "seq,nosuch,alsonot",
            "--out",
            "x",
        ],
        tmp.path(),
    );
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("nosuch, alsonot") && err.contains("registered: "),
        "{err}"
    );
    assert!(!tmp.path().join("x/results.jsonl").exists(), "nothing ran");
}

#[test]
fn render_refuses_a_line_without_a_plan() {
    let tmp = tempfile::tempdir().unwrap();
    let inst = concat!(env!("CARGO_MANIFEST_DIR"), "/data/examples/swap.json");
    let line = r#"{"name": "swap", "algorithm": "hand", "status": "timeout", "optimal": false, "cost": null, "soc": null, "makespan": null, "lower_bound": 6, "first_cost": null, "first_solution_ms": null, "best_solution_ms": null, "time_ms": 2.0, "paths": null, "trace": [], "seed": 1, "stats": {}, "error": null}"#;
    std::fs::write(tmp.path().join("r.jsonl"), format!("{line}\n")).unwrap();
    let out = marrt(&["render", inst, "r.jsonl", "--out", "p.svg"], tmp.path());
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("status timeout"));
}
