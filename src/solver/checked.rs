//! A whole solve, from settings to the result line: what every solver's answer needs and no
//! solver repeats — the checks of the settings and the instance, the instant `infeasible`
//! answer for an unreachable goal, the run itself (the outermost [`SubRun`], which contains
//! a panic), the validator's check of the returned plan, the metrics, and the plan written
//! back as coordinates (see [`crate::format::result_line`]).

use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use super::context::Outcome;
use super::stats::{SolveStats, merge};
use super::subrun::SubRun;
use super::{Proof, Settings, SolveError, Solver, check_settings};
use crate::format::result_line::{SolveResult, Status};
use crate::model::{Instance, Objective, Plan, Problem, validate};
use crate::units::millis;

/// Solves `problem` with `solver` and assembles its checked result line.
pub fn solve(problem: &Problem, solver: &dyn Solver, settings: &Settings) -> SolveResult {
    solve_with_cancel(problem, solver, settings, Arc::new(AtomicBool::new(false)))
}

/// [`solve`] with an external cancel flag (Ctrl-C, a portfolio, a front end shutting down).
pub fn solve_with_cancel(
    problem: &Problem,
    solver: &dyn Solver,
    settings: &Settings,
    cancel: Arc<AtomicBool>,
) -> SolveResult {
    solve_from(problem, solver, settings, cancel, Instant::now())
}

/// [`solve_with_cancel`] with its clock started at `start`: a task started before its
/// instance was loaded, and the load counts against its time limit.
pub fn solve_from(
    problem: &Problem,
    solver: &dyn Solver,
    settings: &Settings,
    cancel: Arc<AtomicBool>,
    start: Instant,
) -> SolveResult {
    let instance = problem.instance();
    let mut result = SolveResult::new(instance.name(), solver.name(), settings.seed);
    result.num_agents = Some(instance.num_agents());
    result.width = Some(instance.grid().width());
    result.height = Some(instance.grid().height());
    result.separation = Some(instance.separation());
    result.stats = settings.to_stats();

    let checked = check_settings(solver, settings).and_then(|()| {
        solver
            .declaration()
            .capabilities
            .check_agents(solver.name(), instance.num_agents())
    });
    if let Err(e) = checked {
        result.status = Status::Error;
        result.error = Some(e.to_string());
        return result;
    }
    // The clock starts before the lower bound, which grows the distance tables: they count,
    // and the bound gives up at the deadline (then the line's `lower_bound` is null, unless the
    // solver's plan needed the tables anyway).
    let run = SubRun::outermost_from(problem, settings.clone(), cancel, start);
    let start = run.ctx().start();
    if let Some(agent) = problem.unreachable_agent() {
        result.status = Status::Infeasible;
        let found = SolveStats {
            unreachable_agent: Some(agent),
            ..SolveStats::default()
        };
        merge(&mut result.stats, &found);
        result.time_ms = millis(start.elapsed());
        return result;
    }
    let outcome = run.solve(solver);
    result.time_ms = millis(start.elapsed());
    result.lower_bound = problem.known_lower_bound().flatten();
    result.stats.extend(outcome.stats);
    let found = SolveStats {
        trace_by: (outcome.trace_by.iter().any(|t| !t.is_empty())).then_some(outcome.trace_by),
        ..SolveStats::default()
    };
    merge(&mut result.stats, &found);
    if let Some(e) = outcome.error {
        result.status = Status::Error;
        result.error = Some(e.to_string());
        return result;
    }
    let Outcome {
        best, trace, proof, ..
    } = outcome;
    match best {
        Some(plan) => {
            record_plan(&mut result, problem, solver, settings, plan, trace, proof);
            // Checking and converting a large plan takes time of its own: it counts.
            result.time_ms = millis(start.elapsed());
        }
        None if proof == Proof::Infeasible => result.status = Status::Infeasible,
        None => result.status = Status::Timeout,
    }
    result
}

/// Validates the best plan and writes it, its metrics and its trace into `result`; a plan the
/// validator rejects makes the result an internal error, never a silent bad answer.
fn record_plan(
    result: &mut SolveResult,
    problem: &Problem,
    solver: &dyn Solver,
    settings: &Settings,
    mut plan: Plan,
    trace: Vec<super::TracePoint>,
    proof: Proof,
) {
    plan.trim();
    let instance = problem.instance();
    let m = match validate(instance, &plan) {
        Ok(m) => m,
        Err(e) => {
            result.status = Status::Error;
            result.error = Some(
                SolveError::Internal(format!("{} returned an invalid plan: {e}", solver.name()))
                    .to_string(),
            );
            return;
        }
    };
    result.status = Status::Solved;
    // A plan's tables are grown to every start anyway, so the bound costs little here even
    // when the deadline cut it short before the search.
    result.lower_bound = problem.lower_bound();
    result.cost = Some(m.cost);
    result.soc = Some(m.soc);
    result.makespan = Some(m.makespan);
    result.optimal = proof == Proof::Optimal
        || (settings.objective == Objective::Cost && Some(m.cost) == result.lower_bound);
    result.first_cost = trace.first().map(|t| t.1);
    result.first_solution_ms = trace.first().map(|t| t.0);
    result.best_solution_ms = trace.last().map(|t| t.0);
    result.trace = trace;
    result.paths = Some(coordinates(instance, &plan));
}

/// A plan's paths as `[x, y]` pairs, the result line's form.
fn coordinates(instance: &Instance, plan: &Plan) -> Vec<Vec<[i64; 2]>> {
    plan.paths
        .iter()
        .map(|p| {
            p.iter()
                .map(|&c| {
                    let (x, y) = instance.grid().xy(c);
                    [i64::from(x), i64::from(y)]
                })
                .collect()
        })
        .collect()
}
