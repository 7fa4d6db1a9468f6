//! `marrt report`: the experiment report (tables and the paper's two figures) from result files.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{Context, bail};
use clap::Args;

use marrt::report::{ReportOptions, read_result_files, write_report};

/// Arguments of `marrt report`.
#[derive(Args, Debug)]
pub struct ReportArgs {
    /// Result files (JSON lines, docs/guide.md "Formats"), from any front end; read together.
    #[arg(value_name = "RESULTS.jsonl", required = true)]
    pub results: Vec<PathBuf>,
    /// The directory to write summary.md, summary.json and the two figures into.
    #[arg(long, value_name = "DIR", default_value = "report")]
    pub out: PathBuf,
    /// The time limit to mark in Figure 1 (default: the one recorded in the lines' stats).
    #[arg(long, value_parser = marrt::units::parse_duration)]
    pub time_limit: Option<Duration>,
}

/// Runs `marrt report`.
pub fn run(args: ReportArgs) -> anyhow::Result<ExitCode> {
    let results = read_result_files(&args.results)?;
    if results.is_empty() {
        bail!(
            "no result lines in {}",
            args.results
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let opts = ReportOptions {
        time_limit_ms: args.time_limit.map(|d| d.as_secs_f64() * 1e3),
    };
    let analysis = write_report(&results, &args.out, &opts)
        .with_context(|| format!("cannot write the report into {}", args.out.display()))?;
    super::print_report(&analysis, &args.out)?;
    Ok(ExitCode::SUCCESS)
}
