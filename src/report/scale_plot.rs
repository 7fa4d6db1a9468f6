//! The scale figures' drawing: one panel per map, one curve per series against the number of
//! agents, one legend for the whole figure.

use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::figures::{DASHES, DrawResult, colour, font};

/// How a figure's y axis reads its values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum YAxis {
    /// A percentage, 0 to 100.
    Percent,
    /// A ratio of at least 1 (cost over the lower bound).
    Ratio,
    /// Milliseconds over several decades: drawn on a log scale.
    LogMs,
}

/// One scale figure: its title and its y axis' name and kind.
pub struct Figure<'a> {
    /// The title, completed by "against the number of agents".
    pub title: &'a str,
    /// The y axis' description.
    pub y_desc: &'a str,
    /// How the axis reads.
    pub axis: YAxis,
}

/// One map's panel: its name, its largest number of agents and, per series, its points
/// `(agents, value)`.
pub struct Panel {
    /// The map.
    pub map: String,
    /// The largest number of agents any series ran (the x axis' end).
    pub x_max: usize,
    /// Per series, its points in order of agents.
    pub curves: Vec<(String, Vec<(usize, f64)>)>,
}

/// The figure as an SVG document.
pub fn draw(panels: &[Panel], figure: &Figure) -> String {
    let mut svg = String::new();
    if let Err(e) = draw_panels(&mut svg, panels, figure) {
        // plotters' SVG backend writes into a String and cannot fail on I/O; a bug.
        panic!("drawing `{}` failed: {e}", figure.title);
    }
    svg
}

/// A time in ms as a tick label: `0.01`, `1`, `100`, `10 s`.
fn ms_label(ms: f64) -> String {
    if ms >= 1000.0 {
        format!("{} s", ms / 1000.0)
    } else {
        format!("{ms}")
    }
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

fn draw_panels(svg: &mut String, panels: &[Panel], figure: &Figure) -> DrawResult<()> {
    let cols = panels.len().clamp(1, 4);
    let rows = panels.len().div_ceil(cols).max(1);
    let series: Vec<&String> = {
        let mut a: Vec<&String> = panels
            .iter()
            .flat_map(|p| p.curves.iter().map(|c| &c.0))
            .collect();
        a.sort();
        a.dedup();
        a
    };
    // The legend runs in rows of its own under the title, wrapped to the figure's width.
    let width = 330 * cols as u32;
    let key_width = |name: &str| 24 + 6 + 8 * name.chars().count() as i32 + 18;
    let mut legend_rows: Vec<Vec<usize>> = vec![Vec::new()];
    let mut used = 0;
    for (k, s) in series.iter().enumerate() {
        let w = key_width(s);
        if used + w > width as i32 - 32 && !legend_rows.last().is_some_and(Vec::is_empty) {
            legend_rows.push(Vec::new());
            used = 0;
        }
        used += w;
        legend_rows.last_mut().expect("one row at least").push(k);
    }
    let head = 40 + 22 * legend_rows.len() as u32;
    let root = SVGBackend::with_string(svg, (width, 280 * rows as u32 + head)).into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(head);
    title.draw_text(
        &format!("{} against the number of agents", figure.title),
        &font(20),
        (16, 10),
    )?;
    // One legend for the whole figure: every panel has the same series, and a legend inside
    // a panel hides the points of a map whose curve runs through that corner (a success rate
    // of 0 at every rung, say).
    for (r, keys) in legend_rows.iter().enumerate() {
        let y = 48 + 22 * r as i32;
        let mut x = 16;
        for &k in keys {
            title.draw(&legend_key(k, (x, y)))?;
            title.draw_text(series[k], &font(14), (x + 30, y - 8))?;
            x += key_width(series[k]);
        }
    }
    let log = figure.axis == YAxis::LogMs;
    for (area, panel) in body.split_evenly((rows, cols)).iter().zip(panels) {
        let curves: Vec<(usize, Vec<(f64, f64)>)> = panel
            .curves
            .iter()
            .map(|(name, pts)| {
                let k = series.iter().position(|a| *a == name).unwrap_or(0);
                let pts = pts
                    .iter()
                    // A rounded time of 0 ms is drawn at the axis' floor, 1 µs.
                    .map(|&(n, v)| (n as f64, if log { v.max(1e-3).log10() } else { v }))
                    .collect();
                (k, pts)
            })
            .collect();
        let x_max = panel.x_max.max(1) as f64;
        let ys = || curves.iter().flat_map(|(_, p)| p.iter().map(|q| q.1));
        let (y_bottom, y_top) = match figure.axis {
            YAxis::Percent => (0.0, 105.0),
            YAxis::Ratio => (1.0, (ys().fold(1.0f64, f64::max) * 1.1).max(1.1)),
            // Whole decades, so every tick is a power of ten.
            YAxis::LogMs => {
                let lo = ys().fold(f64::INFINITY, f64::min);
                let hi = ys().fold(f64::NEG_INFINITY, f64::max);
                if lo.is_finite() {
                    (lo.floor(), hi.ceil().max(lo.floor() + 1.0))
                } else {
                    (0.0, 3.0)
                }
            }
        };
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.map, font(16))
            .margin(10)
            .x_label_area_size(34)
            .y_label_area_size(52)
            .build_cartesian_2d(0f64..x_max * 1.05, y_bottom..y_top)?;
        let decades = (y_top - y_bottom).round() as usize + 1;
        chart
            .configure_mesh()
            .x_desc("agents")
            .y_desc(figure.y_desc)
            .x_labels(6)
            .y_labels(if log { decades } else { 10 })
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| match figure.axis {
                YAxis::Percent => format!("{v:.0}"),
                YAxis::Ratio => format!("{v:.2}"),
                YAxis::LogMs if (v - v.round()).abs() < 1e-9 => {
                    ms_label(10f64.powi(v.round() as i32))
                }
                YAxis::LogMs => String::new(),
            })
            .label_style(font(12))
            .axis_desc_style(font(13))
            .light_line_style(WHITE.mix(0.0))
            .bold_line_style(BLACK.mix(0.12))
            .draw()?;
        for (k, pts) in curves {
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
