//! A parameter's value is checked where settings are built, on every path: a value outside
//! what its declaration accepts is refused before anything is solved, naming the parameter
//! and the value. On the command line (`solve`, `batch`, `stream`, `run` with a job file) that
//! is one message and exit 2, with no result line and no output file; on a stream line it is
//! that line's error line, and the stream goes on.

use std::path::Path;

use marrt::solver::{ParamKind, SettingsBuilder};
use marrt::{SolveResult, Status};

mod common;
use common::cli::Marrt;

const SWAP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/examples/swap.json");

/// Values outside `kind`: of another type, out of range, not finite, not a choice.
fn outside(kind: &ParamKind) -> Vec<String> {
    let mut v: Vec<String> = ["abc", "", "NaN", "inf", "-inf", "1e400"]
        .map(String::from)
        .to_vec();
    match *kind {
        ParamKind::Bool => v.extend(["1", "yes", "True"].map(String::from)),
        ParamKind::Int { min, max } => {
            v.extend(["-1", "1.5", "18446744073709551616"].map(String::from));
            if min > 0 {
                v.push((min - 1).to_string());
            }
            if max < u64::MAX {
                v.push((max as u128 + 1).to_string());
            }
        }
        ParamKind::Float { min, max } => {
            v.push(format!("{}", min - 1.0));
            if max < f64::MAX {
                v.push(format!("{}", max + 1.0));
            }
        }
        ParamKind::Positive => v.extend(["0", "-1"].map(String::from)),
        ParamKind::Choice(names) => v.push(names[0].to_uppercase()),
        ParamKind::Or(word, other) => {
            v.push(word.to_uppercase());
            v.extend(outside(other).into_iter().filter(|t| t != word));
        }
        ParamKind::Checked { .. } => v.push("nonesuch".into()),
    }
    v
}

#[test]
fn every_parameter_of_every_solver_refuses_a_value_outside_its_kind() {
    let mut tried = 0;
    for solver in marrt::algorithms::REGISTRY {
        let d = solver.declaration();
        for p in d.params {
            for value in outside(&p.kind) {
                let mut b = SettingsBuilder::default();
                b.param(p.name, value.as_str());
                let e = match b.build(*solver) {
                    Ok(_) => panic!("{}: `{}={value}` was accepted", d.name, p.name),
                    Err(e) => e.to_string(),
                };
                assert!(
                    e.contains(&format!("parameter `{}`", p.name)) && e.contains(&value),
                    "{}: `{}={value}`: {e}",
                    d.name,
                    p.name
                );
                tried += 1;
            }
            // What the parameter accepts is in the message, or what its own check says.
            if !matches!(p.kind, ParamKind::Checked { .. }) {
                let mut b = SettingsBuilder::default();
                b.param(p.name, "abc");
                let e = b.build(*solver).unwrap_err().to_string();
                assert!(e.contains(&p.kind.accepts()), "{}: {e}", d.name);
            }
        }
    }
    assert!(tried > 300, "{tried} values tried");
}

#[test]
fn a_refused_value_names_the_parameter_the_value_and_what_it_accepts() {
    let lacam = marrt::algorithms::find("lacam").unwrap();
    let mut b = SettingsBuilder::default();
    b.param("draws", "abc");
    assert_eq!(
        b.build(lacam).unwrap_err().to_string(),
        "parameter `draws`: `abc` is not a whole number from 1 to 4294967295"
    );
    // The library's one-call entry refuses the same settings without solving.
    let mut s = marrt::Settings::default();
    s.params.insert("p_goal".into(), "1.5".into());
    let problem = marrt::Problem::new(marrt::load_instance(Path::new(SWAP), None).unwrap());
    let r = marrt::solve_by_name(&problem, "marrt", &s).unwrap();
    assert_eq!(r.status, Status::Error);
    assert_eq!(
        r.error.as_deref(),
        Some("parameter `p_goal`: `1.5` is not a number from 0 to 1")
    );
    assert!(!r.stats.contains_key("iterations"), "{:?}", r.stats);
}

fn marrt(args: &[&str], dir: &Path, stdin: &str) -> (i32, String, String) {
    Marrt::new(args).dir(dir).stdin(stdin).run()
}

/// A directory holding `inst/swap.json`.
fn workdir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("inst")).unwrap();
    std::fs::copy(SWAP, dir.path().join("inst/swap.json")).unwrap();
    dir
}

#[test]
fn batch_refuses_a_bad_parameter_with_exit_2_before_creating_its_output() {
    let dir = workdir();
    let p = dir.path();
    let (code, out, err) = marrt(
        &[
            "batch",
            "inst",
            "-a",
            "lacam",
            "-P",
            "draws=abc",
            "--out",
            "r.jsonl",
        ],
        p,
        "",
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("parameter `draws`: `abc`"), "{err}");
    assert_eq!(err.lines().count(), 1, "one message: {err}");
    assert!(out.is_empty(), "{out}");
    assert!(!p.join("r.jsonl").exists());
    // Nor is an existing output appended to, even with --resume.
    std::fs::write(p.join("r.jsonl"), "").unwrap();
    let args = [
        "batch", "inst", "-a", "lacam", "-P", "draws=0", "--out", "r.jsonl", "--resume",
    ];
    let (code, _, err) = marrt(&args, p, "");
    assert_eq!(code, 2, "{err}");
    assert_eq!(std::fs::read_to_string(p.join("r.jsonl")).unwrap(), "");
}

#[test]
fn solve_and_stream_refuse_a_bad_parameter_on_the_command_line_with_exit_2() {
    let dir = workdir();
    let p = dir.path();
    let line = std::fs::read_to_string(SWAP).unwrap().replace('\n', " ");
    for (front, algorithm, param) in [
        ("solve", "lns", "size=1"),
        ("stream", "auto", "backoff=inf"),
        ("solve", "pp", "search=dfs"),
        ("stream", "auto", "members="),
    ] {
        let mut args = vec![front, "-a", algorithm, "-P", param];
        if front == "solve" {
            args.push("inst/swap.json");
        }
        let (code, out, err) = marrt(&args, p, &line);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?}: no result line: {out}");
        let name = param.split('=').next().unwrap();
        assert!(err.contains(&format!("parameter `{name}`")), "{err}");
    }
}

#[test]
fn a_job_file_with_a_bad_parameter_is_refused_naming_the_file_and_the_configuration() {
    let dir = workdir();
    let p = dir.path();
    let job = r#"{
        "out": "r.jsonl",
        "sources": [{"dir": "inst"}],
        "configs": [
            {"label": "fine", "algorithm": "lacam"},
            {"label": "broken", "algorithm": "lacam", "params": {"restart_rate": 2}}
        ]
    }"#;
    std::fs::write(p.join("job.json"), job).unwrap();
    let (code, out, err) = marrt(&["run", "job.json"], p, "");
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty());
    for part in [
        "job.json",
        "configs[1] (`broken`)",
        "parameter `restart_rate`: `2` is not a number from 0 to 1",
    ] {
        assert!(err.contains(part), "{part:?} in {err}");
    }
    assert!(!p.join("r.jsonl").exists());
}

#[test]
fn a_stream_line_with_a_bad_parameter_is_an_error_line_and_the_stream_goes_on() {
    let dir = workdir();
    let swap = std::fs::read_to_string(SWAP).unwrap().replace('\n', " ");
    let with = |extra: &str| swap.replacen('{', &format!("{{{extra}"), 1);
    let input = [
        with(r#""id": 1, "#),
        with(r#""id": 2, "params": {"draws": "abc"}, "#),
        with(r#""id": 3, "params": {"draws": 2}, "#),
        // The stream's own parameters, checked for the solver this line names.
        with(r#""id": 4, "algorithm": "pp", "#),
    ]
    .join("\n");
    let (code, out, err) = marrt(
        &[
            "stream",
            "-a",
            "lacam",
            "-P",
            "guide=false",
            "--time-limit",
            "2s",
        ],
        dir.path(),
        &input,
    );
    // The stream goes on past the refused lines, and its exit says there were some.
    assert_eq!(code, 1, "{err}");
    let r: Vec<SolveResult> = out
        .lines()
        .map(|l| SolveResult::from_json_line(l).unwrap())
        .collect();
    assert_eq!(r.len(), 4, "{out}");
    assert_eq!((r[0].status, r[2].status), (Status::Solved, Status::Solved));
    assert_eq!(r[2].stats["draws"], "2");
    assert_eq!(r[1].status, Status::Error);
    let e = r[1].error.as_deref().unwrap();
    assert!(
        e.contains("line 2") && e.contains("parameter `draws`: `abc` is not a whole number"),
        "{e}"
    );
    assert_eq!(r[1].id, Some(2.into()));
    assert_eq!(r[3].status, Status::Error);
    assert!(
        r[3].error
            .as_deref()
            .unwrap()
            .contains("algorithm `pp` has no parameter `guide`"),
        "{:?}",
        r[3].error
    );
}

/// The edge values of `kind` the issue names (not a number, infinities, a negative, a float
/// beyond `f64`) and its own bounds just outside.
fn edges(kind: &ParamKind) -> Vec<String> {
    let mut v: Vec<String> = ["NaN", "inf", "-1", "1e400"].map(String::from).to_vec();
    match *kind {
        ParamKind::Int { min, max } => {
            if min > 0 {
                v.push((min - 1).to_string());
            }
            if max < u64::MAX {
                v.push((max as u128 + 1).to_string());
            }
        }
        ParamKind::Float { min, max } => {
            v.push(format!("{}", min - 1.0));
            if max < f64::MAX {
                v.push(format!("{}", max + 1.0));
            }
        }
        ParamKind::Or(_, other) => v.extend(edges(other).into_iter().skip(4)),
        _ => {}
    }
    // A value its kind accepts is not an edge of it (`-1` is a choice of none, say).
    v.retain(|t| kind.check(t).is_err());
    v
}

/// Every registered parameter's edge values through `batch`, `solve` and a job file (each
/// value to one of them, in turn, so each parameter meets all three): exit 2, one message
/// naming the parameter, no result line and no output file.
#[test]
fn every_parameters_edge_values_are_refused_by_every_front_end_before_any_solve() {
    let dir = workdir();
    let p = dir.path();
    let mut tried = [0usize; 3];
    let mut turn = 0usize;
    for solver in marrt::algorithms::REGISTRY {
        let d = solver.declaration();
        for param in d.params {
            for value in edges(&param.kind) {
                turn += 1;
                let front = turn % 3;
                let assignment = format!("{}={value}", param.name);
                let (code, out, err) = match front {
                    0 => marrt(
                        &[
                            "batch",
                            "inst",
                            "-a",
                            d.name,
                            "-P",
                            &assignment,
                            "--out",
                            "r.jsonl",
                        ],
                        p,
                        "",
                    ),
                    1 => marrt(
                        &["solve", "inst/swap.json", "-a", d.name, "-P", &assignment],
                        p,
                        "",
                    ),
                    _ => {
                        let job = serde_json::json!({
                            "out": "r.jsonl",
                            "sources": [{"dir": "inst"}],
                            "configs": [{"algorithm": d.name, "params": {param.name: value}}],
                        });
                        std::fs::write(p.join("job.json"), job.to_string()).unwrap();
                        marrt(&["run", "job.json"], p, "")
                    }
                };
                let what = format!("{} front {front}: {assignment}: {err}", d.name);
                assert_eq!(code, 2, "{what}");
                assert!(
                    err.contains(&format!("parameter `{}`", param.name)),
                    "{what}"
                );
                assert!(out.is_empty(), "no result line: {what}: {out}");
                assert!(!p.join("r.jsonl").exists(), "no output file: {what}");
                tried[front] += 1;
            }
        }
    }
    assert!(tried.iter().all(|&n| n > 30), "{tried:?}");
}
