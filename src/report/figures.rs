//! The paper's two figures as SVG, drawn with `plotters`' SVG backend.
//!
//! Text is emitted as SVG `<text>` elements in a generic `sans-serif` family and
//! laid out with `plotters`' built-in size estimate (its `ttf` feature is off), so drawing needs
//! no system font and the files render on any machine; lines carry the Okabe–Ito colours, which
//! stay apart for colour-blind readers, plus a dash pattern per series, which stays apart in
//! black-and-white print.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::stats::{mean, percentile};
use super::summary::{Analysis, Curve, SuboptSeries};

/// The Okabe–Ito palette without its yellow, which is too light on white.
pub const OKABE_ITO: [RGBColor; 7] = [
    RGBColor(0x00, 0x72, 0xB2), // blue
    RGBColor(0xD5, 0x5E, 0x00), // vermillion
    RGBColor(0x00, 0x9E, 0x73), // bluish green
    RGBColor(0xCC, 0x79, 0xA7), // reddish purple
    RGBColor(0xE6, 0x9F, 0x00), // orange
    RGBColor(0x56, 0xB4, 0xE9), // sky blue
    RGBColor(0x00, 0x00, 0x00), // black
];

/// Dash patterns `(dash, gap)` in pixels, one per series (0 = solid).
pub(super) const DASHES: [(u32, u32); 4] = [(0, 0), (10, 4), (3, 3), (14, 4)];

/// The figures' size in pixels.
const SIZE: (u32, u32) = (860, 520);

/// The floor of the log time axis: a rounded first-solution time of 0 ms is drawn here.
const MIN_MS: f64 = 1e-3;

pub(super) type DrawResult<T> = Result<T, Box<dyn std::error::Error>>;

pub(super) fn font(size: u32) -> TextStyle<'static> {
    ("sans-serif", size).into_font().color(&BLACK)
}

/// Draws the series' legend in the figures' one style at `position`; `area` widens the
/// space a legend entry's sample takes (plotters' default otherwise).
fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    area: Option<u32>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut labels = chart.configure_series_labels();
    labels
        .position(position)
        .label_font(font(15))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK.mix(0.4));
    if let Some(area) = area {
        labels.legend_area_size(area);
    }
    labels.draw()
}

pub(super) fn colour(i: usize) -> RGBColor {
    OKABE_ITO[i % OKABE_ITO.len()]
}

fn time_label(ms: f64) -> String {
    if ms >= 1000.0 {
        format!("{} s", ms / 1000.0)
    } else {
        format!("{ms} ms")
    }
}

/// Figure 1 as an SVG document: per algorithm its first-solution times sorted ascending
/// against the instance index, on a log time axis, with the time limit marked.
pub fn performance_curve(analysis: &Analysis) -> String {
    let mut svg = String::new();
    if let Err(e) = draw_curve(&mut svg, &analysis.curves, analysis.summary.time_limit_ms) {
        // plotters' SVG backend writes into a String and cannot fail on I/O; this is a bug.
        panic!("drawing Figure 1 failed: {e}");
    }
    svg
}

fn draw_curve(svg: &mut String, curves: &[Curve], limit: Option<f64>) -> DrawResult<()> {
    let root = SVGBackend::with_string(svg, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let total = curves.iter().map(|c| c.attempted).max().unwrap_or(0).max(1);
    let fastest = curves
        .iter()
        .flat_map(|c| c.times_ms.first())
        .fold(f64::INFINITY, |a, &b| a.min(b.max(MIN_MS)));
    let slowest = curves
        .iter()
        .flat_map(|c| c.times_ms.last())
        .fold(0.0f64, |a, &b| a.max(b));
    let top = limit.unwrap_or(slowest).max(slowest).max(1.0) * 2.0;
    let bottom = if fastest.is_finite() {
        (fastest / 2.0).max(MIN_MS)
    } else {
        0.01
    };
    // Decade ticks, so the log axis reads as 0.01, 0.1, 1, 10, … ms.
    let decades: Vec<f64> = (-3..=6)
        .map(|e| 10f64.powi(e))
        .filter(|&d| d >= bottom && d <= top)
        .collect();
    let mut chart = ChartBuilder::on(&root)
        .caption("Figure 1 — first-solution performance curve", font(22))
        .margin(16)
        .x_label_area_size(54)
        .y_label_area_size(78)
        .build_cartesian_2d(
            0f64..total as f64,
            (bottom..top).log_scale().with_key_points(decades),
        )?;
    chart
        .configure_mesh()
        .x_desc(format!(
            "instances solved, each algorithm's own sorted by time (of {total} attempted)"
        ))
        .y_desc("time to first solution (ms, log scale)")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v}"))
        .label_style(font(14))
        .axis_desc_style(font(16))
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.12))
        .draw()?;
    if let Some(l) = limit {
        let style = BLACK.stroke_width(1);
        chart.draw_series(DashedLineSeries::new(
            [(0.0, l), (total as f64, l)],
            6,
            6,
            style,
        ))?;
        chart.draw_series(std::iter::once(Text::new(
            format!("time limit {}", time_label(l)),
            (total as f64 * 0.99, l * 1.12),
            font(14).pos(Pos::new(HPos::Right, VPos::Bottom)),
        )))?;
    }
    for (i, c) in curves.iter().enumerate() {
        let style = colour(i).stroke_width(3);
        let pts: Vec<(f64, f64)> = c
            .times_ms
            .iter()
            .enumerate()
            .map(|(k, &t)| ((k + 1) as f64, t.max(MIN_MS)))
            .collect();
        let share = c.times_ms.len() as f64 / c.attempted.max(1) as f64 * 100.0;
        let label = format!("{} — {share:.1} % solved", c.display);
        let (dash, gap) = DASHES[i % DASHES.len()];
        let anno = if dash == 0 {
            chart.draw_series(LineSeries::new(pts.clone(), style))?
        } else {
            chart.draw_series(DashedLineSeries::new(pts.clone(), dash, gap, style))?
        };
        anno.label(label).legend(move |(x, y)| {
            let pts = vec![(x, y), (x + 36, y)];
            if dash == 0 {
                PathElement::new(pts, style).into_dyn()
            } else {
                DashedPathElement::new(pts, dash, gap, style).into_dyn()
            }
        });
        // A single solved instance is a point, not a line: mark every curve's end.
        if let Some(&end) = pts.last() {
            chart.draw_series(std::iter::once(Circle::new(end, 4, colour(i).filled())))?;
        }
    }
    if curves.iter().all(|c| c.times_ms.is_empty()) {
        chart.draw_series(std::iter::once(Text::new(
            "no instance solved",
            (total as f64 * 0.4, (bottom * top).sqrt()),
            font(18),
        )))?;
    }
    legend(&mut chart, SeriesLabelPosition::LowerRight, Some(46))?;
    root.present()?;
    Ok(())
}

/// Figure 2 as an SVG document: per anytime algorithm, the suboptimality (%) of its first and
/// of its best solution on the instances with a proved optimum, as box plots.
pub fn suboptimality(analysis: &Analysis) -> String {
    let mut svg = String::new();
    if let Err(e) = draw_subopt(
        &mut svg,
        &analysis.subopt,
        analysis.summary.optimum.instances,
    ) {
        panic!("drawing Figure 2 failed: {e}");
    }
    svg
}

/// The box of one sample: 5th, 25th, 50th, 75th, 95th percentile and the mean.
struct BoxStats {
    p: [f64; 5],
    mean: f64,
}

fn box_stats(v: &[f64]) -> Option<BoxStats> {
    let q = |p| percentile(v, p);
    Some(BoxStats {
        p: [q(5.0)?, q(25.0)?, q(50.0)?, q(75.0)?, q(95.0)?],
        mean: mean(v)?,
    })
}

fn draw_subopt(svg: &mut String, series: &[SuboptSeries], proved: usize) -> DrawResult<()> {
    let root = SVGBackend::with_string(svg, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let n = series.len().max(1);
    let stats: Vec<(Option<BoxStats>, Option<BoxStats>)> = series
        .iter()
        .map(|s| (box_stats(&s.first), box_stats(&s.best)))
        .collect();
    let high = stats
        .iter()
        .flat_map(|(a, b)| [a, b])
        .flatten()
        .map(|b| b.p[4].max(b.mean))
        .fold(0.0f64, f64::max);
    // Head room for the legend above the tallest whisker.
    let top = (high * 1.45).max(1.0);
    let names: Vec<String> = series
        .iter()
        .map(|s| format!("{} (n = {})", s.display, s.first.len()))
        .collect();
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Figure 2 — solution quality of the anytime algorithms",
            font(22),
        )
        .margin(16)
        .x_label_area_size(54)
        .y_label_area_size(78)
        .build_cartesian_2d(0f64..n as f64, 0f64..top)?;
    chart
        .configure_mesh()
        .x_desc(format!(
            "algorithm (n = instances it solved among the {proved} with a proved optimum)"
        ))
        .y_desc("suboptimality (%)")
        .x_labels(0)
        .y_label_formatter(&|v| {
            if top >= 10.0 {
                format!("{v:.0}")
            } else {
                format!("{v:.1}")
            }
        })
        .label_style(font(14))
        .axis_desc_style(font(16))
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.12))
        .disable_x_mesh()
        .draw()?;
    let kinds = [
        ("first solution", colour(1), -0.2),
        ("best solution within the limit", colour(0), 0.2),
    ];
    for (k, (label, c, shift)) in kinds.into_iter().enumerate() {
        let half = 0.14;
        let mut elements: Vec<DynElement<'static, SVGBackend, (f64, f64)>> = Vec::new();
        for (i, st) in stats.iter().enumerate() {
            let Some(b) = (if k == 0 { &st.0 } else { &st.1 }) else {
                continue;
            };
            let x = i as f64 + 0.5 + shift;
            let line = c.stroke_width(2);
            elements.push(
                Rectangle::new(
                    [(x - half, b.p[1]), (x + half, b.p[3])],
                    c.mix(0.35).filled(),
                )
                .into_dyn(),
            );
            elements
                .push(Rectangle::new([(x - half, b.p[1]), (x + half, b.p[3])], line).into_dyn());
            elements.push(
                PathElement::new(
                    vec![(x - half, b.p[2]), (x + half, b.p[2])],
                    c.stroke_width(4),
                )
                .into_dyn(),
            );
            elements.push(PathElement::new(vec![(x, b.p[0]), (x, b.p[1])], line).into_dyn());
            elements.push(PathElement::new(vec![(x, b.p[3]), (x, b.p[4])], line).into_dyn());
            for y in [b.p[0], b.p[4]] {
                elements.push(
                    PathElement::new(vec![(x - half / 2.0, y), (x + half / 2.0, y)], line)
                        .into_dyn(),
                );
            }
            elements.push(Cross::new((x, b.mean), 6, BLACK.stroke_width(2)).into_dyn());
        }
        chart
            .draw_series(elements)?
            .label(label)
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 7), (x + 24, y + 7)], c.mix(0.5).filled())
            });
    }
    chart
        .draw_series(std::iter::empty::<Cross<(f64, f64), i32>>())?
        .label("mean (box: quartiles, bar: median, whiskers: 5th–95th percentile)")
        .legend(|(x, y)| Cross::new((x + 12, y), 6, BLACK.stroke_width(2)));
    // Category names under the axis, in pixels: plotters places numeric ticks only.
    let label_style = font(15).pos(Pos::new(HPos::Center, VPos::Top));
    for (i, name) in names.iter().enumerate() {
        let (px, py) = chart.backend_coord(&(i as f64 + 0.5, 0.0));
        root.draw(&Text::new(name.clone(), (px, py + 8), label_style.clone()))?;
    }
    if series.iter().all(|s| s.first.is_empty()) {
        chart.draw_series(std::iter::once(Text::new(
            "no anytime algorithm solved an instance with a proved optimum",
            (0.05 * n as f64, top * 0.5),
            font(18),
        )))?;
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight, None)?;
    root.present()?;
    Ok(())
}
