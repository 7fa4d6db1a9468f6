//! Other agents' paths by time and place: the one "paths of the others" table, used as hard
//! constraints (pp's reservation, ID's groups to avoid) and as soft ones (CBS's and ID's
//! conflict-avoidance counts).
//!
//! Each cell keeps a timeline of the agents on it, `(t, agent)` sorted by time, for the times
//! before each agent's arrival, and a list of the agents resting on it for good from their
//! arrival on. A move `from → to` during step `t` can only conflict with an agent whose cell
//! at `t` lies at one of the few offsets from `from` where the separation rule can hold for
//! that move (tabulated from [`SeparationRule`] when the table is made), so a check reads a
//! handful of timelines and never scans all agents; adding or removing one agent's path
//! touches only that path's cells.

use crate::model::{Cell, Grid, Move, SeparationRule, cell_at};

use super::{HardConstraints, SoftConstraints};

/// The paths of some agents, each stored under its agent's index.
pub struct PathTable<'a> {
    grid: &'a Grid,
    rule: &'a SeparationRule,
    /// `paths[agent]`: its path, empty when it is not in the table.
    paths: Vec<Vec<Cell>>,
    /// The agents in the table.
    agents: Vec<u32>,
    /// Per cell: `(t, agent)` for each time `t` before the agent's arrival that it is here.
    timeline: Vec<Vec<(u32, u32)>>,
    /// Per cell: `(arrival, agent)` of the agents resting here from `arrival` on.
    rest: Vec<Vec<(u32, u32)>>,
    /// How many agents arrive at each time; the horizon is the last nonzero one.
    arrivals: Vec<u32>,
    horizon: u32,
    /// Per move of the asking agent: where another agent's cell must be, relative to the
    /// asking agent's, for some move of it to conflict.
    offsets: [Vec<(i32, i32)>; 5],
}

impl<'a> PathTable<'a> {
    /// An empty table on `grid` under `rule`.
    pub fn new(grid: &'a Grid, rule: &'a SeparationRule) -> PathTable<'a> {
        let r = rule.radius();
        let offsets = Move::ALL.map(|ma| {
            let mut v = Vec::new();
            for dy in -r..=r {
                for dx in -r..=r {
                    if Move::ALL
                        .iter()
                        .any(|&mb| rule.conflict_moves(dx, dy, ma, mb))
                    {
                        // (dx, dy) is a's cell minus b's: b is at −(dx, dy) from a.
                        v.push((-dx, -dy));
                    }
                }
            }
            v
        });
        PathTable {
            grid,
            rule,
            paths: Vec::new(),
            agents: Vec::new(),
            timeline: vec![Vec::new(); grid.len()],
            rest: vec![Vec::new(); grid.len()],
            arrivals: Vec::new(),
            horizon: 0,
            offsets,
        }
    }

    /// Whether no path is in the table.
    pub fn is_empty(&self) -> bool {
        self.agents.is_empty()
    }

    /// How many paths are in the table.
    pub fn len(&self) -> usize {
        self.agents.len()
    }

    /// The path of `agent`, if it is in the table.
    pub fn path(&self, agent: usize) -> Option<&[Cell]> {
        self.paths
            .get(agent)
            .filter(|p| !p.is_empty())
            .map(|p| p.as_slice())
    }

    /// Puts `path` (non-empty; the agent rests on its last cell afterwards) in the table as
    /// `agent`'s, replacing any earlier one.
    pub fn insert(&mut self, agent: usize, path: &[Cell]) {
        assert!(!path.is_empty(), "a path has at least its start");
        self.remove(agent);
        if self.paths.len() <= agent {
            self.paths.resize_with(agent + 1, Vec::new);
        }
        self.paths[agent].extend_from_slice(path);
        self.agents.push(agent as u32);
        let a = agent as u32;
        let arrival = path.len() as u32 - 1;
        for (t, &c) in path[..arrival as usize].iter().enumerate() {
            let line = &mut self.timeline[c.index()];
            let at = line.partition_point(|&e| e < (t as u32, a));
            line.insert(at, (t as u32, a));
        }
        self.rest[path[arrival as usize].index()].push((arrival, a));
        if self.arrivals.len() <= arrival as usize {
            self.arrivals.resize(arrival as usize + 1, 0);
        }
        self.arrivals[arrival as usize] += 1;
        self.horizon = self.horizon.max(arrival);
    }

    /// Takes `agent`'s path out of the table (nothing when it is not in it).
    pub fn remove(&mut self, agent: usize) {
        let Some(path) = self.paths.get_mut(agent).filter(|p| !p.is_empty()) else {
            return;
        };
        let path = std::mem::take(path);
        let a = agent as u32;
        let arrival = path.len() as u32 - 1;
        for (t, &c) in path[..arrival as usize].iter().enumerate() {
            let line = &mut self.timeline[c.index()];
            if let Ok(at) = line.binary_search(&(t as u32, a)) {
                line.remove(at);
            }
        }
        let rest = &mut self.rest[path[arrival as usize].index()];
        rest.retain(|&(_, b)| b != a);
        self.arrivals[arrival as usize] -= 1;
        while self.horizon > 0 && self.arrivals[self.horizon as usize] == 0 {
            self.horizon -= 1;
        }
        let at = self.agents.iter().position(|&b| b == a).expect("listed");
        self.agents.swap_remove(at);
        // Keep the buffer for the next path of this agent.
        self.paths[agent] = path;
        self.paths[agent].clear();
    }

    /// Empties the table.
    pub fn clear(&mut self) {
        while let Some(&a) = self.agents.last() {
            self.remove(a as usize);
        }
    }

    /// Appends to `out` every agent in the table whose move during step `t` conflicts with
    /// `from → to` (an agent may appear more than once): who blocks that move.
    pub fn conflicting(&self, from: Cell, to: Cell, t: u32, out: &mut Vec<u32>) {
        self.any_conflict(from, to, t, |b| {
            out.push(b);
            false
        });
    }

    /// Appends to `out` every agent whose path visits `cell` at some time, resting there
    /// included (an agent may appear more than once).
    pub fn visitors(&self, cell: Cell, out: &mut Vec<u32>) {
        out.extend(self.timeline[cell.index()].iter().map(|&(_, b)| b));
        out.extend(self.rest[cell.index()].iter().map(|&(_, b)| b));
    }

    /// Calls `f(agent)` for every agent in the table whose move during step `t` conflicts
    /// with `from → to`, until `f` returns true; returns whether it did.
    #[inline]
    fn any_conflict(&self, from: Cell, to: Cell, t: u32, mut f: impl FnMut(u32) -> bool) -> bool {
        if self.agents.is_empty() {
            return false;
        }
        let m = self
            .grid
            .steps(from)
            .iter()
            .position(|&c| c == to)
            .expect("a motion primitive");
        let (x, y) = self.grid.xy(from);
        for &(dx, dy) in &self.offsets[m] {
            let Some(c) = self
                .grid
                .cell_at(x as i64 + dx as i64, y as i64 + dy as i64)
            else {
                continue;
            };
            let line = &self.timeline[c.index()];
            if !line.is_empty() {
                let mut i = line.partition_point(|&(tb, _)| tb < t);
                while i < line.len() && line[i].0 == t {
                    let b = line[i].1;
                    let next = cell_at(&self.paths[b as usize], t as usize + 1);
                    if self.rule.conflict(self.grid, from, to, c, next) && f(b) {
                        return true;
                    }
                    i += 1;
                }
            }
            for &(arrival, b) in &self.rest[c.index()] {
                if arrival <= t && self.rule.conflict(self.grid, from, to, c, c) && f(b) {
                    return true;
                }
            }
        }
        false
    }
}

impl HardConstraints for PathTable<'_> {
    fn horizon(&self) -> u32 {
        self.horizon
    }

    #[inline]
    fn allows(&self, from: Cell, to: Cell, t: u32) -> bool {
        !self.any_conflict(from, to, t, |_| true)
    }

    fn rest_from(&self, goal: Cell) -> u32 {
        if !self.allows(goal, goal, self.horizon) {
            return u32::MAX;
        }
        let mut waits = Vec::new();
        if self.unsafe_waits(goal, &mut waits) != u32::MAX {
            return u32::MAX;
        }
        waits.iter().max().map_or(0, |&t| t + 1)
    }

    /// An agent resting too close to `cell` is too close to every move that starts or ends
    /// there (the rule holds at the move's end points), so from its arrival on `cell` is
    /// dead.
    fn unsafe_waits(&self, cell: Cell, out: &mut Vec<u32>) -> u32 {
        let mut dead = u32::MAX;
        if self.agents.is_empty() {
            return dead;
        }
        let (x, y) = self.grid.xy(cell);
        for &(dx, dy) in &self.offsets[Move::Wait.index()] {
            let Some(c) = self
                .grid
                .cell_at(x as i64 + dx as i64, y as i64 + dy as i64)
            else {
                continue;
            };
            for &(t, b) in &self.timeline[c.index()] {
                let next = cell_at(&self.paths[b as usize], t as usize + 1);
                if self.rule.conflict(self.grid, cell, cell, c, next) {
                    out.push(t);
                }
            }
            for &(arrival, _) in &self.rest[c.index()] {
                if self.rule.conflict(self.grid, cell, cell, c, c) {
                    dead = dead.min(arrival);
                }
            }
        }
        dead
    }
}

impl SoftConstraints for PathTable<'_> {
    fn horizon(&self) -> u32 {
        self.horizon
    }

    #[inline]
    fn count(&self, from: Cell, to: Cell, t: u32) -> u32 {
        let mut n = 0;
        self.any_conflict(from, to, t, |_| {
            n += 1;
            false
        });
        n
    }
}
