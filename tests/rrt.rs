//! MA-RRT* and isMA-RRT*: validity, optimality bounds, traces, determinism, warm starts.

mod common;

use std::sync::Arc;
use std::time::Duration;

use common::oracle::{OracleObjective, optimum};
use marrt::algorithms::marrt::{self as rrt, config::Sampling};
use marrt::solver::{Algorithm, Declaration};
use marrt::{
    Grid, Instance, Plan, Problem, Settings, SolveContext, SolveError, SolveResult, Solver, Status,
};

fn settings(iterations: u64) -> Settings {
    Settings {
        time_limit: Duration::from_secs(5),
        max_iterations: Some(iterations),
        ..Settings::default()
    }
}

fn solve(problem: &Problem, algorithm: &str, settings: &Settings) -> SolveResult {
    marrt::solve_by_name(problem, algorithm, settings).expect("registered")
}

/// The trace is strictly falling in cost and never going back in time, and ends at the
/// returned cost.
fn check_trace(r: &SolveResult) {
    assert!(!r.trace.is_empty(), "{}: a solution has a trace", r.name);
    for w in r.trace.windows(2) {
        assert!(
            w[1].1 < w[0].1,
            "{}: trace cost must fall: {:?}",
            r.name,
            r.trace
        );
        assert!(
            w[1].0 >= w[0].0,
            "{}: trace time must not fall: {:?}",
            r.name,
            r.trace
        );
    }
    assert_eq!(r.trace.last().unwrap().1, r.cost.unwrap(), "{}", r.name);
}

/// Small instances the brute-force oracle can price: one to three agents.
fn oracle_instances() -> Vec<(Instance, Option<u64>)> {
    common::small_instances(500, 4)
        .into_iter()
        .filter(|i| {
            i.num_agents() <= 2 || (i.num_agents() == 3 && i.grid().free_cells().len() <= 36)
        })
        .map(|i| {
            let opt = optimum(&i, OracleObjective::Cost, 1_000_000);
            (i, opt)
        })
        .collect()
}

#[test]
fn small_instances_are_solved_never_below_and_mostly_at_the_optimum() {
    let cases = oracle_instances();
    let feasible = cases.iter().filter(|c| c.1.is_some()).count();
    assert!(feasible >= 200, "only {feasible} feasible oracle instances");
    // Measured on this set with 3000 iterations: marrt solves 277/277 and is optimal on
    // 94 %, ismarrt solves all and is optimal on all; the bounds leave room for other seeds.
    for (algorithm, min_solved, min_optimal) in [("marrt", 0.97, 0.85), ("ismarrt", 0.99, 0.95)] {
        let (mut solved, mut optimal) = (0, 0);
        for (inst, opt) in &cases {
            let problem = Problem::new(inst.clone());
            let r = solve(&problem, algorithm, &settings(3000));
            assert!(
                r.error.is_none(),
                "{} {algorithm}: {:?}",
                inst.name(),
                r.error
            );
            match opt {
                None => assert_ne!(r.status, Status::Solved, "{}: no plan exists", inst.name()),
                Some(opt) if r.status == Status::Solved => {
                    let cost = r.cost.unwrap();
                    assert!(
                        cost >= *opt,
                        "{}: cost {cost} below the optimum {opt}",
                        inst.name()
                    );
                    check_trace(&r);
                    solved += 1;
                    optimal += usize::from(cost == *opt);
                }
                Some(_) => assert_eq!(r.status, Status::Timeout),
            }
        }
        let share = |k: usize| k as f64 / feasible as f64;
        eprintln!("{algorithm}: solved {solved}/{feasible}, optimal on {optimal}/{feasible}");
        assert!(
            share(solved) >= min_solved,
            "{algorithm}: solved only {solved}/{feasible}"
        );
        assert!(
            share(optimal) >= min_optimal,
            "{algorithm}: optimal on only {optimal}/{feasible}"
        );
    }
}

fn paper(size: u32, agents: usize, index: usize) -> Problem {
    let spec = marrt::generate::SetSpec::paper(4, 1);
    Problem::new(marrt::generate::paper_instance(size, agents, index, &spec).unwrap())
}

/// Everything of a result that must not depend on timing.
fn fingerprint(r: &SolveResult) -> String {
    let mut stats = r.stats.clone();
    stats.remove("iterations_per_s");
    stats.remove("shortcut_ms");
    let costs: Vec<u64> = r.trace.iter().map(|t| t.1).collect();
    format!(
        "{:?} {:?} {:?} {:?} {:?} {:?}",
        r.status, r.cost, r.paths, costs, stats, r.optimal
    )
}

#[test]
fn one_thread_and_an_iteration_cap_give_the_same_result_bit_for_bit() {
    for (size, agents, algorithm) in [(30, 5, "marrt"), (30, 7, "ismarrt"), (10, 6, "ismarrt")] {
        let problem = paper(size, agents, 0);
        let s = Settings {
            restarts: 3,
            threads: 1,
            seed: 7,
            ..settings(1500)
        };
        let a = solve(&problem, algorithm, &s);
        let b = solve(&problem, algorithm, &s);
        assert_eq!(a.status, Status::Solved, "{:?}", a.error);
        assert_eq!(fingerprint(&a), fingerprint(&b));
        let other = solve(
            &problem,
            algorithm,
            &Settings {
                seed: 8,
                ..s.clone()
            },
        );
        assert_eq!(other.status, Status::Solved);
        assert_ne!(a.stats, other.stats, "another seed, another run");
    }
}

#[test]
fn with_an_iteration_cap_the_thread_count_changes_nothing() {
    // The example: 50x50, 8 agents, 3000 iterations, 2 restarts, seed 7 gave 321 on
    // one thread and 315 on two before restarts shared plans only at batch boundaries.
    for (size, agents, algorithm, restarts) in [(50, 8, "marrt", 2), (30, 7, "ismarrt", 3)] {
        let problem = paper(size, agents, 0);
        let run = |threads: usize| {
            let s = Settings {
                restarts,
                threads,
                seed: 7,
                ..settings(3000)
            };
            let mut r = solve(&problem, algorithm, &s);
            assert_eq!(r.status, Status::Solved, "{:?}", r.error);
            assert_eq!(r.stats["sharing"], "batch");
            r.stats.remove("threads");
            fingerprint(&r)
        };
        let one = run(1);
        for threads in [2, 3, 0] {
            assert_eq!(
                one,
                run(threads),
                "{algorithm} {size}x{size}: {threads} threads"
            );
        }
    }
}

/// MA-RRT* with every addition to the paper's loop off: uniform samples, no pruning, no
/// reseeding, no shortcuts.
fn bare(iterations: u64, seed: u64) -> Settings {
    let mut s = Settings {
        seed,
        ..settings(iterations)
    };
    for (k, v) in [
        ("prune", "false"),
        ("reseed_after", "0"),
        ("informed", "false"),
        ("goal_rewire", "false"),
        ("shortcut", "false"),
    ] {
        s.params.insert(k.into(), v.into());
    }
    s
}

#[test]
fn a_tree_holding_the_whole_joint_space_reaches_the_optimum() {
    // 5x3 with two pillars, three agents: 1716 joint states, optimum 16 (proved by OA). Before
    // a duplicate state re-ran choose-parent and rewiring, seeds 2 and 4 stalled at 17.
    let rows = [".....", ".@.@.", "....."];
    let grid = Arc::new(Grid::new(5, 3, |x, y| {
        rows[y as usize].as_bytes()[x as usize] == b'.'
    }));
    let inst = Instance::from_coords(
        "pillars",
        grid,
        &[([0, 0], [4, 0]), ([4, 0], [0, 0]), ([2, 2], [2, 0])],
        0.8,
    )
    .unwrap();
    assert_eq!(optimum(&inst, OracleObjective::Cost, 1_000_000), Some(16));
    let problem = Problem::new(inst);
    for seed in 1..=6 {
        let r = solve(&problem, "marrt", &bare(40_000, seed));
        assert_eq!(r.cost, Some(16), "seed {seed}: {:?}", r.trace);
        assert!(r.stats["duplicates"].as_u64().unwrap() > 0);
    }
    // Small oracle instances whose joint space is at most a few thousand states.
    let mut checked = 0;
    for (inst, opt) in oracle_instances() {
        let free = inst.grid().free_cells().len() as u64;
        let Some(opt) = opt else { continue };
        if free.pow(inst.num_agents() as u32) > 2000 || inst.num_agents() < 2 {
            continue;
        }
        let r = solve(&Problem::new(inst.clone()), "marrt", &bare(40_000, 1));
        assert_eq!(r.cost, Some(opt), "{}: {:?}", inst.name(), r.trace);
        checked += 1;
    }
    assert!(checked >= 20, "only {checked} small instances");
}

#[test]
fn the_spatial_hash_changes_nothing_but_speed() {
    for (size, agents) in [(10, 8), (30, 5), (50, 10)] {
        let problem = paper(size, agents, 1);
        let mut s = settings(2000);
        s.params.insert("index".into(), "hash".into());
        let hash = solve(&problem, "ismarrt", &s);
        s.params.insert("index".into(), "linear".into());
        let scan = solve(&problem, "ismarrt", &s);
        let strip = |r: &SolveResult| {
            let mut r = r.clone();
            r.stats.remove("index");
            r.stats.remove("index_used");
            fingerprint(&r)
        };
        assert_eq!(strip(&hash), strip(&scan), "{size}x{size} n{agents}");
    }
}

#[test]
fn marrt_connects_new_vertices_to_the_goal_on_a_crowded_map() {
    // 9 agents on a 10x10 map with obstacles: without the greedy step to the joint goal,
    // uniform MA-RRT* found no plan here within 1 s (about 30 000 iterations) on the paper
    // set; with it, within a few hundred. (`solve` validates the plan.)
    let problem = paper(10, 9, 0);
    let r = solve(&problem, "marrt", &settings(5000));
    assert_eq!(r.status, Status::Solved, "{:?}", r.error);
    assert_eq!(r.stats["goal_connect"], true);
    check_trace(&r);
}

#[test]
fn every_option_solves_and_validates() {
    let problem = paper(30, 3, 2);
    for (k, v) in [
        ("neighbours", "radius"),
        ("neighbours", "knn"),
        ("heuristic", "manhattan"),
        ("prune", "false"),
        ("max_steps", "3"),
        ("p_goal", "0.3"),
        ("steer_wait", "always"),
        ("steer_wait", "never"),
        ("steer_wait", "goal"),
        ("rewire", "after_first"),
        ("goal_rewire", "true"),
        ("goal_connect", "false"),
        ("goal_connect", "true"),
        ("informed", "false"),
        ("shortcut", "false"),
        ("preset", "original"),
    ] {
        // Manhattan everywhere (the authors' code's steering) is weak with uniform samples.
        let algorithms: &[&str] = if k == "heuristic" || k == "preset" {
            &["ismarrt"]
        } else {
            &["marrt", "ismarrt"]
        };
        for &algorithm in algorithms {
            let mut s = settings(4000);
            s.params.insert(k.into(), v.into());
            let r = solve(&problem, algorithm, &s);
            assert_eq!(
                r.status,
                Status::Solved,
                "{algorithm} {k}={v}: {:?}",
                r.error
            );
            assert_eq!(r.stats[k].to_string().trim_matches('"'), v);
            check_trace(&r);
        }
    }
    let mut s = settings(10);
    s.params.insert("neighbours".into(), "all".into());
    let r = solve(&problem, "marrt", &s);
    assert_eq!(r.status, Status::Error);
    assert!(r.error.unwrap().contains("neighbours"));
}

#[test]
fn parallel_restarts_share_one_run() {
    let problem = paper(50, 8, 0);
    let s = Settings {
        restarts: 4,
        threads: 2,
        time_limit: Duration::from_millis(300),
        ..Settings::default()
    };
    let r = solve(&problem, "ismarrt", &s);
    assert_eq!(r.status, Status::Solved, "{:?}", r.error);
    check_trace(&r);
    assert_eq!(r.stats["threads"], 2);
    assert!(r.time_ms < 400.0, "overshot the limit: {} ms", r.time_ms);
}

/// The nice value of the calling thread, from `/proc/thread-self/stat` (field 19).
#[cfg(target_os = "linux")]
fn own_nice() -> i64 {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").expect("procfs");
    // The command name (field 2) may hold spaces: count fields after its closing parenthesis.
    let rest = &stat[stat.rfind(')').expect("comm") + 2..];
    rest.split(' ')
        .nth(16)
        .expect("nice field")
        .parse()
        .expect("a number")
}

#[cfg(target_os = "linux")]
#[test]
fn a_helper_thread_yields_the_cpu_and_only_it() {
    let caller = own_nice();
    let helper = std::thread::spawn(|| {
        let before = own_nice();
        rrt::restarts::spare_cpu_only();
        (before, own_nice())
    })
    .join()
    .unwrap();
    assert_eq!(
        helper,
        (caller, 19),
        "the helper ends at the lowest priority"
    );
    assert_eq!(own_nice(), caller, "the calling thread keeps its priority");
}

#[test]
fn a_root_at_the_joint_goal_is_the_trivial_plan() {
    let grid = Arc::new(Grid::new(4, 4, |_, _| true));
    let inst =
        Instance::from_coords("home", grid, &[([0, 0], [0, 0]), ([3, 3], [3, 3])], 0.8).unwrap();
    let problem = Problem::new(inst);
    for algorithm in ["marrt", "ismarrt"] {
        let r = solve(&problem, algorithm, &settings(100));
        assert_eq!(r.status, Status::Solved);
        assert_eq!(r.cost, Some(0));
        assert!(r.optimal);
    }
}

/// isMA-RRT* started from a given plan: the test's way of calling `rrt::solve_from`.
struct FromPlan(Plan);

/// A test wrapper of isMA-RRT\*, with its parameters.
const WRAPPER: Declaration = Declaration {
    name: "ismarrt-wrapper",
    description: "test wrapper",
    ..<marrt::algorithms::ismarrt::IsMarrt as Algorithm>::DECLARATION
};

impl Solver for FromPlan {
    fn declaration(&self) -> &Declaration {
        &WRAPPER
    }
    fn solve(
        &self,
        problem: &Problem,
        settings: &Settings,
        ctx: &SolveContext,
    ) -> Result<(), SolveError> {
        rrt::solve_from(problem, settings, ctx, Sampling::Informed, Some(&self.0))
    }
}

/// A portfolio in miniature: offers a plan to the run, then runs isMA-RRT* on the same run
/// (with `warm_start=incumbent` in the settings, it starts from that plan).
struct OfferThenIsMarrt(Plan);

impl Solver for OfferThenIsMarrt {
    fn declaration(&self) -> &Declaration {
        &WRAPPER
    }
    fn solve(
        &self,
        problem: &Problem,
        settings: &Settings,
        ctx: &SolveContext,
    ) -> Result<(), SolveError> {
        ctx.offer(self.0.clone());
        rrt::solve_from(problem, settings, ctx, Sampling::Informed, None)
    }
}

#[test]
fn a_warm_start_plan_is_the_first_branch_and_only_improves() {
    let problem = paper(30, 8, 3);
    // A valid plan, probably not optimal: a short isMA-RRT* run.
    let first = solve(&problem, "ismarrt", &settings(1000));
    assert_eq!(first.status, Status::Solved);
    let plan = plan_again(&first, &problem);
    let cost = first.cost.unwrap();
    // No iterations: the plan itself comes back.
    let r = marrt::solve(&problem, &FromPlan(plan.clone()), &settings(0));
    assert_eq!(r.status, Status::Solved, "{:?}", r.error);
    assert_eq!(r.cost, Some(cost));
    assert_eq!(r.stats["warm_start_cost"], cost);
    // With iterations, rewiring can only make it cheaper.
    let r = marrt::solve(&problem, &FromPlan(plan.clone()), &settings(3000));
    assert_eq!(r.status, Status::Solved);
    assert!(r.cost.unwrap() <= cost);
    assert_eq!(r.first_cost, Some(cost));
    check_trace(&r);
    // The incumbent of the run, when asked for.
    let mut s = settings(0);
    s.params.insert("warm_start".into(), "incumbent".into());
    let r = marrt::solve(&problem, &OfferThenIsMarrt(plan), &s);
    assert_eq!(r.stats["warm_start_cost"], cost);
    assert_eq!(r.cost, Some(cost));
}

fn plan_again(r: &SolveResult, problem: &Problem) -> Plan {
    let grid = problem.grid();
    Plan::new(
        r.paths
            .as_ref()
            .unwrap()
            .iter()
            .map(|p| {
                p.iter()
                    .map(|&[x, y]| grid.cell_at(x, y).unwrap())
                    .collect()
            })
            .collect(),
    )
}
