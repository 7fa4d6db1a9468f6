//! The problem's own concepts — grid, instance, plan, the separation rule, costs, distances —
//! and their exact definitions, which every solver, the validator, every format and every
//! test in the crate agree on. Nothing here searches. The problem follows Čáp, Novák,
//! Vokřínek and Pěchouček, *Multi-agent RRT\*: Sampling-based Cooperative Pathfinding*
//! (AAMAS 2013); where the paper is silent, this page decides.
//!
//! # World and motion
//!
//! A [`Grid`] of `width × height` cells; a cell is `(x, y)`, `x` the column (0 = left), `y`
//! the row (0 = the top row of the map text). Blocked cells are obstacles; free cells are the
//! waypoints. Every agent has the same motion graph: from a free cell it may move to one of
//! its 4 neighbours that is free (1 m at 1 m/s, so 1 s), or wait where it is for 1 s (the five
//! [`Move`]s). All agents start together at time 0 and act in lock-step, one move per agent
//! per second.
//!
//! A path for agent `i` is a sequence of cells `p_i[0..=T_i]` with `p_i[0] = start_i`,
//! consecutive cells equal (wait) or 4-adjacent (move), and `p_i[T_i] = goal_i`. After its
//! last step an agent stays on its goal forever; to compare agents, every path is padded with
//! its goal to the common horizon `T = max T_i`. A [`Plan`] is one path per agent.
//!
//! # The separation rule (the only conflict rule)
//!
//! Between `t` and `t + 1` an agent moves in a straight line at constant speed: its position
//! at `t + s`, `s ∈ [0, 1]`, is `p[t] + s·(p[t+1] − p[t])`. A plan is **valid** when for
//! every pair of agents `i ≠ j` and every `t < T` the smallest Euclidean distance between
//! their positions over `s ∈ [0, 1]` is **greater than** `d_sep`, the instance's
//! `separation` ([`DEFAULT_SEPARATION`] = 0.8 when it names none). The minimum is computed
//! exactly, not by sampling: with `r = p_i[t] − p_j[t]` and
//! `v = (p_i[t+1] − p_i[t]) − (p_j[t+1] − p_j[t])`, the minimum of `|r + s·v|²` is at
//! `s* = clamp(−(r·v)/|v|², 0, 1)` (`s* = 0` when `v = 0`); see [`separation`].
//!
//! On the unit grid this forbids, by separation (the last column holds from 1 up to √2):
//!
//! | two agents … | closest | 0.5 | 0.8 | ≥ 1 |
//! |---|---:|:-:|:-:|:-:|
//! | on one cell (vertex conflict) | 0 | forbidden | forbidden | forbidden |
//! | swapping cells (edge conflict) | 0 | forbidden | forbidden | forbidden |
//! | one entering a cell at a right angle while the other leaves it | √½ ≈ 0.707 | allowed | forbidden | forbidden |
//! | following in a straight line | 1 | allowed | allowed | forbidden |
//! | passing on adjacent rows, or side by side | 1 | allowed | allowed | forbidden |
//! | on diagonal neighbours | √2 | allowed | allowed | allowed (forbidden from √2 on) |
//!
//! Below √½ the rule is exactly the classic vertex + swap rule of the MAPF literature
//! (`--separation 0.5` for comparisons on the Moving AI benchmarks). Starts must be pairwise
//! more than `d_sep` apart, and so must goals (on the grid at `d_sep < 1`: distinct); a start
//! may equal its own goal. An [`Instance`] that exists satisfies this.
//!
//! ```
//! use marrt::model::separation_violation;
//!
//! // One second: a enters (1, 1) from below while b leaves it to the right.
//! let right_angle = vec![vec![[1, 2], [1, 1]], vec![[1, 1], [2, 1]]];
//! assert!(separation_violation(&right_angle, 0.5).is_none());
//! assert!(separation_violation(&right_angle, 0.8).is_some());
//! // b following a along a row, one cell behind.
//! let following = vec![vec![[1, 0], [2, 0]], vec![[0, 0], [1, 0]]];
//! assert!(separation_violation(&following, 0.8).is_none());
//! assert!(separation_violation(&following, 1.0).is_some());
//! ```
//!
//! # Costs
//!
//! Every solution reports three numbers ([`Metrics`]), whichever objective was minimised:
//!
//! - **cost** — the paper's metric and the default objective: the total time agents spend
//!   outside their destinations. An agent's step from `t` to `t + 1` costs 1, except a wait
//!   on its own goal, which costs 0 — also when the agent leaves its goal again later.
//! - **soc** — the classic sum of costs: for each agent the first time from which it stays on
//!   its goal for good, summed. Solvers that say so minimise it instead
//!   (`--objective soc`); see [`Objective`].
//! - **makespan** — `T`, when the last agent arrives for good.
//!
//! The paper's cost is at most the classic sum of costs of the same plan, and can be less
//! where the cheapest plan has an agent wait on its goal and later step off it. On
//! `random-32-32-20` at `--separation 0.5` the proved optima for the scenarios' first
//! k = 1..5 agents are, for even-1, 4, 11, 29, 66 and 102 — the published optimal sums of
//! costs — and for random-1 36, 50, 79, 99 and 130, against published 36, 52, 81, 101 and
//! 132. The gaps are the paper's cost: in random-1 agent 1 reaches its goal at t = 12, waits
//! there for free, and steps off and back at t = 26–28 to let agent 0 through (cost 14),
//! where the classic sum of costs charges the waiting (its soc is 28).
//! `tests/optimal_movingai.rs` proves these optima with the optimal searches and checks that
//! none exceeds the published figure.
//!
//! The **lower bound** used everywhere ([`Problem::lower_bound`]) is the sum over agents of
//! the single-agent shortest-path distance from start to goal on the free grid (obstacles
//! only, other agents ignored): no plan costs less under either objective, and a plan that
//! costs exactly that much is optimal. **Suboptimality** in percent is
//! `(cost / optimal cost − 1) · 100`, measured only where some solver proved its cost
//! optimal. The formats that carry instances and results are described in
//! [`crate::format`].

pub mod distance;
pub mod grid;
pub mod instance;
pub mod objective;
pub mod plan;
pub mod problem;
pub mod separation;
pub mod validate;

pub use distance::DistanceTable;
pub use grid::{Cell, Grid, Halt, Halted, Move};
pub use instance::{Agent, CLASSIC_SEPARATION, DEFAULT_SEPARATION, Instance, InstanceError};
pub use objective::Objective;
pub use plan::{Metrics, Plan, cell_at, trim_final_waits};
pub use problem::Problem;
pub use separation::SeparationRule;
pub use validate::{PlanError, separation_violation, validate, validate_coords};
