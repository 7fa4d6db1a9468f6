//! `marrt report` on Moving AI runs, marrt's and other solvers': per map, one row per rung and
//! the three scale figures; lacam3's `result.txt` files (data/peers/lacam3, made by lacam3 on
//! the same scenarios) validated and placed beside marrt's rows.

use std::path::{Path, PathBuf};

mod common;
use common::cli::marrt_in;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data");
const MAPS: [&str; 2] = ["empty-8-8", "random-32-32-10"];
const RUNGS: [usize; 3] = [10, 20, 30];

/// marrt's ladder on both maps' first random scenario: lacam at the classic rule, under an
/// iteration cap so every machine writes the same plans.
fn ladder(dir: &Path, separation: &str) -> PathBuf {
    let mut lines = String::new();
    for map in MAPS {
        for k in RUNGS {
            let m = format!("{DATA}/movingai/{map}/{map}.map");
            let s = format!("{DATA}/movingai/{map}/{map}-random-1.scen");
            let k = k.to_string();
            let (code, out, err) = marrt_in(
                &[
                    "solve",
                    "--map",
                    &m,
                    "--scen",
                    &s,
                    "--agents",
                    &k,
                    "--separation",
                    separation,
                    "-a",
                    "lacam",
                    "--max-iterations",
                    "100",
                ],
                dir,
            );
            assert_eq!(code, 0, "{err}");
            lines += &out;
        }
    }
    let path = dir.join(format!("marrt-{separation}.jsonl"));
    std::fs::write(&path, lines).unwrap();
    path
}

fn lacam3_files() -> Vec<String> {
    let mut files: Vec<String> = std::fs::read_dir(format!("{DATA}/peers/lacam3"))
        .unwrap()
        .map(|e| e.unwrap().path().display().to_string())
        .collect();
    files.sort();
    assert_eq!(files.len(), 6);
    files
}

/// `marrt report --instances data/movingai` into `rep/` (unless `extra` names another
/// `--out`).
fn report(dir: &Path, inputs: &[String], extra: &[&str]) -> (i32, String, String) {
    let instances = format!("{DATA}/movingai");
    let mut args = vec!["report", "--instances", &instances];
    if !extra.contains(&"--out") {
        args.extend(["--out", "rep"]);
    }
    args.extend_from_slice(extra);
    args.extend(inputs.iter().map(String::as_str));
    marrt_in(&args, dir)
}

/// The row of `map` at `agents` in a Markdown table.
fn row<'a>(table: &'a str, map: &str, agents: usize) -> &'a str {
    let head = format!("| {map} | {agents} |");
    table
        .lines()
        .find(|l| l.starts_with(&head))
        .unwrap_or_else(|| panic!("no row {head} in\n{table}"))
}

#[test]
fn a_two_map_ladder_with_lacam3_beside_it() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let ours = ladder(dir, "0.5");
    let mut inputs = vec![ours.display().to_string()];
    inputs.extend(lacam3_files());
    let (code, out, err) = report(dir, &inputs, &["--csv", "summary.csv"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.starts_with("| map | agents | lacam solved | lacam cost/LB | lacam first plan | lacam3 (peer) solved |"),
        "{out}"
    );
    // Every rung of both maps, each series solved its one scenario there.
    for map in MAPS {
        for k in RUNGS {
            let r = row(&out, map, k);
            assert_eq!(r.matches(" 1/1 |").count(), 2, "{r}");
        }
    }
    assert!(
        err.contains("6 runs of other solvers, each plan validated under the classic rule"),
        "{err}"
    );
    assert!(!err.contains("WARNING"), "{err}");
    let rep = dir.join("rep");
    let doc = std::fs::read_to_string(rep.join("scale.md")).unwrap();
    assert!(
        doc.contains("2 maps, 6 (map, agents) rows, 2 series"),
        "{doc}"
    );
    assert!(
        doc.contains(&out.trim_end().lines().nth(2).unwrap().to_owned()),
        "{doc}"
    );
    for f in marrt::report::scale::FIGURES {
        let svg = std::fs::read_to_string(rep.join(f)).unwrap();
        for name in MAPS.iter().chain(&["lacam", "lacam3 (peer)"]) {
            assert!(
                svg.contains(&format!(">\n{name}\n</text>")),
                "{f} names {name}"
            );
        }
    }
    assert!(
        !rep.join("summary.md").exists(),
        "the paper's tables are for paper results"
    );
    // The lacam3 cost over the bound, recomputed from its file: sum_of_loss / the bound.
    let csv = std::fs::read_to_string(dir.join("summary.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(
        rows[0],
        "map,agents,series,attempted,solved,errors,success_rate,cost_over_lb_mean,first_plan_ms_median"
    );
    assert_eq!(rows.len(), 1 + 2 * 3 * 2, "{csv}");
    let peer = rows
        .iter()
        .find(|r| r.starts_with("empty-8-8,20,lacam3 (peer),"))
        .unwrap();
    // lacam3's file: sum_of_loss=123, comp_time_initial_solution=22; the bound of those 20
    // agents is what marrt's own line for the instance records.
    let lb = std::fs::read_to_string(&ours)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
        .find(|v| v["name"] == "empty-8-8-random-1-k20")
        .unwrap()["lower_bound"]
        .as_u64()
        .unwrap();
    assert_eq!(
        *peer,
        format!(
            "empty-8-8,20,lacam3 (peer),1,1,0,1,{},22",
            123.0 / lb as f64
        )
    );
}

/// A peer's plan is validated: a collision or a cost its plan does not give is an error
/// line, counted as attempted and not solved, and said on stderr; an unsolved run is a
/// timeout.
#[test]
fn invalid_and_unsolved_peer_runs_are_not_solved() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let good =
        std::fs::read_to_string(format!("{DATA}/peers/lacam3/empty-8-8-random-1-k10.txt")).unwrap();
    // Agent 1 jumps onto agent 0's start at t=1: not a unit step, and a collision.
    let first = good.lines().find(|l| l.starts_with("1:")).unwrap();
    let cells: Vec<&str> = first[2..].split("),").collect();
    let zero = good.lines().find(|l| l.starts_with("0:")).unwrap();
    let start0 = zero[2..].split("),").next().unwrap();
    let jumped = format!("1:{}),{start0}),{}", cells[0], cells[2..].join("),"));
    let bad_plan = good.replace(first, &jumped);
    // Three runs of one instance are repetitions when their seeds differ.
    let bad_cost = good
        .replace("sum_of_loss=55", "sum_of_loss=50")
        .replace("seed=0", "seed=1");
    let unsolved = good
        .split("\nsolution=\n")
        .next()
        .unwrap()
        .replace("solved=1", "solved=0")
        .replace("seed=0", "seed=2")
        + "\nsolution=\n";
    let mut inputs = Vec::new();
    for (name, text) in [
        ("a.txt", &bad_plan),
        ("b.txt", &bad_cost),
        ("c.txt", &unsolved),
    ] {
        std::fs::write(dir.join(name), text).unwrap();
        inputs.push(name.to_owned());
    }
    let (code, out, err) = report(dir, &inputs, &[]);
    assert_eq!(code, 0, "{err}");
    assert!(
        row(&out, "empty-8-8", 10).starts_with("| empty-8-8 | 10 | 0/3 | – | – |"),
        "{out}"
    );
    assert!(
        err.contains("WARNING: lacam3 (peer): 2 lines ended in an error")
            && err.contains("invalid plan"),
        "{err}"
    );
}

/// CBSH2-RTC / MAPF-LNS2 path files are (row, col): read so, they are the scenario's agents;
/// a converter that wrote (x, y) instead matches no scenario and is told so.
#[test]
fn path_files_are_row_col_and_named_by_their_directory() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let text = std::fs::read_to_string(format!(
        "{DATA}/peers/lacam3/random-32-32-10-random-1-k20.txt"
    ))
    .unwrap();
    let plan = marrt::format::parse_plan_text(&text, "p").unwrap();
    let write = |swap: bool| {
        let mut s = String::new();
        for (i, p) in plan.paths.iter().enumerate() {
            s += &format!("Agent {i}: ");
            for &[x, y] in p {
                s += &if swap {
                    format!("({x},{y})->")
                } else {
                    format!("({y},{x})->")
                };
            }
            s.push('\n');
        }
        s
    };
    std::fs::create_dir(dir.join("cbsh2")).unwrap();
    std::fs::write(dir.join("cbsh2/paths.txt"), write(false)).unwrap();
    let (code, out, err) = report(dir, &["cbsh2/paths.txt".to_owned()], &[]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("cbsh2 (peer) solved"), "{out}");
    assert!(row(&out, "random-32-32-10", 20).contains(" 1/1 |"), "{out}");
    std::fs::write(dir.join("cbsh2/paths.txt"), write(true)).unwrap();
    let (code, _, err) = report(dir, &["cbsh2/paths.txt".to_owned()], &[]);
    assert_eq!(code, 1);
    assert!(
        err.contains(
            "cbsh2/paths.txt: no scenario under --instances has these agents' starts and goals"
        ),
        "{err}"
    );
}

/// Several result files are a series each, named by their paths; series solved at other
/// separations are a warning; results that are not Moving AI runs keep the paper's report.
#[test]
fn files_side_by_side_are_series_and_paper_results_keep_the_paper_tables() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let a = ladder(dir, "0.5");
    let b = ladder(dir, "0.8");
    let inputs = [a.display().to_string(), b.display().to_string()];
    let (code, out, err) = report(dir, &inputs, &["--csv", "-"]);
    assert_eq!(code, 0, "{err}");
    // `--csv -`: standard output is the CSV alone.
    assert!(out.starts_with("map,agents,series,"), "{out}");
    for p in &inputs {
        assert!(out.contains(&format!("empty-8-8,10,{p},1,1,0,1,")), "{out}");
    }
    assert!(
        err.contains("the series ran at different separations"),
        "{err}"
    );
    // A paper-style instance file's results: the paper's report, and its CSV per algorithm.
    let swap = format!("{DATA}/examples/swap.json");
    let (code, line, err) = marrt_in(&["solve", &swap, "-a", "cbs"], dir);
    assert_eq!(code, 0, "{err}");
    std::fs::write(dir.join("swap.jsonl"), line).unwrap();
    let (code, out, err) = report(
        dir,
        &["swap.jsonl".to_owned()],
        &["--csv", "paper.csv", "--out", "paper"],
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("| cbs | 1 / 1 |"), "{out}");
    assert!(dir.join("paper/summary.md").exists() && !dir.join("paper/scale.md").exists());
    let csv = std::fs::read_to_string(dir.join("paper.csv")).unwrap();
    assert!(
        csv.starts_with("algorithm,attempted,solved,") && csv.contains("\ncbs,1,1,0,0,0,1,"),
        "{csv}"
    );
}
