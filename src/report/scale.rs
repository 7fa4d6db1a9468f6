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
    // (title, y axis, file, value, whether the value is a percentage)
    let figures: [(&str, &str, &str, CellValue, bool); 2] = [
        (
            "success rate within the limit (%)",
            "solved (%)",
            FIGURES[0],
            &success,
            true,
        ),
        (
            "cost / lower bound (solved)",
            "cost / LB",
            FIGURES[1],
            &cost,
            false,
        ),
    ];
    for (title, y_desc, file, value, percent) in figures {
        let mut svg = String::new();
        if let Err(e) = draw_panels(&mut svg, &maps, (title, y_desc, percent), value) {
            // plotters' SVG backend writes into a String and cannot fail on I/O; a bug.
            panic!("drawing {file} failed: {e}");
        }
        std::fs::write(dir.join(file), svg)?;
    }
    Ok(table)
}

/// A line sample of series `k` from `(x, y)`, 24 px long: the legend's key.
fn legend_key<DB: DrawingBackend>(
    k: usize,
    (x, y): (i32, i32),
) -> DynElement<'static, DB, (i32, i32)> {
    let style = colour(k).stroke_width(2);
    let (dash, gap) = DASHES[k % DASHES.len()];
    let pts = vec![(x, y), (x + 24, y)];
    if dash == 0 {
        PathElement::new(pts, style).into_dyn()
    } else {
        DashedPathElement::new(pts, dash, gap, style).into_dyn()
    }
}

fn draw_panels(
    svg: &mut String,
    maps: &BTreeMap<String, MapCells>,
    (title_text, y_desc, percent): (&str, &str, bool),
    value: CellValue,
) -> DrawResult<()> {
    let cols = maps.len().clamp(1, 4);
    let rows = maps.len().div_ceil(cols).max(1);
    let root = SVGBackend::with_string(svg, (330 * cols as u32, 280 * rows as u32 + 40))
        .into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(40);
    title.draw_text(
        &format!("{title_text} against the number of agents"),
        &font(20),
        (16, 10),
    )?;
    let algs: Vec<&String> = {
        let mut a: Vec<&String> = maps.values().flat_map(|m| m.keys()).collect();
        a.sort();
        a.dedup();
        a
    };
    // One legend for the whole figure, right-aligned in the title row: every panel has the
    // same series, and a legend inside a panel hides the points of a map whose curve runs
    // through that corner (a success rate of 0 at every rung, say).
    let mut x = title.dim_in_pixel().0 as i32 - 16;
    for (k, alg) in algs.iter().enumerate().rev() {
        x -= 24 + 6 + 8 * alg.chars().count() as i32 + 18;
        title.draw(&legend_key(k, (x, 20)))?;
        title.draw_text(alg, &font(14), (x + 30, 12))?;
    }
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
        let y_top = if percent { 105.0 } else { y_max * 1.1 };
        let y_bottom = if percent { 0.0 } else { 1.0 };
        let mut chart = ChartBuilder::on(panel)
            .caption(map, font(16))
            .margin(10)
            .x_label_area_size(34)
            .y_label_area_size(46)
            .build_cartesian_2d(0f64..x_max * 1.05, y_bottom..y_top.max(y_bottom + 0.1))?;
        chart
            .configure_mesh()
            .x_desc("agents")
            .y_desc(y_desc)
            .x_labels(6)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| {
                if percent {
                    format!("{v:.0}")
                } else {
                    format!("{v:.2}")
                }
            })
            .label_style(font(12))
            .axis_desc_style(font(13))
            .light_line_style(WHITE.mix(0.0))
            .bold_line_style(BLACK.mix(0.12))
            .draw()?;
        for (k, pts) in series {
            let style = colour(k).stroke_width(2);
            let (dash, gap) = DASHES[k % DASHES.len()];
            if dash == 0 {
                chart.draw_series(LineSeries::new(pts.clone(), style))?;
            } else {
                chart.draw_series(DashedLineSeries::new(pts.clone(), dash, gap, style))?;
            }
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, colour(k).filled())))?;
        }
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
        let mut svg = String::new();
        let rate = |c: &ScaleCell| Some(c.solved as f64 / c.attempted as f64 * 100.0);
        draw_panels(&mut svg, &maps, ("success", "solved (%)", true), &rate).unwrap();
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
