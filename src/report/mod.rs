//! The experiment report: summary statistics, the paper's two figures, and a picture of any
//! solution.
//!
//! A report is a pure function of result lines ([`crate::format::result_line`]), from any front end
//! and any number of files. [`analyse`] turns them into one [`Analysis`]; the Markdown, the
//! JSON and both figures are drawn from it, and [`write_report`] writes them into a directory.

pub mod figures;
pub mod inputs;
pub mod peers;
pub mod render;
pub mod scale;
pub mod scale_plot;
pub mod stats;
pub mod summary;
pub mod table;

use std::path::{Path, PathBuf};

pub use render::{RenderOptions, render_svg};
pub use summary::{Analysis, ReportOptions, Summary, analyse};

use crate::format::{FormatError, SolveResult};

/// Reads result lines from JSON-lines files; a bad line is an error naming its file and line.
pub fn read_result_files(paths: &[PathBuf]) -> Result<Vec<SolveResult>, FormatError> {
    let mut out = Vec::new();
    for path in paths {
        out.extend(inputs::read_result_lines(path)?);
    }
    Ok(out)
}

/// The files [`write_report`] writes, by name.
pub const REPORT_FILES: [&str; 4] = [
    "summary.md",
    "summary.json",
    "performance-curve.svg",
    "suboptimality.svg",
];

/// Writes `summary.md`, `summary.json`, `performance-curve.svg` and `suboptimality.svg` into
/// `dir` (created if missing) and returns the analysis they came from.
pub fn write_report(
    results: &[SolveResult],
    dir: &Path,
    opts: &ReportOptions,
) -> std::io::Result<Analysis> {
    let analysis = analyse(results, opts);
    std::fs::create_dir_all(dir)?;
    let json = serde_json::to_string_pretty(&analysis.summary).expect("a summary serialises");
    std::fs::write(dir.join("summary.md"), table::markdown(&analysis.summary))?;
    std::fs::write(dir.join("summary.json"), json + "\n")?;
    std::fs::write(
        dir.join("performance-curve.svg"),
        figures::performance_curve(&analysis),
    )?;
    std::fs::write(
        dir.join("suboptimality.svg"),
        figures::suboptimality(&analysis),
    )?;
    Ok(analysis)
}
