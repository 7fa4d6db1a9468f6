//! `marrt run JOB.json`: run a job file's sources × configurations × seeds as one batch.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;

use super::args::OutputArgs;
use super::print_summary;
use marrt::engine::job::load_job;
use marrt::engine::{BatchOptions, Parallel, run_batch};

/// Arguments of `marrt run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// The job file (JSON; see docs/guide.md, "Job files").
    #[arg(value_name = "JOB.json")]
    pub job: PathBuf,
    /// The results file, instead of the job's `out`.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Threads, instead of the job's `threads` (0 = all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// `instances`, `restarts` or `auto`, instead of the job's `parallel`.
    #[arg(long, value_parser = |t: &str| t.parse::<Parallel>())]
    pub parallel: Option<Parallel>,
    /// Resume, shard and progress.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Reads the job (any error in it stops here, before solving), then runs it.
pub fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    args.output.check()?;
    let job = load_job(&args.job)?;
    super::note_rungs_above_size("run", job.rungs_above_size);
    let out = args
        .out
        .or(job.out)
        .context("the job names no `out` file: add one, or pass --out")?;
    args.output.check_out(&out)?;
    let opts = BatchOptions {
        out: out.clone(),
        threads: args.threads.or(job.threads).unwrap_or(0),
        parallel: args.parallel.or(job.parallel).unwrap_or_default(),
        resume: args.output.resume,
        wait: args.output.wait,
        shard: args.output.shard,
        progress: args.output.progress,
        stop_at_failure: args.output.stop_at_failure || job.stop_at_failure,
        format: args.output.format.format,
    };
    let Some(summary) = super::batch::unless_closed(run_batch(job.tasks, &opts))? else {
        return Ok(ExitCode::SUCCESS);
    };
    print_summary("run", &out, &summary);
    if let Some(code) = super::interrupted_exit(
        "run",
        "the finished results are kept: rerun with --resume to do the rest",
    ) {
        return Ok(code);
    }
    Ok(super::batch_exit("run", &summary))
}
