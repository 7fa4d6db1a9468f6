//! Property tests of every parser and front end, in-process: arbitrary text and mutations of
//! valid inputs get a clear error or a valid result — never a panic, an abort or a hang.
//!
//! Mutations (bytes replaced, inserted, deleted, digits grown) of a valid input reach far
//! deeper than random text, which most readers refuse on its first byte.

use std::io::Cursor;
use std::path::Path;
use std::time::Duration;

use marrt::engine::Shard;
use marrt::engine::job::parse_job;
use marrt::engine::stream::{StreamOptions, run_stream};
use marrt::format::claim::{Claim, check_claim};
use marrt::format::instance_json::{ReadOptions, parse_instance};
use marrt::format::{parse_map, parse_plan_text, parse_scen};
use marrt::units::{duration_from_ms, parse_duration};
use marrt::{Settings, SolveResult, Status};
use proptest::prelude::*;

const CASES: u32 = 2000;

/// One edit of a text: what to do, where (a fraction of its length), and with which byte.
type Edit = (u8, f64, u8);

/// Bytes that matter to the formats: brackets, quotes, digits, separators, signs.
const ALPHABET: &[u8] = b"{}[]()\",:.=@ -+0123456789eE\n\t/aTx\\";

fn mutate(text: &str, edits: &[Edit]) -> String {
    let mut b = text.as_bytes().to_vec();
    for &(kind, at, byte) in edits {
        let i = ((at * b.len() as f64) as usize).min(b.len());
        let c = ALPHABET[byte as usize % ALPHABET.len()];
        match kind % 5 {
            0 if i < b.len() => b[i] = c,
            1 => b.insert(i, c),
            2 if i < b.len() => {
                b.remove(i);
            }
            // Grow a number: the overflow and huge-size cases.
            3 => b
                .splice(i..i, b"99999999999".iter().copied())
                .for_each(drop),
            _ if i < b.len() => b.truncate(i),
            _ => {}
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    prop::collection::vec((any::<u8>(), 0.0..1.0f64, any::<u8>()), 0..6)
}

fn text() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(ALPHABET.to_vec()), 0..80)
        .prop_map(|b| String::from_utf8(b).unwrap())
}

fn read_options() -> ReadOptions {
    ReadOptions {
        source: "fuzz.json".into(),
        base_dir: None,
        default_name: "fuzz".into(),
        separation_override: None,
        extra_fields: vec!["id"],
    }
}

const INSTANCE: &str = r#"{"name": "f", "map": ["....", ".@..", "...."], "agents": [{"start": [0, 0], "goal": [3, 2]}, {"start": [3, 0], "goal": [0, 2]}], "separation": 0.8}"#;
const MAP: &str = "type octile\nheight 3\nwidth 4\nmap\n....\n.@..\n....\n";
const SCEN: &str = "version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\t5.0\n0\tm.map\t4\t3\t3\t0\t0\t2\t5.0\n";
const JOB: &str = r#"{"sources": [{"paper": {"per_cell": 1, "sizes": [10], "agents": [2], "seed": 1}}, {"files": ["a.json"], "separation": 0.5}, {"scen": "m.scen", "map": "m.map", "agents": [1, 2]}], "configs": [{"label": "pp", "algorithm": "ismarrt", "time_limit": "100ms", "params": {"warm_start": "pp"}, "restarts": 1, "max_iterations": 2000}], "time_limit": "2s", "seed": 1, "repetitions": 2, "out": "r.jsonl", "threads": 0, "parallel": "auto"}"#;
const LINE: &str = r#"{"name": "f", "algorithm": "x", "status": "solved", "cost": 10, "soc": 10, "makespan": 5, "lower_bound": 10, "trace": [[1.0, 10]], "paths": [[[0,0],[1,0],[2,0],[3,0],[3,1],[3,2]], [[3,0],[3,1],[3,2],[2,2],[1,2],[0,2]]]}"#;
const PLAN: &str = "agents=2\nsoc=10\nmakespan=5\nsum_of_loss=10\nsolution=\n0:(0,0),(3,0),\n1:(1,0),(3,1),\n2:(2,0),(3,2),\n3:(3,0),(2,2),\n4:(3,1),(1,2),\n5:(3,2),(0,2),\n";

fn instance() -> marrt::Instance {
    parse_instance(INSTANCE, &read_options()).unwrap()
}

/// A claim's check never panics; a valid verdict is only given to a plan the validator
/// accepts.
fn check_any_claim(claim: &Claim) {
    let inst = instance();
    if let Ok(v) = check_claim(&inst, claim, "f")
        && let Some(paths) = &claim.paths
        && claim.status.is_none_or(|s| s == Status::Solved)
    {
        assert!(marrt::validate_coords(&inst, paths).is_ok(), "{v}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: CASES, ..ProptestConfig::default() })]

    #[test]
    fn instance_json(e in edits(), t in text()) {
        for input in [mutate(INSTANCE, &e), t] {
            if let Ok(inst) = parse_instance(&input, &read_options()) {
                prop_assert!(inst.num_agents() >= 1);
            }
        }
    }

    #[test]
    fn moving_ai_maps_and_scenarios(e in edits(), t in text()) {
        for input in [mutate(MAP, &e), t.clone()] {
            if let Ok(g) = parse_map(&input, "m.map") {
                prop_assert!(g.len() <= input.len());
            }
        }
        for input in [mutate(SCEN, &e), t] {
            let _ = parse_scen(&input, "m.scen");
        }
    }

    #[test]
    fn job_files(e in edits(), t in text()) {
        for input in [mutate(JOB, &e), t] {
            if let Ok(job) = parse_job(&input, Path::new("/nonexistent")) {
                prop_assert!(!job.tasks.is_empty());
            }
        }
    }

    #[test]
    fn result_lines_for_validate(e in edits(), t in text()) {
        for input in [mutate(LINE, &e), t] {
            if let Ok(claim) = Claim::from_json_line(&input) {
                check_any_claim(&claim);
            }
            // The engine's own reader of result lines (`--resume`, the report) too.
            let _ = SolveResult::from_json_line(&input);
        }
    }

    #[test]
    fn plan_files(e in edits(), t in text()) {
        for input in [mutate(PLAN, &e), t] {
            if let Ok(plan) = parse_plan_text(&input, "p.txt") {
                prop_assert!(!plan.paths.is_empty() || plan.get("solved") == Some("0"));
                if let Ok(claim) = Claim::from_plan_text(&plan) {
                    check_any_claim(&claim);
                }
            }
        }
    }

    #[test]
    fn peer_output_files(e in edits(), t in text()) {
        let path_file = "Agent 0: (0,0)->(0,1)->(0,2)->(0,3)->(1,3)->(2,3)->\nAgent 1: (0,3)->\n";
        let lacam = PLAN.replace("agents=2\n", "agents=2\nsolved=1\nstarts=(0,0),(3,0),\ngoals=(3,2),(0,2),\n");
        for input in [mutate(&lacam, &e), mutate(path_file, &e), t] {
            if let Ok(Some(run)) = marrt::format::parse_peer_run(&input, "r.txt") {
                prop_assert_eq!(run.endpoints.len(), run.agents);
                if let Some(paths) = &run.paths {
                    prop_assert!(paths.iter().all(|p| !p.is_empty()));
                }
            }
        }
    }

    #[test]
    fn arbitrary_paths_are_judged_not_panicked_on(
        paths in prop::collection::vec(
            prop::collection::vec(
                (prop::sample::select(vec![-1i64, 0, 1, 2, 3, 4, i64::MAX, i64::MIN]),
                 prop::sample::select(vec![-1i64, 0, 1, 2, 3, i64::MAX, i64::MIN])),
                0..8),
            0..4),
    ) {
        let paths: Vec<Vec<[i64; 2]>> =
            paths.into_iter().map(|p| p.into_iter().map(|(x, y)| [x, y]).collect()).collect();
        let _ = marrt::validate_coords(&instance(), &paths);
    }

    #[test]
    fn durations_shards_and_separations(t in text(), ms in any::<f64>(), e in edits()) {
        for input in [t.clone(), mutate("1.5s", &e), mutate("250ms", &e)] {
            if let Ok(d) = parse_duration(&input) {
                prop_assert!(d <= marrt::units::MAX_DURATION);
            }
            if let Ok(s) = input.parse::<Shard>() {
                prop_assert!(s.index < s.count);
            }
        }
        if let Ok(d) = duration_from_ms(ms) {
            prop_assert!(d <= marrt::units::MAX_DURATION);
        }
        let sep = ms.abs();
        let _ = instance().with_separation(sep);
    }

    /// Every solver's every parameter, given arbitrary text: a clear error or a solve, and
    /// never a panic caught as an internal error.
    #[test]
    fn solver_parameters(p in any::<prop::sample::Index>(), e in edits()) {
        let pairs: Vec<_> = marrt::algorithms::REGISTRY
            .iter()
            .flat_map(|s| s.declaration().params.iter().map(move |p| (*s, p)))
            .collect();
        let (solver, param) = *p.get(&pairs);
        let mut settings = Settings {
            time_limit: Duration::from_millis(5),
            threads: 1,
            ..Settings::default()
        };
        settings.params.insert(param.name.into(), mutate(param.default, &e));
        let r = marrt::solve(&marrt::Problem::new(instance()), solver, &settings);
        let err = r.error.unwrap_or_default();
        prop_assert!(!err.contains("internal error"), "{}={:?}: {err}",
            param.name, settings.params[param.name]);
    }
}

/// Stream lines: arbitrary and mutated lines through the whole stream, in-process. Every
/// non-blank line gets exactly one result, in order; a bad one is an error line.
#[test]
fn stream_lines() {
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases: 300,
        ..ProptestConfig::default()
    });
    let lines = prop::collection::vec((edits(), text(), any::<bool>()), 1..12);
    runner
        .run(&lines, |lines| {
            let input: Vec<String> = lines
                .iter()
                .map(|(e, t, raw)| if *raw { t.clone() } else { mutate(INSTANCE, e) })
                .map(|l| l.replace('\n', " "))
                .collect();
            let settings = Settings {
                time_limit: Duration::from_millis(5),
                ..Settings::default()
            };
            let mut opts = StreamOptions::new("pp", settings);
            opts.threads = 1;
            let mut out = Vec::new();
            let text = input.join("\n");
            let summary = run_stream(Cursor::new(text.into_bytes()), &mut out, &opts);
            let expected = input.iter().filter(|l| !l.trim().is_empty()).count();
            prop_assert_eq!(summary.lines, expected);
            let out = String::from_utf8(out).unwrap();
            for line in out.lines() {
                let r = SolveResult::from_json_line(line).unwrap();
                let err = r.error.unwrap_or_default();
                prop_assert!(!err.contains("internal error"), "{}", err);
            }
            Ok(())
        })
        .unwrap();
}

/// The seeds the mutations start from are valid: mutations then probe the readers' depths,
/// not their first check.
#[test]
fn the_seeds_are_valid_inputs() {
    assert_eq!(instance().num_agents(), 2);
    assert_eq!(parse_map(MAP, "m.map").unwrap().len(), 12);
    assert_eq!(parse_scen(SCEN, "m.scen").unwrap().len(), 2);
    let job = parse_job(JOB, Path::new("/nonexistent")).unwrap();
    assert_eq!(job.tasks.len(), (1 + 1 + 2) * 2);
    let claim = Claim::from_json_line(LINE).unwrap();
    check_claim(&instance(), &claim, "f").unwrap();
    let plan = Claim::from_plan_text(&parse_plan_text(PLAN, "p.txt").unwrap()).unwrap();
    check_claim(&instance(), &plan, "f").unwrap();
}
