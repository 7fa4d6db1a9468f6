//! `marrt experiment`: the paper's evaluation or the scale experiment
//! ([`marrt::experiment`]) — arguments in, the library's protocol run, what it did printed.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use clap::{Args, ValueEnum};

use marrt::engine::BatchSummary;
use marrt::experiment::paper::{PaperConfig, Preset};
use marrt::experiment::scale::ScaleConfig;
use marrt::experiment::{ExperimentError, Prepared, RunOptions};

/// How big an experiment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Scale {
    /// One instance per (size, agents) cell, 1 s each: 50 instances, about a minute on 2
    /// cores (100 s if every solve ran to its limit).
    Quick,
    /// The paper's: 120 per cell (6000 instances), 5 s each.
    Paper,
}

/// Which instance set `marrt experiment` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Suite {
    /// The paper's generated set (grid sizes × 1–10 agents).
    Paper,
    /// Moving AI benchmark maps with agent ladders up to each scenario's size.
    Movingai,
}

/// Arguments of `marrt experiment`.
#[derive(Args, Debug)]
pub struct ExperimentArgs {
    /// `quick` (50 instances, 1 s each) or `paper` (6000 instances, 5 s each).
    #[arg(long, value_enum, default_value = "quick")]
    pub scale: Scale,
    /// Instances per (grid size, agents) cell, overriding the scale's.
    #[arg(long)]
    pub per_cell: Option<usize>,
    /// Time limit per solve, overriding the scale's (`5s`, `250ms`).
    #[arg(long, value_parser = marrt::units::parse_duration)]
    pub time_limit: Option<Duration>,
    /// Algorithms, comma-separated (registered names, see `marrt algorithms`; default
    /// ja,oa,marrt,ismarrt, and lacam for `--suite movingai`).
    #[arg(long, value_delimiter = ',')]
    pub algorithms: Option<Vec<String>>,
    /// Square grid sides, comma-separated (default: the paper's 10,30,50,70,90).
    #[arg(long, value_delimiter = ',')]
    pub sizes: Option<Vec<u32>>,
    /// Numbers of agents, comma-separated (default: the paper's 1 to 10).
    #[arg(long, value_delimiter = ',')]
    pub agents: Option<Vec<usize>>,
    /// The master seed of the instance set and of every solver.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Directory for results.jsonl and the report.
    #[arg(long, value_name = "DIR", default_value = "experiment")]
    pub out: PathBuf,
    /// Threads (0 = all cores); each solve runs on one.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// `--resume` (finish an interrupted run), `--shard i/n` (split a run across machines,
    /// then `marrt report` over all the shards' results files), `--progress`.
    #[command(flatten)]
    pub output: super::args::OutputArgs,
    /// The instance set: `paper` (generated, the paper's evaluation) or `movingai` (the scale
    /// experiment on Moving AI maps; default algorithm lacam, 10 s per solve).
    #[arg(long, value_enum, default_value = "paper")]
    pub suite: Suite,
    /// movingai: the directory holding `<map>/<map>.map` and `<map>/<map>-random-<k>.scen`,
    /// or the Moving AI download as it unzips (`mapf-map/` beside `scen-random/`).
    #[arg(long, value_name = "DIR", default_value = "data/movingai")]
    pub movingai_dir: PathBuf,
    /// movingai: maps, comma-separated (default: every map of the directory that has the
    /// scenarios asked for).
    #[arg(long, value_delimiter = ',')]
    pub maps: Option<Vec<String>>,
    /// movingai: random scenario numbers, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2,3,4,5")]
    pub scenarios: Vec<u32>,
    /// movingai: agent counts, comma-separated (default: five even steps up to each
    /// scenario's size).
    #[arg(long, value_delimiter = ',')]
    pub ladder: Option<Vec<usize>>,
    /// movingai: the separation of every instance (default 0.8; 0.5 is the classic rule).
    #[arg(long)]
    pub separation: Option<f64>,
}

impl ExperimentArgs {
    fn run_options(&self) -> RunOptions {
        RunOptions {
            out: self.out.clone(),
            threads: self.threads,
            resume: self.output.resume,
            shard: self.output.shard,
            progress: self.output.progress,
        }
    }

    /// The paper's experiment these arguments describe.
    fn paper(&self) -> PaperConfig {
        let preset = match self.scale {
            Scale::Quick => Preset::QUICK,
            Scale::Paper => Preset::PAPER,
        };
        let mut c = PaperConfig::new(preset, self.seed, self.run_options());
        c.per_cell = self.per_cell.unwrap_or(c.per_cell);
        c.time_limit = self.time_limit.unwrap_or(c.time_limit);
        c.algorithms = self.algorithms.clone();
        c.sizes = self.sizes.clone();
        c.agents = self.agents.clone();
        c
    }

    /// The scale experiment these arguments describe.
    fn scale(&self) -> ScaleConfig {
        ScaleConfig {
            movingai_dir: self.movingai_dir.clone(),
            maps: self.maps.clone(),
            scenarios: self.scenarios.clone(),
            ladder: self.ladder.clone(),
            separation: self.separation,
            algorithms: self.algorithms.clone(),
            time_limit: self.time_limit,
            seed: self.seed,
            run: self.run_options(),
        }
    }
}

/// Runs `marrt experiment`.
pub fn run(args: ExperimentArgs) -> anyhow::Result<ExitCode> {
    match args.suite {
        Suite::Paper => run_paper(&args.paper()),
        Suite::Movingai => run_scale(&args.scale()),
    }
}

fn run_paper(config: &PaperConfig) -> anyhow::Result<ExitCode> {
    let plan = marrt::experiment::paper::plan(config).map_err(flag_error)?;
    if plan.reused {
        eprintln!(
            "marrt experiment: {} holds a run of the same settings: reusing its finished results",
            config.run.out.display()
        );
    }
    let p = &plan.run;
    eprintln!(
        "marrt experiment: {} instances × {} algorithms = {} solves{}, {}",
        plan.instances,
        plan.algorithms.len(),
        p.tasks.len(),
        p.batch
            .shard
            .map(|s| format!(" (shard {s}: about {:.0})", p.shard_solves()))
            .unwrap_or_default(),
        cost(p),
    );
    let outcome = plan.execute()?;
    if let Some(code) = interrupted(&outcome.results, &outcome.batch) {
        return Ok(code);
    }
    if let Some(analysis) = &outcome.report {
        super::print_report(analysis, &config.run.out)?;
    }
    if let Some(e) = &outcome.example {
        eprintln!(
            "marrt experiment: drew {} ({}) in {} (open it in a browser: it moves)",
            e.name,
            e.algorithm,
            e.svg.display()
        );
    }
    Ok(super::batch_exit("experiment", &outcome.batch))
}

fn run_scale(config: &ScaleConfig) -> anyhow::Result<ExitCode> {
    let plan = marrt::experiment::scale::plan(config).map_err(flag_error)?;
    let p = &plan.run;
    eprintln!(
        "marrt experiment --suite movingai: {} maps, {} solves, {}",
        plan.maps.len(),
        p.tasks.len(),
        cost(p),
    );
    let outcome = plan.execute()?;
    if let Some(code) = interrupted(&outcome.results, &outcome.batch) {
        return Ok(code);
    }
    if let Some(table) = &outcome.table {
        super::print_stdout(&format!("{table}\n"))?;
        let out = &config.run.out;
        let figures: Vec<String> = marrt::report::scale::FIGURES
            .iter()
            .map(|f| out.join(f).display().to_string())
            .collect();
        eprintln!(
            "marrt experiment: wrote {} and {}",
            out.join("scale.md").display(),
            figures.join(", ")
        );
    }
    Ok(super::batch_exit("experiment", &outcome.batch))
}

/// What a run costs: `1 s each, 2 threads (at most about 100 s)`.
fn cost(p: &Prepared) -> String {
    format!(
        "{} s each, {} threads (at most about {:.0} s)",
        p.time_limit.as_secs_f64(),
        p.threads(),
        p.worst_case().as_secs_f64()
    )
}

/// Prints the batch's summary line; the exit code if the run was interrupted (then it wrote no
/// report).
fn interrupted(results: &Path, batch: &BatchSummary) -> Option<ExitCode> {
    super::print_summary("experiment", results, batch);
    super::interrupted_exit(
        "experiment",
        "the finished results are kept: rerun with --resume to do the rest",
    )
}

/// A configuration error, named by the flag that set the field (`per_cell` is `--per-cell`).
fn flag_error(e: ExperimentError) -> anyhow::Error {
    match e {
        ExperimentError::Invalid { field, message } => {
            super::UsageError(format!("--{}: {message}", field.replace('_', "-"))).into()
        }
        e => e.into(),
    }
}
