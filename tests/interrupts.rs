//! SIGINT and SIGTERM during `batch`, `ctx` and `experiment`: the solves in flight stop at
//! once, the output holds only whole lines, the exit code says which signal (130 / 143), and
//! `--resume` completes the rest with no duplicates. And the time limit's own interruption:
//! a solve whose plan is millions of cells stops searching early enough for its result line
//! to be checked and written by the limit.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use marrt::model::{Agent, Cell, Grid, Instance, Plan, Problem};
use marrt::solver::Declaration;
use marrt::solver::context::FINISH_NS_PER_CELL;
use marrt::{Settings, SolveContext, SolveError, SolveResult, Solver, Status};

fn marrt(dir: &Path, args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_marrt"));
    c.args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    c
}

/// Starts `args`, sends `signal` after `after`, and returns the exit code, the time from the
/// signal to the exit, and stderr.
fn interrupt(dir: &Path, args: &[&str], signal: &str, after: Duration) -> (i32, Duration, String) {
    let child = marrt(dir, args).spawn().unwrap();
    std::thread::sleep(after);
    let sent = Instant::now();
    let killed = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    let waited = sent.elapsed();
    eprintln!(
        "{args:?}: exit {:?} {waited:?} after {signal}",
        out.status.code()
    );
    (
        out.status.code().unwrap_or(-1),
        waited,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Every line of `path` is a whole result line; returns their keys.
fn keys(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    assert!(text.is_empty() || text.ends_with('\n'), "a torn last line");
    text.lines()
        .map(|l| SolveResult::from_json_line(l).unwrap().key.unwrap())
        .collect()
}

fn generate(dir: &Path) {
    let ok = marrt(
        dir,
        &["gen", "--sizes", "30", "--agents", "6,8", "--per-cell", "3"],
    )
    .args(["--seed", "1", "--out", "inst"])
    .status()
    .unwrap();
    assert!(ok.success());
}

/// MA-RRT* runs until its limit unless it proves its answer: every solve is in flight when
/// the signal comes.
const LONG: [&str; 6] = ["-a", "marrt", "--time-limit", "60s", "--threads", "2"];

#[test]
fn sigint_stops_a_batch_and_resume_finishes_it() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    generate(p);
    let mut args = vec!["batch", "inst", "--out", "o.jsonl", "--progress", "off"];
    args.extend(LONG);
    let (code, waited, err) = interrupt(p, &args, "-INT", Duration::from_millis(800));
    assert_eq!(code, 130, "{err}");
    assert!(
        waited < Duration::from_secs(2),
        "exited {waited:?} after the signal"
    );
    assert!(err.contains("rerun with --resume"), "{err}");
    let before = keys(&p.join("o.jsonl"));
    assert!(before.len() < 6, "{before:?}");
    let out = marrt(
        p,
        &[
            "batch",
            "inst",
            "--out",
            "o.jsonl",
            "--progress",
            "off",
            "--resume",
        ],
    )
    .args(["-a", "marrt", "--time-limit", "100ms"])
    .output()
    .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut after = keys(&p.join("o.jsonl"));
    after.sort();
    after.dedup();
    assert_eq!(after.len(), 6, "every task once: {after:?}");
}

#[test]
fn sigterm_stops_a_job_run_with_143() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    generate(p);
    let job = r#"{"sources": [{"dir": "inst"}],
        "configs": [{"label": "rrt", "algorithm": "marrt"}],
        "time_limit": "60s", "threads": 2, "out": "job.jsonl"}"#;
    std::fs::write(p.join("job.json"), job).unwrap();
    let (code, waited, err) = interrupt(
        p,
        &["run", "job.json", "--progress", "off"],
        "-TERM",
        Duration::from_millis(800),
    );
    assert_eq!(code, 143, "{err}");
    assert!(
        waited < Duration::from_secs(2),
        "exited {waited:?} after the signal"
    );
    assert!(keys(&p.join("job.jsonl")).len() < 6);
}

#[test]
fn sigint_stops_an_experiment_without_a_report() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let args = [
        "experiment",
        "--sizes",
        "30",
        "--agents",
        "6,8",
        "--algorithms",
        "marrt",
        "--time-limit",
        "60s",
        "--threads",
        "2",
        "--out",
        "exp",
        "--progress",
        "off",
    ];
    let (code, waited, err) = interrupt(p, &args, "-INT", Duration::from_millis(800));
    assert_eq!(code, 130, "{err}");
    assert!(
        waited < Duration::from_secs(2),
        "exited {waited:?} after the signal"
    );
    keys(&p.join("exp/results.jsonl"));
    assert!(
        !p.join("exp/summary.md").exists(),
        "no report of a partial run"
    );
}

/// Offers one long plan at once — every agent stepping right and back in step with the
/// others, three cells apart — then waits for the run to say stop, and records when it did.
struct Shuttle {
    steps: usize,
    stopped_at: std::sync::Mutex<Option<Duration>>,
}

impl Solver for Shuttle {
    fn declaration(&self) -> &Declaration {
        const SHUTTLE: Declaration = Declaration::new("shuttle", "a long valid plan, then waiting");
        &SHUTTLE
    }

    fn solve(&self, problem: &Problem, _: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        let grid = problem.grid();
        let paths = (0..problem.num_agents())
            .map(|i| {
                let g = problem.goal(i);
                let (x, y) = grid.xy(g);
                let right = grid.cell_at(i64::from(x) + 1, i64::from(y)).unwrap();
                (0..=self.steps)
                    .map(|t| if t % 2 == 0 { g } else { right })
                    .collect()
            })
            .collect();
        assert!(ctx.offer(Plan::new(paths)));
        while !ctx.should_stop() {
            std::thread::sleep(Duration::from_millis(1));
        }
        *self.stopped_at.lock().unwrap() = Some(ctx.start().elapsed());
        Ok(())
    }
}

#[test]
fn a_huge_plan_stops_the_search_early_enough_to_finish_by_the_limit() {
    // 200 agents on a 60 x 60 map, each shuttling for 20 000 s: 4 million cells, whose
    // check and conversion must fit in the time limit after the search.
    let grid = Grid::new(60, 60, |_, _| true);
    let agents: Vec<Agent> = (0..200u32)
        .map(|i| {
            let c = Cell((i / 20) * 3 * 60 + (i % 20) * 3);
            Agent { start: c, goal: c }
        })
        .collect();
    let instance = Instance::new("shuttle", std::sync::Arc::new(grid), agents, 0.8).unwrap();
    let problem = Problem::new(instance);
    let solver = Shuttle {
        steps: 20_000,
        stopped_at: std::sync::Mutex::new(None),
    };
    let limit = Duration::from_secs(2);
    let settings = Settings {
        time_limit: limit,
        ..Settings::default()
    };
    let r = marrt::solve(&problem, &solver, &settings);
    assert_eq!(r.status, Status::Solved, "{:?}", r.error);
    let cells = 200 * 20_001;
    let reserve = Duration::from_nanos(cells * FINISH_NS_PER_CELL);
    let stopped = solver.stopped_at.lock().unwrap().unwrap();
    // The search was told to stop a reserve before the limit (half of it is slack for a
    // loaded machine), and the line's time covers the check that followed.
    assert!(
        stopped + reserve / 2 < limit,
        "stopped at {stopped:?}, reserve {reserve:?}"
    );
    assert!(r.time_ms > stopped.as_secs_f64() * 1e3);
    assert!(
        r.time_ms < (limit + Duration::from_secs(2)).as_secs_f64() * 1e3,
        "{} ms",
        r.time_ms
    );
}
