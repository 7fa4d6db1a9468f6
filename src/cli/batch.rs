//! `marrt batch`: every instance file under directories, solved into a resumable results file.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::bail;
use clap::Args;

use super::args::{OutputArgs, ParallelArgs, SolverArgs, parse_separation};
use super::print_summary;
use marrt::engine::{BatchOptions, Task, run_batch, sources_in_dir};

/// Arguments of `marrt batch`.
#[derive(Args, Debug)]
pub struct BatchArgs {
    /// Directories (searched recursively) or instance files.
    #[arg(value_name = "DIR", required = true)]
    pub dirs: Vec<PathBuf>,
    /// The results file (JSON lines), appended line by line.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Agent counts for the `.scen` files found (comma-separated); without it they are skipped.
    #[arg(long, value_name = "K", value_delimiter = ',')]
    pub agents: Vec<usize>,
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
    if args.agents.contains(&0) {
        bail!("--agents: counts must be at least 1");
    }
    let settings = args.solver.settings()?;
    let mut sources = Vec::new();
    let mut skipped_scen = 0;
    for d in &args.dirs {
        if d.is_dir() {
            let scanned = sources_in_dir(d, &dir_key(d), &args.agents, args.separation);
            if let Some(code) = super::interrupted_exit("batch", "nothing was solved") {
                return Ok(code);
            }
            let (found, skipped) = scanned.map_err(anyhow::Error::msg)?;
            sources.extend(found);
            skipped_scen += skipped;
        } else if d.extension().is_some_and(|x| x == "scen") {
            if args.agents.is_empty() {
                bail!("{}: a .scen file needs --agents", d.display());
            }
            for &k in &args.agents {
                sources.push(marrt::engine::Source::scenario(
                    None,
                    d.clone(),
                    k,
                    args.separation,
                ));
            }
        } else if d.exists() {
            sources.push(marrt::engine::Source::file(d.clone(), args.separation));
        } else {
            bail!("{}: no such file or directory", d.display());
        }
    }
    if skipped_scen > 0 {
        eprintln!(
            "marrt batch: skipped {skipped_scen} .scen files (give --agents K to solve them)"
        );
    }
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
    };
    let summary = run_batch(tasks, &opts)?;
    print_summary("batch", &args.out, &summary);
    if let Some(code) = super::interrupted_exit(
        "batch",
        "the finished results are kept: rerun with --resume to do the rest",
    ) {
        return Ok(code);
    }
    Ok(ExitCode::SUCCESS)
}

/// A directory's key prefix: its own name, however it was reached (`inst`, `./inst/`,
/// `/data/inst` all give `inst`), so keys survive a change of working directory.
fn dir_key(d: &std::path::Path) -> String {
    std::fs::canonicalize(d)
        .ok()
        .and_then(|c| c.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_else(|| ".".to_owned())
}
