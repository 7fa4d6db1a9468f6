//! `marrt experiment --suite movingai`: the scale experiment — Moving AI maps, their random
//! scenarios and a ladder of agent counts, solved through the batch engine, reported as
//! success rate and cost over the lower bound against the number of agents.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};

use marrt::Settings;
use marrt::engine::{BatchOptions, Parallel, Source, Task, read_results, run_batch};

/// Which instance set `marrt experiment` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Suite {
    /// The paper's generated set (grid sizes × 1–10 agents).
    Paper,
    /// Moving AI benchmark maps with agent ladders up to each scenario's size.
    Movingai,
}

/// The options of the `movingai` suite.
#[derive(Args, Debug)]
pub struct MovingAiArgs {
    /// The instance set: `paper` (generated, the paper's evaluation) or `movingai` (the scale
    /// experiment on Moving AI maps; default algorithm lacam, 10 s per solve).
    #[arg(long, value_enum, default_value = "paper")]
    pub suite: Suite,
    /// movingai: the directory holding `<map>/<map>.map` and `<map>/<map>-random-<k>.scen`.
    #[arg(long, value_name = "DIR", default_value = "data/movingai")]
    pub movingai_dir: PathBuf,
    /// movingai: maps, comma-separated (default: every map of the directory that has the
    /// scenarios asked for).
    #[arg(long, value_delimiter = ',')]
    pub maps: Option<Vec<String>>,
    /// movingai: random scenario numbers, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2,3,4,5")]
    pub scenarios: Vec<u32>,
    /// movingai: agent counts, comma-separated (default: five even steps up to each
    /// scenario's size).
    #[arg(long, value_delimiter = ',')]
    pub ladder: Option<Vec<usize>>,
    /// movingai: the separation of every instance (default 0.8; 0.5 is the classic rule).
    #[arg(long)]
    pub separation: Option<f64>,
}

/// Agents in a scenario file: its lines after the version line.
fn scenario_size(scen: &Path) -> anyhow::Result<usize> {
    let text =
        std::fs::read_to_string(scen).with_context(|| format!("cannot read {}", scen.display()))?;
    Ok(text
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .count())
}

/// Five even steps up to `size`, rounded down to tens (at least 10), the last the whole
/// scenario.
fn default_ladder(size: usize) -> Vec<usize> {
    let mut v: Vec<usize> = (1..5)
        .map(|k| (size * k / 5 / 10 * 10).max(10).min(size))
        .chain([size])
        .collect();
    v.dedup();
    v
}

/// Runs the suite: `algorithms` (default lacam), `limit` (default 10 s) per solve.
pub fn run(
    args: &MovingAiArgs,
    algorithms: Option<&[String]>,
    limit: Option<Duration>,
    seed: u64,
    threads: usize,
    out: &Path,
    output: &super::args::OutputArgs,
) -> anyhow::Result<ExitCode> {
    let algorithms: Vec<String> = algorithms.map_or_else(|| vec!["lacam".into()], <[_]>::to_vec);
    let limit = limit.unwrap_or(Duration::from_secs(10));
    let dir = &args.movingai_dir;
    let maps = match &args.maps {
        Some(m) => m.clone(),
        None => {
            let mut m: Vec<String> = std::fs::read_dir(dir)
                .with_context(|| format!("cannot read {}", dir.display()))?
                .filter_map(|e| e.ok()?.file_name().into_string().ok())
                .filter(|m| {
                    args.scenarios
                        .iter()
                        .all(|k| dir.join(m).join(format!("{m}-random-{k}.scen")).is_file())
                })
                .collect();
            m.sort();
            m
        }
    };
    if maps.is_empty() {
        bail!(
            "--maps: no map in {} has the scenarios asked for",
            dir.display()
        );
    }
    // Each algorithm's settings, built and checked by the one builder.
    let builder = marrt::solver::SettingsBuilder {
        time_limit: Some(limit),
        seed: Some(seed),
        threads: Some(1),
        ..Default::default()
    };
    let configs = algorithms
        .iter()
        .map(|a| Ok((a, builder.build(marrt::algorithms::find(a)?)?)))
        .collect::<Result<Vec<(&String, Settings)>, marrt::SolveError>>()?;
    let mut tasks = Vec::new();
    for m in &maps {
        let map = dir.join(m).join(format!("{m}.map"));
        for k in &args.scenarios {
            let scen = dir.join(m).join(format!("{m}-random-{k}.scen"));
            let size = scenario_size(&scen)?;
            let ladder = args.ladder.clone().unwrap_or_else(|| default_ladder(size));
            for &n in ladder.iter().filter(|&&n| n <= size) {
                let src = Source::scenario(Some(map.clone()), scen.clone(), n, args.separation);
                for (alg, settings) in &configs {
                    tasks.push(Task::new(src.clone(), *alg, None, settings.clone()));
                }
            }
        }
    }
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let results_path = out.join("results.jsonl");
    let threads_used = marrt::engine::resolve_threads(threads);
    eprintln!(
        "marrt experiment --suite movingai: {} maps, {} solves, {} s each, {threads_used} threads \
         (at most about {:.0} s)",
        maps.len(),
        tasks.len(),
        limit.as_secs_f64(),
        tasks.len() as f64 * limit.as_secs_f64() / threads_used as f64,
    );
    let opts = BatchOptions {
        out: results_path.clone(),
        threads,
        parallel: Parallel::Instances,
        resume: output.resume,
        shard: output.shard,
        progress: output.progress,
    };
    let batch = run_batch(tasks, &opts)?;
    super::args::print_summary("experiment", &results_path, &batch);
    let results = read_results(&results_path)?;
    let table = marrt::report::scale::write(&results, out)
        .with_context(|| format!("cannot write the report into {}", out.display()))?;
    super::print_stdout(&format!("{table}\n"))?;
    eprintln!(
        "marrt experiment: wrote {}, {} and {}",
        out.join("scale.md").display(),
        out.join(marrt::report::scale::FIGURES[0]).display(),
        out.join(marrt::report::scale::FIGURES[1]).display()
    );
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_ladder_reaches_the_scenario_size_in_tens() {
        assert_eq!(default_ladder(1000), [200, 400, 600, 800, 1000]);
        assert_eq!(default_ladder(461), [90, 180, 270, 360, 461]);
        assert_eq!(default_ladder(12), [10, 12]);
    }
}
