//! The scale experiment: Moving AI maps, their random scenarios and a ladder of agent counts,
//! solved through the batch engine and reported as success rate and cost over the lower bound
//! against the number of agents ([`crate::report::scale`]).
//!
//! ```no_run
//! use marrt::experiment::RunOptions;
//! use marrt::experiment::scale::{ScaleConfig, plan};
//!
//! let mut config = ScaleConfig::new("data/movingai", 1, RunOptions::new("scale"));
//! config.maps = Some(vec!["empty-8-8".into()]);
//! config.scenarios = vec![1];
//! let outcome = plan(&config)?.execute()?;
//! println!("{}", outcome.table.unwrap_or_default());
//! # Ok::<(), marrt::experiment::ExperimentError>(())
//! ```

use std::path::{Path, PathBuf};
use std::time::Duration;

use super::{ExperimentError, Prepared, RunOptions};
use crate::engine::{BatchSummary, DOWNLOAD_MAP_DIR, Source};

/// The algorithm of the scale experiment, the default of [`ScaleConfig::algorithms`].
pub const SCALE_ALGORITHM: &str = "lacam";

/// The limit of each solve unless [`ScaleConfig::time_limit`] says otherwise.
pub const SCALE_TIME_LIMIT: Duration = Duration::from_secs(10);

/// The random scenarios of every map unless [`ScaleConfig::scenarios`] says otherwise.
pub const SCALE_SCENARIOS: [u32; 5] = [1, 2, 3, 4, 5];

/// What the scale experiment runs.
#[derive(Clone, Debug)]
pub struct ScaleConfig {
    /// The directory holding `<map>/<map>.map` and `<map>/<map>-random-<k>.scen` (this
    /// repository's `data/movingai/`), or the Moving AI download as it unzips:
    /// `mapf-map/<map>.map` beside `scen-random/<map>-random-<k>.scen`.
    pub movingai_dir: PathBuf,
    /// Maps (`None`: every map of the directory that has all the scenarios asked for).
    pub maps: Option<Vec<String>>,
    /// Random scenario numbers.
    pub scenarios: Vec<u32>,
    /// Agent counts (`None`: five even steps up to each scenario's size, [`default_ladder`]);
    /// counts beyond a scenario's size are left out for it.
    pub ladder: Option<Vec<usize>>,
    /// The separation of every instance (`None`: Moving AI's default, 0.8).
    pub separation: Option<f64>,
    /// Registered algorithm names (`None`: [`SCALE_ALGORITHM`]).
    pub algorithms: Option<Vec<String>>,
    /// The limit of each solve (`None`: [`SCALE_TIME_LIMIT`]).
    pub time_limit: Option<Duration>,
    /// The master seed of every solver.
    pub seed: u64,
    /// Where it writes and how it runs.
    pub run: RunOptions,
}

impl ScaleConfig {
    /// Every map of `movingai_dir` with [`SCALE_SCENARIOS`], the default ladder, algorithm and
    /// limit.
    pub fn new(movingai_dir: impl Into<PathBuf>, seed: u64, run: RunOptions) -> ScaleConfig {
        ScaleConfig {
            movingai_dir: movingai_dir.into(),
            maps: None,
            scenarios: SCALE_SCENARIOS.to_vec(),
            ladder: None,
            separation: None,
            algorithms: None,
            time_limit: None,
            seed,
            run,
        }
    }
}

/// The scale experiment, checked and ready to run.
#[derive(Debug)]
pub struct ScalePlan {
    /// Its tasks and how they run.
    pub run: Prepared,
    /// The maps, in the order of the tasks.
    pub maps: Vec<String>,
}

/// What a run of the scale experiment did and wrote.
#[derive(Debug)]
pub struct ScaleOutcome {
    /// The results file.
    pub results: PathBuf,
    /// What the batch did.
    pub batch: BatchSummary,
    /// The report's table (also written as `scale.md`, beside the figures
    /// [`crate::report::scale::FIGURES`]); `None` when the run was interrupted.
    pub table: Option<String>,
}

/// Agents in a scenario file: its lines after the version line.
fn scenario_size(scen: &Path) -> Result<usize, ExperimentError> {
    let text = crate::limits::read_text(scen).map_err(|e| ExperimentError::Io {
        path: scen.to_path_buf(),
        message: e.to_string(),
    })?;
    Ok(text
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .count())
}

/// Five even steps up to `size`, rounded down to tens (at least 10), the last the whole
/// scenario.
pub fn default_ladder(size: usize) -> Vec<usize> {
    let mut v: Vec<usize> = (1..5)
        .map(|k| (size * k / 5 / 10 * 10).max(10).min(size))
        .chain([size])
        .collect();
    v.dedup();
    v
}

/// Where a map's files are in `dir`: a folder per map, or the download's layout.
struct Layout<'a> {
    dir: &'a Path,
    download: bool,
}

impl Layout<'_> {
    fn of(dir: &Path) -> Layout<'_> {
        Layout {
            dir,
            download: dir.join(DOWNLOAD_MAP_DIR).is_dir(),
        }
    }

    /// The folder listing the maps (by map folder, or by `.map` file).
    fn listing(&self) -> PathBuf {
        match self.download {
            true => self.dir.join(DOWNLOAD_MAP_DIR),
            false => self.dir.to_path_buf(),
        }
    }

    fn map(&self, m: &str) -> PathBuf {
        match self.download {
            true => self.dir.join(DOWNLOAD_MAP_DIR).join(format!("{m}.map")),
            false => self.dir.join(m).join(format!("{m}.map")),
        }
    }

    fn scen(&self, m: &str, k: u32) -> PathBuf {
        match self.download {
            true => self.dir.join("scen-random"),
            false => self.dir.join(m),
        }
        .join(format!("{m}-random-{k}.scen"))
    }
}

/// The maps of `config`: its own, or every map of the directory that has all its scenarios.
fn maps(config: &ScaleConfig) -> Result<Vec<String>, ExperimentError> {
    let dir = &config.movingai_dir;
    let layout = Layout::of(dir);
    let maps = match &config.maps {
        Some(m) => m.clone(),
        None => {
            let listing = layout.listing();
            let mut m: Vec<String> = std::fs::read_dir(&listing)
                .map_err(|e| ExperimentError::io(&listing, "cannot read", e))?
                .filter_map(|e| e.ok()?.file_name().into_string().ok())
                .map(|m| match layout.download {
                    true => m.strip_suffix(".map").unwrap_or(&m).to_owned(),
                    false => m,
                })
                .filter(|m| {
                    config
                        .scenarios
                        .iter()
                        .all(|&k| layout.scen(m, k).is_file())
                })
                .collect();
            m.sort();
            m
        }
    };
    if maps.is_empty() {
        return Err(ExperimentError::invalid(
            "maps",
            format!("no map in {} has the scenarios asked for", dir.display()),
        ));
    }
    Ok(maps)
}

/// Checks `config`, finds its maps and scenarios and builds every task: map-major, then
/// scenario, agent count and algorithm.
pub fn plan(config: &ScaleConfig) -> Result<ScalePlan, ExperimentError> {
    let algorithms = config
        .algorithms
        .clone()
        .unwrap_or_else(|| vec![SCALE_ALGORITHM.to_owned()]);
    let limit = config.time_limit.unwrap_or(SCALE_TIME_LIMIT);
    let layout = Layout::of(&config.movingai_dir);
    let maps = maps(config)?;
    let mut sources = Vec::new();
    for m in &maps {
        let map = layout.map(m);
        for &k in &config.scenarios {
            let scen = layout.scen(m, k);
            let size = scenario_size(&scen)?;
            let ladder = config
                .ladder
                .clone()
                .unwrap_or_else(|| default_ladder(size));
            for &n in ladder.iter().filter(|&&n| n <= size) {
                sources.push(Source::scenario(
                    Some(map.clone()),
                    scen.clone(),
                    n,
                    config.separation,
                ));
            }
        }
    }
    let run = super::prepare(&sources, &algorithms, limit, config.seed, &config.run)?;
    Ok(ScalePlan { run, maps })
}

impl ScalePlan {
    /// Runs the batch, then writes the report from the whole results file.
    pub fn execute(self) -> Result<ScaleOutcome, ExperimentError> {
        let results_path = self.run.batch.out.clone();
        let dir = self.run.dir.clone();
        let (batch, results) = self.run.run()?;
        let table = match results {
            Some(results) => Some(
                crate::report::scale::write(&results, &dir)
                    .map_err(|e| ExperimentError::io(&dir, "cannot write the report", e))?,
            ),
            None => None,
        };
        Ok(ScaleOutcome {
            results: results_path,
            batch,
            table,
        })
    }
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
