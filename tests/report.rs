//! The report on hand-made result lines with known answers, and the solution renderer.

use std::sync::Arc;

use marrt::report::{RenderOptions, ReportOptions, analyse, render_svg, write_report};
use marrt::{Grid, Instance, SolveResult, Status};

const A: &str = "paper-10x10-n01-000";
const B: &str = "paper-10x10-n02-000";
const C: &str = "paper-30x30-n01-000";
const D: &str = "paper-30x30-n02-000";

/// A result line (shape read from the generated name); `cost: None` is a timeout.
fn line(
    name: &str,
    alg: &str,
    cost: Option<u64>,
    first: Option<u64>,
    optimal: bool,
    ms: f64,
) -> SolveResult {
    let mut r = SolveResult::new(name, alg, 1);
    if let Some(c) = cost {
        r.status = Status::Solved;
        r.cost = Some(c);
        r.first_cost = first.or(Some(c));
        r.first_solution_ms = Some(ms);
        r.optimal = optimal;
    }
    r.time_ms = 1000.0;
    r.stats.insert("time_limit_ms".into(), 1000.0.into());
    r
}

/// JA proves the optimum of A (10) and C (20); isMA-RRT* solves all four, not optimally.
fn lines() -> Vec<SolveResult> {
    vec![
        line(A, "ja", Some(10), None, true, 4.0),
        line(B, "ja", None, None, false, 0.0),
        line(C, "ja", Some(20), None, true, 8.0),
        line(D, "ja", None, None, false, 0.0),
        line(A, "ismarrt", Some(11), Some(12), false, 1.0),
        line(B, "ismarrt", Some(30), Some(33), false, 2.0),
        line(C, "ismarrt", Some(20), Some(25), false, 3.0),
        line(D, "ismarrt", Some(40), Some(40), false, 10.0),
    ]
}

fn close(a: Option<f64>, b: f64) -> bool {
    a.is_some_and(|a| (a - b).abs() < 1e-9)
}

#[test]
fn shares_times_and_suboptimality_match_the_hand_computed_answers() {
    let an = analyse(&lines(), &ReportOptions::default());
    let s = &an.summary;
    assert_eq!((s.lines, s.instances, s.duplicates), (8, 4, 0));
    assert_eq!(s.time_limit_ms, Some(1000.0));
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert_eq!(s.optimum.instances, 2);
    let keys: Vec<&str> = s.algorithms.iter().map(|a| a.key.as_str()).collect();
    assert_eq!(keys, ["ja", "ismarrt"], "the paper's order");

    let ja = &s.algorithms[0];
    assert_eq!(
        (ja.display.as_str(), ja.attempted, ja.solved, ja.timeout),
        ("JA", 4, 2, 2)
    );
    assert_eq!(ja.share_solved, 0.5);
    assert_eq!(ja.paper_share_solved, Some(0.21));
    assert!(!ja.anytime, "JA returned only proved optima");
    assert_eq!(ja.proved_optimal, 2);
    let sizes: Vec<(&str, usize, usize)> = ja
        .by_size
        .iter()
        .map(|g| (g.group.as_str(), g.attempted, g.solved))
        .collect();
    assert_eq!(sizes, [("10x10", 2, 1), ("30x30", 2, 1)]);
    let agents: Vec<(&str, f64)> = ja
        .by_agents
        .iter()
        .map(|g| (g.group.as_str(), g.share))
        .collect();
    assert_eq!(agents, [("1", 1.0), ("2", 0.0)]);
    assert!(close(ja.first_solution.median_ms, 6.0));
    assert!(close(ja.first_solution.p90_ms, 8.0));

    let is = &s.algorithms[1];
    assert_eq!(
        (is.display.as_str(), is.solved, is.share_solved),
        ("isMA-RRT*", 4, 1.0)
    );
    assert_eq!(is.paper_share_solved, Some(0.77));
    assert!(is.anytime);
    // Times 1, 2, 3, 10: median 2.5, nearest-rank p90 = the 4th.
    assert!(close(is.first_solution.median_ms, 2.5));
    assert!(close(is.first_solution.p90_ms, 10.0));
    // On A (opt 10) and C (opt 20): first 12 → 20 %, 25 → 25 %; best 11 → 10 %, 20 → 0 %.
    let q = &is.suboptimality;
    assert_eq!(q.instances, 2);
    assert!(close(q.first.mean, 22.5) && close(q.first.median, 22.5));
    assert!(close(q.best.mean, 5.0) && close(q.best.median, 5.0));

    // Figure 2 draws only the anytime algorithm; Figure 1 both, times ascending.
    assert_eq!(an.subopt.len(), 1);
    assert_eq!(an.curves[1].times_ms, [1.0, 2.0, 3.0, 10.0]);
}

#[test]
fn contradicting_optima_are_reported_and_left_out() {
    let mut l = lines();
    // OA claims a different optimum for A; on C a non-optimal plan beats JA's "optimum".
    l.push(line(A, "oa", Some(9), None, true, 1.0));
    l.push(line(C, "marrt", Some(19), Some(19), false, 1.0));
    let s = analyse(&l, &ReportOptions::default()).summary;
    assert_eq!(s.optimum.instances, 0);
    let names: Vec<&str> = s
        .optimum
        .disagreements
        .iter()
        .map(|d| d.name.as_str())
        .collect();
    assert_eq!(names, [A, C]);
    assert!(
        s.warnings
            .iter()
            .any(|w| w.contains("OPTIMUM DISAGREEMENT on paper-10x10-n01-000"))
    );
    let is = s.algorithms.iter().find(|a| a.key == "ismarrt").unwrap();
    assert_eq!(is.suboptimality.instances, 0);
    assert_eq!(is.suboptimality.first.mean, None);
    // OA ran on one instance of four: the report says so.
    assert!(
        s.warnings
            .iter()
            .any(|w| w.starts_with("OA ran on 1 of the 4"))
    );
}

#[test]
fn a_later_line_replaces_an_earlier_one_and_labels_group_apart() {
    let mut l = lines();
    l.push(line(B, "ja", Some(30), None, true, 5.0)); // a re-run solved B
    let mut labelled = line(A, "ismarrt", Some(10), Some(10), false, 1.0);
    labelled.label = Some("ismarrt-fast".into());
    l.push(labelled);
    let s = analyse(
        &l,
        &ReportOptions {
            time_limit_ms: Some(5000.0),
        },
    )
    .summary;
    assert_eq!(s.duplicates, 1);
    assert_eq!(
        s.time_limit_ms,
        Some(5000.0),
        "the option overrides the lines' limit"
    );
    let ja = &s.algorithms[0];
    assert_eq!((ja.solved, ja.share_solved), (3, 0.75));
    assert_eq!(s.optimum.instances, 3);
    let lab = s
        .algorithms
        .iter()
        .find(|a| a.key == "ismarrt-fast")
        .unwrap();
    assert_eq!(
        (lab.display.as_str(), lab.attempted, lab.paper_share_solved),
        ("ismarrt-fast", 1, None)
    );
}

#[test]
fn the_report_directory_holds_every_file_and_json_matches() {
    let dir = tempfile::tempdir().unwrap();
    let an = write_report(&lines(), dir.path(), &ReportOptions::default()).unwrap();
    for f in marrt::report::REPORT_FILES {
        assert!(dir.path().join(f).is_file(), "{f} missing");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(json["optimum"]["instances"], 2);
    assert_eq!(
        json["algorithms"][1]["suboptimality"]["first"]["mean"],
        22.5
    );
    let back: marrt::report::Summary = serde_json::from_value(json).unwrap();
    assert_eq!(back, an.summary);
    let md = std::fs::read_to_string(dir.path().join("summary.md")).unwrap();
    assert!(
        md.contains("| isMA-RRT* | 4 / 4 | 100.0 % | 77 % |"),
        "{md}"
    );
    let fig1 = std::fs::read_to_string(dir.path().join("performance-curve.svg")).unwrap();
    let fig2 = std::fs::read_to_string(dir.path().join("suboptimality.svg")).unwrap();
    for (fig, needles) in [
        (
            &fig1,
            &[
                "<svg",
                "time limit 1 s",
                "JA — 50.0 % solved",
                "ms, log scale",
            ][..],
        ),
        (
            &fig2,
            &[
                "<svg",
                "isMA-RRT* (n = 2)",
                "suboptimality (%)",
                "first solution",
            ][..],
        ),
    ] {
        for n in needles {
            assert!(fig.contains(n), "`{n}` not in the figure");
        }
        assert!(
            !fig.contains("font-face") && !fig.contains("<image"),
            "no embedded fonts or bitmaps"
        );
    }
    assert!(!fig2.contains(">JA"), "JA is not an anytime algorithm");
}

#[test]
fn empty_figures_still_draw() {
    let dir = tempfile::tempdir().unwrap();
    let l = vec![line(A, "ja", None, None, false, 0.0)];
    write_report(&l, dir.path(), &ReportOptions::default()).unwrap();
    let fig1 = std::fs::read_to_string(dir.path().join("performance-curve.svg")).unwrap();
    assert!(fig1.contains("no instance solved"));
}

fn swap_instance() -> Instance {
    let grid = Arc::new(Grid::new(3, 2, |_, _| true));
    Instance::from_coords(
        "swap",
        grid,
        &[([0, 0], [2, 0]), ([2, 0], [0, 0]), ([1, 1], [1, 1])],
        0.5,
    )
    .unwrap()
}

#[test]
fn render_animates_one_disc_per_agent_along_its_path() {
    let inst = swap_instance();
    let paths: Vec<Vec<[i64; 2]>> = vec![
        vec![[0, 0], [1, 0], [2, 0]],
        vec![[2, 0], [2, 1], [1, 1], [0, 1], [0, 0]],
        vec![[1, 1], [1, 1]],
    ];
    let svg = render_svg(
        &inst,
        &paths,
        &RenderOptions {
            seconds_per_step: Some(1.0),
            ..Default::default()
        },
    );
    assert_eq!(svg.matches("<animateTransform").count(), 3);
    assert_eq!(svg.matches("<polyline").count(), 3);
    assert_eq!(
        svg.matches(r#"repeatCount="indefinite""#).count(),
        4,
        "three agents and the time bar"
    );
    // Each agent has a key frame per plan second up to the common horizon 4, plus the hold.
    for anim in svg.split("<animateTransform").skip(1) {
        let values = anim
            .split("values=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        let times = anim
            .split("keyTimes=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        assert_eq!(values.split(';').count(), 6);
        assert_eq!(times.split(';').count(), 6);
    }
    // Agent 0 waits at its goal (2,0) after t = 2: its last frames are the goal's centre.
    let first = svg.split("<animateTransform").nth(1).unwrap();
    let values = first
        .split("values=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    let frames: Vec<&str> = values.split(';').collect();
    assert_eq!(frames[2], frames[5]);
    assert_ne!(frames[0], frames[2]);
    // Colours differ per agent.
    let colours: Vec<String> = (0..3).map(marrt::report::render::agent_colour).collect();
    for c in &colours {
        assert!(svg.contains(c.as_str()));
    }
    assert_ne!(colours[0], colours[1]);
}

#[test]
fn mixed_time_limits_are_a_warning() {
    let mut l = lines();
    assert!(
        analyse(&l, &ReportOptions::default())
            .summary
            .warnings
            .is_empty()
    );
    // A resumed run with another --time-limit appended a line.
    let mut other = line(D, "ja", None, None, false, 0.0);
    other.stats.insert("time_limit_ms".into(), 5000.0.into());
    l.push(other);
    let s = analyse(&l, &ReportOptions::default()).summary;
    assert_eq!(s.time_limit_ms, Some(5000.0));
    assert!(
        s.warnings
            .iter()
            .any(|w| w.contains("different time limits (1000 ms, 5000 ms)")),
        "{:?}",
        s.warnings
    );
}
