//! The report's numbers: per algorithm (or label), the share solved overall, per grid size and
//! per number of agents; first-solution times; proved optima and suboptimality
//! (see [the costs](crate::model#costs)).
//!
//! Every number is a plain function of the deduplicated result lines, computed
//! once here into a [`Summary`] (what `summary.json` holds) and an [`Analysis`] (the summary
//! plus the series the figures draw), so the tables, the figures and the JSON cannot disagree.

use std::collections::{BTreeMap, HashMap};

use serde::{Deserialize, Serialize};

use super::stats::{mean, median, percentile, sorted};
use crate::format::{SolveResult, Status};

/// The paper's solved shares (6000 instances, 5 s each; Čáp et al. 2013), by algorithm name.
pub const PAPER_SHARES: &[(&str, &str, f64)] = &[
    ("ja", "JA", 0.21),
    ("oa", "OA", 0.38),
    ("marrt", "MA-RRT*", 0.56),
    ("ismarrt", "isMA-RRT*", 0.77),
];

/// What the report may be told beyond the result lines.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReportOptions {
    /// The per-solve time limit to mark in Figure 1; by default the largest
    /// `stats.time_limit_ms` among the lines.
    pub time_limit_ms: Option<f64>,
}

/// Solved counts of one group of instances (one grid size, or one number of agents).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupShare {
    /// The group: `30x30`, or the number of agents as text; `unknown` when a line says neither.
    pub group: String,
    /// Instances of the group the algorithm ran on.
    pub attempted: usize,
    /// Of them, solved (`status: solved`).
    pub solved: usize,
    /// `solved / attempted`.
    pub share: f64,
}

/// Median and 90th percentile of the first-solution times of the solved instances.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimeSummary {
    /// Solved instances with a first-solution time.
    pub count: usize,
    /// Median, ms.
    pub median_ms: Option<f64>,
    /// Nearest-rank 90th percentile, ms.
    pub p90_ms: Option<f64>,
}

/// Mean and median of a set of values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MeanMedian {
    /// The mean.
    pub mean: Option<f64>,
    /// The median.
    pub median: Option<f64>,
}

/// Suboptimality in percent on the instances with a proved optimum that the algorithm solved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Suboptimality {
    /// How many instances it is measured on.
    pub instances: usize,
    /// Of the first solution found (`first_cost`).
    pub first: MeanMedian,
    /// Of the returned (best) solution (`cost`).
    pub best: MeanMedian,
}

/// Everything the report says about one algorithm (or one label).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AlgorithmSummary {
    /// The grouping key: the label when the lines have one, else the algorithm.
    pub key: String,
    /// The solver's name.
    pub algorithm: String,
    /// The configuration's label, when given.
    pub label: Option<String>,
    /// The name shown in tables and legends (`isMA-RRT*` for `ismarrt`).
    pub display: String,
    /// Instances it ran on.
    pub attempted: usize,
    /// Solved within the limit.
    pub solved: usize,
    /// Ended without a plan.
    pub timeout: usize,
    /// Proved infeasible.
    pub infeasible: usize,
    /// Ended in an error.
    pub errors: usize,
    /// `solved / attempted`.
    pub share_solved: f64,
    /// The paper's share for this algorithm ([`PAPER_SHARES`]), when it is one of the paper's.
    pub paper_share_solved: Option<f64>,
    /// Per grid size, smallest first.
    pub by_size: Vec<GroupShare>,
    /// Per number of agents, fewest first.
    pub by_agents: Vec<GroupShare>,
    /// First-solution times of the solved instances.
    pub first_solution: TimeSummary,
    /// Lines whose returned cost it proved optimal.
    pub proved_optimal: usize,
    /// Whether it returned any solution not proved optimal (Figure 2 shows these).
    pub anytime: bool,
    /// Suboptimality of its first and best solutions.
    pub suboptimality: Suboptimality,
}

/// Two or more lines claim different optimal costs for one instance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Disagreement {
    /// The instance.
    pub name: String,
    /// Every claim: `(algorithm or label, cost)`, and for a plan cheaper than a claimed
    /// optimum that plan's cost (`(key, cost)` with the key marked `(not optimal)`).
    pub claims: Vec<(String, u64)>,
}

/// The proved optima.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OptimumSummary {
    /// Instances whose optimum is known: some line proved it and no line contradicts it.
    pub instances: usize,
    /// Instances where the lines contradict each other; left out of every suboptimality.
    pub disagreements: Vec<Disagreement>,
}

/// The whole report's numbers: what `summary.json` holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Result lines read.
    pub lines: usize,
    /// Lines replaced by a later line for the same instance and key.
    pub duplicates: usize,
    /// Distinct instances.
    pub instances: usize,
    /// The time limit the runs had (ms), when known.
    pub time_limit_ms: Option<f64>,
    /// Per algorithm, the paper's first, in the paper's order.
    pub algorithms: Vec<AlgorithmSummary>,
    /// The proved optima.
    pub optimum: OptimumSummary,
    /// Everything a reader must not miss: disagreements, errors, uneven coverage.
    pub warnings: Vec<String>,
}

/// One curve of Figure 1: sorted first-solution times.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Legend name.
    pub display: String,
    /// Instances attempted (the curve's possible length).
    pub attempted: usize,
    /// First-solution times of the solved instances, ascending, ms.
    pub times_ms: Vec<f64>,
}

/// One algorithm's data in Figure 2, percent.
#[derive(Clone, Debug, PartialEq)]
pub struct SuboptSeries {
    /// Legend name.
    pub display: String,
    /// First-solution suboptimality per measured instance.
    pub first: Vec<f64>,
    /// Best-solution suboptimality per measured instance.
    pub best: Vec<f64>,
}

/// The summary and the series behind the figures.
#[derive(Clone, Debug, PartialEq)]
pub struct Analysis {
    /// The numbers.
    pub summary: Summary,
    /// Figure 1, one per algorithm.
    pub curves: Vec<Curve>,
    /// Figure 2, one per anytime algorithm.
    pub subopt: Vec<SuboptSeries>,
}

/// The name shown for an algorithm (the paper's spelling for the paper's algorithms).
pub fn display_name(algorithm: &str) -> String {
    PAPER_SHARES
        .iter()
        .find(|p| p.0 == algorithm)
        .map_or_else(|| algorithm.to_owned(), |p| p.1.to_owned())
}

/// The grid size and number of agents of a line: its own fields, else read from a generated
/// name (`paper-30x30-n05-017`), else the number of paths.
pub fn line_shape(r: &SolveResult) -> (Option<(u32, u32)>, Option<usize>) {
    let mut size = r.width.zip(r.height);
    let mut agents = r.num_agents;
    for part in r.name.split('-') {
        if size.is_none()
            && let Some((w, h)) = part.split_once('x')
            && let (Ok(w), Ok(h)) = (w.parse(), h.parse())
        {
            size = Some((w, h));
        }
        if agents.is_none()
            && let Some(k) = part.strip_prefix('n')
            && let Ok(k) = k.parse()
        {
            agents = Some(k);
        }
    }
    (size, agents.or_else(|| r.paths.as_ref().map(Vec::len)))
}

fn key_of(r: &SolveResult) -> String {
    r.label.clone().unwrap_or_else(|| r.algorithm.clone())
}

/// Keys in the paper's order first, then the others in order of first appearance.
fn ordered_keys(lines: &[&SolveResult]) -> Vec<String> {
    let mut keys: Vec<(String, String)> = Vec::new();
    for r in lines {
        let k = key_of(r);
        if !keys.iter().any(|(x, _)| *x == k) {
            keys.push((k, r.algorithm.clone()));
        }
    }
    let rank = |alg: &str| {
        PAPER_SHARES
            .iter()
            .position(|p| p.0 == alg)
            .unwrap_or(usize::MAX)
    };
    // A stable sort keeps first appearance among equals.
    keys.sort_by_key(|(_, alg)| rank(alg));
    keys.into_iter().map(|(k, _)| k).collect()
}

/// The optimum of every instance where the lines agree on one, and the disagreements.
fn optima(lines: &[&SolveResult]) -> (HashMap<String, u64>, Vec<Disagreement>) {
    let mut claims: BTreeMap<&str, Vec<(String, u64)>> = BTreeMap::new();
    for r in lines {
        if r.status == Status::Solved
            && r.optimal
            && let Some(c) = r.cost
        {
            claims.entry(&r.name).or_default().push((key_of(r), c));
        }
    }
    // Every solved cost per instance, for the check below in one pass over the lines.
    let mut plans: HashMap<&str, Vec<&SolveResult>> = HashMap::new();
    for r in lines {
        if r.status == Status::Solved && !r.optimal && claims.contains_key(r.name.as_str()) {
            plans.entry(&r.name).or_default().push(r);
        }
    }
    let mut found = HashMap::new();
    let mut bad = Vec::new();
    for (name, mut cl) in claims {
        let first = cl[0].1;
        // A plan cheaper than a proved optimum refutes the proof (or the plan).
        for r in plans.get(name).into_iter().flatten() {
            if let Some(c) = r.cost
                && c < first
            {
                cl.push((format!("{} (not optimal)", key_of(r)), c));
            }
        }
        if cl.iter().all(|c| c.1 == first) {
            found.insert(name.to_owned(), first);
        } else {
            bad.push(Disagreement {
                name: name.to_owned(),
                claims: cl,
            });
        }
    }
    (found, bad)
}

fn group_shares<K: Ord + Clone>(
    lines: &[&SolveResult],
    group: impl Fn(&SolveResult) -> Option<K>,
    show: impl Fn(&K) -> String,
) -> Vec<GroupShare> {
    let mut by: BTreeMap<Option<K>, (usize, usize)> = BTreeMap::new();
    for r in lines {
        let e = by.entry(group(r)).or_default();
        e.0 += 1;
        e.1 += usize::from(r.status == Status::Solved);
    }
    // `None` sorts first in a BTreeMap; the unknown group reads better last.
    let mut out: Vec<GroupShare> = Vec::new();
    let mut unknown = None;
    for (k, (attempted, solved)) in by {
        let g = GroupShare {
            group: k.as_ref().map_or_else(|| "unknown".to_owned(), &show),
            attempted,
            solved,
            share: solved as f64 / attempted as f64,
        };
        if k.is_some() {
            out.push(g);
        } else {
            unknown = Some(g);
        }
    }
    out.extend(unknown);
    out
}

fn mean_median(v: &[f64]) -> MeanMedian {
    MeanMedian {
        mean: mean(v),
        median: median(v),
    }
}

/// Computes the report's numbers and series from result lines (from any number of files).
///
/// When one instance has several lines with the same key, the last one counts (a resumed or
/// re-run experiment appends), and [`Summary::duplicates`] says how many were dropped.
pub fn analyse(results: &[SolveResult], opts: &ReportOptions) -> Analysis {
    let mut last: HashMap<(String, String), usize> = HashMap::new();
    for (i, r) in results.iter().enumerate() {
        last.insert((r.name.clone(), key_of(r)), i);
    }
    let mut keep: Vec<usize> = last.values().copied().collect();
    keep.sort_unstable();
    let lines: Vec<&SolveResult> = keep.iter().map(|&i| &results[i]).collect();
    let duplicates = results.len() - lines.len();

    let mut names: Vec<&str> = lines.iter().map(|r| r.name.as_str()).collect();
    names.sort_unstable();
    names.dedup();
    let instances = names.len();

    let time_limit_ms = opts.time_limit_ms.or_else(|| {
        lines
            .iter()
            .filter_map(|r| r.stats.get("time_limit_ms").and_then(|v| v.as_f64()))
            .reduce(f64::max)
    });

    let (optimum, disagreements) = optima(&lines);
    let mut warnings = Vec::new();
    // A resumed run with another --time-limit appends lines of another experiment.
    let mut limits: Vec<f64> = lines
        .iter()
        .filter_map(|r| r.stats.get("time_limit_ms").and_then(|v| v.as_f64()))
        .collect();
    limits.sort_by(f64::total_cmp);
    limits.dedup();
    if limits.len() > 1 {
        let shown: Vec<String> = limits.iter().map(|l| format!("{l} ms")).collect();
        warnings.push(format!(
            "the lines were run with different time limits ({}): shares and times mix them",
            shown.join(", ")
        ));
    }
    for d in &disagreements {
        let claims: Vec<String> = d.claims.iter().map(|(k, c)| format!("{k}: {c}")).collect();
        warnings.push(format!(
            "OPTIMUM DISAGREEMENT on {}: {} — a solver's optimality proof or plan is wrong; \
             the instance is left out of the suboptimality figures",
            d.name,
            claims.join(", ")
        ));
    }

    let mut algorithms = Vec::new();
    let mut curves = Vec::new();
    let mut subopt = Vec::new();
    for key in ordered_keys(&lines) {
        let mine: Vec<&SolveResult> = lines.iter().copied().filter(|r| key_of(r) == key).collect();
        let first = mine[0];
        let count = |s: Status| mine.iter().filter(|r| r.status == s).count();
        let solved: Vec<&SolveResult> = mine
            .iter()
            .copied()
            .filter(|r| r.status == Status::Solved)
            .collect();
        let times: Vec<f64> = solved.iter().filter_map(|r| r.first_solution_ms).collect();
        let (mut sub_first, mut sub_best) = (Vec::new(), Vec::new());
        for r in &solved {
            if let (Some(&opt), Some(cost)) = (optimum.get(&r.name), r.cost)
                && opt > 0
            {
                let pct = |c: u64| (c as f64 / opt as f64 - 1.0) * 100.0;
                sub_first.push(pct(r.first_cost.unwrap_or(cost)));
                sub_best.push(pct(cost));
            }
        }
        let display = first
            .label
            .clone()
            .unwrap_or_else(|| display_name(&first.algorithm));
        let errors = count(Status::Error);
        if errors > 0 {
            let msg = mine
                .iter()
                .find_map(|r| r.error.clone())
                .unwrap_or_default();
            warnings.push(format!(
                "{display}: {errors} lines ended in an error, e.g. {msg}"
            ));
        }
        if mine.len() < instances {
            warnings.push(format!(
                "{display} ran on {} of the {instances} instances: its shares are over its own",
                mine.len()
            ));
        }
        let anytime = solved.iter().any(|r| !r.optimal);
        let summary = AlgorithmSummary {
            key: key.clone(),
            algorithm: first.algorithm.clone(),
            label: first.label.clone(),
            display: display.clone(),
            attempted: mine.len(),
            solved: solved.len(),
            timeout: count(Status::Timeout),
            infeasible: count(Status::Infeasible),
            errors,
            share_solved: solved.len() as f64 / mine.len() as f64,
            paper_share_solved: PAPER_SHARES
                .iter()
                .find(|p| p.0 == first.algorithm && first.label.is_none())
                .map(|p| p.2),
            by_size: group_shares(
                &mine,
                |r| line_shape(r).0.map(|(w, h)| (w as u64 * h as u64, w, h)),
                |&(_, w, h)| format!("{w}x{h}"),
            ),
            by_agents: group_shares(&mine, |r| line_shape(r).1, |k| k.to_string()),
            first_solution: TimeSummary {
                count: times.len(),
                median_ms: median(&times),
                p90_ms: percentile(&times, 90.0),
            },
            proved_optimal: solved.iter().filter(|r| r.optimal).count(),
            anytime,
            suboptimality: Suboptimality {
                instances: sub_first.len(),
                first: mean_median(&sub_first),
                best: mean_median(&sub_best),
            },
        };
        algorithms.push(summary);
        curves.push(Curve {
            display: display.clone(),
            attempted: mine.len(),
            times_ms: sorted(&times),
        });
        if anytime {
            subopt.push(SuboptSeries {
                display,
                first: sub_first,
                best: sub_best,
            });
        }
    }
    if algorithms
        .windows(2)
        .any(|w| w[0].attempted != w[1].attempted)
    {
        warnings.push("the algorithms ran on different numbers of instances".to_owned());
    }

    let summary = Summary {
        lines: results.len(),
        duplicates,
        instances,
        time_limit_ms,
        algorithms,
        optimum: OptimumSummary {
            instances: optimum.len(),
            disagreements,
        },
        warnings,
    };
    Analysis {
        summary,
        curves,
        subopt,
    }
}
