//! LaCAM\* (`lacam`): a search over configurations whose successors come from PIBT — the
//! solver for hundreds to thousands of agents.
//!
//! Okumura's LaCAM (AAAI 2023) searches depth first over configurations (one cell per agent)
//! and generates each successor with one step of PIBT (Okumura et al., AIJ 2022), which moves
//! every agent at once towards its goal by priority inheritance: a step costs time linear in
//! the number of agents, so a first plan for a thousand agents takes a fraction of a second.
//! Low-level constraints, tried breadth first per configuration, make the search complete:
//! it finds a plan when one exists and proves `infeasible` when it has exhausted the
//! reachable configurations. LaCAM\* (IJCAI 2023) keeps searching after the first plan and
//! rewires the explored configuration graph, so its cost falls over time, and a search that
//! exhausts the space has proved its plan optimal.
//!
//! PIBT is generalised to the project's separation rule ([`crate::model::separation`]): a
//! move is legal only when it keeps the separation with every move already fixed this step,
//! and priority passes to every neighbour the move would otherwise collide with; see
//! `pibt`. The search's edge cost is the agents' summed step cost of `cost` (a wait on one's
//! own destination is free). Under `soc` the search is the same and each plan is priced by
//! the run under `soc`; exhausting the space then proves nothing about optimality.
//!
//! [`super::lacam_retime`] (`lacam-retime`) is the same search under the classic rule with
//! rotations forbidden, each plan retimed to the instance's rule: the route to thousands of
//! agents at separations in [√½, 1), where PIBT under the rule itself moves dense groups
//! slowly (it cannot turn a train round a corner within one step).
//!
//! Before the search, every agent gets a guide path that spreads the agents over the map
//! (space-utilisation optimisation, as lacam3 does; see `guide`); PIBT prefers its next
//! cell; and each expansion draws several PIBT steps and keeps the cheapest (lacam3's
//! Monte-Carlo successors). On the warehouse with 1000 agents the two together more than
//! halve the waiting in the first plan (`docs/reports/2026-12-16-lacam-guide-draws/`).
//! lacam3's refiners are the portfolio's `lns` member here ([`super::lns`]); its
//! multi-threaded PIBT draws are not implemented (the draws run in turn).
//!
//! ## Memory
//! A configuration is stored once, in 16-bit words when the map has fewer than 65 536 cells,
//! with a 16-bit wait count per agent for PIBT's priorities — about 4 kB per configuration at
//! 1000 agents — both in megabyte chunks that never move (a doubling vector peaks at up to
//! three times its contents); `settings.max_nodes` caps the configurations. Once it has a
//! plan, LaCAM\* stops refining when its search holds `-P memory_mb` megabytes (default 32;
//! `stats.stopped_by` is then `memory`, and `stats.memory_bytes` says how much it held); the
//! first plan is searched for without that bound. At scale refinement buys little for its
//! memory, and the portfolio's `lns` member improves the plan far more with the time: on
//! random-32-32-10 with 200 agents and the warehouse with 300, ten unbounded seconds of
//! refinement gain 0.9 % and 1.7 % at 415 MB, where `lns` is 20–30 % cheaper still
//! (`docs/reports/2026-12-16-time-limit-memory/`, "LaCAM\*'s memory budget").
//!
//! ## In the portfolio
//! Declared capabilities: anytime, a fast first plan, and meant for teams beyond the paper's
//! ten agents. So `auto` includes it from 11 agents on and asks it for the first plan before
//! `pp`, which follows it in the registry (at separations in [√½, 1) `lacam-retime` comes
//! first); below 11, the optimal searches prove optima that lacam's search proves only on
//! tiny maps.
//!
//! ## Limits at 0.8
//! Where `lacam` still finds no plan within 10 s at separation 0.8, the causes differ
//! (`docs/reports/2026-12-16-lacam-sep08/`): in the rooms of room-32-32-4, 3 × 3 rooms fill
//! and no agent can turn through a one-cell door behind another, so PIBT's steps cycle among
//! few configurations (most expansions return to a known one) and most draws fail, on the
//! expansion's constraint or on the step's validation; on the warehouse every expansion
//! reaches a new configuration but the summed distance barely falls (agents circle in the
//! aisles); den312d with 1000 agents is still far from the goal when the time ends. At
//! scale, [`super::lacam_retime`] is the way round.
//!
//! Files: `pibt` (the successor generator), `guide` (the guide paths), `search`
//! (configurations, constraints, rewiring), `table` (the configuration store and hash
//! index); `lacam-retime`, the same search under the classic rule retimed, is [`super::lacam_retime`].

mod guide;
mod pibt;
mod search;
mod table;

use std::time::Instant;

use crate::model::{Cell, Plan, Problem, SeparationRule};
use crate::rng::{Rng, rng_for};
use crate::solver::stats::{GuideStats, LacamStats, StoppedBy};
use crate::solver::{
    Algorithm, Capabilities, Declaration, FirstPlanAtScale, Objective, Param, ParamKind, Settings,
    SolveContext, SolveError, StopCheck,
};
use crate::units::millis;

use guide::Guide;

use search::{ConfigSearch, SearchOutcome};

/// LaCAM\*: configuration search with PIBT successors, complete and anytime.
pub struct Lacam;

/// The count parameters' range: what a `u32` holds, from 1.
const COUNT: ParamKind = ParamKind::int(1, u32::MAX as u64);

/// Whether to keep improving after the first plan.
const ANYTIME: Param = Param {
    name: "anytime",
    default: "true",
    kind: ParamKind::Bool,
    help: "keep searching and rewiring after the first plan (LaCAM*); false stops at the \
           first plan (LaCAM)",
};

/// The chance of restarting the depth-first descent from the start configuration.
const RESTART_RATE: Param = Param {
    name: "restart_rate",
    default: "0.001",
    kind: ParamKind::PROBABILITY,
    help: "probability, on reaching a known configuration, of continuing from the start \
           configuration instead (diversifies the refinement)",
};

/// How many PIBT draws an expansion may make before the first plan.
const ATTEMPTS: Param = Param {
    name: "attempts",
    default: "4",
    kind: COUNT,
    help: "before the first plan, PIBT steps drawn per expansion (with fresh tie-breaks) \
           while they only reach known configurations; 1 draws once",
};

/// How many PIBT successors an expansion draws, the best kept.
const DRAWS: Param = Param {
    name: "draws",
    default: "10",
    kind: COUNT,
    help: "PIBT steps drawn per expansion (fresh tie-breaks), the one of least edge cost plus \
           summed distances kept (lacam3's Monte-Carlo successors, which draw 10)",
};

/// The memory LaCAM\* may hold once it has a plan.
const MEMORY_MB: Param = Param {
    name: "memory_mb",
    default: "32",
    kind: ParamKind::at_least(0),
    help: "megabytes of configurations, priorities and edges the search may hold once it has \
           a plan; refinement stops there (`stats.stopped_by` = memory); a first plan is \
           searched for without this bound",
};

/// Whether PIBT follows guide paths.
const GUIDE: Param = Param {
    name: "guide",
    default: "true",
    kind: ParamKind::Bool,
    help: "before searching, give every agent a guide path spread away from the others' \
           (space-utilisation optimisation; at most half the time left); PIBT prefers its \
           next cell",
};

/// How much longer than the shortest a guide path may be.
const GUIDE_MARGIN: Param = Param {
    name: "guide_margin",
    default: "10",
    kind: ParamKind::int(0, u32::MAX as u64),
    help: "steps a guide path may exceed the agent's shortest path by",
};

/// The parameters [`search`] reads, which `lacam` and `lacam-retime` both take after their
/// own `anytime`.
const SEARCH_PARAMS: [Param; 6] = [
    RESTART_RATE,
    ATTEMPTS,
    DRAWS,
    MEMORY_MB,
    GUIDE,
    GUIDE_MARGIN,
];

/// `anytime` followed by [`SEARCH_PARAMS`].
pub(super) const fn with_anytime(anytime: Param) -> [Param; 7] {
    let mut all = [anytime; 7];
    let mut k = 0;
    while k < SEARCH_PARAMS.len() {
        all[k + 1] = SEARCH_PARAMS[k];
        k += 1;
    }
    all
}

/// `lacam`'s parameters.
const PARAMS: [Param; 7] = with_anytime(ANYTIME);

/// The cheap first plan of LaCAM\* (and of `lacam-retime`'s classic search) on large
/// instances: no guide paths, one PIBT draw per expansion, no anytime refinement. Guide paths
/// (about 1 s at 1000 agents, more than linear beyond) and ten draws per expansion are paid
/// before any plan exists: at 2000 agents on a 256×256 map the defaults' first plan takes ten
/// times as long, and from about 5000 it does not come within 30 s
/// (`docs/reports/2026-12-22-scale10k/`).
pub(super) const FIRST_PLAN_AT_SCALE: FirstPlanAtScale = FirstPlanAtScale {
    from_agents: 1500,
    params: &[("guide", "false"), ("draws", "1"), ("anytime", "false")],
};

/// The random stream of LaCAM under the master seed.
const STREAM: u64 = 0x1aca;

impl Algorithm for Lacam {
    /// What `lacam` is.
    const DECLARATION: Declaration = Declaration {
        name: "lacam",
        description: "LaCAM*: depth-first search over configurations with PIBT successors; \
                      complete, anytime, for hundreds to thousands of agents",
        capabilities: Capabilities {
            // Only by exhausting the configurations: in reach on tiny instances alone.
            proves_optimality: true,
            anytime: true,
            fast_first_plan: true,
            // Beyond the paper's ten agents, where the joint-space and optimal searches stop
            // reaching; below, those prove optima that lacam's search only proves on tiny maps.
            meant_for: (11, usize::MAX),
            first_plan_at_scale: Some(FIRST_PLAN_AT_SCALE),
            ..Capabilities::DEFAULT
        },
        params: &PARAMS,
        objectives: &[Objective::Cost, Objective::Soc],
    };

    fn solve(problem: &Problem, settings: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        let anytime: bool = ANYTIME.read(settings)?;
        let mode = SearchMode::under(problem.rule());
        let outcome = search(problem, settings, ctx, &mode, |plan| {
            ctx.offer(plan);
            anytime
        })?;
        if let Ended::Exhausted { goal_cost } = outcome {
            match goal_cost {
                None => ctx.prove_infeasible(),
                Some(_) if settings.objective == Objective::Cost => ctx.prove_optimal(),
                Some(_) => {}
            }
        }
        Ok(())
    }
}

/// How a search ended.
pub(super) enum Ended {
    /// The run's stop (deadline, cancel, caps) or `on_plan` ended it.
    Stopped,
    /// It reached every configuration it could improve on: the goal's cost, if it was
    /// reached at all.
    Exhausted {
        /// The goal's cost.
        goal_cost: Option<u64>,
    },
    /// It gave up without a plan (see [`SearchMode::stall_after`]).
    Stalled,
}

/// What PIBT decides under and when the search gives up.
pub(super) struct SearchMode<'r> {
    /// The rule PIBT's moves keep.
    pub rule: &'r SeparationRule,
    /// Whether PIBT may move agents round a cycle of cells within one step.
    pub no_rotations: bool,
    /// A quick attempt: one PIBT step drawn per expansion, no guide paths, and giving up
    /// before the first plan after this many expansions in a row that bring no
    /// configuration nearer the goal.
    pub stall_after: Option<u64>,
    /// When the search must end if the run's deadline does not come first.
    pub until: Option<Instant>,
    /// PIBT refuses right-angle following even where `rule` allows it (see `pibt`).
    pub follow_straight: bool,
}

impl<'r> SearchMode<'r> {
    /// PIBT under `rule`, rotations allowed where the rule allows them, never giving up.
    pub fn under(rule: &'r SeparationRule) -> Self {
        SearchMode {
            rule,
            no_rotations: false,
            stall_after: None,
            until: None,
            follow_straight: false,
        }
    }
}

/// Runs LaCAM\* on `problem` in `mode`, the parameters read from `settings`, handing every
/// plan it finds to `on_plan` (which says whether to go on) and its counters to `ctx`'s
/// stats.
pub(super) fn search(
    problem: &Problem,
    settings: &Settings,
    ctx: &SolveContext,
    mode: &SearchMode,
    mut on_plan: impl FnMut(Plan) -> bool,
) -> Result<Ended, SolveError> {
    let rule = mode.rule;
    let quick = mode.stall_after.is_some();
    let restart_rate: f64 = RESTART_RATE.read(settings)?;
    let attempts: u32 = ATTEMPTS.read(settings)?;
    let draws: u32 = if quick { 1 } else { DRAWS.read(settings)? };
    let mut stop = StopCheck::new(ctx, settings.max_iterations);
    if let Some(until) = mode.until {
        stop = stop.until(until);
    }
    // Each table is allocated on first use (the run's lower bound has usually grown it to its
    // start already); the clock is read between agents so a thousand allocations of a large
    // map cannot run far past the deadline.
    let mut dist = Vec::with_capacity(problem.num_agents());
    for i in 0..problem.num_agents() {
        if stop.now() {
            return Ok(Ended::Stopped);
        }
        dist.push(problem.distance(i));
    }
    let mut rng = rng_for(settings.seed, &[STREAM]);
    let guide = if GUIDE.read(settings)? && !quick && problem.num_agents() > 1 {
        let margin: u32 = GUIDE_MARGIN.read(settings)?;
        // Half the time left, as lacam3 gives it; with an iteration cap the run is a
        // function of its settings alone, so the passes end only by converging.
        let built = Instant::now();
        let mut half_time = settings.max_iterations.is_none().then(|| {
            let half = ctx.deadline().saturating_duration_since(built) / 2;
            StopCheck::new(ctx, None).until(built + half)
        });
        let guide_stop = half_time.as_mut().unwrap_or(&mut stop);
        let (guide, report) = Guide::build(problem, rule, &dist, margin, &mut rng, guide_stop);
        ctx.record(&GuideStats {
            guide_passes: u64::from(report.passes),
            guide_conflicts: report.conflicts,
            guide_ms: millis(built.elapsed()),
            guide_cut_short: report.cut_short,
        });
        if stop.now() {
            return Ok(Ended::Stopped);
        }
        Some(guide)
    } else {
        None
    };
    let pibt = pibt::Pibt::new(problem.grid(), rule, dist.clone(), guide, mode.no_rotations)
        .follow_straight(mode.follow_straight);
    let mut search = ConfigSearch::new(problem, dist, pibt, rng, restart_rate, attempts, draws);
    if let Some(expansions) = mode.stall_after {
        search = search.stalling_after(expansions);
    }
    let max_nodes = settings.max_nodes.map_or(usize::MAX, |m| m as usize);
    let memory_mb: u64 = MEMORY_MB.read(settings)?;
    let memory = usize::try_from(memory_mb.saturating_mul(1 << 20)).unwrap_or(usize::MAX);
    // A later plan is given up at the deadline: the incumbent stands.
    let give_up = || ctx.best_cost().is_some() && ctx.should_stop();
    let outcome = search.run(&mut stop, max_nodes, memory, |s| {
        s.plan(give_up).is_none_or(&mut on_plan)
    });
    let [by_constraint, stuck, invalid] = search.pibt_fails();
    ctx.record(&LacamStats {
        configurations: search.configurations() as u64,
        constraints: search.constraint_count() as u64,
        expansions: search.counters.expansions,
        pibt_failures: search.counters.pibt_failures,
        pibt_failures_constraint: by_constraint,
        pibt_failures_stuck: stuck,
        pibt_failures_invalid: invalid,
        rewired: search.counters.rewired,
        min_h: search.counters.min_h,
        memory_bytes: search.bytes() as u64,
        stopped_by: search.memory_capped.then_some(StoppedBy::Memory),
    });
    Ok(match outcome {
        SearchOutcome::Exhausted => Ended::Exhausted {
            goal_cost: search.goal_cost(),
        },
        SearchOutcome::Stopped => Ended::Stopped,
        SearchOutcome::Stalled => Ended::Stalled,
    })
}

/// PIBT steps on their own, outside a search: what `benches/scale.rs` times, and a way to
/// watch the successor generator work.
pub struct PibtStepper<'a> {
    pibt: pibt::Pibt<'a>,
    order: Vec<u32>,
    rng: Rng,
}

impl<'a> PibtStepper<'a> {
    /// A stepper on `problem` (building every agent's distance table) with agents in index
    /// order of priority.
    pub fn new(problem: &'a Problem, seed: u64) -> PibtStepper<'a> {
        let dist = (0..problem.num_agents())
            .map(|i| problem.distance(i))
            .collect();
        PibtStepper {
            pibt: pibt::Pibt::new(problem.grid(), problem.rule(), dist, None, false),
            order: (0..problem.num_agents() as u32).collect(),
            rng: rng_for(seed, &[STREAM]),
        }
    }

    /// One step of every agent from `from` into `out`; false when PIBT found no legal one.
    pub fn step(&mut self, from: &[Cell], out: &mut Vec<Cell>) -> bool {
        self.pibt.step(from, &self.order, &[], &mut self.rng, out)
    }
}
