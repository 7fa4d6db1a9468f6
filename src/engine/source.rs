//! Where a task's instance comes from, loaded at most once however many tasks share it.
//!
//! A [`Source`] is a cheap, cloneable handle (an `Arc`) to a loader and a
//! once-filled cell holding the [`Problem`] built from it. Every configuration of an
//! experiment that names the same source shares one handle, so the file is read and the
//! distance tables are computed once; and the problem is freed when the last task holding the
//! handle is done, so a batch of thousands of files never holds them all in memory.

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use super::ladder::AgentLadder;
use crate::generate::{SetSpec, paper_instance};
use crate::model::{DEFAULT_SEPARATION, Halt, Halted, Instance, Problem};

/// A shareable, lazily loaded instance (see the module docs).
#[derive(Clone)]
pub struct Source(Arc<Inner>);

struct Inner {
    key: String,
    /// The key without the agent count: shared by every rung of a scenario's ladder.
    ladder_key: String,
    name: String,
    loader: Loader,
    problem: OnceLock<Result<Arc<Problem>, String>>,
    /// Held while the problem is loaded, so that concurrent tasks load it once.
    loading: parking_lot::Mutex<()>,
    /// An instance file's `id` field, known once the file is loaded; results echo it.
    file_id: OnceLock<Option<serde_json::Value>>,
    /// A scenario's map stem, known once the scenario is read (even if the map is missing).
    map_name: OnceLock<String>,
}

#[derive(Clone)]
enum Loader {
    Ready(Instance),
    Prepared(Arc<Problem>),
    File {
        path: PathBuf,
        separation: Option<f64>,
    },
    Scenario {
        map: Option<PathBuf>,
        /// A folder to look for the map in first (`--maps DIR`), when `map` is not given.
        maps: Option<PathBuf>,
        scen: PathBuf,
        agents: usize,
        separation: Option<f64>,
    },
    Generated {
        spec: Arc<SetSpec>,
        size: u32,
        agents: usize,
        index: usize,
    },
}

impl std::fmt::Debug for Source {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Source").field("key", &self.0.key).finish()
    }
}

fn stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string())
}

impl Loader {
    /// The agent count of a scenario.
    fn agents(&self) -> Option<usize> {
        match self {
            Loader::Scenario { agents, .. } => Some(*agents),
            _ => None,
        }
    }

    /// What a key adds to the instance's base identity: `#k<agents>` for a scenario (when
    /// `with_agents`), and `@d<separation>` when the separation is overridden, so one file or
    /// scenario at two separations is two tasks.
    fn key_suffix(&self, with_agents: bool) -> String {
        let separation = match self {
            Loader::File { separation, .. } | Loader::Scenario { separation, .. } => *separation,
            Loader::Ready(_) | Loader::Prepared(_) | Loader::Generated { .. } => None,
        };
        let mut suffix = match self.agents() {
            Some(k) if with_agents => format!("#k{k}"),
            _ => String::new(),
        };
        if let Some(d) = separation {
            suffix.push_str(&format!("@d{d}"));
        }
        suffix
    }
}

impl Source {
    /// A source keyed `base` plus the loader's [`Loader::key_suffix`].
    fn new(base: String, name: String, loader: Loader) -> Source {
        Source(Arc::new(Inner {
            key: base.clone() + &loader.key_suffix(true),
            ladder_key: base + &loader.key_suffix(false),
            name,
            loader,
            problem: OnceLock::new(),
            loading: parking_lot::Mutex::new(()),
            file_id: OnceLock::new(),
            map_name: OnceLock::new(),
        }))
    }

    /// An instance already in memory. Its key is its name.
    pub fn instance(instance: Instance) -> Source {
        let name = instance.name().to_owned();
        Source::new(name.clone(), name, Loader::Ready(instance))
    }

    /// A problem already built (a library caller's, solved again and again): its tables,
    /// grown by earlier solves, are shared, not derived anew. Its key is its instance's name.
    pub fn prepared(problem: Arc<Problem>) -> Source {
        let name = problem.instance().name().to_owned();
        Source::new(name.clone(), name, Loader::Prepared(problem))
    }

    /// An instance file (`.json`, see [`crate::format::instance_json`]), read when first
    /// needed; `separation` overrides the file's own. Its key is the path as given, plus
    /// `@d<separation>` when overridden, so one file at two separations is two tasks.
    pub fn file(path: impl Into<PathBuf>, separation: Option<f64>) -> Source {
        let path = path.into();
        Source::new(
            path.display().to_string(),
            stem(&path),
            Loader::File { path, separation },
        )
    }

    /// The first `agents` agents of a Moving AI scenario. Without `map`, the map is the file
    /// the scenario's first line names, found by [`find_scenario_map`] (beside the scenario,
    /// or in the download's `mapf-map/` folder; see [`Source::with_maps`] for a folder of
    /// one's own). The separation defaults to 0.8. Its key is `<scen path>#k<agents>`, plus
    /// `@d<separation>` when given.
    pub fn scenario(
        map: Option<PathBuf>,
        scen: impl Into<PathBuf>,
        agents: usize,
        separation: Option<f64>,
    ) -> Source {
        let scen = scen.into();
        Source::new(
            scen.display().to_string(),
            format!("{}-k{agents}", stem(&scen)),
            Loader::Scenario {
                map,
                maps: None,
                scen,
                agents,
                separation,
            },
        )
    }

    /// The same source looking for its scenario's map in `dir` first (`--maps DIR`), before
    /// the places [`find_scenario_map`] looks; no change to a source that is not a scenario
    /// or names its map. A builder step like [`Source::with_key`]; the key is unchanged.
    pub fn with_maps(self, dir: Option<PathBuf>) -> Source {
        let mut loader = self.0.loader.clone();
        if let Loader::Scenario { maps, .. } = &mut loader {
            *maps = dir;
        }
        Source(Arc::new(Inner {
            key: self.0.key.clone(),
            ladder_key: self.0.ladder_key.clone(),
            name: self.0.name.clone(),
            loader,
            problem: OnceLock::new(),
            loading: parking_lot::Mutex::new(()),
            file_id: OnceLock::new(),
            map_name: OnceLock::new(),
        }))
    }

    /// The instance at `(size, agents, index)` of a generated set, made when first needed.
    /// Its key is its name, `paper-30x30-n05-017` (so the spec's seed should be unique in a run).
    pub fn generated(spec: Arc<SetSpec>, size: u32, agents: usize, index: usize) -> Source {
        let name = crate::generate::instance_name(size, agents, index);
        Source::new(
            name.clone(),
            name,
            Loader::Generated {
                spec,
                size,
                agents,
                index,
            },
        )
    }

    /// Every instance of a generated set, in its canonical order.
    pub fn generated_set(spec: SetSpec) -> Vec<Source> {
        let spec = Arc::new(spec);
        spec.coordinates()
            .into_iter()
            .map(|(s, n, i)| Source::generated(spec.clone(), s, n, i))
            .collect()
    }

    /// The same source with its key rooted at `base` instead of the path as given (the
    /// identity shards and default task keys use); the `#k<agents>` and `@d<separation>`
    /// suffixes follow as in the constructors. A builder step: the copy starts unloaded, so
    /// call it before the problem is needed.
    pub fn with_key(self, base: impl Into<String>) -> Source {
        Source::new(base.into(), self.0.name.clone(), self.0.loader.clone())
    }

    /// The stable identity of the instance.
    pub fn key(&self) -> &str {
        &self.0.key
    }

    /// The key without a scenario's agent count (the key itself for any other source): what
    /// the rungs of one scenario's ladder share. Shards split by it, so a scenario's rungs
    /// land in one share and `--stop-at-failure` sees them all.
    pub fn ladder_key(&self) -> &str {
        &self.0.ladder_key
    }

    /// The agent count of a scenario source (a rung of its ladder); `None` for other sources.
    pub fn agents(&self) -> Option<usize> {
        self.0.loader.agents()
    }

    /// The name results carry when the instance cannot be loaded (a file's stem); once
    /// loaded, results carry the instance's own name.
    pub fn fallback_name(&self) -> &str {
        &self.0.name
    }

    /// A Moving AI source's map and scenario stems (`random-32-32-10`,
    /// `random-32-32-10-random-1`), which result lines carry; the map once
    /// [`Source::problem`] has read the scenario. `None` for other sources.
    pub fn scenario_names(&self) -> Option<(Option<String>, String)> {
        match &self.0.loader {
            Loader::Scenario { map, scen, .. } => Some((
                map.as_deref()
                    .map(stem)
                    .or_else(|| self.0.map_name.get().cloned()),
                stem(scen),
            )),
            _ => None,
        }
    }

    /// The `id` field of an instance file, once [`Source::problem`] has loaded it.
    pub fn file_id(&self) -> Option<serde_json::Value> {
        self.0.file_id.get().cloned().flatten()
    }

    /// The problem, loaded and derived on first call (concurrent callers wait for the one
    /// load); the error is the reader's message, naming the file and what is wrong.
    pub fn problem(&self) -> Result<Arc<Problem>, String> {
        Ok(self.problem_until(Halt::NEVER)?.expect("never halted"))
    }

    /// [`Source::problem`], polling `halt` while a map is read and its tables built (seconds
    /// for a 4096×4096 map): `Ok(None)` when it said stop. A load stopped by one task's
    /// deadline is not kept: the next task sharing the source loads it under its own.
    pub fn problem_until(&self, halt: Halt<'_>) -> Result<Option<Arc<Problem>>, String> {
        if let Some(p) = self.0.problem.get() {
            return p.clone().map(Some);
        }
        // One load at a time: the others wait for it, then find it done (or, when it was
        // stopped, load under their own halt).
        let _one = self.0.loading.lock();
        if let Some(p) = self.0.problem.get() {
            return p.clone().map(Some);
        }
        let loaded = match &self.0.loader {
            Loader::Prepared(p) => Ok(p.clone()),
            _ => match self.load(halt) {
                Ok(Some(i)) => match Problem::new_until(i, halt) {
                    Ok(p) => Ok(Arc::new(p)),
                    Err(Halted) => return Ok(None),
                },
                Ok(None) => return Ok(None),
                Err(e) => Err(e),
            },
        };
        self.0.problem.get_or_init(|| loaded).clone().map(Some)
    }

    /// The instance (`Ok(None)`: `halt` stopped the reading of a scenario's map).
    fn load(&self, halt: Halt<'_>) -> Result<Option<Instance>, String> {
        match &self.0.loader {
            Loader::Ready(i) => Ok(Some(i.clone())),
            Loader::Prepared(p) => Ok(Some(p.instance().clone())),
            Loader::File { path, separation } => {
                let (instance, id) = crate::format::load_instance_with_id(path, *separation)
                    .map_err(|e| e.to_string())?;
                let _ = self.0.file_id.set(id);
                Ok(Some(instance))
            }
            Loader::Scenario {
                map,
                maps,
                scen,
                agents,
                separation,
            } => {
                let map = match map {
                    Some(m) => m.clone(),
                    None => {
                        let (file, line) = named_map(scen)?;
                        let _ = self.0.map_name.set(stem(&file));
                        locate_map(scen, &file, line, maps.as_deref())?
                    }
                };
                // A map found by name (not one the user named) must be a regular file: a FIFO
                // there would block the load, a device never end.
                if let Ok(Some(kind)) = crate::limits::regular_file_kind(&map) {
                    return Err(format!(
                        "{}: the map file is {kind}, not a regular file",
                        map.display()
                    ));
                }
                let _ = self.0.map_name.set(stem(&map));
                crate::format::movingai::load_scenario_until(
                    &map,
                    scen,
                    *agents,
                    separation.unwrap_or(DEFAULT_SEPARATION),
                    halt,
                )
                .map_err(|e| e.to_string())
            }
            Loader::Generated {
                spec,
                size,
                agents,
                index,
            } => paper_instance(*size, *agents, *index, spec)
                .map(Some)
                .map_err(|e| e.to_string()),
        }
    }
}

/// The folder of `.map` files in the Moving AI benchmark download, beside its `scen-random/`
/// and `scen-even/` folders of `.scen` files.
pub const DOWNLOAD_MAP_DIR: &str = "mapf-map";

/// The map a scenario names on its first agent line (only the file name counts: the column
/// may hold a path from the benchmark's own machines), looked for in `maps` when given, then
/// beside the scenario, then in a [`DOWNLOAD_MAP_DIR`] folder beside the scenario's folder
/// (the download's layout, `mapf-map/` next to `scen-random/`). The first that exists is
/// the map; an error names the scenario's line, the map and every place looked.
pub fn find_scenario_map(scen: &Path, maps: Option<&Path>) -> Result<PathBuf, String> {
    let (file, line) = named_map(scen)?;
    locate_map(scen, &file, line, maps)
}

/// The map file name a scenario's first agent line names, and that line.
fn named_map(scen: &Path) -> Result<(PathBuf, usize), String> {
    let text = crate::limits::read_text(scen).map_err(|e| format!("{}: {e}", scen.display()))?;
    let agents =
        crate::format::parse_scen(&text, &scen.display().to_string()).map_err(|e| e.to_string())?;
    let first = agents
        .first()
        .ok_or_else(|| format!("{}: the scenario has no agents", scen.display()))?;
    let file = Path::new(&first.map).file_name().ok_or_else(|| {
        format!(
            "{}: no map file named on line {}",
            scen.display(),
            first.line
        )
    })?;
    Ok((PathBuf::from(file), first.line))
}

/// Where the map `file` that `scen` names on `line` is (see [`find_scenario_map`]).
fn locate_map(
    scen: &Path,
    file: &Path,
    line: usize,
    maps: Option<&Path>,
) -> Result<PathBuf, String> {
    let beside = scen.parent().unwrap_or(Path::new(""));
    let above = match beside.parent() {
        Some(p) => p.to_path_buf(),
        // `x.scen` or `/x.scen`: the folder above the working directory (or the root).
        None if beside.as_os_str().is_empty() => PathBuf::from(".."),
        None => beside.to_path_buf(),
    };
    let places: Vec<PathBuf> = maps
        .into_iter()
        .map(Path::to_path_buf)
        .chain([beside.to_path_buf(), above.join(DOWNLOAD_MAP_DIR)])
        .collect();
    if let Some(found) = places.iter().map(|d| d.join(file)).find(|p| p.is_file()) {
        return Ok(found);
    }
    let looked: Vec<String> = places
        .iter()
        .map(|d| match d.as_os_str().is_empty() {
            true => "./".to_owned(),
            false => format!("{}/", d.display()),
        })
        .collect();
    Err(format!(
        "{}: line {line} names the map `{}`, which is in none of {} (give its folder with --maps DIR)",
        scen.display(),
        file.display(),
        looked.join(", ")
    ))
}

/// How the files a batch names become sources: the agent counts of each `.scen` file, the
/// separation of every instance, and a folder of maps.
#[derive(Clone, Debug, Default)]
pub struct SourceOptions {
    /// The agent counts each `.scen` file is solved at, one source per rung; an empty ladder
    /// passes `.scen` files over.
    pub agents: AgentLadder,
    /// Overrides every instance's separation (`.scen` files default to 0.8).
    pub separation: Option<f64>,
    /// A folder to look for scenarios' maps in first (`--maps DIR`).
    pub maps: Option<PathBuf>,
}

/// The sources a batch found, and what it passed over.
#[derive(Debug, Default)]
pub struct Found {
    /// One per instance file, and one per `.scen` file and rung.
    pub sources: Vec<Source>,
    /// `.scen` files passed over for want of agent counts.
    pub scen_without_agents: usize,
    /// Rungs left out because they ask for more agents than their scenario has.
    pub rungs_above_size: usize,
}

impl Found {
    /// Adds what `other` found.
    pub fn extend(&mut self, other: Found) {
        self.sources.extend(other.sources);
        self.scen_without_agents += other.scen_without_agents;
        self.rungs_above_size += other.rungs_above_size;
    }
}

/// One source per rung of `opts.agents` that `scen` has agents for, each keyed `key`
/// (`#k<agents>` follows) and taking its map from `map` when given. A scenario that cannot
/// be read keeps every rung: each becomes an error line naming the file.
pub fn scenario_sources(scen: &Path, map: Option<&Path>, key: &str, opts: &SourceOptions) -> Found {
    let size = crate::limits::read_text(scen)
        .ok()
        .and_then(|t| crate::format::parse_scen(&t, "").ok())
        .map(|a| a.len());
    let mut found = Found::default();
    for &k in opts.agents.rungs() {
        if size.is_some_and(|n| k > n) {
            found.rungs_above_size += 1;
            continue;
        }
        let s = Source::scenario(map.map(Path::to_path_buf), scen, k, opts.separation)
            .with_maps(opts.maps.clone())
            .with_key(key);
        found.sources.push(s);
    }
    found
}

/// Every instance file under `dir` (recursively, in sorted path order): each `.json` file,
/// and each `.scen` file once per rung of `opts.agents` it has agents for (none when the
/// ladder is empty).
///
/// A source's key is `key_prefix/<path relative to dir>` (with `/` separators, and
/// `#k<agents>` for scenarios), so it does not depend on the working directory or on how
/// `dir` was spelled: a resumed or sharded run elsewhere computes the same keys. Each
/// directory is visited once (by device and inode): a symlink loop is reported on stderr and
/// not followed. Only regular files are instance files. An [`interrupt`](super::interrupt)
/// ends the walk with an error. The download's layout (`mapf-map/` beside `scen-*/`) needs
/// nothing more: its `.map` files are not instances, and each scenario finds its map there
/// ([`find_scenario_map`]).
pub fn sources_in_dir(dir: &Path, key_prefix: &str, opts: &SourceOptions) -> Result<Found, String> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    // Directories by device and inode: one reached twice (a symlink to a parent, two links to
    // one tree) is a loop or a repeat, reported and not followed, so every directory is
    // visited once and the walk ends.
    let mut visited = rustc_hash::FxHashSet::default();
    let meta =
        |p: &Path| std::fs::metadata(p).map_err(|e| format!("{}: cannot read: {e}", p.display()));
    visited.insert(super::file_identity(&meta(dir)?));
    // Polled at every entry: one directory may hold millions.
    let interrupted = || match super::interrupted() {
        Some(sig) => Err(format!(
            "{}: interrupted (signal {sig}) while looking for instance files",
            dir.display()
        )),
        None => Ok(()),
    };
    while let Some(d) = stack.pop() {
        interrupted()?;
        let entries = std::fs::read_dir(&d)
            .map_err(|e| format!("{}: cannot read the directory: {e}", d.display()))?;
        for e in entries {
            interrupted()?;
            let p = e
                .map_err(|e| format!("{}: cannot read the directory: {e}", d.display()))?
                .path();
            // A dangling symlink is no instance file.
            let Ok(m) = std::fs::metadata(&p) else {
                continue;
            };
            if m.is_dir() {
                // Without an identity (no inodes) a directory is always visited.
                let id = super::file_identity(&m);
                if id.is_none() || visited.insert(id) {
                    stack.push(p);
                } else {
                    eprintln!(
                        "marrt: {}: a directory already visited (a symlink loop or a second \
                         link to it); not followed",
                        p.display()
                    );
                }
            } else if m.is_file() {
                // Only regular files: a FIFO would block the walk, a device never ends.
                files.push(p);
            }
        }
    }
    files.sort();
    let mut found = Found::default();
    for p in files {
        let rel: Vec<String> = p
            .strip_prefix(dir)
            .unwrap_or(&p)
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        let key = format!("{key_prefix}/{}", rel.join("/"));
        match p.extension().and_then(|x| x.to_str()) {
            Some("json") => found
                .sources
                .push(Source::file(p, opts.separation).with_key(key)),
            Some("scen") if opts.agents.is_empty() => found.scen_without_agents += 1,
            Some("scen") => found.extend(scenario_sources(&p, None, &key, opts)),
            _ => {}
        }
    }
    Ok(found)
}
