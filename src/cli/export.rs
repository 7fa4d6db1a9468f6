//! `marrt export`: one solution as a plan file for the field's tools (lacam's output format,
//! which Kei18's mapf-visualizer draws; see [`marrt::format::plan_text`]).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;

use super::args::NamedInstance;
use marrt::format::{map_to_text, write_plan_text};
use marrt::report::read_result_files;

/// Arguments of `marrt export`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// `INSTANCE RESULTS` (INSTANCE: a `.json` file, or `-` for standard input), or just
    /// `RESULTS` with --map/--scen/--agents. RESULTS holds JSON lines; the solved line for
    /// the instance is written.
    #[arg(value_name = "INSTANCE RESULTS", num_args = 1..=2, required = true)]
    pub paths: Vec<PathBuf>,
    /// The instance as a Moving AI scenario, and the separation.
    #[command(flatten)]
    pub instance: NamedInstance,
    /// The plan file to write (`-` for stdout).
    #[arg(long, value_name = "plan.txt", default_value = "-")]
    pub out: PathBuf,
    /// Export the line of this algorithm (or label) when several solved the instance.
    #[arg(short, long)]
    pub algorithm: Option<String>,
    /// The map's file name written into `map_file=` (default: the instance's name + `.map`).
    #[arg(long, value_name = "NAME.map")]
    pub map_file: Option<String>,
    /// Also write the instance's map as a Moving AI `.map` file (the visualizer's first
    /// argument); `map_file=` then names it.
    #[arg(long, value_name = "NAME.map")]
    pub map_out: Option<PathBuf>,
}

/// Runs `marrt export`.
pub fn run(args: ExportArgs) -> anyhow::Result<ExitCode> {
    let (instance, results) = args.instance.with_results(&args.paths)?;
    let lines = read_result_files(std::slice::from_ref(&results))?;
    let line = super::render::solved_line(
        &instance,
        &lines,
        &results,
        args.algorithm.as_deref(),
        "export",
    )?;
    let instance = super::render::at_line_separation(instance, line, args.instance.separation)?;
    let paths = line.paths.as_ref().expect("a solved line has paths");
    // The figures are recomputed from the plan, so the file says what its plan gives.
    let m = marrt::validate_coords(&instance, paths)
        .with_context(|| format!("{}: the plan is invalid", results.display()))?;
    if let Some(p) = &args.map_out {
        std::fs::write(p, map_to_text(instance.grid()))
            .with_context(|| format!("cannot write {}", p.display()))?;
    }
    let map_name = args.map_file.clone().or_else(|| {
        let p = args.map_out.as_ref()?;
        Some(p.file_name()?.to_string_lossy().into_owned())
    });
    let header = [
        ("agents", paths.len().to_string()),
        (
            "map_file",
            map_name.unwrap_or_else(|| format!("{}.map", instance.name())),
        ),
        (
            "solver",
            line.label.clone().unwrap_or(line.algorithm.clone()),
        ),
        ("solved", "1".to_owned()),
        ("soc", m.soc.to_string()),
        ("makespan", m.makespan.to_string()),
        ("sum_of_loss", m.cost.to_string()),
        ("comp_time", line.time_ms.to_string()),
        ("seed", line.seed.to_string()),
        ("separation", instance.separation().to_string()),
    ];
    let text = write_plan_text(&header, paths);
    if args.out.as_os_str() == "-" {
        super::print_stdout(&text)?;
    } else {
        std::fs::write(&args.out, text)
            .with_context(|| format!("cannot write {}", args.out.display()))?;
        eprintln!("marrt export: wrote {}", args.out.display());
    }
    Ok(ExitCode::SUCCESS)
}
