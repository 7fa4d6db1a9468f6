//! `marrt.solve` and `marrt.solve_many`: keyword arguments to the library's `SettingsBuilder`
//! (its defaults, its checks, its messages), one checked solve or the batch engine's run,
//! with the GIL released and Ctrl-C turned into the engine's cancel flag: on the main thread
//! by a signal handler of the solve's own ([`crate::sigint`]), otherwise by a waiting thread
//! that looks for Python's signals ([`wait`]).

use std::ffi::CString;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::time::Duration;

use pyo3::exceptions::{PyRuntimeError, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};
use serde_json::Value;

use crate::convert::value_error;
use crate::problem::Problem;
use crate::result::SolveResult;
use marrt::engine::{Interrupt, Parallel, Source, Task, execute_with};
use marrt::solver::{Settings, SettingsBuilder, Solver};

/// How often the waiting thread looks for a Python signal (Ctrl-C) while a solve runs.
const TICK: Duration = Duration::from_millis(50);

/// The keyword arguments every solve takes; `None` is the library's default.
struct Options<'a, 'py> {
    time_limit: Option<&'a Bound<'py, PyAny>>,
    seed: Option<u64>,
    restarts: Option<usize>,
    max_iterations: Option<u64>,
    max_nodes: Option<u64>,
    objective: Option<&'a str>,
    params: Option<&'a Bound<'py, PyDict>>,
}

impl Options<'_, '_> {
    /// The solver called `algorithm` and these settings for it, built and checked by the
    /// library's `SettingsBuilder`; `threads` is the solve's own (restarts, portfolio).
    fn settings(
        &self,
        algorithm: &str,
        threads: Option<usize>,
    ) -> PyResult<(&'static dyn Solver, Settings)> {
        let solver = marrt::algorithms::find(algorithm).map_err(value_error)?;
        let mut b = SettingsBuilder {
            time_limit: self.time_limit.map(time_limit).transpose()?,
            seed: self.seed,
            max_iterations: self.max_iterations,
            max_nodes: self.max_nodes,
            restarts: self.restarts,
            threads,
            objective: self
                .objective
                .map(|o| {
                    o.parse()
                        .map_err(|e| PyValueError::new_err(format!("objective: {e}")))
                })
                .transpose()?,
            params: Vec::new(),
        };
        if let Some(params) = self.params {
            for (k, v) in params.iter() {
                let name: String = k
                    .extract()
                    .map_err(|_| PyValueError::new_err("params: names must be strings"))?;
                b.param_value(&name, &param_value(&v)?)
                    .map_err(value_error)?;
            }
        }
        let settings = b.build(solver).map_err(value_error)?;
        Ok((solver, settings))
    }
}

/// A time limit in seconds (a number) or as the command line writes it (`"250ms"`), read
/// by the command line's parser. A bare number above an hour gets the command line's
/// warning (milliseconds meant?) as a Python `UserWarning` at the caller's line; a filter
/// that turns warnings into errors makes it one.
fn time_limit(obj: &Bound<'_, PyAny>) -> PyResult<Duration> {
    let text = if obj.is_instance_of::<PyString>() {
        obj.extract::<String>()?
    } else if obj.is_instance_of::<PyInt>() || obj.is_instance_of::<PyFloat>() {
        obj.extract::<f64>()?.to_string()
    } else {
        return Err(PyValueError::new_err(
            "time_limit: must be seconds (a number) or a duration such as \"250ms\"",
        ));
    };
    let limit = marrt::units::parse_duration(&text)
        .map_err(|e| PyValueError::new_err(format!("time_limit: {e}")))?;
    if let Some(warning) = marrt::units::bare_seconds_warning(&text) {
        let py = obj.py();
        let message = CString::new(format!("time_limit: {warning}"))
            .map_err(|_| PyValueError::new_err("time_limit: contains a NUL character"))?;
        // Stack level 1 from a native function: the Python line that called it.
        PyErr::warn(py, &py.get_type::<PyUserWarning>(), &message, 1)?;
    }
    Ok(limit)
}

/// A parameter's value as a job file would give it: a string, number or boolean. Anything
/// else becomes a JSON value the builder refuses with its own message; a number JSON cannot
/// hold (NaN, infinity) becomes its text, which the parameter's check refuses.
fn param_value(v: &Bound<'_, PyAny>) -> PyResult<Value> {
    Ok(if v.is_instance_of::<PyBool>() {
        Value::Bool(v.extract()?)
    } else if v.is_instance_of::<PyInt>() {
        match v.extract::<i64>() {
            Ok(i) => Value::from(i),
            Err(_) => Value::String(v.str()?.to_string()),
        }
    } else if v.is_instance_of::<PyFloat>() {
        let f: f64 = v.extract()?;
        serde_json::Number::from_f64(f).map_or_else(|| Value::String(f.to_string()), Value::Number)
    } else if v.is_instance_of::<PyString>() {
        Value::String(v.extract()?)
    } else {
        Value::Null
    })
}

/// Runs `work` on a thread of its own while this thread waits with the GIL released,
/// looking for a Python signal every [`TICK`]. When a signal handler raises (Ctrl-C's
/// `KeyboardInterrupt`), `cancel` is called, `work` is waited for — it ends within a tick of
/// its cancel flag — and the exception is raised; the interpreter stays usable.
fn wait<T: Send>(
    py: Python<'_>,
    cancel: &(dyn Fn() + Sync),
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    let slot: Mutex<Option<std::thread::Result<T>>> = Mutex::new(None);
    let filled = Condvar::new();
    std::thread::scope(|s| {
        s.spawn(|| {
            let out = catch_unwind(AssertUnwindSafe(work));
            *slot.lock().unwrap_or_else(PoisonError::into_inner) = Some(out);
            filled.notify_all();
        });
        let mut raised: Option<PyErr> = None;
        let out = loop {
            let done = py.detach(|| {
                let guard = slot.lock().unwrap_or_else(PoisonError::into_inner);
                let (mut guard, _) = filled
                    .wait_timeout_while(guard, TICK, |v| v.is_none())
                    .unwrap_or_else(PoisonError::into_inner);
                guard.take()
            });
            if let Some(out) = done {
                break out;
            }
            if raised.is_none()
                && let Err(e) = py.check_signals()
            {
                cancel();
                raised = Some(e);
            }
        };
        if let Some(e) = raised {
            return Err(e);
        }
        out.map_err(panicked)
    })
}

/// A panic that escaped the library (which contains a solver's own) as a `RuntimeError`.
fn panicked(panic: Box<dyn std::any::Any + Send>) -> PyErr {
    let what = panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_default();
    PyRuntimeError::new_err(format!("internal error: {what}"))
}

/// Solves `problem` with the registered solver `algorithm` and returns its checked result
/// line. The GIL is released while it runs; Ctrl-C cancels it and raises `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (
    problem, algorithm = "auto", *, time_limit = None, seed = None, threads = None,
    restarts = None, max_iterations = None, max_nodes = None, objective = None, params = None
))]
#[allow(clippy::too_many_arguments)] // Python's keyword arguments, one per setting.
pub fn solve<'py>(
    py: Python<'py>,
    problem: &Problem,
    algorithm: &str,
    time_limit: Option<&Bound<'py, PyAny>>,
    seed: Option<u64>,
    threads: Option<usize>,
    restarts: Option<usize>,
    max_iterations: Option<u64>,
    max_nodes: Option<u64>,
    objective: Option<&str>,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<SolveResult> {
    let options = Options {
        time_limit,
        seed,
        restarts,
        max_iterations,
        max_nodes,
        objective,
        params,
    };
    let (solver, settings) = options.settings(algorithm, threads)?;
    let problem = problem.problem();
    let run = |cancel| marrt::solver::solve_with_cancel(problem, solver, &settings, cancel);
    #[cfg(target_os = "linux")]
    if let Some(out) = crate::sigint::solve_here(py, run) {
        return Ok(SolveResult(out?.map_err(panicked)?));
    }
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = cancel.clone();
    let r = wait(py, &|| cancel.store(true, Ordering::SeqCst), move || {
        run(flag)
    })?;
    Ok(SolveResult(r))
}

/// Solves every problem with the same solver and settings on the batch engine's thread pool
/// (`threads` threads, all cores when 0 or `None`) and returns one result per problem, in
/// order. `parallel` is the engine's mode: `instances`, `restarts` or `auto`.
#[pyfunction]
#[pyo3(signature = (
    problems, algorithm = "auto", *, time_limit = None, seed = None, threads = None,
    parallel = "auto", restarts = None, max_iterations = None, max_nodes = None,
    objective = None, params = None
))]
#[allow(clippy::too_many_arguments)] // Python's keyword arguments, one per setting.
pub fn solve_many<'py>(
    py: Python<'py>,
    problems: &Bound<'py, PyAny>,
    algorithm: &str,
    time_limit: Option<&Bound<'py, PyAny>>,
    seed: Option<u64>,
    threads: Option<usize>,
    parallel: &str,
    restarts: Option<usize>,
    max_iterations: Option<u64>,
    max_nodes: Option<u64>,
    objective: Option<&str>,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Vec<SolveResult>> {
    let options = Options {
        time_limit,
        seed,
        restarts,
        max_iterations,
        max_nodes,
        objective,
        params,
    };
    let (_, settings) = options.settings(algorithm, None)?;
    let parallel: Parallel = parallel
        .parse()
        .map_err(|e| PyValueError::new_err(format!("parallel: {e}")))?;
    let mut tasks = Vec::new();
    for (i, p) in problems
        .try_iter()
        .map_err(|_| PyValueError::new_err("problems: must be a sequence of marrt.Problem"))?
        .enumerate()
    {
        let p = p?;
        let p = p.cast::<Problem>().map_err(|_| {
            PyValueError::new_err(format!("problems[{i}]: must be a marrt.Problem"))
        })?;
        let mut task = Task::new(
            Source::prepared(p.get().problem().clone()),
            algorithm,
            None,
            settings.clone(),
        );
        // Positions: unique however often a problem is listed, and where its result goes.
        task.key = i.to_string();
        tasks.push(task);
    }
    let n = tasks.len();
    let slots: Mutex<Vec<Option<marrt::SolveResult>>> = Mutex::new(vec![None; n]);
    let interrupt = Interrupt::new();
    let ran = wait(py, &|| interrupt.raise(2), || {
        execute_with(
            tasks,
            threads.unwrap_or(0),
            parallel,
            &interrupt,
            |task, mut r| {
                r.key = None;
                let i: usize = task.key.parse().expect("keys are positions");
                slots.lock().unwrap_or_else(PoisonError::into_inner)[i] = Some(r);
                true
            },
        )
    })?;
    ran.map_err(value_error)?;
    slots
        .into_inner()
        .unwrap_or_else(PoisonError::into_inner)
        .into_iter()
        .map(|r| {
            r.map(SolveResult).ok_or_else(|| {
                PyRuntimeError::new_err("internal error: the engine dropped a result")
            })
        })
        .collect()
}
