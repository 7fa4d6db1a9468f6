//! The two experiment protocols as library calls: the paper's evaluation ([`paper`]) and the
//! scale experiment on Moving AI maps ([`scale`]).
//!
//! A protocol turns a typed configuration into [`Task`]s and runs them through the batch
//! engine into `results.jsonl` in one directory, then writes its report beside them. Each is
//! two steps, so that a front end can say what is about to run before it runs: `plan` checks
//! the configuration and builds every task (and, for the paper's, decides whether earlier
//! results in the directory are reused); [`Prepared`] then runs. Progress during the run is
//! the engine's ([`Progress`]); nothing else is printed — the outcome is returned.

pub mod paper;
pub mod scale;

use std::path::{Path, PathBuf};
use std::time::Duration;

use crate::engine::{
    BatchOptions, BatchSummary, EngineError, Parallel, Progress, Shard, Task, read_results,
    run_batch,
};
use crate::format::SolveResult;
use crate::solver::{SettingsBuilder, SolveError};

/// Why an experiment could not run (a task that fails is an error line, not this).
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// A configuration field is out of range or names something that does not exist.
    #[error("{field}: {message}")]
    Invalid {
        /// The configuration field (`per_cell`, `algorithms`, …).
        field: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// The settings of an algorithm were refused by its solver.
    #[error(transparent)]
    Settings(#[from] SolveError),
    /// The directory holds results of different settings.
    #[error(
        "{} holds results of other settings: {}; pass --out DIR for a separate run, or remove {}",
        dir.display(), differences.join(", "), dir.display()
    )]
    OtherSettings {
        /// The experiment's directory.
        dir: PathBuf,
        /// Each setting that differs: `name now (the results there have then)`.
        differences: Vec<String>,
    },
    /// The directory holds results whose settings were not recorded.
    #[error(
        "{} holds results of unrecorded settings: pass --resume to finish that run with these \
         settings, or --out DIR for a separate run",
        .0.display()
    )]
    UnrecordedSettings(PathBuf),
    /// A file or directory could not be read or written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// The batch engine could not run.
    #[error(transparent)]
    Engine(#[from] EngineError),
}

impl ExperimentError {
    fn invalid(field: &'static str, message: impl Into<String>) -> ExperimentError {
        ExperimentError::Invalid {
            field,
            message: message.into(),
        }
    }

    fn io(path: &Path, what: &str, e: impl std::fmt::Display) -> ExperimentError {
        ExperimentError::Io {
            path: path.to_path_buf(),
            message: format!("{what}: {e}"),
        }
    }
}

/// Where an experiment writes and how it spends the machine: what both protocols share.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// The directory of `results.jsonl` and the report (created if missing).
    pub out: PathBuf,
    /// Threads (0 = all cores); each solve runs on one.
    pub threads: usize,
    /// Finish an interrupted run: skip the tasks `results.jsonl` already holds.
    pub resume: bool,
    /// Run only this share of the tasks (the shards' results together are the whole run).
    pub shard: Option<Shard>,
    /// The engine's progress line on stderr.
    pub progress: Progress,
}

impl RunOptions {
    /// All cores, no resume, no shard, automatic progress, into `out`.
    pub fn new(out: impl Into<PathBuf>) -> RunOptions {
        RunOptions {
            out: out.into(),
            threads: 0,
            resume: false,
            shard: None,
            progress: Progress::Auto,
        }
    }

    /// The results file in the directory.
    pub fn results_path(&self) -> PathBuf {
        self.out.join("results.jsonl")
    }
}

/// An experiment's tasks, ready to run.
#[derive(Debug)]
pub struct Prepared {
    /// The experiment's directory.
    pub dir: PathBuf,
    /// Every task of the whole run, in instance-major order.
    pub tasks: Vec<Task>,
    /// How they run: into the directory's `results.jsonl`, one thread per solve.
    pub batch: BatchOptions,
    /// The limit of every solve.
    pub time_limit: Duration,
}

impl Prepared {
    /// The number of threads the run uses (`0` resolved to the machine's cores).
    pub fn threads(&self) -> usize {
        crate::engine::resolve_threads(self.batch.threads)
    }

    /// The solves this run's shard holds, about (a shard's share of the tasks is split by a
    /// hash, so it is known only when run).
    pub fn shard_solves(&self) -> f64 {
        let share = self.batch.shard.map_or(1.0, |s| 1.0 / s.count as f64);
        self.tasks.len() as f64 * share
    }

    /// The run's longest duration, about: every solve of the shard to its limit, on every
    /// thread.
    pub fn worst_case(&self) -> Duration {
        self.time_limit
            .mul_f64(self.shard_solves() / self.threads() as f64)
    }

    /// Runs the batch, then reads the whole results file back — unless the run was
    /// interrupted (then its results are partial and `None`).
    fn run(self) -> Result<(BatchSummary, Option<Vec<SolveResult>>), ExperimentError> {
        let out = self.batch.out.clone();
        let summary = run_batch(self.tasks, &self.batch)?;
        if summary.interrupted.is_some() {
            return Ok((summary, None));
        }
        let results = read_results(&out)?;
        Ok((summary, Some(results)))
    }
}

/// The tasks of `sources` × `algorithms`, instance-major (a killed run has whole instances
/// done, and each instance is built once for all its algorithms while it is cached), each
/// solve's settings built for its solver: `limit`, `seed`, one thread.
fn prepare(
    sources: &[crate::engine::Source],
    algorithms: &[String],
    limit: Duration,
    seed: u64,
    run: &RunOptions,
) -> Result<Prepared, ExperimentError> {
    check_algorithms(algorithms)?;
    let builder = SettingsBuilder {
        time_limit: Some(limit),
        seed: Some(seed),
        threads: Some(1),
        ..SettingsBuilder::default()
    };
    let settings = algorithms
        .iter()
        .map(|a| {
            let solver = crate::algorithms::find(a)?;
            Ok((a, builder.build(solver)?))
        })
        .collect::<Result<Vec<_>, SolveError>>()?;
    let mut tasks = Vec::with_capacity(sources.len() * algorithms.len());
    for src in sources {
        for (alg, s) in &settings {
            tasks.push(Task::new(src.clone(), alg.as_str(), None, s.clone()));
        }
    }
    std::fs::create_dir_all(&run.out)
        .map_err(|e| ExperimentError::io(&run.out, "cannot create the directory", e))?;
    let batch = BatchOptions {
        threads: run.threads,
        parallel: Parallel::Instances,
        resume: run.resume,
        wait: false,
        shard: run.shard,
        progress: run.progress,
        ..BatchOptions::new(run.results_path())
    };
    Ok(Prepared {
        dir: run.out.clone(),
        tasks,
        batch,
        time_limit: limit,
    })
}

/// At least one algorithm, each registered; the unregistered ones are named together.
fn check_algorithms(algorithms: &[String]) -> Result<(), ExperimentError> {
    if algorithms.is_empty() {
        return Err(ExperimentError::invalid("algorithms", "name at least one"));
    }
    let missing: Vec<&str> = algorithms
        .iter()
        .map(String::as_str)
        .filter(|a| crate::algorithms::find(a).is_err())
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    Err(ExperimentError::invalid(
        "algorithms",
        format!(
            "not registered in this build: {} (registered: {})",
            missing.join(", "),
            crate::algorithms::names().join(", ")
        ),
    ))
}
