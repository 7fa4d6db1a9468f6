//! The planner's parameters: each declared once (name, default, accepted values, help) in
//! [`params`](mod@params), read with [`Param::read`](crate::solver::Param::read) into a plain
//! [`RrtConfig`] before the search starts, and echoed in `stats`.
//!
//! A typo is an error before any work, and the result line records exactly the configuration
//! that produced it. `preset=original` replaces the defaults (never a value given explicitly)
//! with the choices of the authors' code, see [`Preset::Original`].

use std::str::FromStr;

use crate::model::Problem;
use crate::solver::stats::RrtConfigStats;
use crate::solver::{Settings, SolveError};

pub mod params;

pub use params::*;

/// How the near set of a new vertex is chosen. Both rules are Karaman & Frazzoli's (2011);
/// the paper states neither.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Neighbours {
    /// The `⌈2e·ln n⌉` nearest vertices (k-nearest RRT\*).
    Knn,
    /// Every vertex within `min(γ·(ln n / n)^{1/(2N)}, η)` (the shrinking ball).
    Radius,
}
crate::choice::choices!(Neighbours, "a near-set rule", { Knn => "knn", Radius => "radius" });

/// The distance a greedy step towards an agent's own goal follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SteerHeuristic {
    /// The BFS distance to the goal (shortest paths around obstacles); Manhattan elsewhere.
    Bfs,
    /// Manhattan everywhere (the authors' code).
    Manhattan,
}
crate::choice::choices!(SteerHeuristic, "a steering distance", { Bfs => "bfs", Manhattan => "manhattan" });

/// When greedy steering resolves a conflict by making an agent wait.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SteerWait {
    /// Never: a conflicting step ends the extension (the authors' code).
    Never,
    /// On the way to the joint goal only (goal samples, connections to the goal vertex).
    Goal,
    /// On every extension and connection.
    Always,
}
crate::choice::choices!(SteerWait, "a steering wait rule", { Never => "never", Goal => "goal", Always => "always" });

/// When choose-parent and rewiring start.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rewire {
    /// From the first iteration (RRT\*).
    Always,
    /// From the first plan on; plain RRT until then.
    AfterFirst,
}
crate::choice::choices!(Rewire, "a rewiring rule", { Always => "always", AfterFirst => "after_first" });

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
crate::choice::choices!(IndexKind, "a neighbour index", { Auto => "auto", Hash => "hash", Linear => "linear" });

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
crate::choice::choices!(Sampling, "a sampling", { Uniform => "uniform", Informed => "informed" });

/// Where the tree's first branch comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WarmStart {
    /// Only the root.
    None,
    /// The run's incumbent plan when the solve starts.
    Incumbent,
    /// The first plan of prioritized planning ([`crate::algorithms::pp::first_plan`]).
    Pp,
}
crate::choice::choices!(WarmStart, "a warm start", { None => "none", Incumbent => "incumbent", Pp => "pp" });

/// A set of defaults.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// This crate's measured defaults (`docs/reports/2026-12-16-marrt-ismarrt/`).
    Default,
    /// The choices of the authors' code (`github:mcapino/ma-rrts`:
    /// `MultiAgentScenarioCreator.solveMARRT` / `solveBMARRT`, `RRTStarPlanner`,
    /// `JointOnGraphDomain`): the radius near set with `γ = 1.2·W·N`, `η = 1.2·W·N²`,
    /// extensions of up to `1.2·W·N` joint steps, Manhattan greedy steering in which an agent
    /// waits only once it is on its target, goal bias 0.1, isMA-RRT\* samples only around the
    /// agents' own paths (σ = 0.5, no uniform share), and none of reseeding, informed
    /// sampling, shortcuts, waiting steering (`steer_wait=never`), goal rewiring or
    /// `goal_connect`.
    ///
    /// What still differs from their code: their tree keeps a revisited joint state as a
    /// second vertex, ours improves the one vertex; their pruning tests the parent's cost plus
    /// cost-to-go, ours the new vertex's; their near-set `n` counts inserted vertices
    /// (duplicates included), ours the tree's vertices; their single-agent paths come from
    /// per-agent RRT\* trees that are still converging, ours are exact BFS paths; their
    /// separation test samples the continuous motion every separation / 4, ours is the exact
    /// rule of [`crate::model::separation`].
    Original,
}
crate::choice::choices!(Preset, "a preset", { Default => "default", Original => "original" });

impl Preset {
    /// The values this preset gives `problem`'s parameters, as `-P` text.
    fn values(self, problem: &Problem) -> Vec<(&'static str, String)> {
        match self {
            Preset::Default => Vec::new(),
            Preset::Original => {
                let n = problem.num_agents() as f64;
                let side = 1.2 * problem.grid().width() as f64;
                vec![
                    (NEIGHBOURS.name, "radius".into()),
                    (GAMMA.name, format!("{}", side * n)),
                    (ETA.name, format!("{}", side * n * n)),
                    (MAX_STEPS.name, format!("{}", (side * n).ceil())),
                    (HEURISTIC.name, "manhattan".into()),
                    (P_UNIFORM.name, "0".into()),
                    (RESEED_AFTER.name, "0".into()),
                    (INFORMED.name, "false".into()),
                    (GOAL_REWIRE.name, "false".into()),
                    (GOAL_CONNECT_MARRT.name, "false".into()),
                    (SHORTCUT.name, "false".into()),
                    (STEER_WAIT_MARRT.name, "never".into()),
                    (REWIRE.name, "always".into()),
                ]
            }
        }
    }
}

/// `auto` (`None`) or a number: what `gamma` and `eta` accept.
#[derive(Clone, Copy, Debug)]
struct AutoOr(Option<f64>);

impl FromStr for AutoOr {
    type Err = std::num::ParseFloatError;

    fn from_str(text: &str) -> Result<AutoOr, Self::Err> {
        match text {
            "auto" => Ok(AutoOr(None)),
            _ => text.parse().map(|v| AutoOr(Some(v))),
        }
    }
}

/// The parsed parameters of one solve.
#[derive(Clone, Debug, PartialEq)]
pub struct RrtConfig {
    /// Uniform or informed sampling.
    pub sampling: Sampling,
    /// The preset the defaults came from.
    pub preset: Preset,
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
    /// The distance greedy steps towards an agent's own goal follow.
    pub heuristic: SteerHeuristic,
    /// The neighbour index.
    pub index: IndexKind,
    /// Whether vertices that cannot beat the incumbent are skipped.
    pub prune: bool,
    /// Whether uniform samples are drawn from the informed set once a plan exists.
    pub informed: bool,
    /// Whether every new or improved vertex is tried as the joint goal's parent.
    pub goal_rewire: bool,
    /// Whether every new vertex also extends greedily towards the joint goal (before the
    /// first plan).
    pub goal_connect: bool,
    /// Whether each new best plan is shortcut agent by agent and grafted into the tree.
    pub shortcut: bool,
    /// When greedy steering may make an agent wait instead of breaking the separation.
    pub steer_wait: SteerWait,
    /// When choose-parent and rewiring start.
    pub rewire: Rewire,
    /// The warm start.
    pub warm_start: WarmStart,
    /// Iterations without a solution before a fresh tree (doubling); 0 = never.
    pub reseed_after: u64,
    /// Whether the run ends at its first solution.
    pub stop_at_first: bool,
}

impl RrtConfig {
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
    ) -> Result<RrtConfig, SolveError> {
        let preset: Preset = PRESET.read(settings)?;
        let mut effective = settings.clone();
        for (name, value) in preset.values(problem) {
            effective.params.entry(name.into()).or_insert(value);
        }
        let s = &effective;
        let max_steps: u32 = MAX_STEPS.read(s)?;
        let sigma: f64 = SIGMA.read(s)?;
        let n = problem.num_agents() as f64;
        let g = problem.grid();
        let gamma: AutoOr = GAMMA.read(s)?;
        let eta: AutoOr = ETA.read(s)?;
        Ok(RrtConfig {
            sampling,
            preset,
            p_goal: P_GOAL.read(s)?,
            max_steps,
            sigma,
            p_uniform: P_UNIFORM.read(s)?,
            neighbours: NEIGHBOURS.read(s)?,
            gamma: gamma.0.unwrap_or(n * (g.width() + g.height()) as f64 / 2.0),
            eta: eta.0.unwrap_or(n * max_steps as f64),
            heuristic: HEURISTIC.read(s)?,
            index: INDEX.read(s)?,
            prune: PRUNE.read(s)?,
            informed: INFORMED.read(s)?,
            goal_rewire: GOAL_REWIRE.read(s)?,
            goal_connect: match sampling {
                Sampling::Uniform => GOAL_CONNECT_MARRT.read(s)?,
                Sampling::Informed => GOAL_CONNECT_ISMARRT.read(s)?,
            },
            shortcut: SHORTCUT.read(s)?,
            rewire: REWIRE.read(s)?,
            steer_wait: match sampling {
                Sampling::Uniform => STEER_WAIT_MARRT.read(s)?,
                Sampling::Informed => STEER_WAIT_ISMARRT.read(s)?,
            },
            warm_start: WARM_START.read(s)?,
            reseed_after: RESEED_AFTER.read(s)?,
            stop_at_first: STOP_AT_FIRST.read(s)?,
        })
    }

    /// The configuration as stats: every parameter with its effective value.
    pub fn to_stats(&self) -> RrtConfigStats {
        let informed = self.sampling == Sampling::Informed;
        let radius = self.neighbours == Neighbours::Radius;
        RrtConfigStats {
            sampling: self.sampling.name(),
            preset: self.preset.name(),
            p_goal: self.p_goal,
            max_steps: self.max_steps,
            sigma: informed.then_some(self.sigma),
            p_uniform: informed.then_some(self.p_uniform),
            neighbours: self.neighbours.name(),
            gamma: radius.then_some(self.gamma),
            eta: radius.then_some(self.eta),
            heuristic: self.heuristic.name(),
            index: self.index.name(),
            prune: self.prune,
            informed: self.informed,
            goal_rewire: self.goal_rewire,
            goal_connect: self.goal_connect,
            shortcut: self.shortcut,
            rewire: self.rewire.name(),
            steer_wait: self.steer_wait.name(),
            warm_start: self.warm_start.name(),
            reseed_after: self.reseed_after,
            stop_at_first: self.stop_at_first,
        }
    }
}
