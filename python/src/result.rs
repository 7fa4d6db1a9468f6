//! `marrt.SolveResult`: one result line (the library's `SolveResult`), its fields as Python
//! values, and `to_json()`, the line exactly as the command line writes it.

use pyo3::prelude::*;
use pyo3::types::PyBytes;

/// The result of one solve: the command line's result line, field by field.
#[pyclass(module = "marrt", name = "SolveResult", frozen)]
pub struct SolveResult(pub marrt::SolveResult);

#[pymethods]
impl SolveResult {
    /// How the solve ended: `solved`, `timeout`, `infeasible` or `error`.
    #[getter]
    fn status(&self) -> &'static str {
        self.0.status.as_str()
    }

    /// True only when the cost is proved optimal.
    #[getter]
    fn optimal(&self) -> bool {
        self.0.optimal
    }

    /// The paper's cost of the plan (time agents spend away from their goals).
    #[getter]
    fn cost(&self) -> Option<u64> {
        self.0.cost
    }

    /// The classic sum of costs of the plan.
    #[getter]
    fn soc(&self) -> Option<u64> {
        self.0.soc
    }

    /// The plan's makespan.
    #[getter]
    fn makespan(&self) -> Option<u64> {
        self.0.makespan
    }

    /// The lower bound on the cost.
    #[getter]
    fn lower_bound(&self) -> Option<u64> {
        self.0.lower_bound
    }

    /// The cost of the first plan found.
    #[getter]
    fn first_cost(&self) -> Option<u64> {
        self.0.first_cost
    }

    /// When the first plan was found, ms after the solve began.
    #[getter]
    fn first_solution_ms(&self) -> Option<f64> {
        self.0.first_solution_ms
    }

    /// When the returned plan was found.
    #[getter]
    fn best_solution_ms(&self) -> Option<f64> {
        self.0.best_solution_ms
    }

    /// The whole solve's time in ms.
    #[getter]
    fn time_ms(&self) -> f64 {
        self.0.time_ms
    }

    /// The plan: per agent, its cells `(x, y)` at t = 0, 1, … up to its arrival; `None`
    /// without a plan.
    #[getter]
    fn paths(&self) -> Option<Vec<Vec<(i64, i64)>>> {
        self.0.paths.as_ref().map(|paths| {
            paths
                .iter()
                .map(|p| p.iter().map(|&[x, y]| (x, y)).collect())
                .collect()
        })
    }

    /// The plan as a numpy array of shape agents × steps × 2 (`[..., 0]` is x), each path
    /// padded by waiting at its goal to the makespan; `None` without a plan. Needs numpy.
    fn paths_array<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let Some(paths) = &self.0.paths else {
            return Ok(None);
        };
        let steps = paths.iter().map(Vec::len).max().unwrap_or(0);
        let mut flat: Vec<u8> = Vec::with_capacity(paths.len() * steps * 16);
        for p in paths {
            for t in 0..steps {
                // A path is never empty: it holds at least the start.
                let [x, y] = p[t.min(p.len() - 1)];
                flat.extend_from_slice(&x.to_ne_bytes());
                flat.extend_from_slice(&y.to_ne_bytes());
            }
        }
        let numpy = py.import("numpy")?;
        let array = numpy
            .call_method1("frombuffer", (PyBytes::new(py, &flat), "int64"))?
            .call_method1("reshape", ((paths.len(), steps, 2),))?
            // A copy owns its memory and is writable, unlike a view of the bytes.
            .call_method0("copy")?;
        Ok(Some(array))
    }

    /// Every improvement `(ms, cost)`, cost strictly falling.
    #[getter]
    fn trace(&self) -> Vec<(f64, u64)> {
        self.0.trace.clone()
    }

    /// The solver's settings and counters (the result line's `stats`).
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::Value::Object(self.0.stats.clone()).to_string();
        py.import("json")?.call_method1("loads", (text,))
    }

    /// What went wrong, for status `error`.
    #[getter]
    fn error(&self) -> Option<&str> {
        self.0.error.as_deref()
    }

    /// The instance's name.
    #[getter]
    fn name(&self) -> &str {
        &self.0.name
    }

    /// The solver's name.
    #[getter]
    fn algorithm(&self) -> &str {
        &self.0.algorithm
    }

    /// The master seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.0.seed
    }

    /// The number of agents.
    #[getter]
    fn num_agents(&self) -> Option<usize> {
        self.0.num_agents
    }

    /// The result line, as the command line writes it (compact JSON, no newline).
    fn to_json(&self) -> String {
        self.0.to_json_line()
    }

    fn __repr__(&self) -> String {
        let r = &self.0;
        let cost = r.cost.map_or_else(|| "None".to_owned(), |c| c.to_string());
        format!(
            "SolveResult(name={:?}, algorithm={:?}, status={:?}, cost={cost}, time_ms={})",
            r.name,
            r.algorithm,
            r.status.as_str(),
            r.time_ms
        )
    }
}
