//! `summary.md`: the report's numbers as Markdown tables, which also read well in a terminal.
//!
//! The text is written only from a [`Summary`], never from the result lines,
//! so it shows exactly the numbers `summary.json` holds.

use std::fmt::Write;

use super::summary::{AlgorithmSummary, GroupShare, Summary};

/// A share as a percentage with one decimal: `56.0 %`.
pub fn pct(share: f64) -> String {
    format!("{:.1} %", share * 100.0)
}

/// A time in ms, to about three significant digits.
pub fn ms(v: Option<f64>) -> String {
    match v {
        None => "–".to_owned(),
        Some(v) if v < 0.1 => format!("{v:.3}"),
        Some(v) if v < 10.0 => format!("{v:.2}"),
        Some(v) if v < 100.0 => format!("{v:.1}"),
        Some(v) => format!("{v:.0}"),
    }
}

fn opt_pct(v: Option<f64>) -> String {
    v.map_or_else(|| "–".to_owned(), |v| format!("{v:.2} %"))
}

/// The main table: solved shares next to the paper's, first-solution times, proofs.
pub fn main_table(s: &Summary) -> String {
    let mut t = String::new();
    t.push_str(
        "| algorithm | solved | share solved | paper | median first solution (ms) \
         | p90 first solution (ms) | proved optimal |\n",
    );
    t.push_str("|---|---:|---:|---:|---:|---:|---:|\n");
    for a in &s.algorithms {
        let _ = writeln!(
            t,
            "| {} | {} / {} | {} | {} | {} | {} | {} |",
            a.display,
            a.solved,
            a.attempted,
            pct(a.share_solved),
            a.paper_share_solved
                .map_or_else(|| "–".to_owned(), |p| format!("{:.0} %", p * 100.0)),
            ms(a.first_solution.median_ms),
            ms(a.first_solution.p90_ms),
            a.proved_optimal,
        );
    }
    t
}

fn group_table(
    s: &Summary,
    title: &str,
    groups: impl Fn(&AlgorithmSummary) -> &[GroupShare],
) -> String {
    // The columns: every group any algorithm has, in the first algorithm's order, then the rest.
    let mut cols: Vec<String> = Vec::new();
    for a in &s.algorithms {
        for g in groups(a) {
            if !cols.contains(&g.group) {
                cols.push(g.group.clone());
            }
        }
    }
    let mut t = format!("| {title} |");
    for c in &cols {
        let _ = write!(t, " {c} |");
    }
    t.push_str("\n|---|");
    t.push_str(&"---:|".repeat(cols.len()));
    t.push('\n');
    for a in &s.algorithms {
        let _ = write!(t, "| {} |", a.display);
        for c in &cols {
            match groups(a).iter().find(|g| &g.group == c) {
                Some(g) => {
                    let _ = write!(t, " {} |", pct(g.share));
                }
                None => t.push_str(" – |"),
            }
        }
        t.push('\n');
    }
    t
}

/// The suboptimality table.
pub fn quality_table(s: &Summary) -> String {
    let mut t = String::from(
        "| algorithm | measured on | first: mean | first: median | best: mean | best: median |\n\
         |---|---:|---:|---:|---:|---:|\n",
    );
    for a in &s.algorithms {
        let q = &a.suboptimality;
        let _ = writeln!(
            t,
            "| {} | {} | {} | {} | {} | {} |",
            a.display,
            q.instances,
            opt_pct(q.first.mean),
            opt_pct(q.first.median),
            opt_pct(q.best.mean),
            opt_pct(q.best.median)
        );
    }
    t
}

fn limit_text(s: &Summary) -> String {
    match s.time_limit_ms {
        Some(l) if l >= 1000.0 => format!("{} s", l / 1000.0),
        Some(l) => format!("{l} ms"),
        None => "unknown".to_owned(),
    }
}

/// The whole `summary.md`.
pub fn markdown(s: &Summary) -> String {
    let mut t = String::from("# marrt experiment report\n\n");
    let _ = writeln!(
        t,
        "{} result lines ({} duplicates dropped), {} instances, time limit per solve {}.\n",
        s.lines,
        s.duplicates,
        s.instances,
        limit_text(s)
    );
    if !s.warnings.is_empty() {
        t.push_str("## Warnings\n\n");
        for w in &s.warnings {
            let _ = writeln!(t, "- **{w}**");
        }
        t.push('\n');
    }
    t.push_str("## Solved within the limit\n\n");
    t.push_str(&main_table(s));
    t.push_str(
        "\n*paper*: the share solved in the paper (6000 instances, 5 s, Java on an AMD \
         FX-8150). First-solution times are over the solved instances; p90 is the \
         nearest-rank 90th percentile.\n\n",
    );
    t.push_str("## Solved by grid size\n\n");
    t.push_str(&group_table(s, "algorithm \\ grid", |a| &a.by_size));
    t.push_str("\n## Solved by number of agents\n\n");
    t.push_str(&group_table(s, "algorithm \\ agents", |a| &a.by_agents));
    t.push_str("\n## Solution quality\n\n");
    let _ = writeln!(
        t,
        "{} instances have a proved optimum (a line with `optimal: true`, no line \
         contradicting it){}. Suboptimality = (cost / optimal cost − 1) · 100, of \
         the first solution found and of the best one returned, on those of them the \
         algorithm solved.\n",
        s.optimum.instances,
        if s.optimum.disagreements.is_empty() {
            String::new()
        } else {
            format!(
                "; {} more have contradicting claims, see the warnings",
                s.optimum.disagreements.len()
            )
        }
    );
    t.push_str(&quality_table(s));
    t.push_str(
        "\n## Figures\n\n\
         ![Figure 1: first-solution performance curve](performance-curve.svg)\n\n\
         ![Figure 2: suboptimality of the first and the best solution](suboptimality.svg)\n",
    );
    t
}

/// What `marrt report` prints: the main tables and the warnings.
pub fn terminal(s: &Summary) -> String {
    let mut t = format!(
        "{} instances, {} result lines, time limit {}\n\n",
        s.instances,
        s.lines,
        limit_text(s)
    );
    t.push_str(&main_table(s));
    let _ = writeln!(
        t,
        "\nsuboptimality on {} instances with a proved optimum:\n",
        s.optimum.instances
    );
    t.push_str(&quality_table(s));
    for w in &s.warnings {
        let _ = writeln!(t, "\nWARNING: {w}");
    }
    t
}

/// A CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180).
pub fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

/// The main table as CSV (`marrt report --csv` on results that are not Moving AI runs): a
/// header row, then one row per algorithm (or label).
pub fn csv(s: &Summary) -> String {
    let mut t = String::from(
        "algorithm,attempted,solved,timeout,infeasible,errors,share_solved,\
         first_solution_median_ms,first_solution_p90_ms,proved_optimal,\
         suboptimality_measured_on,suboptimality_best_mean_pct\n",
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
    for a in &s.algorithms {
        let _ = writeln!(
            t,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            csv_field(&a.display),
            a.attempted,
            a.solved,
            a.timeout,
            a.infeasible,
            a.errors,
            a.share_solved,
            opt(a.first_solution.median_ms),
            opt(a.first_solution.p90_ms),
            a.proved_optimal,
            a.suboptimality.instances,
            opt(a.suboptimality.best.mean),
        );
    }
    t
}
