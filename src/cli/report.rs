//! `marrt report`: the experiment report (tables and the paper's two figures) from result files.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{Context, bail};
use clap::Args;

use marrt::report::{REPORT_FILES, ReportOptions, read_result_files, table, write_report};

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

/// Writes the report of `results` into `out`, prints its table and any warnings.
pub fn write_and_print(
    results: &[marrt::SolveResult],
    out: &std::path::Path,
    time_limit: Option<Duration>,
) -> anyhow::Result<()> {
    let opts = ReportOptions {
        time_limit_ms: time_limit.map(|d| d.as_secs_f64() * 1e3),
    };
    let analysis = write_report(results, out, &opts)
        .with_context(|| format!("cannot write the report into {}", out.display()))?;
    super::print_stdout(&format!("{}\n", table::terminal(&analysis.summary)))?;
    for w in &analysis.summary.warnings {
        eprintln!("marrt report: WARNING: {w}");
    }
    let files: Vec<String> = REPORT_FILES
        .iter()
        .map(|f| out.join(f).display().to_string())
        .collect();
    eprintln!("marrt report: wrote {}", files.join(", "));
    Ok(())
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
    write_and_print(&results, &args.out, args.time_limit)?;
    Ok(ExitCode::SUCCESS)
}
