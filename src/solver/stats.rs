//! Typed stats: every key a result line's `stats` object can hold, as the structs that write
//! them. This file is the documentation of `stats`, the part of the result line
//! ([`crate::format::result_line`]) whose content depends on the solver.
//!
//! A solver fills its stats struct and hands it to [`SolveContext::record`], which merges the
//! struct's fields into `stats` under their own names: a field that is `None` (or, where a
//! field says so, `false`) is left out, so a key is present exactly when it says something, and
//! a key written again takes the later value. Solvers made of parallel restarts or threads sum
//! their counters before recording them. Every line also holds [`SettingsStats`] (the settings
//! it ran with, and each parameter given, under the parameter's own name, as given) and
//! [`SolveStats`] (what `solve()` itself found); a solver's [`WRITERS`] entry lists the structs
//! it can add. The keys of a struct, absent ones included, are read off its `Serialize`
//! implementation ([`keys_of`]): the list of keys is the structs, not a convention beside them.
//!
//! [`SolveContext::record`]: super::SolveContext::record

use std::collections::BTreeMap;

use serde::Serialize;
use serde::ser::{Impossible, SerializeStruct, Serializer};
use serde_json::{Map, Value};

/// The settings a line ran with (every line; from `Settings::to_stats`). Each parameter
/// given (`-P name=value`) is there too, under its own name, as the text given, unless the
/// solver writes its resolved value under that name.
#[derive(Serialize, Default, Debug)]
pub struct SettingsStats {
    /// The time limit, in milliseconds.
    pub time_limit_ms: f64,
    /// The iteration cap, when there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_iterations: Option<u64>,
    /// The node cap, when there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_nodes: Option<u64>,
    /// Independent restarts of a randomised solver.
    pub restarts: usize,
    /// What was minimised: `cost` or `soc`.
    pub objective: &'static str,
}

/// What `solve()` itself adds to a line.
#[derive(Serialize, Default, Debug)]
pub struct SolveStats {
    /// The first agent whose goal cannot be reached from its start, when one cannot (the
    /// line is then `infeasible` without a search).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unreachable_agent: Option<usize>,
    /// Which part of a composite solver (a portfolio member, a warm start) found each
    /// improvement of `trace`, in order (`""`: the solver itself); present when some part
    /// is named.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trace_by: Option<Vec<&'static str>>,
}

/// Why a search stopped before its deadline, when a cap of its own ended it.
#[derive(Serialize, Clone, Copy, Debug, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum StoppedBy {
    /// `Settings::max_nodes`.
    MaxNodes,
    /// LaCAM\*'s `memory_mb`.
    Memory,
}

/// The joint-state searches' counters (`ja`, `od`, `odid`, `oa`), over every search of the
/// solve.
#[derive(Serialize, Default, Debug)]
pub struct JointStats {
    /// Searches run (one per group planned).
    pub searches: u64,
    /// States expanded.
    pub expansions: u64,
    /// Successors generated (valid moves, before duplicate detection).
    pub generated: u64,
    /// The most states one search stored.
    pub max_stored_states: u64,
    /// The most mebibytes one search's closed set held (rounded down).
    pub max_closed_set_mb: u64,
    /// `max_nodes` when the node cap ended the solve.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped_by: Option<StoppedBy>,
}

/// Independence detection's counters (`odid`, `oa`).
#[derive(Serialize, Default, Debug)]
pub struct IndependenceStats {
    /// Groups merged.
    pub merges: u64,
    /// Successful replans at the same cost around another group.
    pub same_cost_replans: u64,
    /// Replans at any cost around another group (OA's capped phases).
    pub avoid_replans: u64,
    /// The largest group planned.
    pub largest_group: u64,
    /// Groups at the end.
    pub groups: u64,
}

/// Standley and Korf's optimal anytime search (`oa`).
#[derive(Serialize, Default, Debug)]
pub struct OaStats {
    /// The last group-size cap tried.
    pub group_cap: u64,
}

/// Conflict-Based Search (`cbs`).
#[derive(Serialize, Default, Debug)]
pub struct CbsStats {
    /// The root's cost, once the root has been planned.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub root_cost: Option<u64>,
    /// Constraint-tree nodes generated.
    pub ct_generated: u64,
    /// Constraint-tree nodes expanded.
    pub ct_expanded: u64,
    /// Single-agent searches run.
    pub low_level_calls: u64,
    /// States the single-agent searches expanded.
    pub low_level_expansions: u64,
    /// The most nodes one single-agent search held.
    pub low_level_peak_nodes: u64,
    /// Bypasses: a child's path adopted by its parent (no costlier, fewer conflicts).
    pub bypasses: u64,
    /// MDDs built to classify conflicts.
    pub mdds: u64,
    /// Splits on a cardinal conflict.
    pub split_cardinal: u64,
    /// Splits on a semi-cardinal conflict.
    pub split_semi_cardinal: u64,
    /// Splits on a non-cardinal conflict.
    pub split_non_cardinal: u64,
    /// Nodes whose heuristic value the high-level heuristic (`heuristic=cg`) raised.
    pub h_raised: u64,
}

/// LaCAM\*'s guide paths (`lacam`, `lacam-retime`; with `guide=true`).
#[derive(Serialize, Default, Debug)]
pub struct GuideStats {
    /// Complete passes over the agents.
    pub guide_passes: u64,
    /// The summed conflict counts of the last complete pass.
    pub guide_conflicts: u64,
    /// Milliseconds spent building them.
    pub guide_ms: f64,
    /// Present (`true`) when their time budget or the run's stop ended the passes.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub guide_cut_short: bool,
}

/// LaCAM\*'s search (`lacam`, `lacam-retime`).
#[derive(Serialize, Default, Debug)]
pub struct LacamStats {
    /// Configurations reached.
    pub configurations: u64,
    /// Constraints created.
    pub constraints: u64,
    /// Expansions: a stored configuration's next constraint taken up and its successor
    /// drawn.
    pub expansions: u64,
    /// PIBT draws that gave no successor.
    pub pibt_failures: u64,
    /// Failed PIBT steps in which a constraint breaks the separation rule.
    pub pibt_failures_constraint: u64,
    /// Failed PIBT steps in which an agent had no legal move.
    pub pibt_failures_stuck: u64,
    /// Failed PIBT steps whose finished step broke the separation rule (or rotated, where
    /// rotations are forbidden).
    pub pibt_failures_invalid: u64,
    /// Configurations given a cheaper parent.
    pub rewired: u64,
    /// The smallest heuristic value of a configuration reached: how near the goal the
    /// search came.
    pub min_h: u64,
    /// Bytes the search held at the end.
    pub memory_bytes: u64,
    /// `memory` when the `memory_mb` cap ended the search.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped_by: Option<StoppedBy>,
}

/// LaCAM\* on the classic rule, its plans retimed (`lacam-retime`).
#[derive(Serialize, Default, Debug)]
pub struct RetimeStats {
    /// The last classic plan's objective value, once there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub classic_cost: Option<u64>,
    /// The last classic plan's makespan, once there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub classic_makespan: Option<u64>,
    /// Classic plans that could not be retimed, when some could not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub retime_failures: Option<u64>,
    /// How long the quick search under the rule itself ran (`native_try`), when it ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub native_ms: Option<f64>,
    /// The objective value of its plan, when it found one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub native_cost: Option<u64>,
    /// How long the quick classic search refusing right-angle following ran, its plan's
    /// retiming included (`straight_try`), when it ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub straight_ms: Option<f64>,
    /// The objective value of its retimed plan, when it found one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub straight_cost: Option<u64>,
    /// How long the last retiming of a classic plan took.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub retime_ms: Option<f64>,
}

/// Prioritized planning (`pp`, and the warm start `pp` of `marrt`, `ismarrt` and `lns`).
#[derive(Serialize, Default, Debug)]
pub struct PpStats {
    /// Agent orders tried.
    pub orders_tried: u64,
    /// Orders that gave every agent a path.
    pub orders_planned: u64,
    /// Orders in which some agent found no path.
    pub orders_failed: u64,
    /// Orders given up when their partial cost reached the incumbent's.
    pub orders_pruned: u64,
    /// States the space-time searches expanded.
    pub expansions: u64,
    /// The most nodes one space-time search held.
    pub peak_nodes: u64,
    /// Whether every order of the sequence was tried.
    pub all_orders_tried: bool,
}

/// Large neighbourhood search (`lns`), recorded as the solve goes: where it started, then
/// what its threads did.
#[derive(Serialize, Default, Debug)]
pub struct LnsStats {
    /// What the first plan came from: `incumbent` (the run's) or the warm-start solver's
    /// name; once chosen.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub warm_start: Option<&'static str>,
    /// The first plan's objective value, once it is known to be valid.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub warm_start_cost: Option<u64>,
    /// Threads repairing the plan, once they start.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub threads: Option<usize>,
    /// Iterations over all threads; the counters from here on are present once the plan
    /// was tabled.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lns_iterations: Option<u64>,
    /// States the repairs' space-time searches expanded, over all threads.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lns_expansions: Option<u64>,
    /// Other threads' changes replayed onto a thread's plan and kept, over all threads.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lns_merged: Option<u64>,
    /// With several threads: the work (search expansions plus path cells moved) of keeping
    /// the threads' plans in step — replaying each other's changes, adopting the cheapest
    /// plan — over all threads: work that no iteration of `lns_iterations` bought.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lns_catch_up_work: Option<u64>,
    /// With several threads: how often a thread took another's cheaper plan, over all
    /// threads (see the parameter `resync`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lns_adopted: Option<u64>,
    /// Per thread, its own iterations that lowered its plan's cost.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lns_accepted: Option<Vec<u64>>,
    /// With several threads: wall time they spent waiting for each other's changes, summed
    /// over the threads, in ms (a timing, not a result).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lns_wait_ms: Option<f64>,
    /// Iterations per neighbourhood kind (random, agent-based, map-based).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lns_neighbourhoods: Option<Vec<u64>>,
    /// Iterations per neighbourhood size: `{"2": n, "4": m, …}`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lns_sizes: Option<BTreeMap<String, u64>>,
    /// Improving iterations per neighbourhood kind.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lns_improving: Option<Vec<u64>>,
    /// The adaptive weights of the neighbourhood kinds at the end (thread 0's, to 3
    /// decimals).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lns_weights: Option<Vec<f64>>,
}

/// MA-RRT\*'s and isMA-RRT\*'s configuration (`marrt`, `ismarrt`): each parameter's
/// resolved value, under the parameter's name.
#[derive(Serialize, Default, Debug)]
pub struct RrtConfigStats {
    /// What the sampler draws: `uniform` (MA-RRT\*) or `informed` (isMA-RRT\*).
    pub sampling: &'static str,
    /// The preset the other values start from: `default` or `original`.
    pub preset: &'static str,
    /// The probability that a sample is the joint goal.
    pub p_goal: f64,
    /// The longest greedy extension, in joint steps.
    pub max_steps: u32,
    /// The standard deviation, in cells, of the informed sampler's noise around the agents'
    /// own paths (informed sampling only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sigma: Option<f64>,
    /// The informed sampler's probability of a uniform sample (informed sampling only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p_uniform: Option<f64>,
    /// The near set: `radius` or `knn`.
    pub neighbours: &'static str,
    /// The radius's `gamma` (radius near sets only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    /// The radius's cap `eta` (radius near sets only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eta: Option<f64>,
    /// The distance greedy steps towards an agent's goal follow: `bfs` or `manhattan`.
    pub heuristic: &'static str,
    /// The neighbour index asked for: `hash`, `linear` or `auto` (`index_used` says which).
    pub index: &'static str,
    /// Whether new vertices that cannot beat the best plan are skipped.
    pub prune: bool,
    /// Whether, once a plan exists, uniform samples come only from the joint states that
    /// could beat it.
    pub informed: bool,
    /// Whether every new or improved vertex tries a connection to the joint goal's vertex.
    pub goal_rewire: bool,
    /// Whether, before the first plan, every new vertex is extended greedily towards the
    /// joint goal too.
    pub goal_connect: bool,
    /// Whether each new best plan is shortened agent by agent and grafted into the tree.
    pub shortcut: bool,
    /// When the tree rewires: `always` or `after_first`.
    pub rewire: &'static str,
    /// When greedy steering makes one agent of a conflicting pair wait: `never`, `goal` or
    /// `always`.
    pub steer_wait: &'static str,
    /// The tree's first branch: `none`, `pp` or `incumbent`.
    pub warm_start: &'static str,
    /// Iterations without a solution before a fresh tree (0: never).
    pub reseed_after: u64,
    /// Present (`true`) when the search stops at its first plan.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub stop_at_first: bool,
}

/// How MA-RRT\* and isMA-RRT\* ran (`marrt`, `ismarrt`).
#[derive(Serialize, Default, Debug)]
pub struct RrtRunStats {
    /// The warm-start plan's objective value, when the tree started from one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub warm_start_cost: Option<u64>,
    /// Threads running the restarts.
    pub threads: usize,
    /// How restarts share their plans: `live` or `batch`.
    pub sharing: &'static str,
    /// The nearest-neighbour index used: `hash` or `linear`.
    pub index_used: &'static str,
    /// Milliseconds spent in the shortcut step, over the restarts (with `shortcut=true`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shortcut_ms: Option<f64>,
    /// Iterations per second of wall time, when any time passed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations_per_s: Option<u64>,
}

/// MA-RRT\*'s and isMA-RRT\*'s search counters (`marrt`, `ismarrt`): one restart's as it
/// runs, their sum ([`RrtStats::add`]) on the line.
#[derive(Serialize, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RrtStats {
    /// Iterations run.
    pub iterations: u64,
    /// Vertices in the final tree.
    pub tree_vertices: u64,
    /// Extensions that did not make even one step.
    pub failed_extensions: u64,
    /// Extensions that ended on a state already in the tree (which was then improved).
    pub duplicates: u64,
    /// New states skipped because they could not beat the best plan.
    pub pruned: u64,
    /// Greedy connections attempted (choose-parent and rewire).
    pub connections: u64,
    /// Successful rewirings (including new parents of improved vertices).
    pub rewires: u64,
    /// Bytes held by the tree's arrays at the end (the largest restart's, summed).
    pub tree_bytes: u64,
    /// Fresh trees started because no solution had been found (see `reseed_after`).
    pub reseeds: u64,
    /// Plans shortened by the shortcut step (with `shortcut=true`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shortcuts: Option<u64>,
    /// Cost removed by the shortcut step, summed over the plans it shortened (with
    /// `shortcut=true`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shortcut_gain: Option<u64>,
    /// Microseconds spent in the shortcut step: not a key of its own, it is written as
    /// [`RrtRunStats::shortcut_ms`].
    #[serde(skip)]
    pub shortcut_us: u64,
    /// Present (`true`) when the node cap ended a restart.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub node_cap_reached: bool,
}

impl RrtStats {
    /// The counters before a restart runs: the shortcut's count from 0 when it shortcuts.
    pub fn new(shortcut: bool) -> RrtStats {
        RrtStats {
            shortcuts: shortcut.then_some(0),
            shortcut_gain: shortcut.then_some(0),
            ..RrtStats::default()
        }
    }

    /// Adds another restart's counters (the tree's bytes: the larger).
    pub fn add(&mut self, other: &RrtStats) {
        let sum = |a: Option<u64>, b: Option<u64>| a.zip(b).map(|(a, b)| a + b).or(a).or(b);
        self.iterations += other.iterations;
        self.tree_vertices += other.tree_vertices;
        self.failed_extensions += other.failed_extensions;
        self.duplicates += other.duplicates;
        self.pruned += other.pruned;
        self.connections += other.connections;
        self.rewires += other.rewires;
        self.tree_bytes = self.tree_bytes.max(other.tree_bytes);
        self.reseeds += other.reseeds;
        self.shortcuts = sum(self.shortcuts, other.shortcuts);
        self.shortcut_gain = sum(self.shortcut_gain, other.shortcut_gain);
        self.shortcut_us += other.shortcut_us;
        self.node_cap_reached |= other.node_cap_reached;
    }
}

/// The sequential baseline (`seq`).
#[derive(Serialize, Default, Debug)]
pub struct SeqStats {
    /// Orderings tried.
    pub orderings_tried: u64,
    /// Why the first rejected plan broke the rules, when no plan was valid.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seq_rejected: Option<String>,
}

/// The portfolio (`auto`).
#[derive(Serialize, Default, Debug)]
pub struct AutoStats {
    /// Its members, by name.
    pub members: Vec<&'static str>,
    /// The members named but left out, with the reason, when some were.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skipped: Option<BTreeMap<&'static str, String>>,
    /// Threads its members ran on (1 under an iteration cap); this and the keys below are
    /// present once there were members to run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub workers: Option<u64>,
    /// How they ran: `sequential` (an iteration cap), `concurrent` or `sliced`; absent when
    /// a first plan ended the solve.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mode: Option<&'static str>,
    /// The member whose cheap configuration for large instances
    /// ([`crate::solver::Capabilities::first_plan_at_scale`]) gave the first plan, when one
    /// ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_plan_at_scale: Option<&'static str>,
    /// The first time slice, in milliseconds (`sliced` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_slice_ms: Option<f64>,
    /// Milliseconds since the start at which the members left stopped taking turns and
    /// ran to the deadline (`sliced` only, once they did).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub concurrent_from_ms: Option<f64>,
    /// Time-sliced turns run (`sliced` only, once one ran).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slices: Option<u64>,
    /// Turns of a parallel member on more than one thread, once one ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parallel_turns: Option<u64>,
    /// Each member's thread time, in milliseconds, its first plan's included.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_ms_by: Option<BTreeMap<&'static str, f64>>,
    /// How many runs each member had, its first plan's included.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub turns_by: Option<BTreeMap<&'static str, u64>>,
    /// The member whose plan is the answer.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub best_by: Option<&'static str>,
    /// The member that proved the answer optimal or the instance infeasible (`lower_bound`:
    /// the plan's cost met the lower bound).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub proved_by: Option<&'static str>,
    /// The members that failed, with their error, when some did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub member_errors: Option<BTreeMap<&'static str, String>>,
}

/// A stats struct of the schema: its name and the keys it can write.
#[derive(Clone, Copy)]
pub struct StatsType {
    /// The struct's name.
    pub name: &'static str,
    keys: fn() -> Vec<&'static str>,
}

impl StatsType {
    /// The keys it can write.
    pub fn keys(&self) -> Vec<&'static str> {
        (self.keys)()
    }
}

/// The [`StatsType`] of a stats struct.
macro_rules! stats_type {
    ($t:ident) => {
        StatsType {
            name: stringify!($t),
            keys: keys_of::<$t>,
        }
    };
}

/// The structs on every line.
pub const COMMON: &[StatsType] = &[stats_type!(SettingsStats), stats_type!(SolveStats)];

/// The structs each solver can add to [`COMMON`], by `--algorithm` name. A portfolio
/// member's or a warm start's own stats stay in its sub-run: only the structs listed here
/// reach the line.
pub const WRITERS: &[(&str, &[StatsType])] = &[
    ("ja", &[stats_type!(JointStats)]),
    ("od", &[stats_type!(JointStats)]),
    (
        "odid",
        &[stats_type!(JointStats), stats_type!(IndependenceStats)],
    ),
    (
        "oa",
        &[
            stats_type!(JointStats),
            stats_type!(IndependenceStats),
            stats_type!(OaStats),
        ],
    ),
    ("cbs", &[stats_type!(CbsStats)]),
    (
        "marrt",
        &[
            stats_type!(RrtConfigStats),
            stats_type!(RrtRunStats),
            stats_type!(RrtStats),
            stats_type!(PpStats),
        ],
    ),
    (
        "ismarrt",
        &[
            stats_type!(RrtConfigStats),
            stats_type!(RrtRunStats),
            stats_type!(RrtStats),
            stats_type!(PpStats),
        ],
    ),
    (
        "lacam-retime",
        &[
            stats_type!(GuideStats),
            stats_type!(LacamStats),
            stats_type!(RetimeStats),
        ],
    ),
    ("lacam", &[stats_type!(GuideStats), stats_type!(LacamStats)]),
    ("pp", &[stats_type!(PpStats)]),
    ("lns", &[stats_type!(LnsStats), stats_type!(PpStats)]),
    ("auto", &[stats_type!(AutoStats)]),
    ("seq", &[stats_type!(SeqStats)]),
];

/// Every key a line of `algorithm` can hold but its parameters: [`COMMON`]'s and its
/// [`WRITERS`] entry's. `None` for a name without an entry.
pub fn keys_for(algorithm: &str) -> Option<Vec<&'static str>> {
    let (_, own) = WRITERS.iter().find(|(name, _)| *name == algorithm)?;
    let mut keys: Vec<&'static str> = COMMON
        .iter()
        .chain(own.iter())
        .flat_map(|t| t.keys())
        .collect();
    keys.sort_unstable();
    keys.dedup();
    Some(keys)
}

/// Merges `stats`' fields into `into` (see the module docs).
pub fn merge(into: &mut Map<String, Value>, stats: &impl Serialize) {
    match serde_json::to_value(stats) {
        Ok(Value::Object(fields)) => into.extend(fields),
        // A stats type is a struct of plain values, whose serialisation cannot fail.
        other => debug_assert!(false, "stats that are not a struct: {other:?}"),
    }
}

/// The keys stats struct `T` can write, present or not: the fields its `Serialize`
/// implementation writes for `T::default()` and those it skips there. Empty for a type that
/// is not a struct.
pub fn keys_of<T: Serialize + Default>() -> Vec<&'static str> {
    let mut keys = Keys(Vec::new());
    // Not a struct: no keys, which the schema's test reports.
    let _ = T::default().serialize(&mut keys);
    keys.0
}

/// A serializer that only collects a struct's field names.
struct Keys(Vec<&'static str>);

/// The error of [`Keys`] on anything but a struct.
fn not_a_struct() -> serde_json::Error {
    serde::ser::Error::custom("stats are a struct")
}

/// The methods of [`Serializer`] that [`Keys`] refuses.
macro_rules! refuse {
    ($($method:ident($($arg:ty),*) -> $ok:ty;)*) => {
        $(fn $method(self, $(_: $arg),*) -> Result<$ok, serde_json::Error> {
            Err(not_a_struct())
        })*
    };
}

impl Serializer for &mut Keys {
    type Ok = ();
    type Error = serde_json::Error;
    type SerializeSeq = Impossible<(), serde_json::Error>;
    type SerializeTuple = Impossible<(), serde_json::Error>;
    type SerializeTupleStruct = Impossible<(), serde_json::Error>;
    type SerializeTupleVariant = Impossible<(), serde_json::Error>;
    type SerializeMap = Impossible<(), serde_json::Error>;
    type SerializeStruct = Self;
    type SerializeStructVariant = Impossible<(), serde_json::Error>;

    refuse! {
        serialize_bool(bool) -> ();
        serialize_i8(i8) -> ();
        serialize_i16(i16) -> ();
        serialize_i32(i32) -> ();
        serialize_i64(i64) -> ();
        serialize_u8(u8) -> ();
        serialize_u16(u16) -> ();
        serialize_u32(u32) -> ();
        serialize_u64(u64) -> ();
        serialize_f32(f32) -> ();
        serialize_f64(f64) -> ();
        serialize_char(char) -> ();
        serialize_str(&str) -> ();
        serialize_bytes(&[u8]) -> ();
        serialize_none() -> ();
        serialize_unit() -> ();
        serialize_unit_struct(&'static str) -> ();
        serialize_unit_variant(&'static str, u32, &'static str) -> ();
        serialize_seq(Option<usize>) -> Self::SerializeSeq;
        serialize_tuple(usize) -> Self::SerializeTuple;
        serialize_tuple_struct(&'static str, usize) -> Self::SerializeTupleStruct;
        serialize_tuple_variant(&'static str, u32, &'static str, usize) -> Self::SerializeTupleVariant;
        serialize_map(Option<usize>) -> Self::SerializeMap;
        serialize_struct_variant(&'static str, u32, &'static str, usize) -> Self::SerializeStructVariant;
    }

    fn serialize_some<T: Serialize + ?Sized>(self, _: &T) -> Result<(), serde_json::Error> {
        Err(not_a_struct())
    }

    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: &T,
    ) -> Result<(), serde_json::Error> {
        Err(not_a_struct())
    }

    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<(), serde_json::Error> {
        Err(not_a_struct())
    }

    fn serialize_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStruct, serde_json::Error> {
        Ok(self)
    }
}

impl SerializeStruct for &mut Keys {
    type Ok = ();
    type Error = serde_json::Error;

    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        _: &T,
    ) -> Result<(), serde_json::Error> {
        self.0.push(key);
        Ok(())
    }

    fn skip_field(&mut self, key: &'static str) -> Result<(), serde_json::Error> {
        self.0.push(key);
        Ok(())
    }

    fn end(self) -> Result<(), serde_json::Error> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_struct_s_keys_include_those_it_leaves_out() {
        let keys = keys_of::<GuideStats>();
        assert_eq!(
            keys,
            [
                "guide_passes",
                "guide_conflicts",
                "guide_ms",
                "guide_cut_short"
            ]
        );
        let mut line = Map::new();
        merge(&mut line, &GuideStats::default());
        assert!(!line.contains_key("guide_cut_short"), "false is left out");
        assert_eq!(line["guide_ms"], 0.0);
        assert!(keys_of::<u64>().is_empty());
    }

    #[test]
    fn merging_writes_the_present_fields_over_what_is_there() {
        let mut line = Map::new();
        line.insert("warm_start".into(), "pp".into());
        line.insert("threads".into(), 4.into());
        merge(
            &mut line,
            &LnsStats {
                warm_start: Some("lacam"),
                ..LnsStats::default()
            },
        );
        assert_eq!(line["warm_start"], "lacam");
        assert_eq!(line["threads"], 4, "a None leaves a key alone");
        assert_eq!(line.len(), 2);
    }

    #[test]
    fn every_stats_struct_has_keys_and_the_enum_writes_its_snake_case_name() {
        for t in COMMON
            .iter()
            .chain(WRITERS.iter().flat_map(|(_, ts)| ts.iter()))
        {
            assert!(!t.keys().is_empty(), "{}", t.name);
        }
        assert_eq!(
            serde_json::to_value(StoppedBy::MaxNodes).unwrap(),
            "max_nodes"
        );
    }
}
