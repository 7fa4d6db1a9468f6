//! The planner's SIPP mode (safe-interval path planning, Phillips & Likhachev 2011): states
//! are `(cell, safe interval)` instead of `(cell, time)`, so a search behind long reservations
//! expands each cell a few times rather than once per time step.
//!
//! A cell's safe intervals are the maximal runs of times during which the agent can stay on
//! it: interval `[a, b]` means waiting on the cell during steps `a..b` breaks no hard
//! constraint, and the waits during steps `a − 1` and `b` do (times are folded: `b` = the
//! fold means "and for ever after"). Moves are checked one by one with
//! [`HardConstraints::allows`], so the separation rule decides, whatever it is: a move is
//! allowed when it conflicts with no reserved move, and at separations of 1 or more agents
//! further than one cell apart do conflict.
//!
//! A label is an arrival time and a cost in one interval. Arriving earlier dominates arriving
//! later at no more than the later cost minus the waiting in between (the agent can wait);
//! since waits on the goal are free under `cost`, a label may leave the goal at every time of
//! its interval, and labels that no other dominates are all kept. SIPP ignores soft
//! constraints: a query that minimises conflicts among equally cheap paths needs A\*
//! ([`super::astar`]).
//!
//! The bound under `cost` is goal-aware: to the distance it adds the steps, from the earliest
//! arrival `t + d` to the first time the agent may rest on its goal for good, during which the
//! goal is busy — the agent pays those elsewhere. It is admissible, and consistent (one step
//! moves `t + d` by at most 2 and costs 1, except a wait on the goal, which skips no busy
//! step), and checked against the exhaustive search of `tests/spacetime.rs`. Behind a goal
//! that stays busy until late, every state that can still reach it in time has the same `f`;
//! the tie-breaking crosses that plateau towards the goal instead of filling it: ties in `f`
//! go to the deeper label (larger `g`), then to the cell nearest the goal, then to the older
//! label.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::{HardConstraints, PathOutcome, PathQuery, fold_and_end, heuristic_at};
use crate::model::{Cell, DistanceTable, Objective};
use crate::solver::StopCheck;

/// One safe interval of one cell.
#[derive(Clone, Copy)]
struct Interval {
    start: u32,
    /// The last time the agent may be on the cell (the fold: for ever).
    end: u32,
    /// Whether the agent may rest here for ever from `start` on.
    rest: bool,
    /// The first label in this interval (`NONE`).
    head: u32,
}

#[derive(Clone, Copy)]
struct Label {
    cell: Cell,
    interval: u32,
    /// Arrival time (folded).
    t: u32,
    g: u32,
    /// Waits on the parent's cell before the move here.
    waits: u32,
    parent: u32,
    /// The next label of the same interval.
    next: u32,
    dead: bool,
}

const NONE: u32 = u32::MAX;

/// The SIPP mode's buffers.
#[derive(Default)]
pub struct Sipp {
    intervals: Vec<Interval>,
    /// Per cell: `(generation, first interval, count)`; stale generations are not computed.
    cell_intervals: Vec<(u32, u32, u32)>,
    generation: u32,
    scratch: Vec<u32>,
    labels: Vec<Label>,
    open: BinaryHeap<Reverse<(u32, u32, u32, u32)>>,
    expansions: u64,
    /// Under `cost`, before the agent may rest on its goal: `goal_busy[τ]` counts the steps
    /// from `τ` on during which it cannot wait on the goal (see [`Sipp::goal_heuristic`]).
    goal_busy: Vec<u32>,
}

impl Sipp {
    /// The expansions and stored labels of the last search.
    pub(super) fn last_counts(&self) -> (u64, usize) {
        (self.expansions, self.labels.len())
    }

    /// The safe intervals of `cell` (computed once per search), as a range of `intervals`.
    fn intervals_of<H: HardConstraints>(&mut self, cell: Cell, hard: &H, fold: u32) -> (u32, u32) {
        let e = self.cell_intervals[cell.index()];
        if e.0 == self.generation {
            return (e.1, e.2);
        }
        self.scratch.clear();
        let dead = hard.unsafe_waits(cell, &mut self.scratch);
        let last = fold.min(dead);
        self.scratch.retain(|&t| t < last);
        if !self.scratch.is_sorted_by(|a, b| a < b) {
            self.scratch.sort_unstable();
            self.scratch.dedup();
        }
        let first = self.intervals.len() as u32;
        let mut start = 0;
        for &u in &self.scratch {
            self.intervals.push(Interval {
                start,
                end: u,
                rest: false,
                head: NONE,
            });
            start = u + 1;
        }
        // `start <= last`: every unsafe wait kept is before it. After a dead time the cell
        // has no interval at all.
        self.intervals.push(Interval {
            start,
            end: last,
            rest: dead > fold && hard.allows(cell, cell, fold),
            head: NONE,
        });
        let count = self.intervals.len() as u32 - first;
        self.cell_intervals[cell.index()] = (self.generation, first, count);
        (first, count)
    }

    /// Answers `q` (soft constraints play no part); the path goes into `path`.
    pub(super) fn search<H: HardConstraints>(
        &mut self,
        q: &PathQuery<'_>,
        hard: &H,
        stop: &mut StopCheck<'_>,
        path: &mut Vec<Cell>,
    ) -> PathOutcome {
        self.labels.clear();
        self.open.clear();
        self.intervals.clear();
        self.expansions = 0;
        let cells = q.grid.len();
        if self.cell_intervals.len() < cells {
            self.cell_intervals.resize(cells, (0, 0, 0));
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.cell_intervals.iter_mut().for_each(|e| e.0 = 0);
            self.generation = 1;
        }
        let Some((fold, end_min)) = fold_and_end(q, hard) else {
            return PathOutcome::NoPath;
        };
        if q.dist.get(q.start) == DistanceTable::UNREACHABLE {
            return PathOutcome::NoPath;
        }
        self.count_goal_busy(q, hard, fold, end_min);
        let h0 = self.goal_heuristic(q, end_min, q.start, 0);
        if h0.0 >= q.bound {
            return PathOutcome::Pruned;
        }
        // The first interval of a cell starts at time 0.
        let (first, _) = self.intervals_of(q.start, hard, fold);
        let mut pruned = false;
        self.add(q.start, first, (0, 0, 0), NONE, h0);
        while let Some(Reverse((_, _, _, idx))) = self.open.pop() {
            let l = self.labels[idx as usize];
            if l.dead {
                continue;
            }
            self.labels[idx as usize].dead = true; // expanded: later labels compare to it
            self.expansions += 1;
            if stop.iteration() {
                return PathOutcome::Stopped;
            }
            let iv = self.intervals[l.interval as usize];
            let stay = q.objective.step_cost(q.goal, l.cell, l.cell);
            if l.cell == q.goal && iv.rest {
                // Rest from max(t, end_min) on: the waits until then are in this interval.
                let end = l.t.max(end_min);
                self.reconstruct(idx, path);
                path.extend(std::iter::repeat_n(q.goal, (end - l.t) as usize));
                return PathOutcome::Found {
                    cost: l.g + stay * (end - l.t),
                    conflicts: 0,
                };
            }
            for &to in q.grid.steps(l.cell) {
                if to == Cell::NONE || to == l.cell || q.dist.get(to) == DistanceTable::UNREACHABLE
                {
                    continue;
                }
                let step = q.objective.step_cost(q.goal, l.cell, to);
                let stay_to = q.objective.step_cost(q.goal, to, to);
                // Leaving later pays off only when waiting here is cheaper than there.
                let every_time = stay < stay_to;
                let (first, count) = self.intervals_of(to, hard, fold);
                // Intervals left before this label's arrival cannot be reached: start at the
                // first one still open at `l.t` (a busy cell has hundreds).
                let ivs = &self.intervals[first as usize..(first + count) as usize];
                let skip = ivs.partition_point(|v| v.end <= l.t && v.end != fold) as u32;
                for k in first + skip..first + count {
                    let target = self.intervals[k as usize];
                    // Departure d during step d → d + 1, arriving at min(d + 1, fold).
                    let lo = l.t.max(target.start.saturating_sub(1));
                    let hi = if target.end == fold {
                        iv.end
                    } else {
                        iv.end.min(target.end - 1)
                    };
                    if target.start > iv.end + 1 {
                        break; // intervals are in time order
                    }
                    if lo > hi {
                        continue;
                    }
                    // In an interval of more than one time no other agent is on the cell at
                    // any of them (a wait during a step conflicts with an agent on the cell
                    // before or after it), nor on `l.cell` at a departure time of `l`'s: the
                    // checks of a move between two safe stays suffice. A one-time interval
                    // may lie between two steps of an agent on the cell, so it gets them all.
                    let between_safe = target.start < target.end;
                    for d in lo..=hi {
                        let allowed = match between_safe {
                            true => hard.allows_between_safe(l.cell, to, d),
                            false => hard.allows(l.cell, to, d),
                        };
                        if !allowed {
                            continue;
                        }
                        let t = (d + 1).min(fold);
                        let g = l.g + stay * (d - l.t) + step;
                        let h = self.goal_heuristic(q, end_min, to, t);
                        if g.saturating_add(h.0) >= q.bound {
                            pruned = true;
                        } else {
                            self.offer(to, k, t, g, d - l.t, idx, stay_to, h);
                        }
                        if !every_time {
                            break;
                        }
                    }
                }
            }
            if self.labels.len() >= q.max_nodes {
                return PathOutcome::NodeLimit;
            }
        }
        PathOutcome::exhausted(pruned)
    }

    /// Under `cost`, fills `goal_busy` for the times before `end_min`, when the agent may
    /// first rest on its goal: from the goal's safe intervals, the steps during which waiting
    /// on the goal breaks a constraint.
    fn count_goal_busy<H: HardConstraints>(
        &mut self,
        q: &PathQuery<'_>,
        hard: &H,
        fold: u32,
        end_min: u32,
    ) {
        self.goal_busy.clear();
        if q.objective != Objective::Cost || end_min == 0 {
            return;
        }
        let (first, count) = self.intervals_of(q.goal, hard, fold);
        self.goal_busy.resize(end_min as usize + 1, 0);
        // Mark the safe waiting steps, then count the others from the end.
        for iv in &self.intervals[first as usize..(first + count) as usize] {
            let safe_end = if iv.end == fold { end_min } else { iv.end };
            for t in iv.start.min(end_min)..safe_end.min(end_min) {
                self.goal_busy[t as usize] = 1;
            }
        }
        let mut busy = 0;
        for t in (0..end_min as usize).rev() {
            busy += 1 - self.goal_busy[t];
            self.goal_busy[t] = busy;
        }
        self.goal_busy[end_min as usize] = 0;
    }

    /// The heuristic of `(cell, t)` and the cell's distance to the goal. Under `cost` a step
    /// is free only as a wait on the goal, and from the earliest arrival there, `t + d`, to
    /// the first time it may rest there, the steps the goal is busy are not: the agent pays
    /// them elsewhere, so they add to the distance (admissible, and consistent: one step
    /// moves `t + d` by at most 2 and costs 1, except a wait on the goal, which skips no busy
    /// step).
    #[inline(always)]
    fn goal_heuristic(&self, q: &PathQuery<'_>, end_min: u32, cell: Cell, t: u32) -> (u32, u32) {
        let d = q.dist.get(cell);
        let h = heuristic_at(q, end_min, d, t);
        match self.goal_busy.get(t.saturating_add(d) as usize) {
            Some(&busy) => (h + busy, d),
            None => (h, d),
        }
    }

    /// Adds the label unless one in the same interval dominates it; kills those it dominates.
    #[allow(clippy::too_many_arguments)]
    fn offer(
        &mut self,
        cell: Cell,
        k: u32,
        t: u32,
        g: u32,
        waits: u32,
        parent: u32,
        stay: u32,
        h: (u32, u32),
    ) {
        let mut at = self.intervals[k as usize].head;
        while at != NONE {
            let o = &mut self.labels[at as usize];
            if o.t <= t && o.g + stay * (t - o.t) <= g {
                return; // dominated (expanded labels still dominate)
            }
            if t <= o.t && g + stay * (o.t - t) <= o.g {
                o.dead = true;
            }
            at = o.next;
        }
        self.add(cell, k, (t, g, waits), parent, h);
    }

    #[allow(clippy::too_many_arguments)]
    fn add(
        &mut self,
        cell: Cell,
        k: u32,
        (t, g, waits): (u32, u32, u32),
        parent: u32,
        (h, near): (u32, u32),
    ) {
        let idx = self.labels.len() as u32;
        let iv = &mut self.intervals[k as usize];
        self.labels.push(Label {
            cell,
            interval: k,
            t,
            g,
            waits,
            parent,
            next: iv.head,
            dead: false,
        });
        iv.head = idx;
        // Lowest f, then the nearest the goal, then the deepest (highest g), then the oldest.
        // Behind a goal that stays busy until late, every state that reaches it in time has
        // the same f: going for the goal first crosses that plateau in a straight line
        // instead of filling it.
        self.open.push(Reverse((g + h, u32::MAX - g, near, idx)));
    }

    fn reconstruct(&self, mut idx: u32, path: &mut Vec<Cell>) {
        path.clear();
        while idx != NONE {
            let l = &self.labels[idx as usize];
            path.push(l.cell);
            if l.parent != NONE {
                let p = self.labels[l.parent as usize].cell;
                path.extend(std::iter::repeat_n(p, l.waits as usize));
            }
            idx = l.parent;
        }
        path.reverse();
    }
}
