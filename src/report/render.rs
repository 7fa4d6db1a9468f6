//! A picture of one solution: the map, every agent's start, goal and path in its own colour,
//! and the agents moving along their paths, as one self-contained animated SVG.
//!
//! The animation is declarative SMIL (`<animateTransform>` with one key frame per
//! second of plan time, linear in between), which is exactly the agents' motion (see [`crate::model`]) — straight lines
//! at constant speed between lock-step ticks — so what plays in the browser is the motion the
//! validator checked. Each agent is drawn as a disc of radius `separation / 2`: two discs touch
//! exactly when two agents come within the separation distance.

use std::fmt::Write;

use crate::model::Instance;

/// How to draw.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderOptions {
    /// Seconds of animation per second of plan time; by default 0.5, less for long plans
    /// so that one loop lasts at most about 30 s.
    pub seconds_per_step: Option<f64>,
    /// A line of text above the map (the result's algorithm and cost, say).
    pub title: Option<String>,
    /// A warning shown in red above the map (an invalid plan, say).
    pub warning: Option<String>,
}

/// Agent `i`'s colour: the Okabe–Ito palette, then evenly spread hues.
pub fn agent_colour(i: usize) -> String {
    // Okabe–Ito without black, which would vanish against the obstacles.
    const PALETTE: [&str; 6] = [
        "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9",
    ];
    match PALETTE.get(i) {
        Some(c) => (*c).to_owned(),
        None => hsl_hex((i as f64 * 137.508) % 360.0, 0.7, 0.4),
    }
}

/// `#rrggbb` of a hue (degrees), saturation and lightness: hex, because not every SVG
/// renderer reads CSS `hsl()` in attributes.
fn hsl_hex(h: f64, s: f64, l: f64) -> String {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let x = c * (1.0 - ((h / 60.0) % 2.0 - 1.0).abs());
    let (r, g, b) = match (h / 60.0) as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let byte = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    format!("#{:02X}{:02X}{:02X}", byte(r), byte(g), byte(b))
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The SVG document of `paths` (per agent its cells `[x, y]` per second, as in result lines)
/// on `instance`. Paths are drawn as given: validate them first.
pub fn render_svg(instance: &Instance, paths: &[Vec<[i64; 2]>], opts: &RenderOptions) -> String {
    let grid = instance.grid();
    let (w, h) = (grid.width() as f64, grid.height() as f64);
    let cell = (900.0 / w.max(h)).clamp(6.0, 64.0);
    let head = 56.0;
    let foot = 44.0;
    let (width, height) = (w * cell, h * cell);
    let (doc_w, doc_h) = (width.max(420.0), height + head + foot);
    let horizon = paths
        .iter()
        .map(|p| p.len().saturating_sub(1))
        .max()
        .unwrap_or(0);
    let spt = opts
        .seconds_per_step
        .unwrap_or_else(|| (30.0 / horizon.max(1) as f64).min(0.5))
        .max(0.01);
    let hold = 1.5;
    let dur = horizon as f64 * spt + hold;
    let centre = |c: [i64; 2]| ((c[0] as f64 + 0.5) * cell, (c[1] as f64 + 0.5) * cell);

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{doc_w:.0}" height="{doc_h:.0}" viewBox="0 0 {doc_w:.0} {doc_h:.0}" font-family="sans-serif">"#
    );
    let _ = writeln!(s, "<title>{}</title>", escape(instance.name()));
    s.push_str("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
    let title = opts
        .title
        .clone()
        .unwrap_or_else(|| instance.name().to_owned());
    let _ = writeln!(
        s,
        r#"<text x="4" y="18" font-size="15">{}</text>"#,
        escape(&title)
    );
    if let Some(wn) = &opts.warning {
        let _ = writeln!(
            s,
            r##"<text x="4" y="36" font-size="13" fill="#C00000">{}</text>"##,
            escape(wn)
        );
    }
    // The time bar fills over the plan's duration, then holds before the loop restarts.
    let bar_end = if dur > 0.0 {
        horizon as f64 * spt / dur
    } else {
        1.0
    };
    let _ = writeln!(
        s,
        r##"<rect x="0" y="{y:.1}" width="{width:.1}" height="6" fill="#eeeeee"/><rect x="0" y="{y:.1}" width="0" height="6" fill="#888888"><animate attributeName="width" values="0;{width:.1};{width:.1}" keyTimes="0;{bar_end:.4};1" dur="{dur:.3}s" repeatCount="indefinite"/></rect>"##,
        y = head - 12.0
    );
    let _ = writeln!(s, r#"<g transform="translate(0,{head})">"#);
    let _ = writeln!(
        s,
        r##"<rect width="{width:.1}" height="{height:.1}" fill="#fbfbfb" stroke="#999999"/>"##
    );
    if cell >= 10.0 {
        s.push_str("<g stroke=\"#e4e4e4\" stroke-width=\"1\">");
        for x in 1..grid.width() {
            let _ = write!(
                s,
                r#"<line x1="{0:.1}" y1="0" x2="{0:.1}" y2="{height:.1}"/>"#,
                x as f64 * cell
            );
        }
        for y in 1..grid.height() {
            let _ = write!(
                s,
                r#"<line x1="0" y1="{0:.1}" x2="{width:.1}" y2="{0:.1}"/>"#,
                y as f64 * cell
            );
        }
        s.push_str("</g>\n");
    }
    // Obstacles as horizontal runs: one rectangle per run keeps big maps small.
    s.push_str("<g fill=\"#505050\">");
    for y in 0..grid.height() {
        let mut x = 0;
        while x < grid.width() {
            let blocked = |x: u32| {
                grid.cell_at(x as i64, y as i64)
                    .is_none_or(|c| !grid.is_free(c))
            };
            if !blocked(x) {
                x += 1;
                continue;
            }
            let x0 = x;
            while x < grid.width() && blocked(x) {
                x += 1;
            }
            let _ = write!(
                s,
                r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{cell:.1}"/>"#,
                x0 as f64 * cell,
                y as f64 * cell,
                (x - x0) as f64 * cell
            );
        }
    }
    s.push_str("</g>\n");
    let radius = (instance.separation() / 2.0 * cell).max(cell * 0.2);
    let mark = cell * 0.8;
    for (i, agent) in instance.agents().iter().enumerate() {
        let c = agent_colour(i);
        let (sx, sy) = grid.xy(agent.start);
        let (gx, gy) = grid.xy(agent.goal);
        let (sx, sy) = centre([sx as i64, sy as i64]);
        let (gx, gy) = centre([gx as i64, gy as i64]);
        // Start: a pale filled square; goal: an outlined square.
        let _ = writeln!(
            s,
            r#"<rect x="{:.1}" y="{:.1}" width="{mark:.1}" height="{mark:.1}" fill="{c}" fill-opacity="0.25"/><rect x="{:.1}" y="{:.1}" width="{mark:.1}" height="{mark:.1}" fill="none" stroke="{c}" stroke-width="{:.1}"/>"#,
            sx - mark / 2.0,
            sy - mark / 2.0,
            gx - mark / 2.0,
            gy - mark / 2.0,
            (cell * 0.12).max(1.0)
        );
    }
    for (i, path) in paths.iter().enumerate() {
        let c = agent_colour(i);
        let pts: Vec<String> = path
            .iter()
            .map(|&p| {
                let (x, y) = centre(p);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{c}" stroke-opacity="0.6" stroke-width="{:.1}" stroke-linejoin="round" stroke-linecap="round"/>"#,
            pts.join(" "),
            (cell * 0.22).max(2.0)
        );
    }
    for (i, path) in paths.iter().enumerate() {
        let Some(&last) = path.last() else { continue };
        let c = agent_colour(i);
        // One key frame per plan second (padded with the goal to the horizon), then a hold.
        let frames: Vec<String> = (0..=horizon)
            .map(|t| {
                let (x, y) = centre(path.get(t).copied().unwrap_or(last));
                format!("{x:.1} {y:.1}")
            })
            .collect();
        let mut times: Vec<String> = (0..=horizon)
            .map(|t| format!("{:.4}", t as f64 * spt / dur))
            .collect();
        let mut values = frames.clone();
        values.push(frames[horizon].clone());
        times.push("1".to_owned());
        let _ = writeln!(
            s,
            r#"<g class="agent" transform="translate({})"><animateTransform attributeName="transform" type="translate" values="{}" keyTimes="{}" calcMode="linear" dur="{dur:.3}s" repeatCount="indefinite"/><circle r="{radius:.1}" fill="{c}" fill-opacity="0.9" stroke="white" stroke-width="1"/>{}</g>"#,
            frames[0],
            values.join(";"),
            times.join(";"),
            if cell >= 14.0 {
                format!(
                    r#"<text text-anchor="middle" dy="0.35em" font-size="{:.0}" fill="white">{i}</text>"#,
                    (radius * 1.1).clamp(7.0, 16.0)
                )
            } else {
                String::new()
            }
        );
    }
    s.push_str("</g>\n");
    let _ = writeln!(
        s,
        r##"<text x="4" y="{:.1}" font-size="12" fill="#444444">pale square: start · outlined square: goal · disc: agent (radius = separation / 2)</text><text x="4" y="{:.1}" font-size="12" fill="#444444">{horizon} s of plan; {spt:.3} s of animation per plan second</text>"##,
        head + height + 18.0,
        head + height + 34.0
    );
    s.push_str("</svg>\n");
    s
}
