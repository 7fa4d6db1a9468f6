//! Agent ladders: the agent counts a scenario is solved at (`--agents 10..100:10`).
//!
//! A ladder is written as comma-separated items, each a count `K` or a range `A..B:STEP`
//! (`A`, `A+STEP`, … up to and including `B` when a step lands on it; `:STEP` defaults to
//! 1). `10..50:20,100` is 10, 30, 50, 100. The rungs are kept in increasing order without
//! repeats, so a ladder climbs whatever order it was written in: that order is what
//! `--stop-at-failure` follows (a scenario's larger rungs are skipped after its first
//! unsolved one). The command line and job files read ladders with this one parser.

use std::fmt;
use std::str::FromStr;

use rustc_hash::FxHashMap;

use super::Task;
use super::output::KeySet;

/// The most rungs one ladder may have: far beyond any scenario (the Moving AI ones have at
/// most 1000 agents), and a typo (`1..1000000000`) is refused before it is expanded.
pub const MAX_RUNGS: usize = 100_000;

/// Agent counts in increasing order, each at least 1 (see the module docs).
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct AgentLadder(Vec<usize>);

impl AgentLadder {
    /// The ladder of these counts (sorted, without repeats); an error names a count of 0 or
    /// too many rungs.
    pub fn from_counts(counts: &[usize]) -> Result<AgentLadder, String> {
        if counts.contains(&0) {
            return Err("agent counts must be at least 1".into());
        }
        if counts.len() > MAX_RUNGS {
            return Err(format!("more than {MAX_RUNGS} agent counts"));
        }
        let mut v = counts.to_vec();
        v.sort_unstable();
        v.dedup();
        Ok(AgentLadder(v))
    }

    /// The rungs, smallest first.
    pub fn rungs(&self) -> &[usize] {
        &self.0
    }

    /// Whether the ladder has no rung.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl FromStr for AgentLadder {
    type Err = String;

    fn from_str(text: &str) -> Result<AgentLadder, String> {
        let bad = |item: &str, why: &str| {
            format!("`{item}`: {why} (write a count K, a range A..B:STEP, or a list: 5,10..30:10)")
        };
        let count = |item: &str, t: &str, what: &str| -> Result<usize, String> {
            match t.trim().parse::<usize>() {
                Ok(0) => Err(bad(item, &format!("the {what} must be at least 1"))),
                Ok(k) => Ok(k),
                Err(_) => Err(bad(
                    item,
                    &format!("the {what} `{t}` is not a whole number"),
                )),
            }
        };
        let mut counts = Vec::new();
        for item in text.split(',').map(str::trim) {
            if item.is_empty() {
                return Err(bad(text, "an empty item"));
            }
            let Some((from, rest)) = item.split_once("..") else {
                counts.push(count(item, item, "count")?);
                continue;
            };
            let (to, step) = match rest.split_once(':') {
                Some((to, step)) => (to, count(item, step, "step")?),
                None => (rest, 1),
            };
            let (from, to) = (count(item, from, "start")?, count(item, to, "end")?);
            if to < from {
                return Err(bad(item, "the end is below the start"));
            }
            let rungs = (to - from) / step + 1;
            if counts.len() + rungs > MAX_RUNGS {
                return Err(bad(item, &format!("more than {MAX_RUNGS} rungs")));
            }
            counts.extend((from..=to).step_by(step));
        }
        AgentLadder::from_counts(&counts)
    }
}

impl fmt::Display for AgentLadder {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let items: Vec<String> = self.0.iter().map(usize::to_string).collect();
        f.write_str(&items.join(","))
    }
}

/// A batch's tasks as chains for [`super::execute_chains`]: a ladder's rungs in one chain,
/// smallest first, every other task a chain of its own.
#[derive(Default)]
pub(crate) struct Chains {
    /// The chains to run, in order of their first task.
    pub(crate) chains: Vec<Vec<Task>>,
    /// Tasks in them.
    pub(crate) todo: usize,
    /// Tasks already done (their key is in the output).
    pub(crate) done: usize,
    /// Tasks not to run: above a rung an earlier run found unsolved.
    pub(crate) stopped: usize,
}

/// Groups `tasks` by [`Task::ladder`] (in order of first appearance; each ladder's rungs by
/// agent count) and leaves out what is `done`; a ladder whose done rung is in `failed` (its
/// line is not `solved`) stops there: its larger rungs not yet done are `stopped`.
pub(crate) fn chains(tasks: Vec<Task>, done: &KeySet, failed: &KeySet) -> Chains {
    let mut index: FxHashMap<String, usize> = FxHashMap::default();
    let mut groups: Vec<Vec<Task>> = Vec::new();
    for t in tasks {
        match t.ladder.as_ref().and_then(|l| index.get(l)) {
            Some(&i) => groups[i].push(t),
            None => {
                if let Some(l) = &t.ladder {
                    index.insert(l.clone(), groups.len());
                }
                groups.push(vec![t]);
            }
        }
    }
    drop(index);
    let mut out = Chains::default();
    for mut group in groups {
        group.sort_by_key(|t| t.source.agents());
        let mut chain = Vec::new();
        let mut rungs = group.into_iter();
        while let Some(t) = rungs.next() {
            if !done.contains(&t.key) {
                chain.push(t);
                continue;
            }
            out.done += 1;
            if failed.contains(&t.key) {
                for rest in rungs.by_ref() {
                    match done.contains(&rest.key) {
                        true => out.done += 1,
                        false => out.stopped += 1,
                    }
                }
            }
        }
        if !chain.is_empty() {
            out.todo += chain.len();
            out.chains.push(chain);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_counts_ranges_and_lists() {
        let rungs = |t: &str| t.parse::<AgentLadder>().unwrap().rungs().to_vec();
        assert_eq!(
            rungs("10..100:10"),
            (1..=10).map(|k| k * 10).collect::<Vec<_>>()
        );
        assert_eq!(rungs("7"), [7]);
        assert_eq!(rungs("10..50:20, 100"), [10, 30, 50, 100]);
        assert_eq!(rungs("3..5"), [3, 4, 5]);
        // The end is included only when a step lands on it; order and repeats do not count.
        assert_eq!(rungs("10..25:10"), [10, 20]);
        assert_eq!(rungs("30,10,10..30:10"), [10, 20, 30]);
        assert_eq!(rungs("10..30:10").len(), 3);
    }

    #[test]
    fn refuses_with_the_item_named() {
        for (text, says) in [
            ("0", "at least 1"),
            ("10..5", "below the start"),
            ("10..x:5", "`x` is not a whole number"),
            ("1..20:0", "step must be at least 1"),
            ("1..1000000000", "more than 100000 rungs"),
            ("5,,6", "empty item"),
            ("", "empty item"),
            ("-3", "not a whole number"),
        ] {
            let e = text.parse::<AgentLadder>().unwrap_err();
            assert!(e.contains(says), "{text}: {e}");
        }
    }
}
