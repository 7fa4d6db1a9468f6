//! The scale report: per Moving AI map, the success rate within the limit, the cost over the
//! lower bound and the time to the first plan against the number of agents — the standard
//! figures of MAPF benchmarks — drawn as one SVG panel per map ([`super::scale_plot`]), and
//! the same numbers as a Markdown table and a CSV file, one row per (map, agents).
//!
//! A series is whatever the caller tags lines with: the label or algorithm
//! (`marrt experiment --suite movingai`), or an input file, or a peer solver
//! (`marrt report`, [`super::inputs`]).

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::Path;

use super::scale_plot::{Figure, Panel, YAxis, draw};
use super::stats::{mean, median};
use super::summary::line_shape;
use super::table::csv_field;
use crate::format::{SolveResult, Status};

/// One (map, series, agents) cell.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ScaleCell {
    /// Instances attempted (one per scenario).
    pub attempted: usize,
    /// Solved within the limit.
    pub solved: usize,
    /// Ended in an error (an invalid peer plan included).
    pub errors: usize,
    /// Mean of cost / lower bound over the solved.
    pub cost_ratio: Option<f64>,
    /// Median time to the first plan over the solved, ms.
    pub first_ms: Option<f64>,
}

/// The cells of one map: `series → agents → cell`.
pub type MapCells = BTreeMap<String, BTreeMap<usize, ScaleCell>>;

/// The scale report's numbers.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ScaleReport {
    /// `map → series → agents → cell`.
    pub maps: BTreeMap<String, MapCells>,
    /// The separation each series ran at (several when its lines differ).
    pub separations: BTreeMap<String, BTreeSet<String>>,
    /// Lines dropped because a later line of the same series solved the same instance.
    pub duplicates: usize,
    /// What a reader must not miss: error lines, series that solved other problems.
    pub warnings: Vec<String>,
}

/// The map a scenario instance was made on: its name `<map>-random-<k>-k<agents>` (or
/// `-even-`) without the scenario and agent suffixes.
pub fn map_of(name: &str) -> &str {
    crate::format::movingai::parse_instance_name(name).map_or_else(
        || name.rsplit_once("-k").map_or(name, |(b, _)| b),
        |n| n.map,
    )
}

/// The series of a line in `marrt experiment --suite movingai`: its label, else its
/// algorithm.
pub fn label_or_algorithm(r: &SolveResult) -> String {
    r.label.clone().unwrap_or_else(|| r.algorithm.clone())
}

/// Groups result lines by map, label (else algorithm) and number of agents.
pub fn analyse(results: &[SolveResult]) -> BTreeMap<String, MapCells> {
    let tagged: Vec<(String, &SolveResult)> =
        results.iter().map(|r| (label_or_algorithm(r), r)).collect();
    analyse_series(&tagged).maps
}

/// Groups lines tagged with their series by map, series and number of agents. When one
/// series has several lines for an instance and seed, the last counts (a resumed run
/// appends); runs with other seeds are repetitions, each attempted.
pub fn analyse_series(lines: &[(String, &SolveResult)]) -> ScaleReport {
    let mut last: BTreeMap<(&str, &str, u64), usize> = BTreeMap::new();
    for (i, (series, r)) in lines.iter().enumerate() {
        last.insert((series, &r.name, r.seed), i);
    }
    let mut keep: Vec<usize> = last.into_values().collect();
    keep.sort_unstable();
    let mut report = ScaleReport {
        duplicates: lines.len() - keep.len(),
        ..ScaleReport::default()
    };
    let mut raw: BTreeMap<(String, String, usize), Vec<&SolveResult>> = BTreeMap::new();
    let mut errors: BTreeMap<&str, (usize, &str)> = BTreeMap::new();
    for &i in &keep {
        let (series, r) = &lines[i];
        let n = line_shape(r).1.unwrap_or(0);
        raw.entry((map_of(&r.name).to_owned(), series.clone(), n))
            .or_default()
            .push(r);
        let sep = r.separation.map_or("unknown".to_owned(), |s| s.to_string());
        report
            .separations
            .entry(series.clone())
            .or_default()
            .insert(sep);
        if r.status == Status::Error {
            let e = errors.entry(series).or_insert((0, ""));
            e.0 += 1;
            if e.1.is_empty() {
                e.1 = r.error.as_deref().unwrap_or("no message");
            }
        }
    }
    for ((map, series, n), group) in raw {
        let solved: Vec<&&SolveResult> = group
            .iter()
            .filter(|r| r.status == Status::Solved)
            .collect();
        let ratios: Vec<f64> = solved
            .iter()
            .filter_map(|r| Some(r.cost? as f64 / r.lower_bound?.max(1) as f64))
            .collect();
        let firsts: Vec<f64> = solved.iter().filter_map(|r| r.first_solution_ms).collect();
        let cell = ScaleCell {
            attempted: group.len(),
            solved: solved.len(),
            errors: group.iter().filter(|r| r.status == Status::Error).count(),
            cost_ratio: mean(&ratios),
            first_ms: median(&firsts),
        };
        report
            .maps
            .entry(map)
            .or_default()
            .entry(series)
            .or_default()
            .insert(n, cell);
    }
    for (series, (n, example)) in errors {
        report.warnings.push(format!(
            "{series}: {n} lines ended in an error (counted as attempted, not solved), e.g. {example}"
        ));
    }
    let seps: BTreeSet<&String> = report.separations.values().flatten().collect();
    if seps.len() > 1 {
        let each: Vec<String> = report
            .separations
            .iter()
            .map(|(s, v)| {
                format!(
                    "{s} at {}",
                    v.iter().cloned().collect::<Vec<_>>().join(" and ")
                )
            })
            .collect();
        report.warnings.push(format!(
            "the series ran at different separations ({}): they solved different problems",
            each.join(", ")
        ));
    }
    report
}

/// Every series of the maps, sorted.
fn series_of(maps: &BTreeMap<String, MapCells>) -> Vec<&String> {
    let mut a: Vec<&String> = maps.values().flat_map(|m| m.keys()).collect();
    a.sort();
    a.dedup();
    a
}

/// The rungs of a map: every number of agents any series ran.
fn ladder(cells: &MapCells) -> BTreeSet<usize> {
    cells.values().flat_map(|c| c.keys().copied()).collect()
}

/// The table: one row per (map, agents), per series solved / attempted, mean cost / lower
/// bound and median first-plan time.
pub fn markdown(maps: &BTreeMap<String, MapCells>) -> String {
    let all = series_of(maps);
    let mut s = String::from("| map | agents |");
    for a in &all {
        let _ = write!(s, " {a} solved | {a} cost/LB | {a} first plan |");
    }
    s.push_str("\n|---|---:|");
    s.push_str(&"---:|---:|---:|".repeat(all.len()));
    s.push('\n');
    for (map, cells) in maps {
        for n in ladder(cells) {
            let _ = write!(s, "| {map} | {n} |");
            for a in &all {
                match cells.get(*a).and_then(|c| c.get(&n)) {
                    Some(c) => {
                        let _ = write!(
                            s,
                            " {}/{} | {} | {} |",
                            c.solved,
                            c.attempted,
                            c.cost_ratio.map_or("–".into(), |r| format!("{r:.3}")),
                            c.first_ms.map_or("–".into(), first_plan_text),
                        );
                    }
                    None => s.push_str(" – | – | – |"),
                }
            }
            s.push('\n');
        }
    }
    s
}

/// A median first-plan time for the table: whole ms, or two decimals below 10 ms.
fn first_plan_text(ms: f64) -> String {
    if ms < 10.0 {
        format!("{ms:.2} ms")
    } else {
        format!("{ms:.0} ms")
    }
}

/// The summary as CSV: a header row, then one row per (map, agents, series).
pub fn csv(maps: &BTreeMap<String, MapCells>) -> String {
    let mut s = String::from(
        "map,agents,series,attempted,solved,errors,success_rate,cost_over_lb_mean,\
         first_plan_ms_median\n",
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
    for (map, cells) in maps {
        for n in ladder(cells) {
            for (series, by_n) in cells {
                if let Some(c) = by_n.get(&n) {
                    let _ = writeln!(
                        s,
                        "{},{n},{},{},{},{},{},{},{}",
                        csv_field(map),
                        csv_field(series),
                        c.attempted,
                        c.solved,
                        c.errors,
                        c.solved as f64 / c.attempted.max(1) as f64,
                        opt(c.cost_ratio),
                        opt(c.first_ms)
                    );
                }
            }
        }
    }
    s
}

/// What a figure plots of a cell.
pub type CellValue<'a> = &'a dyn Fn(&ScaleCell) -> Option<f64>;

/// The panels of a figure that plots `value`: one per map, one curve per series.
pub fn panels(maps: &BTreeMap<String, MapCells>, value: CellValue) -> Vec<Panel> {
    maps.iter()
        .map(|(map, cells)| Panel {
            map: map.clone(),
            x_max: ladder(cells).last().copied().unwrap_or(1),
            curves: cells
                .iter()
                .map(|(series, by_n)| {
                    let pts = by_n
                        .iter()
                        .filter_map(|(&n, c)| Some((n, value(c)?)))
                        .collect();
                    (series.clone(), pts)
                })
                .collect(),
        })
        .collect()
}

/// The figures' file names: success rate, cost / lower bound, time to the first plan.
pub const FIGURES: [&str; 3] = [
    "scale-success.svg",
    "scale-cost.svg",
    "scale-first-plan.svg",
];

/// The Markdown document `scale.md`: the warnings, the table, the figures.
pub fn document(report: &ScaleReport) -> String {
    let mut s = String::from("# Moving AI scale report\n\n");
    let rungs: usize = report.maps.values().map(|c| ladder(c).len()).sum();
    let _ = writeln!(
        s,
        "{} maps, {rungs} (map, agents) rows, {} series{}. Per series: solved / attempted \
         within the limit, the mean cost over the lower bound of the solved, and the median \
         time to their first plan.\n",
        report.maps.len(),
        series_of(&report.maps).len(),
        if report.duplicates > 0 {
            format!(
                " ({} repeated lines dropped: the last counts)",
                report.duplicates
            )
        } else {
            String::new()
        }
    );
    if !report.warnings.is_empty() {
        s.push_str("## Warnings\n\n");
        for w in &report.warnings {
            let _ = writeln!(s, "- **{w}**");
        }
        s.push('\n');
    }
    s.push_str(&markdown(&report.maps));
    s.push('\n');
    for f in FIGURES {
        let _ = writeln!(s, "![{f}]({f})\n");
    }
    s
}

/// Writes `scale.md` and the three figures into `dir` for lines tagged with their series, and
/// returns `scale.md`'s text.
pub fn write_series(report: &ScaleReport, dir: &Path) -> std::io::Result<String> {
    std::fs::create_dir_all(dir)?;
    let doc = document(report);
    std::fs::write(dir.join("scale.md"), &doc)?;
    let success = |c: &ScaleCell| Some(c.solved as f64 / c.attempted.max(1) as f64 * 100.0);
    let cost = |c: &ScaleCell| c.cost_ratio;
    let first = |c: &ScaleCell| c.first_ms;
    let figures: [(Figure, CellValue); 3] = [
        (
            Figure {
                title: "success rate within the limit (%)",
                y_desc: "solved (%)",
                axis: YAxis::Percent,
            },
            &success,
        ),
        (
            Figure {
                title: "cost / lower bound (solved)",
                y_desc: "cost / LB",
                axis: YAxis::Ratio,
            },
            &cost,
        ),
        (
            Figure {
                title: "median time to the first plan (solved)",
                y_desc: "first plan (ms, log)",
                axis: YAxis::LogMs,
            },
            &first,
        ),
    ];
    for (file, (figure, value)) in FIGURES.iter().zip(&figures) {
        std::fs::write(dir.join(file), draw(&panels(&report.maps, *value), figure))?;
    }
    Ok(doc)
}

/// Writes the report of `marrt experiment --suite movingai` (series: label, else algorithm)
/// into `dir` and returns `scale.md`'s text.
pub fn write(results: &[SolveResult], dir: &Path) -> std::io::Result<String> {
    let tagged: Vec<(String, &SolveResult)> =
        results.iter().map(|r| (label_or_algorithm(r), r)).collect();
    write_series(&analyse_series(&tagged), dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(name: &str, alg: &str, n: usize, status: Status, cost: u64, lb: u64) -> SolveResult {
        let mut r = SolveResult::new(name, alg, 1);
        r.status = status;
        r.num_agents = Some(n);
        r.lower_bound = Some(lb);
        if status == Status::Solved {
            r.cost = Some(cost);
            r.first_solution_ms = Some(cost as f64);
        }
        r
    }

    #[test]
    fn cells_count_success_and_average_the_cost_ratio() {
        assert_eq!(
            map_of("warehouse-10-20-10-2-1-random-3-k1000"),
            "warehouse-10-20-10-2-1"
        );
        assert_eq!(map_of("den312d-even-1-k5"), "den312d");
        let results = [
            line(
                "den312d-random-1-k100",
                "lacam",
                100,
                Status::Solved,
                120,
                100,
            ),
            line(
                "den312d-random-2-k100",
                "lacam",
                100,
                Status::Solved,
                150,
                100,
            ),
            line(
                "den312d-random-3-k100",
                "lacam",
                100,
                Status::Timeout,
                0,
                100,
            ),
            line(
                "den312d-random-1-k200",
                "lacam",
                200,
                Status::Timeout,
                0,
                100,
            ),
        ];
        let maps = analyse(&results);
        let cells = &maps["den312d"]["lacam"];
        let c = &cells[&100];
        assert_eq!((c.attempted, c.solved), (3, 2));
        assert!((c.cost_ratio.unwrap() - 1.35).abs() < 1e-12);
        assert_eq!(c.first_ms, Some(135.0));
        assert_eq!((cells[&200].solved, cells[&200].cost_ratio), (0, None));
        let table = markdown(&maps);
        assert!(
            table.contains("| den312d | 100 | 2/3 | 1.350 | 135 ms |"),
            "{table}"
        );
        assert!(table.contains("| den312d | 200 | 0/1 | – | – |"), "{table}");
    }

    #[test]
    fn a_figure_has_one_legend_and_whole_agent_counts_on_its_axis() {
        let results = [
            line(
                "den312d-random-1-k250",
                "auto",
                250,
                Status::Solved,
                300,
                250,
            ),
            line(
                "den312d-random-1-k750",
                "auto",
                750,
                Status::Timeout,
                0,
                750,
            ),
            line(
                "den312d-random-1-k250",
                "lacam",
                250,
                Status::Solved,
                400,
                250,
            ),
            line(
                "maze-32-32-2-random-1-k50",
                "auto",
                50,
                Status::Solved,
                60,
                50,
            ),
            line(
                "maze-32-32-2-random-1-k50",
                "lacam",
                50,
                Status::Solved,
                70,
                50,
            ),
        ];
        let maps = analyse(&results);
        let rate = |c: &ScaleCell| Some(c.solved as f64 / c.attempted as f64 * 100.0);
        let svg = draw(
            &panels(&maps, &rate),
            &Figure {
                title: "success",
                y_desc: "solved (%)",
                axis: YAxis::Percent,
            },
        );
        let texts: Vec<&str> = svg
            .split("</text>")
            .filter_map(|t| Some(t.rsplit_once('>')?.1.trim()))
            .collect();
        // Two panels, two series, but each name once: the figure's legend, not one per panel.
        assert_eq!(texts.iter().filter(|t| **t == "lacam").count(), 1);
        assert_eq!(texts.iter().filter(|t| **t == "auto").count(), 1);
        assert!(texts.contains(&"den312d") && texts.contains(&"maze-32-32-2"));
        assert!(
            texts
                .iter()
                .any(|t| t.parse::<u32>().is_ok_and(|n| n >= 250))
        );
        assert!(
            !texts.iter().any(|t| t.ends_with(".0")),
            "tick labels are whole numbers: {texts:?}"
        );
    }
}
