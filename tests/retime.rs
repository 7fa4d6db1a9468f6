//! Retiming classic plans to a finer separation rule: the result keeps the routes and every
//! cell's visiting order and passes the validator at 0.75, 0.8 and 0.95; a rotation is
//! refused; a straight train keeps its classic timing; `lacam-retime` and `auto` at 0.8
//! solve crowded instances that PIBT under the rule itself jams on, and its quick searches
//! (under the rule, and classic with straight following) lower the first plan's cost.

mod common;

use std::sync::Arc;
use std::time::Duration;

use common::bundled::movingai_problem;
use marrt::rng::{below, rng_for};
use marrt::search::retime::{RetimeError, retime};
use marrt::{
    Agent, Cell, Grid, Instance, Plan, Problem, SeparationRule, Settings, SolveResult, Status,
};

/// A random plan under the classic rule on a `w × h` grid: `n` agents walk at random for
/// `steps` steps, moves that would break the classic rule turned into waits. Rotations
/// (cycles of agents each entering the cell of the next) are allowed.
fn random_classic_plan(seed: u64, w: u32, h: u32, n: usize, steps: usize) -> (Arc<Grid>, Plan) {
    let mut rng = rng_for(seed, &[0x7e71]);
    let grid = Arc::new(Grid::new(w, h, |x, y| {
        !(x * 7 + y * 3 + seed as u32).is_multiple_of(11)
    }));
    let free = grid.free_cells().to_vec();
    let mut at: Vec<Cell> = Vec::new();
    while at.len() < n {
        let c = free[below(&mut rng, free.len() as u64) as usize];
        if !at.contains(&c) {
            at.push(c);
        }
    }
    let mut states = vec![at.clone()];
    for _ in 0..steps {
        let mut next: Vec<Cell> = at
            .iter()
            .map(|&c| {
                let s = grid.steps(c);
                let t = s[below(&mut rng, 5) as usize];
                if t == Cell::NONE { c } else { t }
            })
            .collect();
        // Turn moves into waits until no two agents share a cell, swap, or one enters the
        // cell of one that stays.
        loop {
            let bad = (0..n).find(|&i| {
                next[i] != at[i]
                    && (0..n).any(|j| {
                        j != i
                            && (next[j] == next[i]
                                || (at[j] == next[i] && (next[j] == at[j] || next[j] == at[i])))
                    })
            });
            match bad {
                Some(i) => next[i] = at[i],
                None => break,
            }
        }
        at = next;
        states.push(at.clone());
    }
    (grid, Plan::from_joint_states(&states))
}

/// The agents of some rotation in `plan`: a cycle of agents, each entering in one step the
/// cell the next one leaves.
fn rotations(plan: &Plan) -> Vec<Vec<usize>> {
    let n = plan.num_agents();
    let mut out = Vec::new();
    for t in 0..plan.horizon() {
        let ahead = |i: usize| {
            (plan.at(i, t + 1) != plan.at(i, t))
                .then(|| (0..n).find(|&j| plan.at(j, t) == plan.at(i, t + 1)))
                .flatten()
        };
        for s in 0..n {
            let (mut i, mut cycle) = (s, vec![s]);
            while let Some(j) = ahead(i) {
                if j == s {
                    cycle.sort_unstable();
                    out.push(cycle);
                    break;
                }
                if cycle.contains(&j) {
                    break;
                }
                cycle.push(j);
                i = j;
            }
        }
    }
    out
}

/// Each agent's route (its path without waits), then every cell's visitors in visiting
/// order, as (cell, agent) pairs sorted by cell.
type RoutesAndOrders = (Vec<Vec<Cell>>, Vec<(Cell, usize)>);

fn routes_and_orders(plan: &Plan) -> RoutesAndOrders {
    let mut routes = Vec::new();
    let mut visits = Vec::new();
    for (i, p) in plan.paths.iter().enumerate() {
        let mut r: Vec<Cell> = Vec::new();
        for (t, &c) in p.iter().enumerate() {
            if r.last() != Some(&c) {
                r.push(c);
                visits.push((c, t as u64, i));
            }
        }
        routes.push(r);
    }
    visits.sort_unstable();
    let order = visits.into_iter().map(|(c, _, i)| (c, i)).collect();
    (routes, order)
}

fn instance_of(grid: &Arc<Grid>, plan: &Plan, sep: f64) -> Instance {
    let agents = plan
        .paths
        .iter()
        .map(|p| Agent {
            start: p[0],
            goal: *p.last().unwrap(),
        })
        .collect();
    Instance::new("retime", grid.clone(), agents, sep).unwrap()
}

#[test]
fn random_classic_plans_retime_to_valid_plans_with_the_same_routes_and_orders() {
    let (mut retimed, mut refused) = (0, 0);
    for seed in 0..150u64 {
        let (w, h, n) = [(4, 4, 6), (6, 5, 10), (8, 8, 20), (5, 3, 5)][seed as usize % 4];
        let (grid, plan) = random_classic_plan(seed, w, h, n, 30);
        marrt::validate(&instance_of(&grid, &plan, 0.5), &plan).expect("the generator");
        let rotating = rotations(&plan);
        for sep in [0.75, 0.8, 0.95] {
            match retime(&plan, &grid, &SeparationRule::new(sep), || false) {
                Ok(r) => {
                    assert!(
                        rotating.is_empty(),
                        "seed {seed}: rotation {rotating:?} retimed"
                    );
                    marrt::validate(&instance_of(&grid, &plan, sep), &r)
                        .unwrap_or_else(|e| panic!("seed {seed} at {sep}: {e}"));
                    assert_eq!(
                        routes_and_orders(&r),
                        routes_and_orders(&plan),
                        "seed {seed}"
                    );
                    retimed += 1;
                }
                Err(RetimeError::Rotation(agents)) => {
                    assert!(rotating.contains(&agents), "seed {seed}: {agents:?}");
                    refused += 1;
                }
                Err(e) => panic!("seed {seed} at {sep}: {e}"),
            }
        }
        // Where every following is legal, the execution is never later than the plan.
        let r = retime(&plan, &grid, &SeparationRule::new(0.5), || false);
        if let Ok(r) = r {
            for (a, b) in r.paths.iter().zip(&plan.paths) {
                assert!(a.len() <= b.len(), "seed {seed}: {} > {}", a.len(), b.len());
            }
        }
    }
    // Both outcomes occur on these draws.
    assert!(
        retimed > 100 && refused > 0,
        "{retimed} retimed, {refused} refused"
    );
}

/// `cells` as a path on `grid`.
fn path(grid: &Grid, cells: &[(i64, i64)]) -> Vec<Cell> {
    cells
        .iter()
        .map(|&(x, y)| grid.cell_at(x, y).unwrap())
        .collect()
}

#[test]
fn a_rotation_is_refused() {
    // Four agents round a 2 × 2 block, each onto the next one's cell in the same step.
    let grid = Grid::new(2, 2, |_, _| true);
    let ring = [(0, 0), (1, 0), (1, 1), (0, 1)];
    let paths = (0..4)
        .map(|i| path(&grid, &[ring[i], ring[(i + 1) % 4]]))
        .collect();
    let plan = Plan::new(paths);
    assert_eq!(
        retime(&plan, &grid, &SeparationRule::new(0.8), || false),
        Err(RetimeError::Rotation(vec![0, 1, 2, 3]))
    );
    assert!(matches!(
        retime(&plan, &grid, &SeparationRule::new(1.0), || false),
        Err(RetimeError::Separation(_))
    ));
}

#[test]
fn a_straight_train_keeps_its_timing_and_a_turn_costs_a_follower_one_step() {
    let grid = Grid::new(8, 3, |_, _| true);
    // Three agents one behind the other along row 1, all moving right for three steps.
    let train: Vec<Vec<Cell>> = (0..3)
        .map(|k| {
            let cells: Vec<(i64, i64)> = (0..4).map(|t| (2 - k + t, 1)).collect();
            path(&grid, &cells)
        })
        .collect();
    let plan = Plan::new(train);
    for sep in [0.5, 0.75, 0.8, 0.95] {
        assert_eq!(
            retime(&plan, &grid, &SeparationRule::new(sep), || false).unwrap(),
            plan
        );
    }
    // The leader turns down at (3, 1) while the follower enters (3, 1) from the left.
    let leader = path(&grid, &[(3, 1), (3, 2), (4, 2)]);
    let follower = path(&grid, &[(2, 1), (3, 1), (4, 1)]);
    let plan = Plan::new(vec![leader.clone(), follower]);
    assert_eq!(
        retime(&plan, &grid, &SeparationRule::new(0.5), || false).unwrap(),
        plan
    );
    let r = retime(&plan, &grid, &SeparationRule::new(0.8), || false).unwrap();
    assert_eq!(r.paths[0], leader);
    assert_eq!(r.paths[1], path(&grid, &[(2, 1), (2, 1), (3, 1), (4, 1)]));
}

#[test]
fn a_stop_ends_the_retiming_before_the_next_step() {
    // The three-agent train moves for three steps: asked before each, a stop that holds
    // from its third asking ends it after two.
    let grid = Grid::new(8, 3, |_, _| true);
    let plan = Plan::new(
        (0..3)
            .map(|k| path(&grid, &(0..4).map(|t| (2 - k + t, 1)).collect::<Vec<_>>()))
            .collect(),
    );
    let mut asked = 0;
    let stop = || {
        asked += 1;
        asked >= 3
    };
    assert_eq!(
        retime(&plan, &grid, &SeparationRule::new(0.8), stop),
        Err(RetimeError::Stopped { step: 2 })
    );
    assert_eq!(asked, 3);
    let mut asked = 0;
    let never = || {
        asked += 1;
        false
    };
    assert!(retime(&plan, &grid, &SeparationRule::new(0.8), never).is_ok());
    assert_eq!(asked, 3, "asked once before each of the three steps");
}

fn settings(ms: u64) -> Settings {
    Settings {
        time_limit: Duration::from_millis(ms),
        threads: 1,
        ..Settings::default()
    }
}

#[test]
fn lacam_retime_and_auto_solve_a_crowded_room_at_0_8() {
    // 300 agents in room-32-32-4: auto without the retimed search found no plan in 10 s.
    let p: Problem = movingai_problem("room-32-32-4", 300, 0.8);
    // The portfolio's first plan is lacam-retime's, and LNS improves on it. An iteration cap makes the
    // schedule a function of the settings (members one after another), not of how fast the
    // machine is; lacam under the rule, which would spend its whole cap here, is left out.
    let mut capped = settings(120_000);
    capped.max_iterations = Some(10_000);
    capped
        .params
        .insert("members".into(), "lacam-retime,lns".into());
    let r = marrt::solve_by_name(&p, "auto", &capped).unwrap();
    assert_eq!(r.status, Status::Solved, "{:?}", r.error);
    assert_eq!(r.stats["trace_by"][0], "lacam-retime");
    assert!(
        r.trace.len() >= 2,
        "LNS improved on the retimed plan: {:?}",
        r.trace
    );
    // From 1 on it does not apply.
    let p = Problem::new(common::random_instance(1, 8, 8, 3, 0.0, 1.0));
    let r = marrt::solve_by_name(&p, "lacam-retime", &settings(1_000)).unwrap();
    assert_eq!(r.status, Status::Error);
    assert!(r.error.unwrap().contains("below 1"));
}

/// `lacam-retime`'s result for `p` with `params`, under an iteration cap (so a function of
/// its settings), checked to be solved and valid with the cost it reports.
fn lacam_retime_run(p: &Problem, params: &[(&str, &str)]) -> SolveResult {
    let mut s = settings(120_000);
    s.max_iterations = Some(20_000);
    for &(k, v) in params {
        s.params.insert(k.into(), v.into());
    }
    let r = marrt::solve_by_name(p, "lacam-retime", &s).unwrap();
    assert_eq!(r.status, Status::Solved, "{params:?}: {:?}", r.error);
    let metrics = marrt::validate_coords(p.instance(), r.paths.as_ref().unwrap())
        .expect("a valid plan at 0.8");
    assert_eq!(Some(metrics.cost), r.cost);
    r
}

/// The cost of [`lacam_retime_run`]'s plan.
fn lacam_retime_cost(p: &Problem, params: &[(&str, &str)]) -> u64 {
    lacam_retime_run(p, params).cost.unwrap()
}

#[test]
fn lacam_retime_tries_the_rule_itself_first_and_keeps_the_cheaper_plan() {
    // 500 agents on empty-32-32 at 0.8: the quick search under the rule itself finds a plan
    // there, cheaper than the classic plan retimed (whose crowd turns corners behind one
    // another, a step lost each time). Iteration caps make both runs functions of their
    // settings.
    let p: Problem = movingai_problem("empty-32-32", 500, 0.8);
    // The classic search that follows straight is another attempt: left out here.
    let run = |native_try| {
        lacam_retime_cost(&p, &[("native_try", native_try), ("straight_try", "false")])
    };
    let (tried, retimed) = (run("true"), run("false"));
    assert!(
        tried < retimed,
        "trying the rule first: {tried}, the retimed classic plan: {retimed}"
    );
}

#[test]
fn lacam_retime_tries_a_classic_search_that_follows_straight_and_keeps_the_cheapest_plan() {
    // 200 agents in maze-32-32-2 at 0.8, where the quick search under the rule itself
    // stalls: the retimed classic plan turns trains round the maze's corners, a step lost
    // at every right-angle following; the classic search whose PIBT refuses right-angle
    // following leaves retiming little to repair. Iteration caps make both runs functions
    // of their settings.
    let p: Problem = movingai_problem("maze-32-32-2", 200, 0.8);
    let run = |straight_try| lacam_retime_cost(&p, &[("straight_try", straight_try)]);
    let (tried, retimed) = (run("true"), run("false"));
    assert!(
        tried < retimed,
        "with the straight-following search: {tried}, without: {retimed}"
    );
}

#[test]
fn with_fallback_the_classic_search_runs_only_when_no_quick_attempt_found_a_plan() {
    // maze-32-32-2 with 200 agents at 0.8: the attempt under the rule stalls, the
    // straight-following one finds the cheapest plan (the test above). With `fallback` its
    // plan is the result and the classic search never runs; without, the classic plan is
    // made, retimed and found dearer, and the same plan is the result.
    let p: Problem = movingai_problem("maze-32-32-2", 200, 0.8);
    let run = |fallback| lacam_retime_run(&p, &[("fallback", fallback)]);
    let (only, always) = (run("true"), run("false"));
    assert_eq!(
        only.cost, always.cost,
        "the straight-following plan both times"
    );
    assert_eq!(only.stats["straight_cost"], only.cost.unwrap());
    assert!(
        !only.stats.contains_key("classic_cost"),
        "no classic search with a plan in hand: {:?}",
        only.stats
    );
    assert!(
        always.stats.contains_key("classic_cost"),
        "without fallback the classic plan is made: {:?}",
        always.stats
    );
}
