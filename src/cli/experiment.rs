//! `marrt experiment`: the paper's evaluation re-run — generate the set, solve it with every
//! algorithm through the batch engine, write the report.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};

use marrt::engine::{BatchOptions, Parallel, Source, Task, read_results, run_batch};
use marrt::format::instance_to_json_pretty;
use marrt::generate::SetSpec;
use marrt::report::{RenderOptions, render_svg, summary::line_shape};
use marrt::{Settings, SolveResult, Status};

/// How big an experiment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Scale {
    /// One instance per (size, agents) cell, 1 s each: 50 instances, about a minute on 2
    /// cores (100 s if every solve ran to its limit).
    Quick,
    /// The paper's: 120 per cell (6000 instances), 5 s each.
    Paper,
}

impl Scale {
    /// Instances per cell and the time limit of each solve.
    fn defaults(self) -> (usize, Duration) {
        match self {
            Scale::Quick => (QUICK_PER_CELL, QUICK_LIMIT),
            Scale::Paper => (120, Duration::from_secs(5)),
        }
    }
}

/// The quick scale: every (size, agents) cell of the paper once. Its worst case — every solve
/// running to its limit — is 50 × 4 × 1 s / 2 threads = 100 s on 2 cores.
const QUICK_PER_CELL: usize = 1;
const QUICK_LIMIT: Duration = Duration::from_secs(1);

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
    /// `--suite` and the options of the Moving AI scale experiment.
    #[command(flatten)]
    pub movingai: super::scale::MovingAiArgs,
}

/// Runs `marrt experiment`.
pub fn run(mut args: ExperimentArgs) -> anyhow::Result<ExitCode> {
    if args.movingai.suite == super::scale::Suite::Movingai {
        let (a, o) = (args.algorithms.as_deref(), &args.output);
        return super::scale::run(
            &args.movingai,
            a,
            args.time_limit,
            args.seed,
            args.threads,
            &args.out,
            o,
        );
    }
    let algorithms = args
        .algorithms
        .take()
        .unwrap_or_else(|| ["ja", "oa", "marrt", "ismarrt"].map(String::from).to_vec());
    let (per_cell, limit) = args.scale.defaults();
    let per_cell = args.per_cell.unwrap_or(per_cell);
    let limit = args.time_limit.unwrap_or(limit);
    if per_cell == 0 {
        bail!("--per-cell must be at least 1");
    }
    if algorithms.is_empty() {
        bail!("--algorithms: name at least one");
    }
    let missing: Vec<&str> = algorithms
        .iter()
        .map(String::as_str)
        .filter(|a| marrt::algorithms::find(a).is_err())
        .collect();
    if !missing.is_empty() {
        bail!(
            "--algorithms: not registered in this build: {} (registered: {})",
            missing.join(", "),
            marrt::algorithms::names().join(", ")
        );
    }
    let mut spec = SetSpec::paper(per_cell, args.seed);
    if let Some(s) = &args.sizes {
        spec.sizes = s.clone();
    }
    if let Some(a) = &args.agents {
        spec.agents = a.clone();
    }
    let sources = Source::generated_set(spec.clone());
    // Each algorithm's settings, built and checked by the one builder.
    let builder = marrt::solver::SettingsBuilder {
        time_limit: Some(limit),
        seed: Some(args.seed),
        threads: Some(1),
        ..Default::default()
    };
    let configs = algorithms
        .iter()
        .map(|a| Ok((a, builder.build(marrt::algorithms::find(a)?)?)))
        .collect::<Result<Vec<(&String, Settings)>, marrt::SolveError>>()?;
    // Instance-major order: a killed run has whole instances done, and each generated
    // instance is built once for all algorithms while it is cached.
    let mut tasks = Vec::with_capacity(sources.len() * algorithms.len());
    for src in &sources {
        for (alg, settings) in &configs {
            tasks.push(Task::new(src.clone(), *alg, None, settings.clone()));
        }
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let results_path = args.out.join("results.jsonl");
    let resume = reuse_or_refuse(&args, &spec, limit, &results_path)?;
    let threads = marrt::engine::resolve_threads(args.threads);
    let share = args.output.shard.map_or(1.0, |s| 1.0 / s.count as f64);
    eprintln!(
        "marrt experiment: {} instances × {} algorithms = {} solves{}, {} s each, {threads} threads \
         (at most about {:.0} s)",
        sources.len(),
        algorithms.len(),
        tasks.len(),
        args.output
            .shard
            .map(|s| format!(" (shard {s}: about {:.0})", tasks.len() as f64 * share))
            .unwrap_or_default(),
        limit.as_secs_f64(),
        tasks.len() as f64 * share * limit.as_secs_f64() / threads as f64,
    );
    let opts = BatchOptions {
        out: results_path.clone(),
        threads: args.threads,
        parallel: Parallel::Instances,
        resume,
        shard: args.output.shard,
        progress: args.output.progress,
    };
    let batch = run_batch(tasks, &opts)?;
    super::args::print_summary("experiment", &results_path, &batch);
    if let Some(code) = super::interrupted_exit(
        "experiment",
        "the finished results are kept: rerun with --resume to do the rest",
    ) {
        return Ok(code);
    }
    let results = read_results(&results_path)?;
    super::report::write_and_print(&results, &args.out, None)?;
    if let Some(line) = example(&results) {
        write_example(line, &sources, &args.out)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The settings that decide an experiment's results, as written to `settings.json` beside
/// them.
fn manifest(args: &ExperimentArgs, spec: &SetSpec, limit: Duration) -> serde_json::Value {
    serde_json::json!({
        "per_cell": spec.per_cell,
        "sizes": spec.sizes,
        "agents": spec.agents,
        "seed": args.seed,
        "time_limit_ms": limit.as_secs_f64() * 1e3,
        "algorithms": args.algorithms,
        "shard": args.output.shard.map(|s| s.to_string()),
    })
}

/// Whether to resume into `results`: a rerun of the same settings reuses what is finished
/// (a different one is refused, naming what differs), and the settings are recorded for
/// the next run.
fn reuse_or_refuse(
    args: &ExperimentArgs,
    spec: &SetSpec,
    limit: Duration,
    results: &std::path::Path,
) -> anyhow::Result<bool> {
    let path = args.out.join("settings.json");
    let now = manifest(args, spec, limit);
    let has_results = std::fs::metadata(results).is_ok_and(|m| m.len() > 0);
    let before: Option<serde_json::Value> = std::fs::read_to_string(&path)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    let resume = match (has_results, before) {
        (false, _) => args.output.resume,
        (true, Some(before)) if before == now => {
            eprintln!(
                "marrt experiment: {} holds a run of the same settings: reusing its finished results",
                args.out.display()
            );
            true
        }
        (true, Some(before)) => {
            let differ: Vec<String> = now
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
            bail!(
                "{} holds results of other settings: {}; pass --out DIR for a separate run, or remove {}",
                args.out.display(),
                differ.join(", "),
                args.out.display()
            );
        }
        (true, None) if args.output.resume => true,
        (true, None) => bail!(
            "{} holds results of unrecorded settings: pass --resume to finish that run with these \
             settings, or --out DIR for a separate run",
            results.display()
        ),
    };
    std::fs::write(&path, serde_json::to_string_pretty(&now)? + "\n")
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(resume)
}

/// The most interesting solved line to draw: the most agents, then the largest grid; among
/// equals the last algorithm of the list (the paper's strongest comes last).
fn example(results: &[SolveResult]) -> Option<&SolveResult> {
    results
        .iter()
        .filter(|r| r.status == Status::Solved && r.paths.is_some())
        .max_by_key(|r| {
            let (size, agents) = line_shape(r);
            (
                agents.unwrap_or(0),
                size.map_or(0, |(w, h)| w as u64 * h as u64),
            )
        })
}

fn write_example(
    line: &SolveResult,
    sources: &[Source],
    dir: &std::path::Path,
) -> anyhow::Result<()> {
    let Some(src) = sources.iter().find(|s| s.key() == line.name) else {
        return Ok(());
    };
    let problem = src.problem().map_err(anyhow::Error::msg)?;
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
    let (inst_path, svg_path) = (
        dir.join("example-instance.json"),
        dir.join("example-plan.svg"),
    );
    std::fs::write(&inst_path, instance_to_json_pretty(instance))
        .with_context(|| format!("cannot write {}", inst_path.display()))?;
    std::fs::write(&svg_path, render_svg(instance, paths, &opts))
        .with_context(|| format!("cannot write {}", svg_path.display()))?;
    eprintln!(
        "marrt experiment: drew {} ({}) in {} (open it in a browser: it moves)",
        line.name,
        line.algorithm,
        svg_path.display()
    );
    Ok(())
}
