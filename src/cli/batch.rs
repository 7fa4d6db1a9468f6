//! `marrt batch`: every instance file under directories, solved into a resumable results file.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::bail;
use clap::Args;

use super::args::{OutputArgs, ParallelArgs, SolverArgs, parse_separation};
use super::{UsageError, print_summary};
use marrt::engine::{
    AgentLadder, BatchOptions, BatchSummary, EngineError, Found, SourceOptions, Task, run_batch,
    scenario_sources, sources_in_dir,
};

/// Arguments of `marrt batch`.
#[derive(Args, Debug)]
pub struct BatchArgs {
    /// Directories (searched recursively) or instance files.
    #[arg(value_name = "DIR", required = true)]
    pub dirs: Vec<PathBuf>,
    /// The results file (JSON lines, or CSV with `--format csv`), appended line by line;
    /// `-` writes them to standard output (progress and the summary stay on stderr; no
    /// `--resume`).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Agent counts for the `.scen` files found: `K`, a ladder `A..B:STEP` (B included) or a
    /// list (`5,10..30:10`); one task per scenario and count. Counts above a scenario's size
    /// are left out for it. Without it `.scen` files are skipped.
    #[arg(long, value_name = "LADDER")]
    pub agents: Option<AgentLadder>,
    /// A folder of `.map` files, looked in first for each scenario's map (the file its second
    /// column names); then beside the `.scen`, then in a `mapf-map/` folder beside the
    /// scenario's folder (the Moving AI download's layout).
    #[arg(long, value_name = "DIR")]
    pub maps: Option<PathBuf>,
    /// Override every instance's separation (`.scen` files default to 0.8).
    #[arg(long, value_name = "D", value_parser = parse_separation)]
    pub separation: Option<f64>,
    /// A label for this configuration, written into every line and its key: several
    /// configurations (or time limits) can then share one results file.
    #[arg(long, value_name = "LABEL")]
    pub label: Option<String>,
    /// Resume, shard and progress.
    #[command(flatten)]
    pub output: OutputArgs,
    /// The solver settings.
    #[command(flatten)]
    pub solver: SolverArgs,
    /// How to spend the threads.
    #[command(flatten)]
    pub parallel: ParallelArgs,
}

/// Finds the instances, then runs them as one batch. An unreadable file is an error line
/// naming it, not the end of the batch.
pub fn run(args: BatchArgs) -> anyhow::Result<ExitCode> {
    let settings = args.solver.settings()?;
    args.output.check()?;
    args.output.check_out(&args.out)?;
    let separation = args.solver.separation(args.separation);
    let opts = SourceOptions {
        agents: args.agents.clone().unwrap_or_default(),
        separation,
        maps: args.maps.clone(),
    };
    if let Some(m) = args.maps.as_ref().filter(|m| !m.is_dir()) {
        return Err(UsageError(format!("--maps {}: not a directory", m.display())).into());
    }
    let mut found = Found::default();
    for d in &args.dirs {
        if d.is_dir() {
            let scanned = sources_in_dir(d, &dir_key(d), &opts);
            if let Some(code) = super::interrupted_exit("batch", "nothing was solved") {
                return Ok(code);
            }
            found.extend(scanned.map_err(anyhow::Error::msg)?);
        } else if d.extension().is_some_and(|x| x == "scen") {
            if opts.agents.is_empty() {
                bail!("{}: a .scen file needs --agents", d.display());
            }
            found.extend(scenario_sources(d, None, &d.display().to_string(), &opts));
        } else if d.exists() {
            found
                .sources
                .push(marrt::engine::Source::file(d.clone(), separation));
        } else {
            bail!("{}: no such file or directory", d.display());
        }
    }
    if found.scen_without_agents > 0 {
        eprintln!(
            "marrt batch: skipped {} .scen files (give --agents K to solve them)",
            found.scen_without_agents
        );
    }
    super::note_rungs_above_size("batch", found.rungs_above_size);
    let sources = found.sources;
    if sources.is_empty() {
        let named: Vec<String> = args.dirs.iter().map(|d| d.display().to_string()).collect();
        bail!(
            "no instance files (.json, or .scen with --agents) found in {}",
            named.join(", ")
        );
    }
    let tasks: Vec<Task> = sources
        .into_iter()
        .map(|s| {
            Task::new(
                s,
                &args.solver.algorithm,
                args.label.clone(),
                settings.clone(),
            )
        })
        .collect();
    let opts = BatchOptions {
        out: args.out.clone(),
        threads: args.solver.threads,
        parallel: args.parallel.parallel,
        resume: args.output.resume,
        wait: args.output.wait,
        shard: args.output.shard,
        progress: args.output.progress,
        stop_at_failure: args.output.stop_at_failure,
        format: args.output.format.format,
    };
    let Some(summary) = unless_closed(run_batch(tasks, &opts))? else {
        return Ok(ExitCode::SUCCESS);
    };
    print_summary("batch", &args.out, &summary);
    if let Some(code) = super::interrupted_exit(
        "batch",
        "the finished results are kept: rerun with --resume to do the rest",
    ) {
        return Ok(code);
    }
    Ok(super::batch_exit("batch", &summary))
}

/// The summary of a batch, or `None` when its output was a pipe whose reader closed it
/// (`--out - | head`): the reader has what it wanted, and the run ends quietly, as `stream`
/// does.
pub(super) fn unless_closed(
    ran: Result<BatchSummary, EngineError>,
) -> anyhow::Result<Option<BatchSummary>> {
    match ran {
        Ok(s) => Ok(Some(s)),
        Err(EngineError::OutputClosed(_)) => Ok(None),
        Err(e) => Err(e.into()),
    }
}

/// A directory's key prefix: its own name, however it was reached (`inst`, `./inst/`,
/// `/data/inst` all give `inst`), so keys survive a change of working directory.
fn dir_key(d: &std::path::Path) -> String {
    std::fs::canonicalize(d)
        .ok()
        .and_then(|c| c.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_else(|| ".".to_owned())
}
