//! Job files (`marrt run JOB.json`): instance sources × solver configurations × seeds.
//!
//! A job file is only a compact way to write a list of [`Task`](super::Task)s, so it is read
//! strictly — every unknown field is an error naming it, every configuration is built by
//! the command line's [`SettingsBuilder`] and checked against its solver (every parameter's
//! value included) before anything runs — and then handed to [`super::run_batch`] like
//! any batch. Relative paths in the file are relative to the file's own directory, so a job
//! runs the same from any working directory; and instance keys are the paths as written in
//! the file, so `--resume` and `--shard` agree wherever the job is run from.
//!
//! The schema (every field but `sources` and `configs` optional):
//!
//! ```json
//! {
//!   "comment": "anything: ignored",
//!   "out": "results.jsonl",
//!   "sources": [
//!     {"paper": {"per_cell": 1, "sizes": [10], "agents": [1, 2], "seed": 1,
//!                "obstacles": 0.1, "separation": 0.8}},
//!     {"dir": "instances/", "agents": [5, 10], "separation": 0.5},
//!     {"dir": "mapf-benchmark/", "agents": "10..100:10", "maps": "my-maps/"},
//!     {"files": ["a.json", "b.json"]},
//!     {"scen": "x.scen", "map": "x.map", "agents": [5]}
//!   ],
//!   "configs": [
//!     {"label": "seq-1s", "algorithm": "seq", "time_limit": "1s", "restarts": 1,
//!      "max_iterations": 1000, "max_nodes": 1000000, "objective": "cost", "params": {}}
//!   ],
//!   "time_limit": "5s",
//!   "seeds": [1, 2, 3],
//!   "seed": 1, "repetitions": 3,
//!   "threads": 0, "parallel": "auto",
//!   "stop_at_failure": false
//! }
//! ```
//!
//! `seeds` lists the seeds outright; otherwise `repetitions` runs seeds `seed`,
//! `seed + 1`, … (defaults 1 and 1). A source's `agents` (directories: for their `.scen`
//! files; `scen`: required) lists agent counts or writes a ladder ([`AgentLadder`]); `maps`
//! is a folder its scenarios' maps are looked for in first; its `separation` overrides its
//! instances'.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Duration;

use serde::Deserialize;
use serde_json::Value;

use super::{
    AgentLadder, Config, EngineError, Found, Parallel, Seeds, Source, SourceOptions, Tasks,
    scenario_sources, sources_in_dir,
};
use crate::generate::SetSpec;
use crate::solver::{Objective, Settings, SettingsBuilder};

pub use crate::limits::MAX_TASKS;

/// A job file read and expanded.
#[derive(Clone, Debug)]
pub struct Job {
    /// Every task: for each source's instance, each configuration, each seed, made as the
    /// batch takes it ([`Tasks::product`]).
    pub tasks: Tasks,
    /// The results file the job names, resolved against the job's directory.
    pub out: Option<PathBuf>,
    /// The threads it asks for.
    pub threads: Option<usize>,
    /// The parallel mode it asks for.
    pub parallel: Option<Parallel>,
    /// Rungs of its ladders left out for asking more agents than their scenario has.
    pub rungs_above_size: usize,
    /// Whether a scenario's larger rungs are skipped after its first unsolved one
    /// ([`super::BatchOptions::stop_at_failure`]).
    pub stop_at_failure: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JobFile {
    #[serde(default)]
    #[allow(dead_code)]
    comment: Option<Value>,
    sources: Vec<SourceSpec>,
    configs: Vec<ConfigSpec>,
    #[serde(default)]
    time_limit: Option<DurationSpec>,
    #[serde(default)]
    seeds: Option<Vec<u64>>,
    #[serde(default)]
    seed: Option<u64>,
    #[serde(default)]
    repetitions: Option<u64>,
    #[serde(default)]
    out: Option<PathBuf>,
    #[serde(default)]
    threads: Option<usize>,
    #[serde(default)]
    parallel: Option<String>,
    #[serde(default)]
    stop_at_failure: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SourceSpec {
    #[serde(default)]
    #[allow(dead_code)]
    comment: Option<Value>,
    #[serde(default)]
    paper: Option<PaperSpec>,
    #[serde(default)]
    dir: Option<PathBuf>,
    #[serde(default)]
    files: Option<Vec<PathBuf>>,
    #[serde(default)]
    scen: Option<PathBuf>,
    #[serde(default)]
    map: Option<PathBuf>,
    #[serde(default)]
    agents: Option<AgentsSpec>,
    #[serde(default)]
    maps: Option<PathBuf>,
    #[serde(default)]
    separation: Option<f64>,
}

/// A source's agent counts: a list of numbers, or a ladder as the command line writes it.
#[derive(Deserialize)]
#[serde(untagged)]
enum AgentsSpec {
    Counts(Vec<usize>),
    Ladder(String),
}

impl AgentsSpec {
    fn ladder(&self) -> Result<AgentLadder, String> {
        match self {
            AgentsSpec::Counts(c) => AgentLadder::from_counts(c),
            AgentsSpec::Ladder(t) => t.parse(),
        }
        .map_err(|e| format!("agents: {e}"))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PaperSpec {
    #[serde(default = "one")]
    per_cell: usize,
    #[serde(default)]
    sizes: Option<Vec<u32>>,
    #[serde(default)]
    agents: Option<Vec<usize>>,
    #[serde(default)]
    seed: Option<u64>,
    #[serde(default)]
    obstacles: Option<f64>,
    #[serde(default)]
    separation: Option<f64>,
}

fn one() -> usize {
    1
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ConfigSpec {
    #[serde(default)]
    #[allow(dead_code)]
    comment: Option<Value>,
    #[serde(default)]
    label: Option<String>,
    algorithm: String,
    #[serde(default)]
    time_limit: Option<DurationSpec>,
    #[serde(default)]
    max_iterations: Option<u64>,
    #[serde(default)]
    max_nodes: Option<u64>,
    #[serde(default)]
    restarts: Option<usize>,
    #[serde(default)]
    objective: Option<String>,
    #[serde(default)]
    params: BTreeMap<String, Value>,
}

/// `"5s"`, `"250ms"`, or a number of seconds.
#[derive(Deserialize)]
#[serde(untagged)]
enum DurationSpec {
    Seconds(f64),
    Text(String),
}

impl DurationSpec {
    fn get(&self, field: &str) -> Result<Duration, String> {
        match self {
            DurationSpec::Seconds(s) => crate::units::parse_duration(&s.to_string()),
            DurationSpec::Text(t) => crate::units::parse_duration(t),
        }
        .map_err(|e| format!("{field}: {e}"))
    }
}

/// Reads and expands a job file.
pub fn load_job(path: &Path) -> Result<Job, EngineError> {
    let text = crate::limits::read_text(path).map_err(|e| EngineError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let base = path.parent().unwrap_or(Path::new(""));
    parse_job(&text, base).map_err(|e| match e {
        EngineError::Settings(m) => EngineError::Settings(format!("{}: {m}", path.display())),
        EngineError::Invalid(m) => EngineError::Invalid(format!("{}: {m}", path.display())),
        e => e,
    })
}

/// Expands the job text `text`, whose relative paths are relative to `base`. A configuration
/// whose settings its solver refuses is an [`EngineError::Settings`] naming the configuration;
/// anything else wrong is [`EngineError::Invalid`].
pub fn parse_job(text: &str, base: &Path) -> Result<Job, EngineError> {
    let job: JobFile = serde_json::from_str(text)
        .map_err(|e| {
            if e.is_syntax() || e.is_eof() {
                let problem = crate::format::instance_json::json_problem(&e);
                format!(
                    "line {}, column {}: invalid JSON: {problem}",
                    e.line(),
                    e.column()
                )
            } else {
                e.to_string()
            }
        })
        .map_err(EngineError::Invalid)?;
    if job.sources.is_empty() {
        return Err(EngineError::Invalid("`sources` is empty".into()));
    }
    if job.configs.is_empty() {
        return Err(EngineError::Invalid("`configs` is empty".into()));
    }
    let seeds = match (&job.seeds, job.seed, job.repetitions) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
            return Err(EngineError::Invalid(
                "give `seeds`, or `seed` and `repetitions`, not both".into(),
            ));
        }
        (Some(s), _, _) if s.is_empty() => {
            return Err(EngineError::Invalid("`seeds` is empty".into()));
        }
        (Some(s), _, _) => Seeds::List(s.clone()),
        (None, seed, reps) => {
            let seed = seed.unwrap_or(Settings::default().seed);
            let reps = reps.unwrap_or(1);
            if reps == 0 {
                return Err(EngineError::Invalid(
                    "`repetitions` must be at least 1".into(),
                ));
            }
            if reps > MAX_TASKS {
                return Err(EngineError::Invalid(format!(
                    "`repetitions` {reps} is above the most tasks a job may have, {MAX_TASKS}"
                )));
            }
            Seeds::Range {
                first: seed,
                count: seed.saturating_add(reps) - seed,
            }
        }
    };
    let time_limit = match &job.time_limit {
        Some(d) => Some(d.get("time_limit").map_err(EngineError::Settings)?),
        None => None,
    };
    let parallel = match &job.parallel {
        Some(p) => Some(
            p.parse::<Parallel>()
                .map_err(|e| EngineError::Invalid(format!("parallel: {e}")))?,
        ),
        None => None,
    };
    let configs = job
        .configs
        .iter()
        .enumerate()
        .map(|(i, c)| {
            config(c, time_limit).map_err(|e| {
                let name = c.label.as_deref().unwrap_or(&c.algorithm);
                EngineError::Settings(format!("configs[{i}] (`{name}`): {e}"))
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut labels = std::collections::BTreeSet::new();
    for (label, _, _) in &configs {
        if !labels.insert(label.as_str()) {
            return Err(EngineError::Invalid(format!(
                "two configurations have the label `{label}`: give each a distinct `label`"
            )));
        }
    }
    let per_source = configs.len() as u64 * seeds.len() as u64;
    let mut all = Vec::new();
    let mut rungs_above_size = 0;
    for (i, s) in job.sources.iter().enumerate() {
        let found =
            sources(s, base).map_err(|e| EngineError::Invalid(format!("sources[{i}]: {e}")))?;
        rungs_above_size += found.rungs_above_size;
        all.extend(found.sources);
        if all.len() as u64 * per_source > MAX_TASKS {
            return Err(EngineError::Invalid(format!(
                "sources[{i}]: the job expands to more than {MAX_TASKS} tasks"
            )));
        }
    }
    let configs = configs
        .into_iter()
        .map(|(label, algorithm, settings)| Config {
            label,
            algorithm,
            settings,
        })
        .collect();
    let tasks = Tasks::product(all, configs, seeds);
    Ok(Job {
        tasks,
        // `-` is standard output, not a file `-` beside the job.
        out: job.out.map(|o| {
            if o.as_os_str() == "-" {
                o
            } else {
                base.join(o)
            }
        }),
        threads: job.threads,
        parallel,
        rungs_above_size,
        stop_at_failure: job.stop_at_failure,
    })
}

/// A configuration's label, algorithm and settings (seed still to set), checked against its
/// solver.
fn config(
    c: &ConfigSpec,
    default_limit: Option<Duration>,
) -> Result<(String, String, Settings), String> {
    let solver = crate::algorithms::find(&c.algorithm).map_err(|e| format!("algorithm: {e}"))?;
    let mut b = SettingsBuilder {
        time_limit: match &c.time_limit {
            Some(d) => Some(d.get("time_limit")?),
            None => default_limit,
        },
        max_iterations: c.max_iterations,
        max_nodes: c.max_nodes,
        restarts: c.restarts,
        objective: c
            .objective
            .as_deref()
            .map(str::parse::<Objective>)
            .transpose()
            .map_err(|e| format!("objective: {e}"))?,
        ..SettingsBuilder::default()
    };
    for (k, v) in &c.params {
        b.param_value(k, v).map_err(|e| e.to_string())?;
    }
    let s = b.build(solver).map_err(|e| e.to_string())?;
    let label = c.label.clone().unwrap_or_else(|| c.algorithm.clone());
    Ok((label, c.algorithm.clone(), s))
}

/// The instances of one source entry.
fn sources(s: &SourceSpec, base: &Path) -> Result<Found, String> {
    let kinds = [
        s.paper.is_some(),
        s.dir.is_some(),
        s.files.is_some(),
        s.scen.is_some(),
    ];
    if kinds.iter().filter(|&&k| k).count() != 1 {
        return Err("give exactly one of `paper`, `dir`, `files`, `scen`".into());
    }
    if s.map.is_some() && s.scen.is_none() {
        return Err("`map` goes with `scen`".into());
    }
    if s.maps.is_some() && s.scen.is_none() && s.dir.is_none() {
        return Err("`maps` goes with `scen` or `dir`".into());
    }
    if let Some(d) = s.separation
        && !(d.is_finite() && d > 0.0)
    {
        return Err(format!("separation: {d} is not a positive finite number"));
    }
    let opts = SourceOptions {
        agents: s
            .agents
            .as_ref()
            .map(AgentsSpec::ladder)
            .transpose()?
            .unwrap_or_default(),
        separation: s.separation,
        maps: s.maps.as_ref().map(|m| base.join(m)),
    };
    if let Some(p) = &s.paper {
        if s.agents.is_some() {
            return Err("`agents` of a `paper` source goes inside `paper`".into());
        }
        let mut spec = SetSpec::paper(p.per_cell, p.seed.unwrap_or(1));
        if let Some(v) = &p.sizes {
            spec.sizes = v.clone();
        }
        if let Some(v) = &p.agents {
            spec.agents = v.clone();
        }
        if let Some(v) = p.obstacles {
            spec.obstacles = v;
        }
        if let Some(v) = s.separation.or(p.separation) {
            spec.separation = v;
        }
        if spec.per_cell == 0 || spec.sizes.is_empty() || spec.agents.is_empty() {
            return Err("paper: `per_cell`, `sizes` and `agents` must not be empty".into());
        }
        let count = (spec.per_cell as u64)
            .saturating_mul(spec.sizes.len() as u64)
            .saturating_mul(spec.agents.len() as u64);
        if count > MAX_TASKS {
            return Err(format!(
                "paper: {count} instances is above the most tasks a job may have, {MAX_TASKS}"
            ));
        }
        // Generated names are unique only within one seed; the seed keeps keys distinct
        // when a job holds two paper sets.
        let seed = spec.seed;
        let sources = Source::generated_set(spec)
            .into_iter()
            .map(|src| {
                let key = format!("paper-seed{seed}/{}", src.key());
                src.with_key(key)
            })
            .collect();
        return Ok(Found {
            sources,
            ..Found::default()
        });
    }
    if let Some(d) = &s.dir {
        let prefix = d.display().to_string();
        let prefix = prefix.trim_end_matches('/');
        let found = sources_in_dir(&base.join(d), prefix, &opts)?;
        if found.sources.is_empty() && found.rungs_above_size == 0 {
            return Err(format!(
                "dir: no instance files under {}",
                base.join(d).display()
            ));
        }
        return Ok(found);
    }
    if let Some(files) = &s.files {
        if s.agents.is_some() {
            return Err("`agents` goes with `scen` or `dir`".into());
        }
        let sources = files
            .iter()
            .map(|f| Source::file(base.join(f), s.separation).with_key(f.display().to_string()))
            .collect();
        return Ok(Found {
            sources,
            ..Found::default()
        });
    }
    let scen = s.scen.as_ref().expect("one kind is given");
    if opts.agents.is_empty() {
        return Err("`scen` needs `agents`: agent counts, [5, 10] or \"10..100:10\"".into());
    }
    let map = s.map.as_ref().map(|m| base.join(m));
    Ok(scenario_sources(
        &base.join(scen),
        map.as_deref(),
        &scen.display().to_string(),
        &opts,
    ))
}
