//! Where LNS starts: the run's incumbent, or the first plan of the solver its `warm_start`
//! parameter names, found on the calling thread.

use crate::model::{Plan, Problem};
use crate::solver::stats::LnsStats;
use crate::solver::{
    Algorithm, Proof, Settings, SolveContext, SolveError, Solver, SubRun, check_settings,
};

/// The check of `warm_start`: a registered solver's name, not `lns`'s own.
pub(super) fn check_name(name: &str) -> Result<(), String> {
    let solver = crate::algorithms::find(name).map_err(|e| e.to_string())?;
    if solver.name() == super::Lns::DECLARATION.name {
        return Err("lns cannot warm-start itself".into());
    }
    Ok(())
}

/// The first plan and whether it is the run's incumbent: that, else the first plan of the
/// solver named `name` (offered to the run, tagged with its name). `None` when it found none
/// before the run had to stop.
pub(super) fn warm_start(
    problem: &Problem,
    settings: &Settings,
    ctx: &SolveContext,
    name: &str,
) -> Result<Option<(Plan, bool)>, SolveError> {
    if let Some(plan) = ctx.best_plan() {
        ctx.record(&LnsStats {
            warm_start: Some("incumbent"),
            ..LnsStats::default()
        });
        return Ok(Some((plan, true)));
    }
    let solver = crate::algorithms::find(name)?;
    ctx.record(&LnsStats {
        warm_start: Some(solver.name()),
        ..LnsStats::default()
    });
    let plan = if solver.name() == "pp" {
        // pp's fixed first order, deterministic and unoffered.
        crate::algorithms::pp::first_plan(problem, ctx, settings)
    } else {
        first_plan_of(solver, problem, settings, ctx)?
    };
    if let Some(p) = &plan {
        ctx.offer_tagged(p.clone(), solver.name());
    }
    Ok(plan.map(|p| (p, false)))
}

/// The first plan `solver` offers, with its default parameters (`anytime=false` when it
/// declares that parameter), found on the calling thread by its own search on a sub-run of
/// the rest of this run's time that ends at its first plan.
fn first_plan_of(
    solver: &'static dyn Solver,
    problem: &Problem,
    settings: &Settings,
    ctx: &SolveContext,
) -> Result<Option<Plan>, SolveError> {
    let mut s = settings.clone();
    s.params.clear();
    if solver.declaration().param("anytime").is_some() {
        s.params.insert("anytime".into(), "false".into());
    }
    s.threads = 1;
    s.restarts = 1;
    check_settings(solver, &s)?;
    let outcome = SubRun::inside(ctx, problem, s, None)
        .ending_at_first_plan()
        .solve(solver);
    if let Some(e) = outcome.error {
        return Err(e);
    }
    if outcome.proof == Proof::Infeasible {
        ctx.prove_infeasible();
    }
    Ok(outcome.best)
}
