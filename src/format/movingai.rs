//! Moving AI MAPF benchmark files (Stern et al. 2019): `.map` grids and `.scen` scenarios.
//!
//! A `.map` file is a header — `type octile`, `height H`, `width W`, `map` — followed by `H`
//! rows of `W` characters: `.` `G` `S` free, `@` `O` `T` `W` blocked. A `.scen` file is an
//! optional `version` line, then one agent per line, tab-separated:
//! `bucket map width height start_x start_y goal_x goal_y optimal_length`, coordinates as in
//! [`crate::model`] (`x` the column, `y` the row from the top).
//!
//! A scenario names agents by line, so "the first `k` agents of a scenario" is an instance
//! (named `<scen stem>-k<k>`, at the separation given, 0.8 by default); the scenario's width
//! and height must match the map's. Its last column is an 8-connected optimal length in the
//! Moving AI files and is deliberately ignored: the motion here is 4-connected. The scenarios
//! this crate writes ([`scen_to_text`]) put the 4-connected length there instead, and a bucket
//! of `length / 4` as the Moving AI files do with theirs.

use std::path::Path;
use std::sync::Arc;

use super::error::FormatError;
use crate::model::grid::MAX_SIDE;
use crate::model::{Cell, Grid, Halt, Instance};

/// Whether a Moving AI map character is free (`.` `G` `S`), blocked (`@` `O` `T` `W`), or
/// unknown (`None`).
pub fn map_char_is_free(c: char) -> Option<bool> {
    match c {
        '.' | 'G' | 'S' => Some(true),
        '@' | 'O' | 'T' | 'W' => Some(false),
        _ => None,
    }
}

/// Builds a grid from rows of map characters; `row_line(i)` gives the location of row `i`
/// for error messages. Shared by `.map` files and the instance JSON's `map` array.
pub(crate) fn grid_from_rows(
    rows: &[&str],
    err: impl FnMut(usize, Option<usize>, String) -> FormatError,
) -> Result<Grid, FormatError> {
    Ok(grid_from_rows_until(rows, err, Halt::NEVER)?.expect("never halted"))
}

/// [`grid_from_rows`], polling `halt` as it reads the rows and builds the grid: `Ok(None)`
/// when it said stop.
fn grid_from_rows_until(
    rows: &[&str],
    mut err: impl FnMut(usize, Option<usize>, String) -> FormatError,
    halt: Halt<'_>,
) -> Result<Option<Grid>, FormatError> {
    let Some(first) = rows.first() else {
        return Err(err(0, None, "the map has no rows".into()));
    };
    let width = first.chars().count();
    if width == 0 {
        return Err(err(0, None, "the map's rows are empty".into()));
    }
    if width > MAX_SIDE as usize || rows.len() > MAX_SIDE as usize {
        return Err(err(
            0,
            None,
            format!("the map is larger than {MAX_SIDE} cells on a side"),
        ));
    }
    let mut free = Vec::with_capacity(width * rows.len());
    for (i, row) in rows.iter().enumerate() {
        if halt.poll_row(i as u32).is_err() {
            return Ok(None);
        }
        let n = row.chars().count();
        if n != width {
            return Err(err(
                i,
                None,
                format!("ragged map: this row has {n} characters, the first has {width}"),
            ));
        }
        for (j, c) in row.chars().enumerate() {
            match map_char_is_free(c) {
                Some(f) => free.push(f),
                None => {
                    return Err(err(
                        i,
                        Some(j),
                        format!("unknown map character {c:?} (free: . G S, blocked: @ O T W)"),
                    ));
                }
            }
        }
    }
    let w = width as u32;
    Ok(Grid::build(
        w,
        rows.len() as u32,
        |x, y| free[(y * w + x) as usize],
        halt,
    )
    .ok())
}

/// Reads a Moving AI `.map` file's text: `type`, `height H`, `width W`, `map`, then H rows.
pub fn parse_map(text: &str, source: &str) -> Result<Grid, FormatError> {
    Ok(parse_map_until(text, source, Halt::NEVER)?.expect("never halted"))
}

/// [`parse_map`], polling `halt` as it goes: `Ok(None)` when it said stop.
pub fn parse_map_until(
    text: &str,
    source: &str,
    halt: Halt<'_>,
) -> Result<Option<Grid>, FormatError> {
    let lines: Vec<&str> = text.lines().map(|l| l.trim_end_matches('\r')).collect();
    let mut height = None;
    let mut width = None;
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i].trim();
        i += 1;
        if line.is_empty() {
            continue;
        }
        let mut words = line.split_whitespace();
        match words.next() {
            Some("type") => {}
            Some(key @ ("height" | "width")) => {
                let n: u32 = words
                    .next()
                    .and_then(|w| w.parse().ok())
                    .filter(|&n| n > 0)
                    .ok_or_else(|| {
                        FormatError::line(
                            source,
                            i,
                            format!("`{key}` needs a positive whole number"),
                        )
                    })?;
                if key == "height" {
                    height = Some(n);
                } else {
                    width = Some(n);
                }
            }
            Some("map") => break,
            _ => {
                return Err(FormatError::line(
                    source,
                    i,
                    format!(
                        "expected a `type`, `height`, `width` or `map` header line, found {line:?}"
                    ),
                ));
            }
        }
    }
    let (Some(h), Some(w)) = (height, width) else {
        return Err(FormatError::whole(
            source,
            "missing `height` or `width` header before `map`",
        ));
    };
    let first_row = i;
    let rows: Vec<&str> = lines[first_row..]
        .iter()
        .copied()
        .filter(|l| !l.is_empty())
        .collect();
    if rows.len() != h as usize {
        return Err(FormatError::whole(
            source,
            format!(
                "the header says height {h} but the map has {} rows",
                rows.len()
            ),
        ));
    }
    let grid = grid_from_rows_until(
        &rows,
        |r, c, m| FormatError {
            input: source.to_owned(),
            location: crate::format::error::Location::Line(first_row + r + 1, c.map(|c| c + 1)),
            message: m,
        },
        halt,
    )?;
    let Some(grid) = grid else {
        return Ok(None);
    };
    if grid.width() != w {
        return Err(FormatError::whole(
            source,
            format!(
                "the header says width {w} but the rows have {} characters",
                grid.width()
            ),
        ));
    }
    Ok(Some(grid))
}

/// One agent of a `.scen` file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScenAgent {
    /// The line it came from (1-based).
    pub line: usize,
    /// The map file it names.
    pub map: String,
    /// The map width it states.
    pub width: u32,
    /// The map height it states.
    pub height: u32,
    /// `[x, y]` of the start.
    pub start: [i64; 2],
    /// `[x, y]` of the goal.
    pub goal: [i64; 2],
}

/// Reads a `.scen` file's text: an optional `version` line, then one agent per line
/// (`bucket map width height sx sy gx gy optimal`).
pub fn parse_scen(text: &str, source: &str) -> Result<Vec<ScenAgent>, FormatError> {
    let mut out = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || (i == 0 && line.starts_with("version")) {
            continue;
        }
        let f: Vec<&str> = line.split('\t').map(str::trim).collect();
        let f: Vec<&str> = if f.len() >= 8 {
            f
        } else {
            line.split_whitespace().collect()
        };
        if f.len() < 8 {
            return Err(FormatError::line(
                source,
                i + 1,
                format!(
                    "expected 9 columns (bucket map width height sx sy gx gy optimal), found {}",
                    f.len()
                ),
            ));
        }
        let num = |k: usize, what: &str| -> Result<i64, FormatError> {
            f[k].parse::<i64>().map_err(|_| {
                FormatError::line(
                    source,
                    i + 1,
                    format!("{what}: `{}` is not a whole number", f[k]),
                )
            })
        };
        let width = num(2, "width")?;
        let height = num(3, "height")?;
        if width <= 0 || height <= 0 || width > MAX_SIDE as i64 || height > MAX_SIDE as i64 {
            return Err(FormatError::line(
                source,
                i + 1,
                "width and height must be positive",
            ));
        }
        out.push(ScenAgent {
            line: i + 1,
            map: f[1].to_owned(),
            width: width as u32,
            height: height as u32,
            start: [num(4, "start x")?, num(5, "start y")?],
            goal: [num(6, "goal x")?, num(7, "goal y")?],
        });
    }
    Ok(out)
}

/// Reads a file to a string, within [`crate::limits::MAX_FILE_BYTES`], naming it in the error.
pub(crate) fn read_text(path: &Path) -> Result<String, FormatError> {
    crate::limits::read_text(path)
        .map_err(|e| FormatError::whole(path.display().to_string(), e.to_string()))
}

/// The grid as a Moving AI `.map` file (`.` free, `@` blocked), as [`parse_map`] reads it.
pub fn map_to_text(grid: &Grid) -> String {
    let mut s = format!(
        "type octile\nheight {}\nwidth {}\nmap\n",
        grid.height(),
        grid.width()
    );
    for row in grid.to_rows() {
        s.push_str(&row);
        s.push('\n');
    }
    s
}

/// A `.scen` file of `agents` — `(start, goal, shortest length)` on `grid`, whose map file
/// is named `map` — as [`parse_scen`] reads it: a `version 1` line, then one tab-separated
/// line per agent, `length / 4` as its bucket.
pub fn scen_to_text(
    map: &str,
    grid: &Grid,
    agents: impl IntoIterator<Item = (Cell, Cell, u32)>,
) -> String {
    use std::fmt::Write;
    let (w, h) = (grid.width(), grid.height());
    let mut s = String::from("version 1\n");
    for (start, goal, length) in agents {
        let ((sx, sy), (gx, gy)) = (grid.xy(start), grid.xy(goal));
        let bucket = length / 4;
        let _ = writeln!(
            s,
            "{bucket}\t{map}\t{w}\t{h}\t{sx}\t{sy}\t{gx}\t{gy}\t{length}"
        );
    }
    s
}

/// Loads a Moving AI `.map` file.
pub fn load_map(path: &Path) -> Result<Grid, FormatError> {
    parse_map(&read_text(path)?, &path.display().to_string())
}

/// The parts of a scenario instance's name, `<scen stem>-k<agents>`, for a scenario named as
/// the benchmark names its files, `<map>-random-<n>` or `<map>-even-<n>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InstanceName<'a> {
    /// The map's stem (`random-32-32-10`).
    pub map: &'a str,
    /// The scenario's stem (`random-32-32-10-random-1`).
    pub scen: &'a str,
    /// The number of agents.
    pub agents: usize,
}

/// Reads a scenario instance's name (see [`InstanceName`]); `None` for any other name.
pub fn parse_instance_name(name: &str) -> Option<InstanceName<'_>> {
    let (scen, k) = name.rsplit_once("-k")?;
    let agents = k
        .parse()
        .ok()
        .filter(|_| k.bytes().all(|b| b.is_ascii_digit()))?;
    let (map, n) = ["-random-", "-even-"]
        .iter()
        .find_map(|kind| scen.rsplit_once(kind))?;
    (!map.is_empty() && !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
        .then_some(InstanceName { map, scen, agents })
}

/// The instance made of the first `agents` agents of a scenario on a map, named
/// `<scen stem>-k<agents>`.
pub fn load_scenario(
    map_path: &Path,
    scen_path: &Path,
    agents: usize,
    separation: f64,
) -> Result<Instance, FormatError> {
    Ok(
        load_scenario_until(map_path, scen_path, agents, separation, Halt::NEVER)?
            .expect("never halted"),
    )
}

/// [`load_scenario`], polling `halt` while it reads and builds the map (a 4096×4096 map takes
/// seconds on a loaded machine): `Ok(None)` when it said stop.
pub fn load_scenario_until(
    map_path: &Path,
    scen_path: &Path,
    agents: usize,
    separation: f64,
    halt: Halt<'_>,
) -> Result<Option<Instance>, FormatError> {
    let text = read_text(map_path)?;
    let Some(grid) = parse_map_until(&text, &map_path.display().to_string(), halt)? else {
        return Ok(None);
    };
    drop(text);
    let grid = Arc::new(grid);
    let scen_name = scen_path.display().to_string();
    let all = parse_scen(&read_text(scen_path)?, &scen_name)?;
    if agents == 0 {
        return Err(FormatError::whole(
            &scen_name,
            "--agents must be at least 1",
        ));
    }
    if agents > all.len() {
        return Err(FormatError::whole(
            &scen_name,
            format!(
                "asks for {agents} agents but the scenario has only {}",
                all.len()
            ),
        ));
    }
    let chosen = &all[..agents];
    for a in chosen {
        if a.width != grid.width() || a.height != grid.height() {
            return Err(FormatError::line(
                &scen_name,
                a.line,
                format!(
                    "names a {}×{} map but {} is {}×{}",
                    a.width,
                    a.height,
                    map_path.display(),
                    grid.width(),
                    grid.height()
                ),
            ));
        }
    }
    let coords: Vec<([i64; 2], [i64; 2])> = chosen.iter().map(|a| (a.start, a.goal)).collect();
    let stem = scen_path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    Instance::from_coords(format!("{stem}-k{agents}"), grid, &coords, separation)
        .map(Some)
        .map_err(|e| {
            let line = match &e {
                crate::model::InstanceError::OutsideMap { agent, .. }
                | crate::model::InstanceError::Blocked { agent, .. } => Some(chosen[*agent].line),
                crate::model::InstanceError::TooClose { second, .. } => Some(chosen[*second].line),
                _ => None,
            };
            match line {
                Some(l) => FormatError::line(&scen_name, l, e.to_string()),
                None => FormatError::whole(&scen_name, e.to_string()),
            }
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_a_map_with_every_character() {
        let g = parse_map("type octile\nheight 2\nwidth 4\nmap\n.GS@\nOTW.\n", "m").unwrap();
        assert_eq!((g.width(), g.height()), (4, 2));
        assert_eq!(g.free_cells().len(), 4);
        assert!(!g.is_free(g.cell_at(1, 1).unwrap()), "T is blocked");
    }

    #[test]
    fn map_errors_name_the_line() {
        let e = parse_map("type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n", "m.map").unwrap_err();
        assert_eq!(
            e.to_string(),
            "m.map:6:2: unknown map character 'x' (free: . G S, blocked: @ O T W)"
        );
        let e = parse_map("type octile\nheight 2\nwidth 3\nmap\n...\n..\n", "m.map").unwrap_err();
        assert!(e.to_string().starts_with("m.map:6: ragged map"), "{e}");
        let e = parse_map("type octile\nheight 3\nwidth 3\nmap\n...\n...\n", "m.map").unwrap_err();
        assert!(
            e.to_string().contains("height 3 but the map has 2 rows"),
            "{e}"
        );
    }

    #[test]
    fn instance_names_give_map_scenario_and_agents() {
        let n = parse_instance_name("warehouse-10-20-10-2-1-even-3-k1000").unwrap();
        assert_eq!(
            (n.map, n.scen, n.agents),
            (
                "warehouse-10-20-10-2-1",
                "warehouse-10-20-10-2-1-even-3",
                1000
            )
        );
        for other in [
            "paper-30x30-n05-017",
            "x-random-1",
            "x-random-k5",
            "-random-1-k5",
            "x-random-1-k+5",
        ] {
            assert_eq!(parse_instance_name(other), None, "{other}");
        }
    }

    #[test]
    fn reads_scen_lines() {
        let s = "version 1\n0\tm.map\t32\t32\t20\t5\t22\t3\t2.83\n";
        let a = parse_scen(s, "s").unwrap();
        assert_eq!(a.len(), 1);
        assert_eq!((a[0].start, a[0].goal, a[0].line), ([20, 5], [22, 3], 2));
    }
}
