//! The native module `marrt._marrt`: marrt's library — problem loading, the settings builder,
//! the registry, the batch engine, the result line and the validator — behind Python types.
//! The package `marrt` (`marrt/__init__.py`) re-exports it; its reference is
//! `marrt/__init__.pyi` and `python/README.md`.
//!
//! Nothing here re-implements the library: every check, default and message is the library's,
//! so Python and the command line refuse the same input with the same words. What is here is
//! only conversion — Python objects to coordinates and settings, results to Python values —
//! and the wait for a solve with the GIL released and Ctrl-C watched ([`solve::wait`]).

mod convert;
mod problem;
mod result;
#[cfg(target_os = "linux")]
mod sigint;
mod solve;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{paths_of, value_error};

// Rust's allocations only (Python's own are its allocator's): the command line's allocator.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;
use crate::problem::Problem;

/// Every registered solver, in the registry's order, as the command line's `marrt algorithms`
/// lists them: `name`, `description`, `capabilities`, `objectives` and `params` (each with
/// `name`, `default`, `accepts` and `help`).
#[pyfunction]
fn algorithms(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let out = PyList::empty(py);
    for s in marrt::algorithms::REGISTRY {
        let d = s.declaration();
        let entry = PyDict::new(py);
        entry.set_item("name", d.name)?;
        entry.set_item("description", d.description)?;
        entry.set_item("capabilities", d.capabilities.to_string())?;
        let objectives: Vec<&str> = d.objectives.iter().map(|o| o.name()).collect();
        entry.set_item("objectives", objectives)?;
        let params = PyList::empty(py);
        for p in d.params {
            let param = PyDict::new(py);
            param.set_item("name", p.name)?;
            param.set_item("default", p.default)?;
            param.set_item("accepts", p.kind.accepts())?;
            param.set_item("help", p.help)?;
            params.append(param)?;
        }
        entry.set_item("params", params)?;
        out.append(entry)?;
    }
    Ok(out)
}

/// Checks `paths` (per agent, its `(x, y)` cells at t = 0, 1, …) against `problem` with the
/// library's exact validator and returns the plan's cost; a plan that breaks a rule raises
/// `ValueError` naming the agent, the time and the rule.
#[pyfunction]
fn validate(problem: &Problem, paths: &Bound<'_, PyAny>) -> PyResult<u64> {
    let paths = paths_of(paths)?;
    marrt::validate_coords(problem.problem().instance(), &paths)
        .map(|m| m.cost)
        .map_err(value_error)
}

#[pymodule]
#[pyo3(name = "_marrt")]
fn marrt_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", marrt::VERSION)?;
    m.add_class::<Problem>()?;
    m.add_class::<result::SolveResult>()?;
    m.add_function(wrap_pyfunction!(algorithms, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(solve::solve, m)?)?;
    m.add_function(wrap_pyfunction!(solve::solve_many, m)?)?;
    Ok(())
}
