//! Other solvers' runs as result lines: a [`PeerRun`] (lacam's `result.txt`, a CBSH2-RTC path
//! file) is matched to its Moving AI map and scenario, its plan validated from scratch with the
//! project's validator under the classic rule ([`PEER_SEPARATION`], 0.5), and written as a
//! [`SolveResult`] the report puts beside marrt's lines.
//!
//! The peers' files name at most the map's file name, never the scenario; the scenario is the
//! one whose first agents have the run's starts and goals, found among the `.scen` files of
//! the directories given ([`MovingAiFiles`]). A run whose plan the validator rejects, or
//! whose reported costs are not what its plan gives, becomes an `error` line saying why.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde_json::Value;

use crate::format::claim::{CheckOptions, Claim, Verdict, judge};
use crate::format::movingai::read_text;
use crate::format::{
    FormatError, PEER_SEPARATION, PeerRun, SolveResult, Status, parse_map, parse_scen,
};
use crate::model::{Grid, Instance, Problem, validate_coords};

/// How deep [`MovingAiFiles::scan`] looks below a directory: the download's `DIR/mapf-map/`
/// and `DIR/scen-random/`, the repository's `data/movingai/<map>/`, one level more for a
/// parent of either. Symbolic links to directories are not followed, so no loop is possible.
const SCAN_DEPTH: usize = 3;

/// A scenario's agents as `(map file name, start, goal)`.
type ScenAgents = Vec<(String, [i64; 2], [i64; 2])>;

/// The Moving AI maps and scenarios under some directories, by file name, read on demand.
#[derive(Debug, Default)]
pub struct MovingAiFiles {
    maps: HashMap<String, PathBuf>,
    scens: Vec<PathBuf>,
    grids: HashMap<PathBuf, Arc<Grid>>,
    /// Each scenario's agents `(map file name, start, goal)`, once read.
    agents: HashMap<PathBuf, ScenAgents>,
}

impl MovingAiFiles {
    /// Finds every `.map` and `.scen` file in `dirs` and their subdirectories (up to
    /// [`SCAN_DEPTH`] levels down), in name order.
    pub fn scan(dirs: &[PathBuf]) -> Result<MovingAiFiles, FormatError> {
        let mut files = MovingAiFiles::default();
        let mut stack: Vec<(PathBuf, usize)> = dirs.iter().map(|d| (d.clone(), 0)).collect();
        let mut scens = Vec::new();
        while let Some((dir, depth)) = stack.pop() {
            let name = dir.display().to_string();
            let entries = std::fs::read_dir(&dir).map_err(|e| {
                FormatError::whole(&name, format!("cannot read the directory: {e}"))
            })?;
            for entry in entries {
                let entry = entry.map_err(|e| FormatError::whole(&name, e.to_string()))?;
                let path = entry.path();
                let kind = entry
                    .file_type()
                    .map_err(|e| FormatError::whole(&name, e.to_string()))?;
                if kind.is_dir() {
                    if depth < SCAN_DEPTH {
                        stack.push((path, depth + 1));
                    }
                    continue;
                }
                let file = entry.file_name().to_string_lossy().into_owned();
                match path.extension().and_then(|x| x.to_str()) {
                    Some("map") => {
                        files.maps.entry(file).or_insert(path);
                    }
                    Some("scen") => scens.push(path),
                    _ => {}
                }
            }
        }
        scens.sort();
        files.scens = scens;
        Ok(files)
    }

    /// The map called `file`: among the scanned ones, else beside `near` (a peer's output).
    fn map_path(&self, file: &str, near: &Path) -> Option<PathBuf> {
        let beside = near.parent().map(|d| d.join(file));
        self.maps
            .get(file)
            .cloned()
            .or_else(|| beside.filter(|p| p.is_file()))
    }

    fn grid(&mut self, path: &Path) -> Result<Arc<Grid>, FormatError> {
        if let Some(g) = self.grids.get(path) {
            return Ok(g.clone());
        }
        let grid = Arc::new(parse_map(&read_text(path)?, &path.display().to_string())?);
        self.grids.insert(path.to_path_buf(), grid.clone());
        Ok(grid)
    }

    /// The scenario whose first agents are `endpoints`, with the map file it names; when
    /// `map_file` is given, only scenarios on that map are tried.
    fn scenario(
        &mut self,
        map_file: Option<&str>,
        endpoints: &[([i64; 2], [i64; 2])],
    ) -> Result<Option<(PathBuf, String)>, FormatError> {
        let stem = map_file.map(|m| m.strip_suffix(".map").unwrap_or(m).to_owned());
        for path in self.scens.clone() {
            let file = path.file_name().map(|f| f.to_string_lossy().into_owned());
            // The benchmark's scenarios are named after their map: skip the others unread.
            if let (Some(stem), Some(file)) = (&stem, &file)
                && !file.starts_with(&format!("{stem}-"))
            {
                continue;
            }
            if !self.agents.contains_key(&path) {
                let all = parse_scen(&read_text(&path)?, &path.display().to_string())?;
                let agents = all.into_iter().map(|a| (a.map, a.start, a.goal)).collect();
                self.agents.insert(path.clone(), agents);
            }
            let agents = &self.agents[&path];
            let matches = agents.len() >= endpoints.len()
                && agents
                    .iter()
                    .zip(endpoints)
                    .all(|((_, s, g), (ps, pg))| s == ps && g == pg);
            if matches && !endpoints.is_empty() {
                let map = agents[0].0.clone();
                if map_file.is_none_or(|m| m == map) {
                    return Ok(Some((path, map)));
                }
            }
        }
        Ok(None)
    }
}

/// The peer run read from `source` as a result line: matched to its scenario among `files`
/// (named `<scen stem>-k<agents>` like marrt's own lines, or `<map stem>-k<agents>` when no
/// scenario has its agents), validated at [`PEER_SEPARATION`].
pub fn peer_result(
    run: &PeerRun,
    source: &Path,
    files: &mut MovingAiFiles,
) -> Result<SolveResult, FormatError> {
    let name_of_source = source.display().to_string();
    let scen = files.scenario(run.map_file.as_deref(), &run.endpoints)?;
    let map_file = match (&scen, &run.map_file) {
        (Some((_, m)), _) | (None, Some(m)) => m.clone(),
        (None, None) => {
            return Err(FormatError::whole(
                &name_of_source,
                "no scenario under --instances has these agents' starts and goals: give the \
                 directory of the maps and scenarios it was solved on",
            ));
        }
    };
    let map_path = files.map_path(&map_file, source).ok_or_else(|| {
        FormatError::whole(
            &name_of_source,
            format!("map_file={map_file}: no such map beside it or under --instances"),
        )
    })?;
    let grid = files.grid(&map_path)?;
    let stem = |p: &Path| {
        p.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    let name = match &scen {
        Some((s, _)) => format!("{}-k{}", stem(s), run.agents),
        None => format!("{}-k{}", stem(&map_path), run.agents),
    };
    let mut r = SolveResult::new(&name, run.kind.name(), run.seed.unwrap_or(0));
    r.num_agents = Some(run.agents);
    r.width = Some(grid.width());
    r.height = Some(grid.height());
    r.separation = Some(PEER_SEPARATION);
    r.time_ms = run.time_ms.unwrap_or(0.0);
    r.stats
        .insert("peer_file".into(), Value::String(name_of_source.clone()));
    if scen.is_none() {
        r.stats
            .insert("scenario".into(), Value::String("not found".into()));
    }
    let instance = match Instance::from_coords(&name, grid, &run.endpoints, PEER_SEPARATION) {
        Ok(i) => i,
        Err(e) => {
            r.status = Status::Error;
            r.error = Some(format!("{name_of_source}: not an instance: {e}"));
            return Ok(r);
        }
    };
    let claim = Claim {
        algorithm: Some(run.kind.name().to_owned()),
        status: Some(if run.paths.is_some() {
            Status::Solved
        } else {
            Status::Timeout
        }),
        cost: run.claimed.0,
        soc: run.claimed.1,
        makespan: run.claimed.2,
        paths: run.paths.clone(),
        ..Claim::default()
    };
    r.lower_bound = Problem::new(instance.clone()).lower_bound();
    match judge(&instance, &claim, &CheckOptions::default(), &name_of_source) {
        Verdict::Valid(_) => {
            let paths = run.paths.clone().unwrap_or_default();
            let m = validate_coords(&instance, &paths).expect("judged valid");
            r.status = Status::Solved;
            (r.cost, r.soc, r.makespan) = (Some(m.cost), Some(m.soc), Some(m.makespan));
            r.first_solution_ms = run.first_solution_ms;
            r.paths = Some(paths);
        }
        Verdict::NoPlan(s, _) => r.status = s,
        Verdict::Invalid(t) | Verdict::Disagrees(t) => {
            r.status = Status::Error;
            r.error = Some(format!("invalid plan: {t}"));
        }
    }
    Ok(r)
}
