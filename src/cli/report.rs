//! `marrt report`: the report of any results — the scale report (per Moving AI map, success,
//! cost over the lower bound and time to the first plan against agents) for Moving AI runs,
//! marrt's and its peers', and the paper's tables and figures for the rest.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{Context, bail};
use clap::Args;

use marrt::report::inputs::{Inputs, Tagged, read_inputs};
use marrt::report::{ReportOptions, analyse, scale, table, write_report};

/// Arguments of `marrt report`.
#[derive(Args, Debug)]
pub struct ReportArgs {
    /// Result files (JSON lines, docs/guide.md "Formats"), from any front end, and other
    /// solvers' output files: lacam/lacam3 `result.txt`, CBSH2-RTC/MAPF-LNS2 path files.
    #[arg(value_name = "RESULTS", required = true)]
    pub results: Vec<PathBuf>,
    /// The directory to write the report into.
    #[arg(long, value_name = "DIR", default_value = "report")]
    pub out: PathBuf,
    /// Directories holding the Moving AI maps and scenarios the peers' files were solved on
    /// (searched three levels down); a peer's file names no scenario, so it is found by its
    /// agents' starts and goals. lacam's `map_file` is also looked for beside its file.
    #[arg(long, value_name = "DIR")]
    pub instances: Vec<PathBuf>,
    /// Also write the summary as CSV to FILE (`-`: standard output): one row per (map,
    /// agents, series) for Moving AI runs, else one per algorithm.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// The time limit to mark in Figure 1 (default: the one recorded in the lines' stats).
    #[arg(long, value_parser = marrt::units::parse_duration)]
    pub time_limit: Option<Duration>,
}

/// Runs `marrt report`.
pub fn run(args: ReportArgs) -> anyhow::Result<ExitCode> {
    let inputs = read_inputs(&args.results, &args.instances)?;
    if inputs.lines.is_empty() {
        bail!(
            "no result lines in {}",
            args.results
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let (scale_lines, paper_lines): (Vec<&Tagged>, Vec<&Tagged>) =
        inputs.lines.iter().partition(|t| Inputs::is_scale(t));
    let mut csv = None;
    // `--csv -` makes standard output the CSV alone.
    let tables_out = args.csv.as_deref() != Some(Path::new("-"));
    if !paper_lines.is_empty() {
        let lines: Vec<marrt::SolveResult> = paper_lines.iter().map(|t| t.line.clone()).collect();
        let opts = ReportOptions {
            time_limit_ms: args.time_limit.map(|d| d.as_secs_f64() * 1e3),
        };
        let analysis = write_report(&lines, &args.out, &opts)
            .with_context(|| format!("cannot write the report into {}", args.out.display()))?;
        if tables_out {
            super::print_report(&analysis, &args.out)?;
        }
        csv = Some(table::csv(&analyse(&lines, &opts).summary));
    }
    if !scale_lines.is_empty() {
        let tagged: Vec<(String, &marrt::SolveResult)> = scale_lines
            .iter()
            .map(|t| (t.series.clone(), &t.line))
            .collect();
        let report = scale::analyse_series(&tagged);
        scale::write_series(&report, &args.out)
            .with_context(|| format!("cannot write the report into {}", args.out.display()))?;
        if tables_out {
            super::print_stdout(&format!("{}\n", scale::markdown(&report.maps)))?;
        }
        if inputs.peer_runs > 0 {
            eprintln!(
                "marrt report: {} runs of other solvers, each plan validated under the classic \
                 rule (vertex and swap conflicts: separation {})",
                inputs.peer_runs,
                marrt::format::PEER_SEPARATION
            );
        }
        for w in &report.warnings {
            eprintln!("marrt report: WARNING: {w}");
        }
        let files: Vec<String> = std::iter::once("scale.md")
            .chain(scale::FIGURES)
            .map(|f| args.out.join(f).display().to_string())
            .collect();
        eprintln!("marrt report: wrote {}", files.join(", "));
        csv = Some(scale::csv(&report.maps));
    }
    if let (Some(path), Some(text)) = (&args.csv, csv) {
        write_csv(path, &text)?;
    }
    Ok(ExitCode::SUCCESS)
}

fn write_csv(path: &Path, text: &str) -> anyhow::Result<()> {
    if path.as_os_str() == "-" {
        return super::print_stdout(text);
    }
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))?;
    eprintln!("marrt report: wrote {}", path.display());
    Ok(())
}
