//! Arguments shared by the subcommands: which instances, and the solver settings.

use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::Context;
use clap::Args;

use super::UsageError;
use marrt::format::{FormatError, ResultFormat};
use marrt::solver::SettingsBuilder;
use marrt::{Instance, Objective, Settings};

/// Where instances come from: files (`-`: standard input), or one Moving AI scenario
/// (`solve`).
#[derive(Args, Debug, Clone)]
pub struct InstanceArgs {
    /// Instance files (`.json`: the instance format of docs/guide.md, "Formats"); `-` reads
    /// one from standard input.
    #[arg(value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// The Moving AI scenario, and the separation.
    #[command(flatten)]
    pub named: NamedInstance,
}

impl InstanceArgs {
    /// Loads every named instance, in order, with its file's `id` (echoed in results); an
    /// unreadable one is an error naming its file. `separation` overrides every instance's.
    pub fn load(
        &self,
        separation: Option<f64>,
    ) -> Vec<Result<(Instance, Option<serde_json::Value>), FormatError>> {
        let mut out: Vec<_> = self
            .files
            .iter()
            .map(|f| load_instance_file(f, separation))
            .collect();
        out.extend(
            self.named
                .scenario(separation)
                .map(|r| r.map(|i| (i, None))),
        );
        out
    }

    /// Whether any instance was named.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty() && self.named.map.is_none()
    }
}

/// The one way the commands that read an instance (`solve`, `render`, `export`) name it: an
/// instance file (`-`: standard input), or `--map M --scen S --agents K`, the first K agents
/// of a Moving AI scenario.
#[derive(Args, Debug, Clone)]
pub struct NamedInstance {
    /// A Moving AI `.map` file (with --scen and --agents).
    #[arg(long, value_name = "M.map", requires_all = ["scen", "agents"])]
    pub map: Option<PathBuf>,
    /// A Moving AI `.scen` file: its first --agents agents form the instance.
    #[arg(long, value_name = "S.scen", requires_all = ["map", "agents"])]
    pub scen: Option<PathBuf>,
    /// How many agents of the scenario, from its first line.
    #[arg(long, value_name = "K", requires_all = ["map", "scen"])]
    pub agents: Option<usize>,
    /// Override every instance's separation (Moving AI files have none: the default is 0.8;
    /// the classic MAPF rule of vertex and swap conflicts is 0.5).
    #[arg(long, value_name = "D", value_parser = parse_separation, allow_hyphen_values = true)]
    pub separation: Option<f64>,
}

impl NamedInstance {
    /// The scenario instance at `separation` (default 0.8), when `--map` names one.
    pub fn scenario(&self, separation: Option<f64>) -> Option<Result<Instance, FormatError>> {
        let (map, scen, k) = (self.map.as_ref()?, self.scen.as_ref()?, self.agents?);
        let sep = separation.unwrap_or(marrt::model::DEFAULT_SEPARATION);
        Some(marrt::load_scenario(map, scen, k, sep))
    }

    /// The instance and the results file of `[INSTANCE] RESULTS` (`render`, `export`): with
    /// `--map`, `paths` is only the results file. A line's recorded separation is the
    /// caller's to apply: `--separation` is in [`NamedInstance::separation`].
    pub fn with_results(&self, paths: &[PathBuf]) -> anyhow::Result<(Instance, PathBuf)> {
        match (self.scenario(self.separation), paths) {
            (Some(inst), [results]) => Ok((inst?, results.clone())),
            (None, [inst, results]) => Ok((
                load_instance_file(inst, self.separation)?.0,
                results.clone(),
            )),
            (Some(_), _) => Err(UsageError(
                "with --map, --scen and --agents give only the RESULTS file".into(),
            )
            .into()),
            (None, _) => Err(UsageError(
                "give INSTANCE RESULTS, or RESULTS with --map, --scen and --agents".into(),
            )
            .into()),
        }
    }
}

/// Loads an instance file, or one instance object from standard input for `-` (its
/// `map_file` relative to the working directory; its name, when it has none, `stdin`).
pub fn load_instance_file(
    path: &Path,
    separation: Option<f64>,
) -> Result<(Instance, Option<serde_json::Value>), FormatError> {
    if path.as_os_str() != "-" {
        return marrt::format::load_instance_with_id(path, separation);
    }
    let source = "<stdin>".to_owned();
    let text = marrt::limits::read_text_from(std::io::stdin().lock())
        .map_err(|e| FormatError::whole(&source, e.to_string()))?;
    let opts = marrt::format::ReadOptions {
        source: source.clone(),
        base_dir: Some(PathBuf::new()),
        default_name: "stdin".into(),
        separation_override: separation,
        extra_fields: vec!["id"],
    };
    let value: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| marrt::format::instance_json::json_syntax_error(&source, &e))?;
    let instance = marrt::format::instance_json::instance_from_value(&value, &opts)?;
    Ok((instance, value.get("id").cloned()))
}

/// Parses a separation: a positive finite number.
pub fn parse_separation(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(d) if d.is_finite() && d > 0.0 => Ok(d),
        _ => Err(format!("`{text}` is not a positive finite number")),
    }
}

/// The solver settings every solving subcommand takes. Their defaults are the library's,
/// [`Settings::default`]'s (shown by `--help`), but for `--threads`: a command line uses all
/// cores unless told otherwise.
#[derive(Args, Debug, Clone)]
pub struct SolverArgs {
    /// The algorithm (`marrt algorithms` lists them). `auto` runs the portfolio.
    #[arg(short, long, default_value = "auto")]
    pub algorithm: String,
    /// Wall-clock limit per solve: `5s`, `250ms` or seconds (`1.5`).
    #[arg(long, default_value_t = TimeLimit(Settings::default().time_limit, None))]
    pub time_limit: TimeLimit,
    /// Master seed of every random choice.
    #[arg(long, default_value_t = Settings::default().seed)]
    pub seed: u64,
    /// Independent restarts of a randomised solver, at least 1 (run in parallel, best
    /// returned).
    #[arg(long, default_value_t = Settings::default().restarts)]
    pub restarts: usize,
    /// Threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Stop after this many iterations or expansions.
    #[arg(long)]
    pub max_iterations: Option<u64>,
    /// Stop when the search holds this many nodes (a memory cap).
    #[arg(long)]
    pub max_nodes: Option<u64>,
    /// What to minimise: `cost` (the paper's) or `soc` (classic sum of costs).
    #[arg(long, default_value_t = Settings::default().objective)]
    pub objective: Objective,
    /// The MAPF benchmark's conventions, as lacam3, CBSH2-RTC and the Moving AI results
    /// use them: vertex and swap conflicts only (`--separation 0.5`) and the sum of costs
    /// (`--objective soc`). The paper's defaults are 0.8 and `cost`.
    #[arg(long, conflicts_with_all = ["separation", "objective"])]
    pub classic: bool,
    /// MA-RRT*/isMA-RRT*: the tree's first branch — `pp` (a prioritized-planning plan),
    /// `incumbent` or `none` (the paper's algorithm). Same as `-P warm_start=…`.
    #[arg(long, value_name = "none|pp|incumbent")]
    pub warm_start: Option<String>,
    /// An algorithm parameter `NAME=VALUE` (repeatable; `marrt algorithms NAME` lists them).
    #[arg(short = 'P', long = "param", value_name = "NAME=VALUE")]
    pub params: Vec<String>,
}

impl SolverArgs {
    /// The library settings these arguments describe, built and checked by the same
    /// [`SettingsBuilder`] as a job file's configurations: a refused one is a
    /// [`marrt::SolveError`], which the command line exits 2 on.
    pub fn settings(&self) -> anyhow::Result<Settings> {
        if let Some(w) = self
            .time_limit
            .1
            .as_deref()
            .and_then(marrt::units::bare_seconds_warning)
        {
            eprintln!("marrt: warning: --time-limit {w}");
        }
        let mut b = SettingsBuilder {
            time_limit: Some(self.time_limit.0),
            seed: Some(self.seed),
            max_iterations: self.max_iterations,
            max_nodes: self.max_nodes,
            restarts: Some(self.restarts),
            threads: Some(self.threads),
            objective: Some(match self.classic {
                true => Objective::Soc,
                false => self.objective,
            }),
            params: Vec::new(),
        };
        for p in &self.params {
            b.param_assignment(p).context("--param")?;
        }
        if let Some(w) = &self.warm_start {
            b.param("warm_start", w.as_str());
        }
        let solver = marrt::algorithms::find(&self.algorithm).context("--algorithm")?;
        Ok(b.build(solver)?)
    }
}

impl SolverArgs {
    /// The separation to solve at: `explicit` (the command's `--separation`), else the
    /// classic rule's with `--classic`, else the instances' own.
    pub fn separation(&self, explicit: Option<f64>) -> Option<f64> {
        explicit.or(self.classic.then_some(marrt::model::CLASSIC_SEPARATION))
    }
}

/// A time limit as the command line writes it (`5s`, `250ms`, `1.5`), shown the same way, with
/// the text it was read from (`None` for the default), for the bare-number warning.
#[derive(Clone, Debug)]
pub struct TimeLimit(pub Duration, pub Option<String>);

impl std::str::FromStr for TimeLimit {
    type Err = String;

    fn from_str(text: &str) -> Result<TimeLimit, String> {
        marrt::units::parse_duration(text).map(|d| TimeLimit(d, Some(text.to_owned())))
    }
}

impl std::fmt::Display for TimeLimit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0.as_millis() {
            ms if ms % 1000 == 0 => write!(f, "{}s", ms / 1000),
            ms => write!(f, "{ms}ms"),
        }
    }
}

/// How a multi-instance subcommand spends its threads (`--threads` sizes the pool).
#[derive(Args, Debug, Clone)]
pub struct ParallelArgs {
    /// `instances`: many solves at once, one thread each (throughput); `restarts`: one solve
    /// at a time with every thread on its restarts (latency); `auto`: instances when there
    /// are at least as many solves as threads.
    #[arg(long, default_value_t)]
    pub parallel: marrt::engine::Parallel,
}

/// Where a batch writes, and which part of it runs.
#[derive(Args, Debug, Clone)]
pub struct OutputArgs {
    /// Skip the tasks the output already holds (and cut a torn last line): finishes a run that
    /// was killed, with no duplicates. Without it, an existing non-empty output is an error.
    #[arg(long)]
    pub resume: bool,
    /// When another run is writing the output (it holds the file's lock), wait for it to
    /// finish instead of refusing.
    #[arg(long)]
    pub wait: bool,
    /// Run only share I of N (0-based), split by a fixed hash of each instance's key: the N
    /// shares' outputs together are one whole run (`--shard $SLURM_ARRAY_TASK_ID/N`).
    #[arg(long, value_name = "I/N", value_parser = parse_shard)]
    pub shard: Option<marrt::engine::Shard>,
    /// Progress on stderr: `auto` (redrawn on a terminal, a line every 5 s otherwise),
    /// `plain` (a line every 5 s), `off`.
    #[arg(long, default_value_t)]
    pub progress: marrt::engine::Progress,
    /// Run each scenario's agent ladder smallest first and skip its larger rungs after its
    /// first that is not solved (the MAPF tracker's protocol); the skipped are counted in the
    /// summary, and have no line.
    #[arg(long)]
    pub stop_at_failure: bool,
    /// How the results are written.
    #[command(flatten)]
    pub format: FormatArgs,
}

impl OutputArgs {
    /// Refuses `--resume` with CSV output, which has no keys to resume by.
    pub fn check(&self) -> anyhow::Result<()> {
        if self.resume && self.format.format == ResultFormat::Csv {
            return Err(UsageError(
                "--resume needs JSON-lines output (CSV rows carry no keys): resume without \
                 --format csv, or write the CSV in one run"
                    .into(),
            )
            .into());
        }
        Ok(())
    }

    /// Refuses `--resume` when the results go to standard output (`--out -`): nothing there
    /// can be read back.
    pub fn check_out(&self, out: &std::path::Path) -> anyhow::Result<()> {
        if self.resume && out.as_os_str() == "-" {
            return Err(UsageError(
                "--resume reads the results back from their file: standard output (--out -) \
                 cannot be resumed; write to a file to resume"
                    .into(),
            )
            .into());
        }
        Ok(())
    }
}

/// The format results are written in.
#[derive(Args, Debug, Clone)]
pub struct FormatArgs {
    /// `jsonl` (result lines, docs/guide.md "Result line"; what `--resume`, `validate` and
    /// `report` read) or `csv` (a header row, then one row per task: map, scen, agents,
    /// algorithm, status, costs, lower bound, times, seed; docs/guide.md "CSV").
    #[arg(long, default_value_t)]
    pub format: ResultFormat,
}

fn parse_shard(text: &str) -> Result<marrt::engine::Shard, String> {
    text.parse()
}
