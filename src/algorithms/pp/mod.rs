//! Prioritized planning (`pp`): agents planned one after another in space-time, each
//! avoiding the ones before it — the decoupled baseline the paper left out.
//!
//! Erdmann and Lozano-Pérez's prioritized planning, Silver's cooperative A*: fix an order
//! of the agents; plan the first alone, reserve its path, plan the second against that
//! reservation, and so on. Each agent's search is the space-time planner
//! ([`crate::search::spacetime`]) behind a [`PathTable`] of the agents before it, minimising
//! its share of the objective under the separation rule (see [`crate::model::separation`]) —
//! vertex, swap, the right-angle following conflict at separation 0.8, and every offset
//! within the rule's radius, so neighbouring cells conflict too at separations of 1 or more.
//! Agents rest on their goals forever: an agent may only finish at a time from which no
//! earlier agent passes near its goal, and a later agent never comes near an earlier agent's
//! goal after that agent has arrived. The parameter `search` picks the planner's mode: A*
//! over `(cell, time)`, the default, or SIPP over safe intervals. SIPP pays when an agent
//! must wait long behind reserved ones (a door held shut for 200 steps: 225× faster); behind
//! many agents that barely delay it, A* with its exact distance heuristic expands little more
//! than the path, and SIPP's interval bookkeeping costs more
//! (`docs/reports/2026-12-16-spacetime-planner/`).
//!
//! It is anytime: the first order is a fixed rule (longest distance first), then, while time
//! remains, further orders (`orders`) — the agent that failed moved first, the most delayed
//! agent of the best plan moved forward, seeded random permutations — each cut off as soon as
//! its partial cost plus the remaining agents' distances reaches the best cost (branch and
//! bound), every improvement offered to the run. It stops early when every order of a small
//! team (at most eight agents) has been tried. It never claims optimality itself: the run does,
//! when the cost equals the lower bound.
//!
//! **Incomplete.** Fixing an order makes every earlier agent blind to the later ones, so pp
//! fails whenever a solution needs an earlier agent to make way. The smallest example is a
//! swap in a corridor with one side pocket,
//!
//! ```text
//! . . .
//! @ . @
//! ```
//!
//! with agents swapping the two ends of the top row: whichever agent goes first takes the
//! straight path and the other is trapped at the dead end it must leave through the cell the
//! first one is entering; the solution — one agent ducking into the pocket while the other
//! waits — needs both to plan together. No order works, so pp ends with `timeout` although
//! the instance is solvable (optimal cost 10 at separation 0.8). Dense instances with agents
//! crossing in narrow passages fail the same way. When pp does find a plan, its cost can be
//! above the optimum for the same reason.

mod orders;

use crate::model::{Cell, Objective, Plan, Problem, trim_final_waits};
use crate::solver::stats::PpStats;
use crate::solver::{
    Algorithm, Capabilities, Declaration, Incumbent, Param, ParamKind, Settings, SolveContext,
    SolveError, StopCheck,
};

use crate::search::spacetime::{Free, Mode, PathOutcome, PathPlanner, PathQuery, PathTable};
use orders::{Best, Feedback, Orders};

/// The planner mode of each agent's search.
const SEARCH: Param = Param {
    name: "search",
    default: "astar",
    kind: ParamKind::Choice(&Mode::NAMES),
    help: "each agent's search: `astar` over (cell, time) or `sipp` over safe intervals",
};

/// Prioritized planning: space-time A* per agent in priority order, anytime over orders.
pub struct Pp;

impl Algorithm for Pp {
    /// What `pp` is.
    const DECLARATION: Declaration = Declaration {
        name: "pp",
        description: "prioritized planning: space-time A* per agent in priority order, anytime \
                      over orders (fast, incomplete)",
        capabilities: Capabilities {
            anytime: true,
            fast_first_plan: true,
            incumbent: Incumbent::Prunes,
            ..Capabilities::DEFAULT
        },
        params: &[SEARCH],
        objectives: &[Objective::Cost, Objective::Soc],
    };

    fn solve(problem: &Problem, settings: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        let mut planner = PriorityPlanner::new(problem, settings, SEARCH.read(settings)?);
        planner.anytime(ctx, false);
        planner.report(ctx);
        Ok(())
    }
}

/// The plan of the fixed order (longest distance first) or, if that order fails, of the first
/// later order of pp's sequence that works, without offering it to `ctx` (whose clock and
/// limits it obeys). `None` when no order worked before the run had to stop, or none works.
///
/// This is what a warm start needs: isMA-RRT*'s `--warm-start pp` and the `auto` portfolio.
/// The searches run in pp's default mode (`settings` are the caller's, not pp's).
pub fn first_plan(problem: &Problem, ctx: &SolveContext, settings: &Settings) -> Option<Plan> {
    let mut planner = PriorityPlanner::new(problem, settings, Mode::default());
    let plan = planner.anytime(ctx, true);
    planner.report(ctx);
    plan
}

/// How one order's planning ended.
enum OrderOutcome {
    /// Every agent has a path.
    Planned,
    /// This agent found no path behind the ones before it.
    Failed(u32),
    /// The partial cost reached the bound.
    Pruned,
    /// The run must stop.
    Stopped,
}

/// One pp run's state: the buffers reused by every order and every agent.
struct PriorityPlanner<'a> {
    problem: &'a Problem,
    res: PathTable<'a>,
    searcher: PathPlanner,
    mode: Mode,
    orders: Orders,
    objective: Objective,
    max_iterations: Option<u64>,
    max_nodes: usize,
    /// The current order's paths and per-agent costs, by agent index.
    paths: Vec<Vec<Cell>>,
    costs: Vec<u32>,
    /// The best own plan's order and per-agent delays.
    best_order: Vec<u32>,
    best_delays: Vec<u32>,
    failed: u64,
    pruned: u64,
    planned: u64,
}

impl<'a> PriorityPlanner<'a> {
    fn new(problem: &'a Problem, settings: &Settings, mode: Mode) -> PriorityPlanner<'a> {
        let n = problem.num_agents();
        PriorityPlanner {
            problem,
            res: PathTable::new(problem.grid(), problem.rule()),
            searcher: PathPlanner::new(),
            mode,
            orders: Orders::new(problem, settings.seed),
            objective: settings.objective,
            max_iterations: settings.max_iterations,
            max_nodes: settings
                .max_nodes
                .map_or(usize::MAX, |m| m.min(usize::MAX as u64) as usize),
            paths: vec![Vec::new(); n],
            costs: vec![0; n],
            best_order: Vec::new(),
            best_delays: vec![0; n],
            failed: 0,
            pruned: 0,
            planned: 0,
        }
    }

    /// Tries orders until the run stops or every order has been tried, offering each
    /// improvement to `ctx` — or, with `first_only`, returning the first plan unoffered.
    fn anytime(&mut self, ctx: &SolveContext, first_only: bool) -> Option<Plan> {
        let mut stop = StopCheck::new(ctx, self.max_iterations);
        let mut order = self.orders.first(self.problem, &mut stop)?;
        loop {
            let bound = if first_only { None } else { ctx.best_cost() };
            let feedback = match self.plan_order(&order, bound, &mut stop) {
                OrderOutcome::Planned => {
                    let plan = Plan::new(self.paths.clone());
                    if first_only {
                        return Some(plan);
                    }
                    if ctx.offer_tagged(plan, "pp") {
                        self.best_order.clone_from(&order);
                        for (i, d) in self.best_delays.iter_mut().enumerate() {
                            *d =
                                self.costs[i] - self.problem.distance(i).get(self.problem.start(i));
                        }
                    }
                    Feedback::Other
                }
                OrderOutcome::Failed(agent) => {
                    self.failed += 1;
                    Feedback::Failed(&order, agent)
                }
                OrderOutcome::Pruned => {
                    self.pruned += 1;
                    Feedback::Other
                }
                OrderOutcome::Stopped => return None,
            };
            if stop.now() {
                return None;
            }
            let best = (!self.best_order.is_empty()).then(|| Best {
                order: &self.best_order,
                delays: &self.best_delays,
            });
            match self.orders.next(feedback, best) {
                Some(o) => order = o,
                None => return None,
            }
        }
    }

    /// Plans the agents in `order`, each behind the ones before it. With a `bound`, gives up
    /// as soon as the plan cannot cost less than it.
    fn plan_order(
        &mut self,
        order: &[u32],
        bound: Option<u64>,
        stop: &mut StopCheck<'_>,
    ) -> OrderOutcome {
        let p = self.problem;
        self.res.clear();
        let mut remaining: u64 = order
            .iter()
            .map(|&i| p.distance(i as usize).get(p.start(i as usize)) as u64)
            .sum();
        let mut partial = 0u64;
        for &i in order {
            let i = i as usize;
            let dist = p.distance(i);
            remaining -= dist.get(p.start(i)) as u64;
            // This agent must cost less than what the bound leaves after the others' minimum.
            let agent_bound = match bound {
                None => u32::MAX,
                Some(b) => match b.checked_sub(partial + remaining) {
                    Some(x) => x.min(u32::MAX as u64) as u32,
                    None => return OrderOutcome::Pruned,
                },
            };
            let q = PathQuery {
                grid: p.grid(),
                rule: p.rule(),
                dist,
                start: p.start(i),
                goal: p.goal(i),
                objective: self.objective,
                finish_min: 0,
                bound: agent_bound,
                max_nodes: self.max_nodes,
            };
            match self.searcher.search(self.mode, &q, &self.res, &Free, stop) {
                PathOutcome::Found { cost, .. } => {
                    self.costs[i] = cost;
                    partial += cost as u64;
                    self.paths[i].clone_from(&self.searcher.path);
                    trim_final_waits(&mut self.paths[i]);
                    self.res.insert(i, &self.paths[i]);
                }
                PathOutcome::NoPath => return OrderOutcome::Failed(i as u32),
                PathOutcome::Pruned => return OrderOutcome::Pruned,
                PathOutcome::Stopped | PathOutcome::NodeLimit => return OrderOutcome::Stopped,
            }
        }
        self.planned += 1;
        OrderOutcome::Planned
    }

    /// Records this run's counters in the run's `stats`.
    fn report(&self, ctx: &SolveContext) {
        ctx.record(&PpStats {
            orders_tried: self.orders.tried() as u64,
            orders_planned: self.planned,
            orders_failed: self.failed,
            orders_pruned: self.pruned,
            expansions: self.searcher.expansions,
            peak_nodes: self.searcher.peak_nodes as u64,
            all_orders_tried: self.orders.exhausted(),
        });
    }
}
