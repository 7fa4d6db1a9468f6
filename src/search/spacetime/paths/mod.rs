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
//! touches only that path's cells. This module keeps the table; `queries.rs` answers what
//! conflicts with a move.
//!
//! How a check reads the table depends on the separation ([`crate::model::separation`]);
//! none scans all agents:
//! - below √½ the rule is the classic vertex + swap rule, and a check is three cell
//!   look-ups: who is on the target after the step, who is on the source before it, and who
//!   swaps;
//! - below 1 conflicting moves always share a cell, so a check reads the four timelines the
//!   rule can involve (source and target, before and after the step), and a wait's unsafe
//!   times come from the cell's own lists; once the table has had 64 insertions, a dense
//!   `(time, cell)` index of the agent there answers most look-ups without a search of the
//!   timeline, as long as it fits in 8 M entries;
//! - from 1 on, the tabulated offsets where the rule can hold, or each agent when the table
//!   holds at most eight.

mod queries;

use crate::model::{Cell, Grid, Move, SeparationRule};

/// A `(time, agent)` pair of a cell's lists.
type Entry = (u32, u32);

/// Up to this many agents, a check tries each agent instead of reading the timelines.
const SCAN_MAX: usize = 8;

/// The paths of some agents, each stored under its agent's index.
pub struct PathTable<'a> {
    grid: &'a Grid,
    rule: &'a SeparationRule,
    /// `paths[agent]`: its path, empty when it is not in the table.
    paths: Vec<Vec<Cell>>,
    /// The agents in the table.
    agents: Vec<u32>,
    /// Per cell: `1 +` the index of its lists in `lines` and `rests`, 0 for none yet (a
    /// table on a big map costs only the cells its paths visit).
    slot: Vec<u32>,
    /// Per visited cell: `(t, agent)` for each time `t` before the agent's arrival that it is
    /// here, sorted.
    lines: Vec<Vec<(u32, u32)>>,
    /// Per visited cell: `(arrival, agent)` of the agents resting here from `arrival` on.
    rests: Vec<Vec<(u32, u32)>>,
    /// How many agents arrive at each time; the horizon is the last nonzero one.
    arrivals: Vec<u32>,
    horizon: u32,
    /// Per move of the asking agent: where another agent's cell must be, relative to the
    /// asking agent's, for some move of it to conflict.
    offsets: [Vec<(i32, i32)>; 5],
    /// Whether the separation is below 1, where conflicting moves always share a cell.
    sharing_rule: bool,
    /// Whether the separation is below √½, where the rule is the classic vertex + swap rule
    /// (see [`crate::model::separation`]): a check needs no table look-ups.
    classic_rule: bool,
    /// Below separation 1, while small enough: `who[t * cells + c]` is `1 +` the one agent
    /// moving from `c` at `t`, 0 for none, [`MULTI`] for several (then the timeline says).
    who: Vec<u32>,
    who_on: bool,
    /// Paths inserted so far: `who` is built once they are many (zeroing it costs more than
    /// a few queries save).
    inserts: u32,
}

/// Insertions after which `who` is built.
const WHO_WARM: u32 = 64;

/// A `who` entry of several agents.
const MULTI: u32 = u32::MAX;

/// The most `who` entries (32 MiB); beyond, the timelines alone answer. A thousand agents
/// on warehouse-10-20-10-2-1 need 6 M (10 143 cells × 590 steps): with `who`, SIPP under LNS
/// ran 0.77× the instructions for the same searches (callgrind); a 256×256 map with paths of
/// 450 steps needs 29 M and stays on the timelines.
const WHO_MAX: usize = 1 << 23;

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
            slot: vec![0; grid.len()],
            lines: Vec::new(),
            rests: Vec::new(),
            arrivals: Vec::new(),
            horizon: 0,
            offsets,
            sharing_rule: rule.separation() < 1.0,
            classic_rule: rule.separation() < std::f64::consts::FRAC_1_SQRT_2,
            who: Vec::new(),
            who_on: false,
            inserts: 0,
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
        let cells = self.grid.len();
        self.inserts = self.inserts.saturating_add(1);
        if self.sharing_rule && self.inserts == WHO_WARM {
            self.build_who();
        }
        if self.who_on && self.who.len() < arrival as usize * cells {
            if arrival as usize * cells > WHO_MAX {
                self.who_on = false;
                self.who = Vec::new();
            } else {
                self.who.resize(arrival as usize * cells, 0);
            }
        }
        for (t, &c) in path[..arrival as usize].iter().enumerate() {
            let k = self.slot_of(c);
            let line = &mut self.lines[k];
            let at = line.partition_point(|&e| e < (t as u32, a));
            line.insert(at, (t as u32, a));
            if self.who_on {
                let e = &mut self.who[t * cells + c.index()];
                *e = if *e == 0 { a + 1 } else { MULTI };
            }
        }
        let k = self.slot_of(path[arrival as usize]);
        self.rests[k].push((arrival, a));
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
        let cells = self.grid.len();
        for (t, &c) in path[..arrival as usize].iter().enumerate() {
            let line = &mut self.lines[self.slot[c.index()] as usize - 1];
            if let Ok(at) = line.binary_search(&(t as u32, a)) {
                line.remove(at);
            }
            if self.who_on {
                let i = line.partition_point(|&(tb, _)| tb < t as u32);
                let here = line[i..].iter().take_while(|e| e.0 == t as u32);
                self.who[t * cells + c.index()] = match here.clone().count() {
                    0 => 0,
                    1 => line[i].1 + 1,
                    _ => MULTI,
                };
            }
        }
        let rest = &mut self.rests[self.slot[path[arrival as usize].index()] as usize - 1];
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

    /// Builds `who` from the timelines, if it fits.
    fn build_who(&mut self) {
        let cells = self.grid.len();
        let rows = self.horizon as usize;
        if rows * cells > WHO_MAX {
            return;
        }
        self.who = vec![0; rows * cells];
        for (c, &s) in self.slot.iter().enumerate() {
            if s == 0 {
                continue;
            }
            for &(t, b) in &self.lines[s as usize - 1] {
                let e = &mut self.who[t as usize * cells + c];
                *e = if *e == 0 { b + 1 } else { MULTI };
            }
        }
        self.who_on = true;
    }

    /// The index of `c`'s lists, made on first use.
    fn slot_of(&mut self, c: Cell) -> usize {
        let s = &mut self.slot[c.index()];
        if *s == 0 {
            self.lines.push(Vec::new());
            self.rests.push(Vec::new());
            *s = self.lines.len() as u32;
        }
        *s as usize - 1
    }

    /// `c`'s timeline and resting agents (empty for a cell no path visited).
    #[inline(always)]
    fn lists(&self, c: Cell) -> (&[Entry], &[Entry]) {
        match self.slot[c.index()] {
            0 => (&[], &[]),
            s => (&self.lines[s as usize - 1], &self.rests[s as usize - 1]),
        }
    }

    /// Empties the table.
    pub fn clear(&mut self) {
        while let Some(&a) = self.agents.last() {
            self.remove(a as usize);
        }
    }

    /// Appends to `out` every agent whose path visits `cell` at some time, resting there
    /// included (an agent may appear more than once).
    pub fn visitors(&self, cell: Cell, out: &mut Vec<u32>) {
        let (line, rest) = self.lists(cell);
        out.extend(line.iter().chain(rest).map(|&(_, b)| b));
    }
}
