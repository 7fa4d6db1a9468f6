//! The paper's evaluation re-run: generate its instance set, solve it with every algorithm
//! through the batch engine, write the report and draw one solution.
//!
//! ```no_run
//! use marrt::experiment::RunOptions;
//! use marrt::experiment::paper::{PaperConfig, Preset, plan};
//!
//! let mut config = PaperConfig::new(Preset::QUICK, 1, RunOptions::new("experiment"));
//! config.algorithms = Some(vec!["pp".into(), "ismarrt".into()]);
//! let prepared = plan(&config)?;
//! println!("{} solves, at most {:?}", prepared.run.tasks.len(), prepared.run.worst_case());
//! let outcome = prepared.execute()?;
//! if let Some(analysis) = &outcome.report {
//!     println!("{}", marrt::report::table::terminal(&analysis.summary));
//! }
//! # Ok::<(), marrt::experiment::ExperimentError>(())
//! ```

use std::path::{Path, PathBuf};
use std::time::Duration;

use serde_json::Value;

use super::{ExperimentError, Prepared, RunOptions};
use crate::engine::{BatchSummary, Source};
use crate::format::instance_json::instance_to_json_pretty;
use crate::format::{SolveResult, Status};
use crate::generate::SetSpec;
use crate::report::render::{RenderOptions, render_svg};
use crate::report::summary::{Analysis, ReportOptions, line_shape};

/// The algorithms of the paper's comparison, the default of [`PaperConfig::algorithms`].
pub const PAPER_ALGORITHMS: [&str; 4] = ["ja", "oa", "marrt", "ismarrt"];

/// A size of the experiment: instances per (grid size, agents) cell and each solve's limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Preset {
    /// Instances per cell.
    pub per_cell: usize,
    /// The limit of each solve.
    pub time_limit: Duration,
}

impl Preset {
    /// Every (size, agents) cell of the paper once, 1 s each: 50 instances. Its worst case —
    /// every solve of the four algorithms running to its limit — is 50 × 4 × 1 s / 2 threads
    /// = 100 s on 2 cores.
    pub const QUICK: Preset = Preset {
        per_cell: 1,
        time_limit: Duration::from_secs(1),
    };

    /// The paper's: 120 instances per cell (6000), 5 s each.
    pub const PAPER: Preset = Preset {
        per_cell: 120,
        time_limit: Duration::from_secs(5),
    };
}

/// What the paper's experiment runs.
#[derive(Clone, Debug)]
pub struct PaperConfig {
    /// Instances per (grid size, agents) cell; at least 1.
    pub per_cell: usize,
    /// The limit of each solve.
    pub time_limit: Duration,
    /// Registered algorithm names; `None` is [`PAPER_ALGORITHMS`] (and is recorded as such).
    pub algorithms: Option<Vec<String>>,
    /// Square grid sides (`None`: the paper's).
    pub sizes: Option<Vec<u32>>,
    /// Numbers of agents (`None`: the paper's 1 to 10).
    pub agents: Option<Vec<usize>>,
    /// The master seed of the instance set and of every solver.
    pub seed: u64,
    /// Where it writes and how it runs.
    pub run: RunOptions,
}

impl PaperConfig {
    /// The paper's set and algorithms at `preset`'s size.
    pub fn new(preset: Preset, seed: u64, run: RunOptions) -> PaperConfig {
        PaperConfig {
            per_cell: preset.per_cell,
            time_limit: preset.time_limit,
            algorithms: None,
            sizes: None,
            agents: None,
            seed,
            run,
        }
    }

    /// The algorithms it runs.
    pub fn algorithm_names(&self) -> Vec<String> {
        self.algorithms
            .clone()
            .unwrap_or_else(|| PAPER_ALGORITHMS.map(String::from).to_vec())
    }
}

/// The experiment, checked and ready to run.
#[derive(Debug)]
pub struct PaperPlan {
    /// Its tasks and how they run.
    pub run: Prepared,
    /// Instances in the set.
    pub instances: usize,
    /// The algorithms, in the order of the tasks.
    pub algorithms: Vec<String>,
    /// Whether the directory held finished results of the same settings, which this run
    /// reuses (solving only what they lack).
    pub reused: bool,
    sources: Vec<Source>,
}

/// The solution [`PaperPlan::execute`] drew.
#[derive(Clone, Debug, PartialEq)]
pub struct Example {
    /// The instance's name.
    pub name: String,
    /// The algorithm whose plan it is.
    pub algorithm: String,
    /// The instance file written.
    pub instance: PathBuf,
    /// The animated SVG written.
    pub svg: PathBuf,
}

/// What a run of the experiment did and wrote.
#[derive(Debug)]
pub struct PaperOutcome {
    /// The results file.
    pub results: PathBuf,
    /// What the batch did.
    pub batch: BatchSummary,
    /// The report written beside the results ([`crate::report::REPORT_FILES`]); `None` when
    /// the run was interrupted (a partial run gets no report).
    pub report: Option<Analysis>,
    /// The solution drawn: the most agents, then the largest grid.
    pub example: Option<Example>,
}

/// Checks `config`, builds the instance set and every task, and decides whether the directory's
/// results are reused: a rerun of the same settings reuses what is finished, other settings are
/// refused (naming what differs). The settings are recorded in `settings.json` for the next
/// run.
pub fn plan(config: &PaperConfig) -> Result<PaperPlan, ExperimentError> {
    let algorithms = config.algorithm_names();
    if config.per_cell == 0 {
        return Err(ExperimentError::invalid("per_cell", "must be at least 1"));
    }
    let mut spec = SetSpec::paper(config.per_cell, config.seed);
    if let Some(s) = &config.sizes {
        spec.sizes = s.clone();
    }
    if let Some(a) = &config.agents {
        spec.agents = a.clone();
    }
    let sources = Source::generated_set(spec.clone());
    let mut run = super::prepare(
        &sources,
        &algorithms,
        config.time_limit,
        config.seed,
        &config.run,
    )?;
    let (resume, reused) = reuse_or_refuse(config, &spec)?;
    run.batch.resume = resume;
    Ok(PaperPlan {
        run,
        instances: sources.len(),
        algorithms,
        reused,
        sources,
    })
}

impl PaperPlan {
    /// Runs the batch, then writes the report and the example drawing from the whole results
    /// file (every shard's own, with `shard`).
    pub fn execute(self) -> Result<PaperOutcome, ExperimentError> {
        let dir = self.run.dir.clone();
        let results_path = self.run.batch.out.clone();
        let (batch, results) = self.run.run()?;
        let Some(results) = results else {
            return Ok(PaperOutcome {
                results: results_path,
                batch,
                report: None,
                example: None,
            });
        };
        let analysis = crate::report::write_report(&results, &dir, &ReportOptions::default())
            .map_err(|e| ExperimentError::io(&dir, "cannot write the report", e))?;
        let example = match example(&results, &self.algorithms) {
            Some(line) => write_example(line, &self.sources, &dir)?,
            None => None,
        };
        Ok(PaperOutcome {
            results: results_path,
            batch,
            report: Some(analysis),
            example,
        })
    }
}

/// The settings that decide an experiment's results, as written to `settings.json` beside
/// them.
fn manifest(config: &PaperConfig, spec: &SetSpec) -> Value {
    serde_json::json!({
        "per_cell": spec.per_cell,
        "sizes": spec.sizes,
        "agents": spec.agents,
        "seed": config.seed,
        "time_limit_ms": config.time_limit.as_secs_f64() * 1e3,
        "algorithms": config.algorithms,
        "shard": config.run.shard.map(|s| s.to_string()),
    })
}

/// Whether to resume into the results file, and whether that reuses a recorded run of the
/// same settings; records the settings.
fn reuse_or_refuse(config: &PaperConfig, spec: &SetSpec) -> Result<(bool, bool), ExperimentError> {
    let dir = &config.run.out;
    let path = dir.join("settings.json");
    let results = config.run.results_path();
    let now = manifest(config, spec);
    let has_results = std::fs::metadata(&results).is_ok_and(|m| m.len() > 0);
    let before: Option<Value> = std::fs::read_to_string(&path)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    let decision = match (has_results, before) {
        (false, _) => (config.run.resume, false),
        (true, Some(before)) if before == now => (true, true),
        (true, Some(before)) => {
            let differences = now
                .as_object()
                .expect("the manifest is an object")
                .iter()
                .filter(|(k, v)| before.get(k.as_str()) != Some(v))
                .map(|(k, v)| {
                    let was = before
                        .get(k.as_str())
                        .map_or("unset".into(), |b| b.to_string());
                    format!("{k} {v} (the results there have {was})")
                })
                .collect();
            return Err(ExperimentError::OtherSettings {
                dir: dir.clone(),
                differences,
            });
        }
        (true, None) if config.run.resume => (true, false),
        (true, None) => return Err(ExperimentError::UnrecordedSettings(results)),
    };
    let text = serde_json::to_string_pretty(&now).expect("a manifest serialises") + "\n";
    std::fs::write(&path, text).map_err(|e| ExperimentError::io(&path, "cannot write", e))?;
    Ok(decision)
}

/// The most interesting solved line to draw: the most agents, then the largest grid; among
/// equals the last of `algorithms` (the paper's strongest comes last), then the first
/// instance by name — never the order of the lines, which is the order the solves finished.
fn example<'a>(results: &'a [SolveResult], algorithms: &[String]) -> Option<&'a SolveResult> {
    results
        .iter()
        .filter(|r| r.status == Status::Solved && r.paths.is_some())
        .max_by_key(|r| {
            let (size, agents) = line_shape(r);
            (
                agents.unwrap_or(0),
                size.map_or(0, |(w, h)| w as u64 * h as u64),
                algorithms.iter().position(|a| *a == r.algorithm),
                std::cmp::Reverse(&r.name),
            )
        })
}

/// Writes `line`'s instance and its animated drawing into `dir`; nothing when the line is not
/// of this experiment's set (a results file shared with other runs).
fn write_example(
    line: &SolveResult,
    sources: &[Source],
    dir: &Path,
) -> Result<Option<Example>, ExperimentError> {
    let Some(src) = sources.iter().find(|s| s.key() == line.name) else {
        return Ok(None);
    };
    let (inst_path, svg_path) = (
        dir.join("example-instance.json"),
        dir.join("example-plan.svg"),
    );
    let problem = src
        .problem()
        .map_err(|e| ExperimentError::io(&inst_path, "cannot build the instance", e))?;
    let instance = problem.instance();
    let opts = RenderOptions {
        title: Some(format!(
            "{} — {}, cost {}",
            line.name,
            line.label.as_deref().unwrap_or(&line.algorithm),
            line.cost.unwrap_or(0)
        )),
        ..RenderOptions::default()
    };
    let paths = line.paths.as_ref().expect("filtered on paths");
    std::fs::write(&inst_path, instance_to_json_pretty(instance))
        .map_err(|e| ExperimentError::io(&inst_path, "cannot write", e))?;
    std::fs::write(&svg_path, render_svg(instance, paths, &opts))
        .map_err(|e| ExperimentError::io(&svg_path, "cannot write", e))?;
    Ok(Some(Example {
        name: line.name.clone(),
        algorithm: line.algorithm.clone(),
        instance: inst_path,
        svg: svg_path,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solved(name: &str, algorithm: &str) -> SolveResult {
        let mut r = SolveResult::new(name, algorithm, 1);
        r.status = Status::Solved;
        r.paths = Some(vec![vec![[0, 0]]]);
        r
    }

    #[test]
    fn the_example_does_not_depend_on_the_order_the_solves_finished() {
        let algorithms = ["seq", "cbs", "odid"].map(String::from);
        let mut lines = vec![
            solved("paper-30x30-n05-001", "odid"),
            solved("paper-30x30-n05-000", "cbs"),
            solved("paper-30x30-n05-000", "odid"),
            solved("paper-90x90-n04-000", "odid"),
            solved("paper-10x10-n05-000", "seq"),
        ];
        for _ in 0..lines.len() {
            lines.rotate_left(1);
            let e = example(&lines, &algorithms).unwrap();
            assert_eq!(
                (e.name.as_str(), e.algorithm.as_str()),
                ("paper-30x30-n05-000", "odid")
            );
            let mut reversed = lines.clone();
            reversed.reverse();
            assert_eq!(example(&reversed, &algorithms), Some(e));
        }
    }
}
