//! The portfolio with stand-in members: proofs stop all, turns in slices, members chosen by
//! capabilities.

use std::sync::Arc;
use std::time::Duration;

use super::portfolio::portfolio;
use super::*;
use crate::format::result_line::Status;
use crate::model::{Grid, Instance, Plan};

/// The corridor swap that defeats pp (see [`super::super::pp`]), and its optimal plan.
fn corridor() -> (Problem, Plan) {
    let g = Arc::new(Grid::new(3, 2, |x, y| y == 0 || x == 1));
    let inst =
        Instance::from_coords("swap", g, &[([0, 0], [2, 0]), ([2, 0], [0, 0])], 0.8).unwrap();
    let p = Problem::new(inst);
    let c = |x, y| p.grid().cell_at(x, y).unwrap();
    let plan = Plan::new(vec![
        vec![c(0, 0), c(0, 0), c(0, 0), c(1, 0), c(2, 0)],
        vec![
            c(2, 0),
            c(1, 0),
            c(1, 1),
            c(1, 1),
            c(1, 1),
            c(1, 0),
            c(0, 0),
        ],
    ]);
    (p, plan)
}

/// A test member: what it declares and what its search does.
struct Stub {
    declaration: Declaration,
    search: fn(&Problem, &SolveContext) -> Result<(), SolveError>,
}

impl Solver for Stub {
    fn declaration(&self) -> &Declaration {
        &self.declaration
    }
    fn solve(&self, problem: &Problem, _: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        (self.search)(problem, ctx)
    }
}

/// A member called `name`, declaring `caps` and `objectives`, searching with `search`.
const fn member(
    name: &'static str,
    caps: Capabilities,
    objectives: &'static [Objective],
    search: fn(&Problem, &SolveContext) -> Result<(), SolveError>,
) -> Stub {
    Stub {
        declaration: Declaration {
            capabilities: caps,
            objectives,
            ..Declaration::new(name, "test member")
        },
        search,
    }
}

/// A member declaring nothing, minimising `cost`, searching with `search`.
const fn stub(
    name: &'static str,
    search: fn(&Problem, &SolveContext) -> Result<(), SolveError>,
) -> Stub {
    member(name, Capabilities::DEFAULT, &[Objective::Cost], search)
}

/// A stand-in for an optimal search: needs 30 ms of its own run, then offers the
/// corridor's optimal plan and proves it.
static SLOW: Stub = stub("slow_prover", |problem, ctx| {
    while ctx.elapsed_ms() < 30.0 {
        if ctx.should_stop() {
            return Ok(());
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    if ctx.should_stop() {
        return Ok(()); // overslept past the slice's end
    }
    let (p, plan) = corridor();
    assert_eq!(p.grid(), problem.grid());
    ctx.offer(plan);
    ctx.prove_optimal();
    Ok(())
});

/// A member that always fails.
static BROKEN: Stub = stub("broken", |_, _| panic!("broken member"));

/// A member that gives up at once.
static QUITTER: Stub = stub("quitter", |_, _| Ok(()));

/// An anytime member that never improves: it only uses its time.
static IDLER: Stub = stub("idler", |_, ctx| {
    while !ctx.should_stop() {
        std::thread::sleep(Duration::from_millis(1));
    }
    Ok(())
});

/// pp and the test members `extra`, as the portfolio would run them.
fn members(settings: &Settings, extra: &[&'static dyn Solver]) -> Vec<Member> {
    let mut registry = vec![crate::algorithms::find("pp").unwrap()];
    registry.extend_from_slice(extra);
    let names: Vec<&str> = registry.iter().map(|s| s.name()).collect();
    let mut skipped = BTreeMap::new();
    choose_members(&names.join(","), &registry, 2, 0.8, settings, &mut skipped).unwrap()
}

/// Runs the portfolio through `solve_with_cancel`'s contract by hand: a solver wrapper.
struct Fixed(Vec<&'static dyn Solver>, u64);

impl Solver for Fixed {
    fn declaration(&self) -> &Declaration {
        &Auto::DECLARATION
    }
    fn solve(&self, p: &Problem, s: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        portfolio(
            p,
            s,
            ctx,
            &members(s, &self.0),
            BTreeMap::new(),
            self.1,
            2.0,
        )
    }
}

fn settings(threads: usize) -> Settings {
    Settings {
        time_limit: Duration::from_secs(2),
        threads,
        ..Settings::default()
    }
}

#[test]
fn the_member_that_proves_stops_all_concurrently() {
    let (p, _) = corridor();
    let r = crate::solver::solve(&p, &Fixed(vec![&SLOW, &BROKEN], 0), &settings(3));
    assert_eq!(r.status, Status::Solved);
    assert_eq!(r.cost, Some(10));
    assert!(r.optimal);
    assert_eq!(r.stats["mode"], "concurrent");
    assert_eq!(r.stats["proved_by"], "slow_prover");
    assert_eq!(r.stats["best_by"], "slow_prover");
    assert!(
        r.stats["member_errors"]["broken"]
            .as_str()
            .unwrap()
            .contains("panicked")
    );
    assert!(r.time_ms < 1000.0, "stopped at the proof, not the deadline");
}

#[test]
fn one_thread_interleaves_and_reruns_with_longer_slices() {
    let (p, _) = corridor();
    // Slices of 5, 10, 20, 40 ms: the prover needs 30 ms, so its fourth run succeeds.
    let r = crate::solver::solve(&p, &Fixed(vec![&SLOW, &IDLER], 5), &settings(1));
    assert_eq!(r.status, Status::Solved);
    assert_eq!(r.cost, Some(10));
    assert_eq!(r.stats["mode"], "sliced");
    assert_eq!(r.stats["proved_by"], "slow_prover");
    // pp tried both orders at its first plan and had nothing more to give; nothing pays
    // until the proof, so the prover and the idler took turns, the prover 4, the idler 3.
    assert!(r.stats["slices"].as_u64().unwrap() >= 7, "{:?}", r.stats);
    assert_eq!(r.stats["turns_by"]["pp"], 1, "{:?}", r.stats);
    assert!(r.stats["turns_by"]["idler"].as_u64().unwrap() >= 3);
    assert!(!r.stats.contains_key("concurrent_from_ms"));
    assert_eq!(r.stats["trace_by"], serde_json::json!(["slow_prover"]));
}

#[test]
fn members_that_fit_the_threads_stop_taking_turns() {
    let (p, _) = corridor();
    // pp has tried every order at its first plan, the quitter is done after its first
    // slice; the prover, whose turn comes next, is then the only member left, so it runs
    // alone until it proves, without a slice of its own.
    let r = crate::solver::solve(&p, &Fixed(vec![&QUITTER, &SLOW], 20), &settings(1));
    assert_eq!(r.cost, Some(10));
    assert_eq!(r.stats["slices"], 1, "{:?}", r.stats);
    assert!(r.stats.contains_key("concurrent_from_ms"));
    assert_eq!(r.stats["proved_by"], "slow_prover");
}

/// Declares `caps` and `objectives` and finds nothing: for testing the choice of members.
const fn declared(
    name: &'static str,
    caps: Capabilities,
    objectives: &'static [Objective],
) -> Stub {
    member(name, caps, objectives, |_, _| Ok(()))
}

const PROVER: Capabilities = Capabilities {
    proves_optimality: true,
    meant_for: (1, 20),
    max_agents: Some(30),
    ..Capabilities::DEFAULT
};
static OLD: Stub = declared(
    "old",
    Capabilities {
        superseded_by: Some("prover"),
        ..PROVER
    },
    &[Objective::Cost],
);
static PROVER_COST: Stub = declared("prover", PROVER, &[Objective::Cost]);
static SAMPLER: Stub = declared(
    "sampler",
    Capabilities {
        anytime: true,
        incumbent: Incumbent::WarmStarts(&[]),
        meant_for: (1, 10),
        ..Capabilities::DEFAULT
    },
    &[Objective::Cost, Objective::Soc],
);
static FAST: Stub = declared(
    "fast",
    Capabilities {
        fast_first_plan: true,
        ..Capabilities::DEFAULT
    },
    &[Objective::Cost, Objective::Soc],
);

fn chosen(spec: &str, agents: usize, objective: Objective) -> Result<Vec<&'static str>, String> {
    let registry: [&'static dyn Solver; 5] = [&OLD, &PROVER_COST, &SAMPLER, &FAST, &Auto];
    let s = Settings {
        objective,
        ..settings(1)
    };
    let mut skipped = BTreeMap::new();
    choose_members(spec, &registry, agents, 0.8, &s, &mut skipped)
        .map(|m| m.iter().map(|m| m.solver.name()).collect())
        .map_err(|e| e.to_string())
}

#[test]
fn members_are_chosen_by_their_capabilities() {
    // Not the superseded one, not the portfolio itself.
    assert_eq!(
        chosen("all", 5, Objective::Cost).unwrap(),
        ["prover", "sampler", "fast"]
    );
    // Outside the sampler's and the prover's agent ranges.
    assert_eq!(chosen("all", 25, Objective::Cost).unwrap(), ["fast"]);
    // The prover does not minimise soc.
    assert_eq!(
        chosen("all", 5, Objective::Soc).unwrap(),
        ["sampler", "fast"]
    );
    assert_eq!(chosen("optimal", 5, Objective::Cost).unwrap(), ["prover"]);
    // Named members are taken as named, even superseded or outside their range, but
    // never beyond a hard limit.
    assert_eq!(
        chosen("old,fast", 25, Objective::Cost).unwrap(),
        ["old", "fast"]
    );
    assert_eq!(chosen("old,fast", 31, Objective::Cost).unwrap(), ["fast"]);
    assert!(
        chosen("nonesuch", 5, Objective::Cost)
            .unwrap_err()
            .contains("nonesuch")
    );
    assert!(chosen("auto", 5, Objective::Cost).is_err());
}

#[test]
fn the_registry_default_is_pp_ismarrt_and_two_optimal_searches() {
    let mut skipped = BTreeMap::new();
    let s = settings(1);
    let names = |m: Vec<Member>| m.iter().map(|m| m.solver.name()).collect::<Vec<_>>();
    let all = choose_members("all", crate::algorithms::REGISTRY, 5, 0.8, &s, &mut skipped).unwrap();
    assert_eq!(names(all), ["oa", "cbs", "ismarrt", "pp"]);
    // The warm start comes from the sampler's declaration.
    let m = choose_members(
        "ismarrt",
        crate::algorithms::REGISTRY,
        5,
        0.8,
        &s,
        &mut skipped,
    );
    assert_eq!(m.unwrap()[0].settings.params["warm_start"], "incumbent");
    // Joint-state searches pack agents in a byte.
    let m = choose_members(
        "ja,pp",
        crate::algorithms::REGISTRY,
        300,
        0.8,
        &s,
        &mut skipped,
    );
    assert_eq!(names(m.unwrap()), ["pp"]);
    assert!(skipped["ja"].contains("at most 255"));
    assert!(skipped.len() == 1, "{skipped:?}");
}

#[test]
fn the_retimed_search_is_a_member_only_between_one_over_root_two_and_one() {
    let mut skipped = BTreeMap::new();
    let s = settings(1);
    let names = |sep: f64| {
        let m = choose_members(
            "all",
            crate::algorithms::REGISTRY,
            300,
            sep,
            &s,
            &mut BTreeMap::new(),
        );
        m.unwrap()
            .iter()
            .map(|m| m.solver.name())
            .collect::<Vec<_>>()
    };
    // First in the registry among the fast first plans, so it makes the first plan at 0.8.
    assert_eq!(names(0.8), ["lacam-retime", "lacam", "pp", "lns"]);
    assert_eq!(names(0.75), names(0.8));
    for sep in [0.5, 0.7, 1.0, 1.5] {
        assert_eq!(names(sep), ["lacam", "pp", "lns"], "at {sep}");
    }
    // Named, it runs wherever it can (below 1).
    let m = choose_members(
        "lacam-retime",
        crate::algorithms::REGISTRY,
        300,
        0.5,
        &s,
        &mut skipped,
    );
    assert_eq!(m.unwrap().len(), 1);
}

#[test]
fn large_instances_start_with_the_cheap_lacam_configurations() {
    let s = settings(1);
    let at = |agents: usize, sep: f64, when: &str| {
        let mut m = choose_members(
            "all",
            crate::algorithms::REGISTRY,
            agents,
            sep,
            &s,
            &mut BTreeMap::new(),
        )
        .unwrap();
        for m in &mut m {
            m.at_scale = at_scale_settings(m, when, agents);
        }
        m.iter()
            .filter_map(|m| Some((m.solver.name(), m.at_scale.clone()?.params)))
            .collect::<Vec<_>>()
    };
    let cheap: BTreeMap<String, String> =
        [("guide", "false"), ("draws", "1"), ("anytime", "false")]
            .map(|(k, v)| (k.to_owned(), v.to_owned()))
            .into();
    assert_eq!(at(1499, 0.5, "declared"), []);
    assert_eq!(at(1500, 0.5, "declared"), [("lacam", cheap.clone())]);
    let mut retimed = cheap.clone();
    retimed.insert("native_try".to_owned(), "false".to_owned());
    retimed.insert("fallback".to_owned(), "true".to_owned());
    assert_eq!(
        at(1500, 0.8, "declared"),
        [("lacam-retime", retimed), ("lacam", cheap.clone())]
    );
    assert_eq!(at(100, 0.5, "always"), [("lacam", cheap)]);
    assert_eq!(at(5000, 0.5, "never"), []);
}
