//! The settings of one solve, and the one builder that turns what a user wrote (command-line
//! flags, a job file's configuration, a stream line) into checked settings.

use std::collections::BTreeMap;
use std::time::Duration;

use serde_json::{Map, Value};

use super::stats::{SettingsStats, merge};
use super::{SolveError, Solver, check_settings};
use crate::model::Objective;
use crate::units::round_ms;

/// The settings of one solve. Algorithm-specific parameters live in `params` as text, each
/// declared by its solver ([`super::Declaration::params`]) and read through its declaration
/// ([`super::Param::read`]). The limits are explained in [`super::termination`].
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// The wall-clock limit of the whole solve.
    pub time_limit: Duration,
    /// The master seed of every random choice.
    pub seed: u64,
    /// Stop a search after this many iterations (sampling solvers) or expansions (searches);
    /// see [`super::termination`].
    pub max_iterations: Option<u64>,
    /// Stop a search when it holds this many nodes (a memory cap), ending the run with the
    /// best plan so far; see [`super::termination`].
    pub max_nodes: Option<u64>,
    /// Independent seeded restarts of a randomised solver, run in parallel; at least 1.
    pub restarts: usize,
    /// Threads a single solve may use (restarts, portfolio members). 0 means all cores.
    pub threads: usize,
    /// What to minimise.
    pub objective: Objective,
    /// Algorithm-specific parameters, `name → text`.
    pub params: BTreeMap<String, String>,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            time_limit: Duration::from_secs(5),
            seed: 1,
            max_iterations: None,
            max_nodes: None,
            restarts: 1,
            threads: 1,
            objective: Objective::Cost,
            params: BTreeMap::new(),
        }
    }
}

impl Settings {
    /// The settings as `stats` entries: [`SettingsStats`] and each parameter given, as
    /// given (solvers add their own).
    pub fn to_stats(&self) -> Map<String, Value> {
        let mut m = Map::new();
        let common = SettingsStats {
            time_limit_ms: round_ms(self.time_limit.as_secs_f64() * 1e3),
            max_iterations: self.max_iterations,
            max_nodes: self.max_nodes,
            restarts: self.restarts,
            objective: self.objective.name(),
        };
        merge(&mut m, &common);
        for (k, v) in &self.params {
            m.insert(k.clone(), v.clone().into());
        }
        m
    }
}

/// Settings as a user writes them, every field optional: the one place where a front end's
/// input becomes [`Settings`], so the command line, job files and stream lines apply the same
/// defaults (those of [`Settings::default`], for every field left out) and the same rules
/// ([`check_settings`]: parameters the solver declares, each with a value it accepts, an
/// objective it minimises, `restarts` and `max_nodes` at least 1).
#[derive(Clone, Debug, Default)]
pub struct SettingsBuilder {
    /// The wall-clock limit.
    pub time_limit: Option<Duration>,
    /// The master seed.
    pub seed: Option<u64>,
    /// The iteration cap.
    pub max_iterations: Option<u64>,
    /// The node cap.
    pub max_nodes: Option<u64>,
    /// Restarts (0 is an error).
    pub restarts: Option<usize>,
    /// Threads (0 = all cores).
    pub threads: Option<usize>,
    /// The objective.
    pub objective: Option<Objective>,
    /// Parameters `name → text`, in the order given; a later one replaces an earlier one.
    pub params: Vec<(String, String)>,
}

/// A builder holding every field of `settings`: settings already built, to change a few
/// fields of (a stream line's seed) and build again, checked for another solver maybe.
impl From<&Settings> for SettingsBuilder {
    fn from(s: &Settings) -> SettingsBuilder {
        SettingsBuilder {
            time_limit: Some(s.time_limit),
            seed: Some(s.seed),
            max_iterations: s.max_iterations,
            max_nodes: s.max_nodes,
            restarts: Some(s.restarts),
            threads: Some(s.threads),
            objective: Some(s.objective),
            params: s
                .params
                .iter()
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect(),
        }
    }
}

impl SettingsBuilder {
    /// Adds parameter `name = value`.
    pub fn param(&mut self, name: impl Into<String>, value: impl Into<String>) -> &mut Self {
        self.params.push((name.into(), value.into()));
        self
    }

    /// Adds parameter `name` with a JSON value, as job files and stream lines give them: a
    /// string, or a number or boolean written as JSON writes it.
    pub fn param_value(&mut self, name: &str, value: &Value) -> Result<&mut Self, SolveError> {
        let text = match value {
            Value::String(t) => t.clone(),
            Value::Number(_) | Value::Bool(_) => value.to_string(),
            _ => {
                return Err(SolveError::Settings(format!(
                    "params.{name}: must be a string, number or boolean"
                )));
            }
        };
        Ok(self.param(name, text))
    }

    /// Adds a parameter written `NAME=VALUE`.
    pub fn param_assignment(&mut self, text: &str) -> Result<&mut Self, SolveError> {
        let Some((k, v)) = text.split_once('=') else {
            return Err(SolveError::Settings(format!(
                "parameter `{text}`: write NAME=VALUE"
            )));
        };
        Ok(self.param(k.trim(), v.trim()))
    }

    /// The settings for `solver`, checked: every rule is applied here, whatever the front end.
    pub fn build(&self, solver: &dyn Solver) -> Result<Settings, SolveError> {
        let d = Settings::default();
        let s = Settings {
            time_limit: self.time_limit.unwrap_or(d.time_limit),
            seed: self.seed.unwrap_or(d.seed),
            max_iterations: self.max_iterations.or(d.max_iterations),
            max_nodes: self.max_nodes.or(d.max_nodes),
            restarts: self.restarts.unwrap_or(d.restarts),
            threads: self.threads.unwrap_or(d.threads),
            objective: self.objective.unwrap_or(d.objective),
            params: self.params.iter().cloned().collect(),
        };
        check_settings(solver, &s)?;
        Ok(s)
    }
}
