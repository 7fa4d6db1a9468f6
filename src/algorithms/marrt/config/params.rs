//! The declarations of `marrt`'s and `ismarrt`'s parameters: name, default, the values it
//! accepts and help of each, once, and the two lists, once;
//! [`super::RrtConfig::from_settings`] reads them with [`Param::read`].

use crate::solver::{Param, ParamKind};

use super::{IndexKind, Neighbours, Preset, Rewire, SteerHeuristic, SteerWait, WarmStart};

/// `gamma` and `eta`: `auto`, or a radius rule's positive number.
const AUTO_OR_POSITIVE: ParamKind = ParamKind::Or("auto", &ParamKind::Positive);

/// `p_goal`: probability that a sample is the joint goal.
pub const P_GOAL: Param = Param {
    name: "p_goal",
    default: "0.1",
    kind: ParamKind::PROBABILITY,
    help: "probability that a sample is the joint goal",
};
/// `max_steps`: the extension length.
pub const MAX_STEPS: Param = Param {
    name: "max_steps",
    default: "100",
    kind: ParamKind::int(1, u32::MAX as u64),
    help: "longest greedy extension towards a sample, in joint steps",
};
/// `sigma`: the noise of isMA-RRT\*'s samples.
pub const SIGMA: Param = Param {
    name: "sigma",
    default: "0.5",
    kind: ParamKind::float(0.0, f64::MAX),
    help: "ismarrt: standard deviation (cells) of the noise around the agents' own paths",
};
/// `p_uniform`: isMA-RRT\*'s share of uniform samples.
pub const P_UNIFORM: Param = Param {
    name: "p_uniform",
    default: "0.05",
    kind: ParamKind::PROBABILITY,
    help: "ismarrt: probability of a uniform sample (keeps the planner complete)",
};
/// `neighbours`: the near-set rule.
pub const NEIGHBOURS: Param = Param {
    name: "neighbours",
    default: "radius",
    kind: ParamKind::Choice(&Neighbours::NAMES),
    help: "near set: `radius` (min(gamma (ln n/n)^(1/2N), eta)) or `knn` (k = ceil(2e ln n)), both Karaman & Frazzoli's",
};
/// `gamma`: the radius rule's constant.
pub const GAMMA: Param = Param {
    name: "gamma",
    default: "auto",
    kind: AUTO_OR_POSITIVE,
    help: "radius near set: the constant gamma; `auto` = N (W + H) / 2",
};
/// `eta`: the radius rule's cap.
pub const ETA: Param = Param {
    name: "eta",
    default: "auto",
    kind: AUTO_OR_POSITIVE,
    help: "radius near set: the largest radius; `auto` = N * max_steps",
};
/// `heuristic`: the distance greedy steps towards an agent's own goal follow.
pub const HEURISTIC: Param = Param {
    name: "heuristic",
    default: "bfs",
    kind: ParamKind::Choice(&SteerHeuristic::NAMES),
    help: "greedy steps towards an agent's own goal follow the `bfs` distance, or `manhattan` everywhere",
};
/// `index`: the neighbour index.
pub const INDEX: Param = Param {
    name: "index",
    default: "auto",
    kind: ParamKind::Choice(&IndexKind::NAMES),
    help: "neighbour index: `hash` (spatial hash), `linear` (scan) or `auto` (hash for up to 2 agents); same answers",
};
/// `prune`: skip vertices that cannot beat the incumbent.
pub const PRUNE: Param = Param {
    name: "prune",
    default: "true",
    kind: ParamKind::Bool,
    help: "skip new vertices whose cost + cost-to-go cannot beat the best plan",
};
/// `informed`: sample only where a cheaper plan can pass, once there is a plan.
pub const INFORMED: Param = Param {
    name: "informed",
    default: "true",
    kind: ParamKind::Bool,
    help: "once a plan exists, draw uniform samples only from joint states whose cost-to-come + cost-to-go bounds beat it",
};
/// `goal_rewire`: try every new or improved vertex as the joint goal's parent.
pub const GOAL_REWIRE: Param = Param {
    name: "goal_rewire",
    default: "false",
    kind: ParamKind::Bool,
    help: "try a greedy connection from every new or improved vertex to the joint goal's vertex",
};
/// `goal_connect` of `marrt`: a greedy extension to the joint goal from every new vertex.
pub const GOAL_CONNECT_MARRT: Param = Param {
    name: "goal_connect",
    default: "true",
    kind: ParamKind::Bool,
    help: "after adding a vertex, extend greedily from it towards the joint goal as well (RRT-Connect's greedy step), before the first plan",
};
/// `goal_connect` of `ismarrt`: off, its samples already follow the agents' own paths.
pub const GOAL_CONNECT_ISMARRT: Param = Param {
    default: "false",
    ..GOAL_CONNECT_MARRT
};
/// `shortcut`: per-agent shortcutting of each new best plan.
pub const SHORTCUT: Param = Param {
    name: "shortcut",
    default: "true",
    kind: ParamKind::Bool,
    help: "shorten each new best plan agent by agent under the separation rule and graft it into the tree",
};
/// `steer_wait` of `marrt`: when greedy steering makes an agent wait instead of breaking the
/// separation.
pub const STEER_WAIT_MARRT: Param = Param {
    name: "steer_wait",
    default: "goal",
    kind: ParamKind::Choice(&SteerWait::NAMES),
    help: "greedy steering makes one agent of a conflicting pair wait instead of ending the step: `never`, towards the joint `goal` only, or `always`",
};
/// `steer_wait` of `ismarrt`: the same choice, a different measured default.
pub const STEER_WAIT_ISMARRT: Param = Param {
    default: "never",
    ..STEER_WAIT_MARRT
};
/// `rewire`: when choose-parent and rewiring start.
pub const REWIRE: Param = Param {
    name: "rewire",
    default: "always",
    kind: ParamKind::Choice(&Rewire::NAMES),
    help: "`always`, or `after_first`: until the first plan the tree grows as plain RRT (parents and rewiring change costs only, not which states it reaches)",
};
/// `reseed_after`: fresh trees before the first solution.
pub const RESEED_AFTER: Param = Param {
    name: "reseed_after",
    default: "1000",
    kind: ParamKind::at_least(0),
    help: "without a solution after this many iterations, start a fresh tree (budget doubling each time); 0 = never",
};
/// `stop_at_first`: end at the first solution.
pub const STOP_AT_FIRST: Param = Param {
    name: "stop_at_first",
    default: "false",
    kind: ParamKind::Bool,
    help: "end the run at its first solution (for first-solution benchmarks)",
};
/// `warm_start`: the tree's first branch.
pub const WARM_START: Param = Param {
    name: "warm_start",
    default: "none",
    kind: ParamKind::Choice(&WarmStart::NAMES),
    help: "`none`; `pp`: a prioritized-planning plan becomes the tree's first branch; `incumbent`: the run's plan at the start does",
};
/// `preset`: a set of defaults.
pub const PRESET: Param = Param {
    name: "preset",
    default: "default",
    kind: ParamKind::Choice(&Preset::NAMES),
    help: "`default`, or `original`: the authors' code's choices as defaults (radius near set, gamma = 1.2 W N, Manhattan steering, no reseeding, informed sampling, goal rewiring, goal connection and shortcuts off)",
};

/// The parameters of a planner whose `goal_connect` and `steer_wait` are these (their
/// defaults differ between the two): `marrt`'s, in the order `marrt algorithms` lists them.
const fn planner(goal_connect: Param, steer_wait: Param) -> [Param; 18] {
    [
        P_GOAL,
        MAX_STEPS,
        NEIGHBOURS,
        GAMMA,
        ETA,
        HEURISTIC,
        INDEX,
        PRUNE,
        INFORMED,
        GOAL_REWIRE,
        goal_connect,
        SHORTCUT,
        steer_wait,
        REWIRE,
        RESEED_AFTER,
        STOP_AT_FIRST,
        WARM_START,
        PRESET,
    ]
}

/// `planner` with the informed sampler's two parameters after the extension length.
const fn with_sampler(planner: [Param; 18]) -> [Param; 20] {
    let mut all = [SIGMA; 20];
    all[3] = P_UNIFORM;
    let mut k = 0;
    while k < planner.len() {
        all[if k < 2 { k } else { k + 2 }] = planner[k];
        k += 1;
    }
    all
}

/// Every parameter of `marrt`.
pub const MARRT_PARAMS: [Param; 18] = planner(GOAL_CONNECT_MARRT, STEER_WAIT_MARRT);

/// Every parameter of `ismarrt`: `marrt`'s, two defaults changed, and its sampler's two.
pub const ISMARRT_PARAMS: [Param; 20] =
    with_sampler(planner(GOAL_CONNECT_ISMARRT, STEER_WAIT_ISMARRT));
