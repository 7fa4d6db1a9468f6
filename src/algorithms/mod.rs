//! The algorithms a user names with `--algorithm`: one module per name, all behind
//! [`crate::solver::Solver`], and the registry that finds them by name.
//!
//! Front ends never name a solver type. They look one up here by the name a user typed
//! (`--algorithm ja`) and hand it to [`crate::solver::solve`]; adding a solver is adding a
//! module and one line to [`REGISTRY`]. The machinery several of them share, and that no user
//! selects by name (single-agent planning, joint-state A\*, retiming, path conflicts), is in
//! [`crate::search`].

pub mod auto;
pub mod cbs;
pub mod ismarrt;
pub mod ja;
pub mod lacam;
pub mod lacam_retime;
pub mod lns;
pub mod marrt;
pub mod oa;
pub mod od;
pub mod odid;
pub mod pp;
pub mod seq;

use crate::format::SolveResult;
use crate::model::Problem;
use crate::solver::{Settings, SolveError, Solver, solve};

/// Every solver, by name, in the order `--help` lists them.
pub static REGISTRY: &[&dyn Solver] = &[
    &ja::JointAStar,
    &od::OperatorDecomposition,
    &odid::OdId,
    &oa::OptimalAnytime,
    &cbs::Cbs,
    &marrt::Marrt,
    &ismarrt::IsMarrt,
    &lacam_retime::LacamRetimed,
    &lacam::Lacam,
    &pp::Pp,
    &lns::Lns,
    &auto::Auto,
    &seq::Sequential,
];

/// The solver called `name`.
pub fn find(name: &str) -> Result<&'static dyn Solver, SolveError> {
    REGISTRY
        .iter()
        .copied()
        .find(|s| s.name() == name)
        .ok_or_else(|| SolveError::UnknownAlgorithm(name.to_owned(), names().join(", ")))
}

/// Solves `problem` with the solver registered as `algorithm`: the library's one-call entry.
pub fn solve_by_name(
    problem: &Problem,
    algorithm: &str,
    settings: &Settings,
) -> Result<SolveResult, SolveError> {
    Ok(solve(problem, find(algorithm)?, settings))
}

/// The names of all solvers.
pub fn names() -> Vec<&'static str> {
    REGISTRY.iter().map(|s| s.name()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::{Incumbent, Settings, check_settings};

    #[test]
    fn names_are_unique_and_declarations_are_consistent() {
        let mut seen = Vec::new();
        for s in REGISTRY {
            let d = s.declaration();
            assert!(!seen.contains(&d.name), "{} twice", d.name);
            seen.push(d.name);
            assert!(
                !d.description.is_empty() && !d.objectives.is_empty(),
                "{}",
                d.name
            );
            let caps = d.capabilities;
            if let Some(by) = caps.superseded_by {
                let other = find(by)
                    .unwrap_or_else(|e| panic!("{}: {e}", d.name))
                    .declaration();
                assert!(other.capabilities.superseded_by != Some(d.name));
                assert!(other.capabilities.proves_optimality >= caps.proves_optimality);
            }
            let (lo, hi) = caps.meant_for;
            assert!(1 <= lo && lo <= hi && caps.max_agents.is_none_or(|m| hi <= m));
            // The warm-start parameters are ones the solver accepts.
            let mut settings = Settings::default();
            if let Incumbent::WarmStarts(params) = caps.incumbent {
                for &(k, v) in params {
                    settings.params.insert(k.into(), v.into());
                }
            }
            check_settings(*s, &settings).unwrap_or_else(|e| panic!("{}: {e}", d.name));
        }
    }

    #[test]
    fn every_parameter_is_declared_once_and_its_default_passes_its_own_check() {
        for s in REGISTRY {
            let d = s.declaration();
            for (i, p) in d.params.iter().enumerate() {
                assert!(
                    d.params[..i].iter().all(|q| q.name != p.name),
                    "{}: `{}` twice",
                    d.name,
                    p.name
                );
                assert!(!p.help.is_empty(), "{}: `{}` has no help", d.name, p.name);
                p.check(p.default)
                    .unwrap_or_else(|e| panic!("{}: the default of {e}", d.name));
                let mut settings = Settings::default();
                settings.params.insert(p.name.into(), p.default.into());
                check_settings(*s, &settings).unwrap_or_else(|e| panic!("{}: {e}", d.name));
            }
        }
    }
}
