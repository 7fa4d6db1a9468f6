//! `marrt.Problem`: an instance with its derived tables (the library's `Problem`), made by
//! the library's readers — Moving AI files, instance JSON files, or an obstacle array and cell
//! lists read as an instance object — so that every check and message is theirs.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;
use serde_json::{Value, json};

use crate::convert::{cells, obstacle_rows, value_error};
use marrt::format::instance_json::instance_from_value;
use marrt::format::{ReadOptions, instance_to_json_line};

/// A cooperative pathfinding problem: a grid, the agents' starts and goals, the separation,
/// and the tables every solve of it shares (they grow as solves read them).
#[pyclass(module = "marrt", name = "Problem", frozen)]
pub struct Problem(Arc<marrt::Problem>);

impl Problem {
    /// The library's problem, shared.
    pub fn problem(&self) -> &Arc<marrt::Problem> {
        &self.0
    }

    fn new(instance: marrt::Instance) -> Problem {
        Problem(Arc::new(marrt::Problem::new(instance)))
    }
}

#[pymethods]
impl Problem {
    /// The first `agents` agents of a Moving AI scenario on its map.
    #[staticmethod]
    #[pyo3(signature = (map, scen, agents, separation = marrt::model::DEFAULT_SEPARATION))]
    fn from_movingai(
        map: PathBuf,
        scen: PathBuf,
        agents: usize,
        separation: f64,
    ) -> PyResult<Self> {
        marrt::load_scenario(&map, &scen, agents, separation)
            .map(Problem::new)
            .map_err(value_error)
    }

    /// An instance JSON file (the command line's instance format); `separation` overrides
    /// the file's own.
    #[staticmethod]
    #[pyo3(signature = (path, separation = None))]
    fn load(path: PathBuf, separation: Option<f64>) -> PyResult<Self> {
        marrt::load_instance(&path, separation)
            .map(Problem::new)
            .map_err(value_error)
    }

    /// A grid given as a 2-D array of obstacles indexed `[y, x]` (true: blocked), and the
    /// agents' starts and goals as cells `(x, y)`. Read as an instance object named `name`,
    /// so errors name it and the field: `grid: agents[1].goal: [6, 4] is a blocked cell`.
    #[staticmethod]
    #[pyo3(signature = (obstacles, starts, goals, separation = marrt::model::DEFAULT_SEPARATION, name = "grid"))]
    fn from_grid(
        obstacles: &Bound<'_, PyAny>,
        starts: &Bound<'_, PyAny>,
        goals: &Bound<'_, PyAny>,
        separation: f64,
        name: &str,
    ) -> PyResult<Self> {
        let rows = obstacle_rows(obstacles)?;
        let starts = cells(starts, "starts")?;
        let goals = cells(goals, "goals")?;
        if starts.len() != goals.len() {
            return Err(value_error(format!(
                "{name}: {} starts but {} goals: give one of each per agent",
                starts.len(),
                goals.len()
            )));
        }
        let agents: Vec<Value> = starts
            .iter()
            .zip(&goals)
            .map(|(s, g)| json!({"start": s, "goal": g}))
            .collect();
        let object = json!({"name": name, "map": rows, "agents": agents});
        let opts = ReadOptions {
            source: name.to_owned(),
            base_dir: None,
            default_name: name.to_owned(),
            // Given as a number, not through JSON, which has no NaN: the instance's own check
            // refuses a bad one.
            separation_override: Some(separation),
            extra_fields: vec![],
        };
        instance_from_value(&object, &opts)
            .map(Problem::new)
            .map_err(value_error)
    }

    /// The instance's name.
    #[getter]
    fn name(&self) -> &str {
        self.0.instance().name()
    }

    /// The number of agents.
    #[getter]
    fn num_agents(&self) -> usize {
        self.0.num_agents()
    }

    /// The grid's width (columns, x).
    #[getter]
    fn width(&self) -> u32 {
        self.0.grid().width()
    }

    /// The grid's height (rows, y).
    #[getter]
    fn height(&self) -> u32 {
        self.0.grid().height()
    }

    /// The separation the plans keep.
    #[getter]
    fn separation(&self) -> f64 {
        self.0.instance().separation()
    }

    /// Each agent's start `(x, y)`.
    #[getter]
    fn starts(&self) -> Vec<(u32, u32)> {
        (0..self.0.num_agents())
            .map(|i| self.0.grid().xy(self.0.start(i)))
            .collect()
    }

    /// Each agent's goal `(x, y)`.
    #[getter]
    fn goals(&self) -> Vec<(u32, u32)> {
        (0..self.0.num_agents())
            .map(|i| self.0.grid().xy(self.0.goal(i)))
            .collect()
    }

    /// The grid's rows, top first, `.` free and `@` blocked.
    #[getter]
    fn map(&self) -> Vec<String> {
        self.0.grid().to_rows()
    }

    /// The lower bound on the cost (`None` when some goal is unreachable).
    fn lower_bound(&self, py: Python<'_>) -> Option<u64> {
        let problem = &self.0;
        py.detach(|| problem.lower_bound())
    }

    /// The instance as one line of instance JSON (the command line's format).
    fn to_json(&self) -> String {
        instance_to_json_line(self.0.instance())
    }

    fn __repr__(&self) -> String {
        format!(
            "Problem(name={:?}, agents={}, grid={}x{}, separation={})",
            self.name(),
            self.num_agents(),
            self.width(),
            self.height(),
            self.separation()
        )
    }
}
