//! The planner's parameters: declared once, read from [`Settings::params`], echoed in `stats`.
//!
//! The one idea: every knob of MA-RRT\* is a named [`Param`] with a default, parsed once
//! into a plain [`Config`] before the search starts, so a typo is an error before any work
//! and the result line records exactly the configuration that produced it.

use serde_json::{Map, Value};

use crate::model::Problem;
use crate::solver::{Param, Settings, SolveError};

/// Every parameter of `marrt` and `ismarrt`.
pub static PARAMS: &[Param] = &[
    Param {
        name: "p_goal",
        default: "0.1",
        help: "probability that a sample is the joint goal",
    },
    Param {
        name: "max_steps",
        default: "100",
        help: "longest greedy extension towards a sample, in joint steps",
    },
    Param {
        name: "sigma",
        default: "0.5",
        help: "ismarrt: standard deviation (cells) of the noise around the agents' own paths",
    },
    Param {
        name: "p_uniform",
        default: "0.05",
        help: "ismarrt: probability of a uniform sample (keeps the planner complete)",
    },
    Param {
        name: "neighbours",
        default: "knn",
        help: "near set: `knn` (k = ceil(2e ln n)) or `radius` (min(gamma (ln n/n)^(1/2N), eta))",
    },
    Param {
        name: "gamma",
        default: "auto",
        help: "radius near set: the constant gamma; `auto` = N (W + H) / 2",
    },
    Param {
        name: "eta",
        default: "auto",
        help: "radius near set: the largest radius; `auto` = N * max_steps",
    },
    Param {
        name: "heuristic",
        default: "true",
        help: "greedy steps towards an agent's own goal follow the `true` BFS distance, or `manhattan` everywhere",
    },
    Param {
        name: "index",
        default: "auto",
        help: "neighbour index: `hash` (spatial hash), `linear` (scan) or `auto` (hash for up to 2 agents); same answers",
    },
    Param {
        name: "prune",
        default: "true",
        help: "skip new vertices whose cost + heuristic cannot beat the best plan",
    },
    Param {
        name: "reseed_after",
        default: "1000",
        help: "without a solution after this many iterations, start a fresh tree (budget doubling each time); 0 = never",
    },
    Param {
        name: "stop_at_first",
        default: "false",
        help: "end the run at its first solution (for first-solution benchmarks)",
    },
    Param {
        name: "warm_start",
        default: "none",
        help: "`none`; `pp`: a prioritized-planning plan becomes the tree's first branch; `incumbent`: the run's plan at the start does",
    },
];

/// How the near set of a new vertex is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Neighbours {
    /// The `⌈2e·ln n⌉` nearest vertices (k-nearest RRT\*).
    Knn,
    /// Every vertex within `min(γ·(ln n / n)^{1/(2N)}, η)` (the paper's shrinking ball).
    Radius,
}

/// Which neighbour index answers nearest and near queries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IndexKind {
    /// The spatial hash for at most [`AUTO_HASH_MAX_AGENTS`] agents, else the scan: where
    /// each was measured faster (`benches/rrt.rs`, `knn_hash` against `knn_linear`).
    Auto,
    /// The spatial hash over the joint states' coordinate sums.
    Hash,
    /// A linear scan: the reference.
    Linear,
}

/// The most agents for which `index = auto` picks the spatial hash.
pub const AUTO_HASH_MAX_AGENTS: usize = 2;

/// What the sampler draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampling {
    /// MA-RRT\*: every agent a uniformly random free cell.
    Uniform,
    /// isMA-RRT\*: around the agents' own optimal paths at a common time.
    Informed,
}

/// Where the tree's first branch comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WarmStart {
    /// Only the root.
    None,
    /// The run's incumbent plan when the solve starts.
    Incumbent,
    /// The first plan of prioritized planning ([`crate::solvers::pp::first_plan`]).
    Pp,
}

/// The parsed parameters of one solve.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// Uniform or informed sampling.
    pub sampling: Sampling,
    /// Probability of sampling the joint goal.
    pub p_goal: f64,
    /// Longest greedy extension, in joint steps.
    pub max_steps: u32,
    /// Noise of informed samples, in cells.
    pub sigma: f64,
    /// Probability of a uniform sample in informed sampling.
    pub p_uniform: f64,
    /// The near-set rule.
    pub neighbours: Neighbours,
    /// The radius rule's constant.
    pub gamma: f64,
    /// The radius rule's cap.
    pub eta: f64,
    /// Whether greedy steps towards an agent's own goal use the BFS distance.
    pub true_distance: bool,
    /// The neighbour index.
    pub index: IndexKind,
    /// Whether vertices that cannot beat the incumbent are skipped.
    pub prune: bool,
    /// The warm start.
    pub warm_start: WarmStart,
    /// Iterations without a solution before a fresh tree (doubling); 0 = never.
    pub reseed_after: u64,
    /// Whether the run ends at its first solution.
    pub stop_at_first: bool,
}

fn bad(name: &str, text: &str, expected: &str) -> SolveError {
    SolveError::Settings(format!("parameter `{name}`: `{text}` is not {expected}"))
}

fn probability(settings: &Settings, name: &str, default: f64) -> Result<f64, SolveError> {
    let p: f64 = settings.param(name, default)?;
    if (0.0..=1.0).contains(&p) {
        Ok(p)
    } else {
        Err(bad(name, &p.to_string(), "a probability in [0, 1]"))
    }
}

fn choice<'a>(settings: &'a Settings, name: &str, default: &'a str) -> &'a str {
    settings.params.get(name).map_or(default, |s| s.trim())
}

fn auto_or_positive(settings: &Settings, name: &str, auto: f64) -> Result<f64, SolveError> {
    match choice(settings, name, "auto") {
        "auto" => Ok(auto),
        text => match text.parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
            _ => Err(bad(name, text, "`auto` or a positive number")),
        },
    }
}

impl Config {
    /// Whether the neighbour index of a problem with `n` agents is the spatial hash.
    pub fn hashed_index(&self, n: usize) -> bool {
        match self.index {
            IndexKind::Auto => n <= AUTO_HASH_MAX_AGENTS,
            IndexKind::Hash => true,
            IndexKind::Linear => false,
        }
    }

    /// Reads the parameters of `settings` for `problem` with the given sampling.
    pub fn from_settings(
        problem: &Problem,
        settings: &Settings,
        sampling: Sampling,
    ) -> Result<Config, SolveError> {
        let p_goal = probability(settings, "p_goal", 0.1)?;
        let p_uniform = probability(settings, "p_uniform", 0.05)?;
        let max_steps: u32 = settings.param("max_steps", 100)?;
        if max_steps == 0 {
            return Err(bad("max_steps", "0", "a positive number of steps"));
        }
        let sigma: f64 = settings.param("sigma", 0.5)?;
        if !(sigma.is_finite() && sigma >= 0.0) {
            return Err(bad("sigma", &sigma.to_string(), "a non-negative number"));
        }
        let neighbours = match choice(settings, "neighbours", "knn") {
            "knn" => Neighbours::Knn,
            "radius" => Neighbours::Radius,
            t => return Err(bad("neighbours", t, "`knn` or `radius`")),
        };
        let n = problem.num_agents() as f64;
        let g = problem.grid();
        let gamma = auto_or_positive(settings, "gamma", n * (g.width() + g.height()) as f64 / 2.0)?;
        let eta = auto_or_positive(settings, "eta", n * max_steps as f64)?;
        let true_distance = match choice(settings, "heuristic", "true") {
            "true" => true,
            "manhattan" => false,
            t => return Err(bad("heuristic", t, "`true` or `manhattan`")),
        };
        let index = match choice(settings, "index", "auto") {
            "auto" => IndexKind::Auto,
            "hash" => IndexKind::Hash,
            "linear" => IndexKind::Linear,
            t => return Err(bad("index", t, "`auto`, `hash` or `linear`")),
        };
        let prune = match choice(settings, "prune", "true") {
            "true" => true,
            "false" => false,
            t => return Err(bad("prune", t, "`true` or `false`")),
        };
        let reseed_after: u64 = settings.param("reseed_after", 1000)?;
        let stop_at_first = match choice(settings, "stop_at_first", "false") {
            "true" => true,
            "false" => false,
            t => return Err(bad("stop_at_first", t, "`true` or `false`")),
        };
        let warm_start = match choice(settings, "warm_start", "none") {
            "none" => WarmStart::None,
            "incumbent" => WarmStart::Incumbent,
            "pp" => WarmStart::Pp,
            t => return Err(bad("warm_start", t, "`none`, `pp` or `incumbent`")),
        };
        Ok(Config {
            sampling,
            p_goal,
            max_steps,
            sigma,
            p_uniform,
            neighbours,
            gamma,
            eta,
            true_distance,
            index,
            prune,
            warm_start,
            stop_at_first,
            reseed_after,
        })
    }

    /// The configuration as `stats` entries, every parameter with its effective value.
    pub fn to_stats(&self) -> Map<String, Value> {
        let mut m = Map::new();
        let sampling = match self.sampling {
            Sampling::Uniform => "uniform",
            Sampling::Informed => "informed",
        };
        m.insert("sampling".into(), sampling.into());
        m.insert("p_goal".into(), self.p_goal.into());
        m.insert("max_steps".into(), self.max_steps.into());
        if self.sampling == Sampling::Informed {
            m.insert("sigma".into(), self.sigma.into());
            m.insert("p_uniform".into(), self.p_uniform.into());
        }
        let nb = match self.neighbours {
            Neighbours::Knn => "knn",
            Neighbours::Radius => "radius",
        };
        m.insert("neighbours".into(), nb.into());
        if self.neighbours == Neighbours::Radius {
            m.insert("gamma".into(), self.gamma.into());
            m.insert("eta".into(), self.eta.into());
        }
        let h = if self.true_distance {
            "true"
        } else {
            "manhattan"
        };
        m.insert("heuristic".into(), h.into());
        let ix = match self.index {
            IndexKind::Auto => "auto",
            IndexKind::Hash => "hash",
            IndexKind::Linear => "linear",
        };
        m.insert("index".into(), ix.into());
        m.insert("prune".into(), self.prune.into());
        let ws = match self.warm_start {
            WarmStart::None => "none",
            WarmStart::Incumbent => "incumbent",
            WarmStart::Pp => "pp",
        };
        m.insert("warm_start".into(), ws.into());
        m.insert("reseed_after".into(), self.reseed_after.into());
        if self.stop_at_first {
            m.insert("stop_at_first".into(), true.into());
        }
        m
    }
}
