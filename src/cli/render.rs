//! `marrt render`: an animated SVG of one solution — map, starts, goals, paths, moving agents.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, bail};
use clap::Args;

use super::args::NamedInstance;
use marrt::report::{RenderOptions, read_result_files, render_svg};
use marrt::{Status, validate_coords};

/// Arguments of `marrt render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// `INSTANCE RESULTS` (INSTANCE: a `.json` file, docs/guide.md "Formats", or `-` for
    /// standard input), or just `RESULTS` with --map/--scen/--agents. RESULTS holds JSON
    /// lines; the solved line for the instance is drawn.
    #[arg(value_name = "INSTANCE RESULTS", num_args = 1..=2, required = true)]
    pub paths: Vec<PathBuf>,
    /// The instance as a Moving AI scenario, and the separation.
    #[command(flatten)]
    pub instance: NamedInstance,
    /// The SVG file to write.
    #[arg(long, value_name = "plan.svg", default_value = "plan.svg")]
    pub out: PathBuf,
    /// Draw the line of this algorithm (or label) when several solved the instance.
    #[arg(short, long)]
    pub algorithm: Option<String>,
    /// Seconds of animation per second of plan time (default 0.5, less for long plans).
    #[arg(long)]
    pub seconds_per_step: Option<f64>,
}

/// Runs `marrt render`.
pub fn run(args: RenderArgs) -> anyhow::Result<ExitCode> {
    let (instance, results) = args.instance.with_results(&args.paths)?;
    let lines = read_result_files(std::slice::from_ref(&results))?;
    let line = solved_line(
        &instance,
        &lines,
        &results,
        args.algorithm.as_deref(),
        "draw",
    )?;
    let instance = at_line_separation(instance, line, args.instance.separation)?;
    let paths = line
        .paths
        .as_ref()
        .expect("a solved line chosen above has paths");
    // Draw an invalid plan too (that is when a picture helps most), but say so on it.
    let warning = match validate_coords(&instance, paths) {
        Ok(_) => None,
        Err(e) => {
            eprintln!("marrt render: WARNING: the plan is INVALID: {e}");
            Some(format!("INVALID PLAN: {e}"))
        }
    };
    let opts = RenderOptions {
        seconds_per_step: args.seconds_per_step,
        title: Some(format!(
            "{} — {}{}, cost {}, makespan {}",
            instance.name(),
            line.label.as_deref().unwrap_or(&line.algorithm),
            if line.optimal { " (optimal)" } else { "" },
            line.cost.map_or_else(|| "?".to_owned(), |c| c.to_string()),
            line.makespan
                .map_or_else(|| "?".to_owned(), |c| c.to_string()),
        )),
        warning,
    };
    let svg = render_svg(&instance, paths, &opts);
    std::fs::write(&args.out, svg)
        .with_context(|| format!("cannot write {}", args.out.display()))?;
    eprintln!(
        "marrt render: wrote {} ({} agents)",
        args.out.display(),
        paths.len()
    );
    Ok(ExitCode::SUCCESS)
}

/// The instance at the separation its line was solved at (a plan solved at 0.5 drawn or
/// exported without `--separation 0.5`), unless `--separation` (`explicit`) says otherwise.
pub fn at_line_separation(
    instance: marrt::Instance,
    line: &marrt::SolveResult,
    explicit: Option<f64>,
) -> anyhow::Result<marrt::Instance> {
    match line.separation {
        Some(d) if explicit.is_none() && d != instance.separation() => instance
            .with_separation(d)
            .with_context(|| format!("the line's separation {d}")),
        _ => Ok(instance),
    }
}

/// The solved line of `instance` in `lines` (read from `file`), by `algorithm` (or label)
/// when given; the only line when there is one. An error says why there is none to `what`.
pub fn solved_line<'a>(
    instance: &marrt::Instance,
    lines: &'a [marrt::SolveResult],
    file: &std::path::Path,
    algorithm: Option<&str>,
    what: &str,
) -> anyhow::Result<&'a marrt::SolveResult> {
    let single = lines.len() == 1;
    let candidates: Vec<_> = lines
        .iter()
        .filter(|r| r.name == instance.name() || single)
        .filter(|r| algorithm.is_none_or(|a| r.algorithm == a || r.label.as_deref() == Some(a)))
        .collect();
    let Some(line) = candidates
        .iter()
        .find(|r| r.status == Status::Solved && r.paths.is_some())
    else {
        match candidates.first() {
            Some(r) => bail!(
                "{}: the line for `{}` ({}) has status {}: there is no plan to {what}",
                file.display(),
                r.name,
                r.algorithm,
                r.status.as_str()
            ),
            None => bail!(
                "{}: no line for instance `{}`{}",
                file.display(),
                instance.name(),
                algorithm.map(|a| format!(" by `{a}`")).unwrap_or_default()
            ),
        }
    };
    if line.name != instance.name() {
        eprintln!(
            "marrt: note: the result is for `{}`, the instance is `{}`",
            line.name,
            instance.name()
        );
    }
    Ok(line)
}
