//! The scale report of `marrt experiment --suite movingai`: per map, the success rate within
//! the limit and the cost over the lower bound against the number of agents — the standard
//! figures of MAPF benchmarks — drawn as one SVG panel per map, and the same numbers as a
//! Markdown table.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::figures::{DASHES, DrawResult, colour, font};
use super::stats::{mean, median};
use crate::format::{SolveResult, Status};

/// One (map, algorithm, agents) cell.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ScaleCell {
    /// Instances attempted (one per scenario).
    pub attempted: usize,
    /// Solved within the limit.
    pub solved: usize,
    /// Mean of cost / lower bound over the solved.
    pub cost_ratio: Option<f64>,
    /// Median time to the first plan over the solved, ms.
    pub first_ms: Option<f64>,
}

/// The cells of one map: `algorithm → agents → cell`.
pub type MapCells = BTreeMap<String, BTreeMap<usize, ScaleCell>>;

/// The map a scenario instance was made on: its name `<map>-random-<k>-k<agents>` (or
/// `-even-`) without the scenario and agent suffixes.
pub fn map_of(name: &str) -> &str {
    let base = name.rsplit_once("-k").map_or(name, |(b, _)| b);
    for kind in ["-random-", "-even-"] {
        if let Some((m, _)) = base.rsplit_once(kind) {
            return m;
        }
    }
    base
}

/// Groups result lines by map, algorithm (or label) and number of agents.
pub fn analyse(results: &[SolveResult]) -> BTreeMap<String, MapCells> {
    let mut raw: BTreeMap<(String, String, usize), Vec<&SolveResult>> = BTreeMap::new();
    for r in results {
        let alg = r.label.clone().unwrap_or_else(|| r.algorithm.clone());
        let n = r.num_agents.unwrap_or(0);
        raw.entry((map_of(&r.name).to_owned(), alg, n))
            .or_default()
            .push(r);
    }
    let mut out: BTreeMap<String, MapCells> = BTreeMap::new();
    for ((map, alg, n), lines) in raw {
        let solved: Vec<&&SolveResult> = lines
            .iter()
            .filter(|r| r.status == Status::Solved)
            .collect();
        let ratios: Vec<f64> = solved
            .iter()
            .filter_map(|r| Some(r.cost? as f64 / r.lower_bound?.max(1) as f64))
            .collect();
        let firsts: Vec<f64> = solved.iter().filter_map(|r| r.first_solution_ms).collect();
        let cell = ScaleCell {
            attempted: lines.len(),
            solved: solved.len(),
            cost_ratio: mean(&ratios),
            first_ms: median(&firsts),
        };
        out.entry(map)
            .or_default()
            .entry(alg)
            .or_default()
            .insert(n, cell);
    }
    out
}

/// The table: one row per (map, agents), per algorithm solved / attempted, mean cost / lower
/// bound and median first-plan time.
pub fn markdown(maps: &BTreeMap<String, MapCells>) -> String {
    let algs: Vec<&String> = {
        let mut a: Vec<&String> = maps.values().flat_map(|m| m.keys()).collect();
        a.sort();
        a.dedup();
        a
    };
    let mut s = String::from("| map | agents |");
    for a in &algs {
        let _ = write!(s, " {a} solved | {a} cost/LB | {a} first plan |");
    }
    s.push_str("\n|---|---:|");
    s.push_str(&"---:|---:|---:|".repeat(algs.len()));
    s.push('\n');
    for (map, cells) in maps {
        let ladder: std::collections::BTreeSet<usize> =
            cells.values().flat_map(|c| c.keys().copied()).collect();
        for n in ladder {
            let _ = write!(s, "| {map} | {n} |");
            for a in &algs {
                match cells.get(*a).and_then(|c| c.get(&n)) {
                    Some(c) => {
                        let _ = write!(
                            s,
                            " {}/{} | {} | {} |",
                            c.solved,
                            c.attempted,
                            c.cost_ratio.map_or("–".into(), |r| format!("{r:.3}")),
                            c.first_ms.map_or("–".into(), |t| format!("{t:.0} ms")),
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

/// What a figure plots of a cell.
type CellValue<'a> = &'a dyn Fn(&ScaleCell) -> Option<f64>;

/// The two figures' file names.
pub const FIGURES: [&str; 2] = ["scale-success.svg", "scale-cost.svg"];

/// Writes `scale.md` and both figures into `dir`.
pub fn write(results: &[SolveResult], dir: &Path) -> std::io::Result<String> {
    let maps = analyse(results);
    std::fs::create_dir_all(dir)?;
    let table = markdown(&maps);
    std::fs::write(dir.join("scale.md"), &table)?;
    let success = |c: &ScaleCell| Some(c.solved as f64 / c.attempted.max(1) as f64 * 100.0);
    let cost = |c: &ScaleCell| c.cost_ratio;
    let figures: [(&str, &str, CellValue); 2] = [
        ("success rate within the limit (%)", FIGURES[0], &success),
        ("cost / lower bound (solved)", FIGURES[1], &cost),
    ];
    for (y_desc, file, value) in figures {
        let mut svg = String::new();
        if let Err(e) = draw_panels(&mut svg, &maps, y_desc, value) {
            // plotters' SVG backend writes into a String and cannot fail on I/O; a bug.
            panic!("drawing {file} failed: {e}");
        }
        std::fs::write(dir.join(file), svg)?;
    }
    Ok(table)
}

fn draw_panels(
    svg: &mut String,
    maps: &BTreeMap<String, MapCells>,
    y_desc: &str,
    value: CellValue,
) -> DrawResult<()> {
    let cols = maps.len().clamp(1, 4);
    let rows = maps.len().div_ceil(cols).max(1);
    let root = SVGBackend::with_string(svg, (330 * cols as u32, 280 * rows as u32 + 40))
        .into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(40);
    title.draw_text(
        &format!("{y_desc} against the number of agents"),
        &font(20),
        (16, 10),
    )?;
    let algs: Vec<&String> = {
        let mut a: Vec<&String> = maps.values().flat_map(|m| m.keys()).collect();
        a.sort();
        a.dedup();
        a
    };
    for (panel, (map, cells)) in body.split_evenly((rows, cols)).iter().zip(maps) {
        let series: Vec<(usize, Vec<(f64, f64)>)> = cells
            .iter()
            .map(|(alg, by_n)| {
                let k = algs.iter().position(|a| *a == alg).unwrap_or(0);
                let pts = by_n
                    .iter()
                    .filter_map(|(&n, c)| Some((n as f64, value(c)?)))
                    .collect();
                (k, pts)
            })
            .collect();
        let x_max = cells
            .values()
            .flat_map(|c| c.keys())
            .max()
            .copied()
            .unwrap_or(1) as f64;
        let y_max = series
            .iter()
            .flat_map(|(_, p)| p.iter().map(|q| q.1))
            .fold(1.0f64, f64::max);
        let y_top = if y_desc.starts_with("success") {
            105.0
        } else {
            y_max * 1.1
        };
        let y_bottom = if y_desc.starts_with("success") {
            0.0
        } else {
            1.0
        };
        let mut chart = ChartBuilder::on(panel)
            .caption(map, font(16))
            .margin(10)
            .x_label_area_size(34)
            .y_label_area_size(46)
            .build_cartesian_2d(0f64..x_max * 1.05, y_bottom..y_top.max(y_bottom + 0.1))?;
        chart
            .configure_mesh()
            .x_desc("agents")
            .label_style(font(12))
            .axis_desc_style(font(13))
            .light_line_style(WHITE.mix(0.0))
            .bold_line_style(BLACK.mix(0.12))
            .draw()?;
        for (k, pts) in series {
            let style = colour(k).stroke_width(2);
            let (dash, gap) = DASHES[k % DASHES.len()];
            let anno = if dash == 0 {
                chart.draw_series(LineSeries::new(pts.clone(), style))?
            } else {
                chart.draw_series(DashedLineSeries::new(pts.clone(), dash, gap, style))?
            };
            anno.label(algs[k].as_str()).legend(move |(x, y)| {
                let pts = vec![(x, y), (x + 24, y)];
                if dash == 0 {
                    PathElement::new(pts, style).into_dyn()
                } else {
                    DashedPathElement::new(pts, dash, gap, style).into_dyn()
                }
            });
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, colour(k).filled())))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .label_font(font(12))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.mix(0.4))
            .draw()?;
    }
    root.present()?;
    Ok(())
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
}
