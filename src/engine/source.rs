//! Where a task's instance comes from, loaded at most once however many tasks share it.
//!
//! A [`Source`] is a cheap, cloneable handle (an `Arc`) to a loader and a
//! once-filled cell holding the [`Problem`] built from it. Every configuration of an
//! experiment that names the same source shares one handle, so the file is read and the
//! distance tables are computed once; and the problem is freed when the last task holding the
//! handle is done, so a batch of thousands of files never holds them all in memory.

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use crate::generate::{SetSpec, paper_instance};
use crate::model::{DEFAULT_SEPARATION, Instance, Problem};

/// A shareable, lazily loaded instance (see the module docs).
#[derive(Clone)]
pub struct Source(Arc<Inner>);

struct Inner {
    key: String,
    name: String,
    loader: Loader,
    problem: OnceLock<Result<Arc<Problem>, String>>,
    /// An instance file's `id` field, known once the file is loaded; results echo it.
    file_id: OnceLock<Option<serde_json::Value>>,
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
    /// What a key adds to the instance's base identity: `#k<agents>` for a scenario, and
    /// `@d<separation>` when the separation is overridden, so one file or scenario at two
    /// separations is two tasks.
    fn key_suffix(&self) -> String {
        let (agents, separation) = match self {
            Loader::File { separation, .. } => (None, *separation),
            Loader::Scenario {
                agents, separation, ..
            } => (Some(*agents), *separation),
            Loader::Ready(_) | Loader::Prepared(_) | Loader::Generated { .. } => (None, None),
        };
        let mut suffix = agents.map_or_else(String::new, |k| format!("#k{k}"));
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
            key: base + &loader.key_suffix(),
            name,
            loader,
            problem: OnceLock::new(),
            file_id: OnceLock::new(),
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
    /// the scenario's first line names, looked up next to the scenario. The separation
    /// defaults to 0.8. Its key is `<scen path>#k<agents>`, plus `@d<separation>` when given.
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
                scen,
                agents,
                separation,
            },
        )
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

    /// The stable identity of the instance: shards split by it.
    pub fn key(&self) -> &str {
        &self.0.key
    }

    /// The name results carry when the instance cannot be loaded (a file's stem); once
    /// loaded, results carry the instance's own name.
    pub fn fallback_name(&self) -> &str {
        &self.0.name
    }

    /// The `id` field of an instance file, once [`Source::problem`] has loaded it.
    pub fn file_id(&self) -> Option<serde_json::Value> {
        self.0.file_id.get().cloned().flatten()
    }

    /// The problem, loaded and derived on first call (concurrent callers wait for the one
    /// load); the error is the reader's message, naming the file and what is wrong.
    pub fn problem(&self) -> Result<Arc<Problem>, String> {
        self.0
            .problem
            .get_or_init(|| match &self.0.loader {
                Loader::Prepared(p) => Ok(p.clone()),
                _ => self.load().map(|i| Arc::new(Problem::new(i))),
            })
            .clone()
    }

    fn load(&self) -> Result<Instance, String> {
        match &self.0.loader {
            Loader::Ready(i) => Ok(i.clone()),
            Loader::Prepared(p) => Ok(p.instance().clone()),
            Loader::File { path, separation } => {
                let (instance, id) = crate::format::load_instance_with_id(path, *separation)
                    .map_err(|e| e.to_string())?;
                let _ = self.0.file_id.set(id);
                Ok(instance)
            }
            Loader::Scenario {
                map,
                scen,
                agents,
                separation,
            } => {
                let map = match map {
                    Some(m) => m.clone(),
                    None => scenario_map(scen)?,
                };
                // A map found by name (not one the user named) must be a regular file: a FIFO
                // there would block the load, a device never end.
                if let Ok(Some(kind)) = crate::limits::regular_file_kind(&map) {
                    return Err(format!(
                        "{}: the map file is {kind}, not a regular file",
                        map.display()
                    ));
                }
                crate::format::load_scenario(
                    &map,
                    scen,
                    *agents,
                    separation.unwrap_or(DEFAULT_SEPARATION),
                )
                .map_err(|e| e.to_string())
            }
            Loader::Generated {
                spec,
                size,
                agents,
                index,
            } => paper_instance(*size, *agents, *index, spec).map_err(|e| e.to_string()),
        }
    }
}

/// The map a scenario names on its first agent line, next to the scenario file.
fn scenario_map(scen: &Path) -> Result<PathBuf, String> {
    let text = crate::limits::read_text(scen).map_err(|e| format!("{}: {e}", scen.display()))?;
    let agents =
        crate::format::parse_scen(&text, &scen.display().to_string()).map_err(|e| e.to_string())?;
    let first = agents
        .first()
        .ok_or_else(|| format!("{}: the scenario has no agents", scen.display()))?;
    // The column may hold a path from the benchmark's own layout: only its file name counts.
    let file = Path::new(&first.map).file_name().ok_or_else(|| {
        format!(
            "{}: no map file named on line {}",
            scen.display(),
            first.line
        )
    })?;
    Ok(scen.parent().unwrap_or(Path::new("")).join(file))
}

/// Every instance file under `dir` (recursively, in sorted path order): each `.json` file,
/// and each `.scen` file once per count in `scen_agents` (none when it is empty). Returns the
/// sources and how many `.scen` files were passed over for want of `scen_agents`.
///
/// A source's key is `key_prefix/<path relative to dir>` (with `/` separators, and
/// `#k<agents>` for scenarios), so it does not depend on the working directory or on how
/// `dir` was spelled: a resumed or sharded run elsewhere computes the same keys. Each
/// directory is visited once (by device and inode): a symlink loop is reported on stderr and
/// not followed. Only regular files are instance files. An [`interrupt`](super::interrupt)
/// ends the walk with an error.
pub fn sources_in_dir(
    dir: &Path,
    key_prefix: &str,
    scen_agents: &[usize],
    separation: Option<f64>,
) -> Result<(Vec<Source>, usize), String> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    // Directories by device and inode: one reached twice (a symlink to a parent, two links to
    // one tree) is a loop or a repeat, reported and not followed, so every directory is
    // visited once and the walk ends.
    let mut visited = rustc_hash::FxHashSet::default();
    let meta =
        |p: &Path| std::fs::metadata(p).map_err(|e| format!("{}: cannot read: {e}", p.display()));
    visited.insert(super::file_identity(&meta(dir)?));
    while let Some(d) = stack.pop() {
        if let Some(sig) = super::interrupted() {
            return Err(format!(
                "{}: interrupted (signal {sig}) while looking for instance files",
                dir.display()
            ));
        }
        let entries = std::fs::read_dir(&d)
            .map_err(|e| format!("{}: cannot read the directory: {e}", d.display()))?;
        for e in entries {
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
    let mut out = Vec::new();
    let mut skipped = 0;
    for p in files {
        let rel: Vec<String> = p
            .strip_prefix(dir)
            .unwrap_or(&p)
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        let key = format!("{key_prefix}/{}", rel.join("/"));
        match p.extension().and_then(|x| x.to_str()) {
            Some("json") => out.push(Source::file(p, separation).with_key(key)),
            Some("scen") if scen_agents.is_empty() => skipped += 1,
            Some("scen") => {
                for &k in scen_agents {
                    out.push(
                        Source::scenario(None, p.clone(), k, separation).with_key(key.clone()),
                    );
                }
            }
            _ => {}
        }
    }
    Ok((out, skipped))
}
