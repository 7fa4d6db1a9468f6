//! A batch's tasks, listed or generated on demand: what [`super::run_batch`] runs.
//!
//! A job file's tasks are sources × configurations × seeds; at its limit of
//! [`MAX_TASKS`](crate::limits::MAX_TASKS) the list would cost gigabytes (a task holds its key,
//! settings and names). [`Tasks::product`] holds only the three factors and makes each task as
//! the engine takes it, so memory grows with the sources, not with the tasks: the engine starts
//! solving the first task long before the last is made. A list built some other way
//! (`Vec<Task>`) converts into [`Tasks`] as it is.

use std::borrow::Cow;

use rustc_hash::FxHashSet;

use super::{EngineError, Shard, Source, Task, task_key};
use crate::solver::Settings;

/// One configuration of a [`Tasks::product`]: the label its tasks carry, the solver, and its
/// settings (the seed is set per task).
#[derive(Clone, Debug)]
pub struct Config {
    /// The label written into result lines and keys.
    pub label: String,
    /// The registered solver's name.
    pub algorithm: String,
    /// The settings, checked against the solver.
    pub settings: Settings,
}

/// The seeds of a [`Tasks::product`]: a run of consecutive seeds (`repetitions`) or a list.
#[derive(Clone, Debug)]
pub enum Seeds {
    /// `first`, `first + 1`, … (`count` seeds), held as two numbers however many.
    Range {
        /// The first seed.
        first: u64,
        /// How many.
        count: u64,
    },
    /// The seeds as listed.
    List(Vec<u64>),
}

impl Seeds {
    /// How many seeds.
    pub fn len(&self) -> usize {
        match self {
            Seeds::Range { count, .. } => *count as usize,
            Seeds::List(v) => v.len(),
        }
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn get(&self, i: usize) -> u64 {
        match self {
            Seeds::Range { first, .. } => first + i as u64,
            Seeds::List(v) => v[i],
        }
    }

    fn distinct(&self) -> bool {
        match self {
            Seeds::Range { .. } => true,
            Seeds::List(v) => {
                let mut s = v.clone();
                s.sort_unstable();
                s.windows(2).all(|w| w[0] != w[1])
            }
        }
    }
}

/// The tasks of a batch (see the module docs).
#[derive(Clone, Debug)]
pub struct Tasks(Repr);

#[derive(Clone, Debug)]
enum Repr {
    Listed(Vec<Task>),
    Product(Product),
}

#[derive(Clone, Debug)]
struct Product {
    sources: Vec<Source>,
    configs: Vec<Config>,
    seeds: Seeds,
}

impl Product {
    fn per_source(&self) -> usize {
        self.configs.len() * self.seeds.len()
    }

    fn task(&self, source: &Source, j: usize) -> Task {
        let c = &self.configs[j / self.seeds.len()];
        let settings = Settings {
            seed: self.seeds.get(j % self.seeds.len()),
            ..c.settings.clone()
        };
        Task::new(
            source.clone(),
            c.algorithm.clone(),
            Some(c.label.clone()),
            settings,
        )
    }
}

impl From<Vec<Task>> for Tasks {
    fn from(tasks: Vec<Task>) -> Tasks {
        Tasks(Repr::Listed(tasks))
    }
}

impl Tasks {
    /// For each source, each configuration, each seed, in that order (source-major: a source's
    /// problem is built once for all its tasks and freed after them), made as they are taken.
    pub fn product(sources: Vec<Source>, configs: Vec<Config>, seeds: Seeds) -> Tasks {
        Tasks(Repr::Product(Product {
            sources,
            configs,
            seeds,
        }))
    }

    /// How many tasks.
    pub fn len(&self) -> usize {
        match &self.0 {
            Repr::Listed(t) => t.len(),
            Repr::Product(p) => p.sources.len() * p.per_source(),
        }
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The tasks' keys, in order, each made on demand.
    pub fn keys(&self) -> Box<dyn Iterator<Item = Cow<'_, str>> + '_> {
        match &self.0 {
            Repr::Listed(t) => Box::new(t.iter().map(|t| Cow::Borrowed(t.key.as_str()))),
            Repr::Product(p) => Box::new(p.sources.iter().flat_map(move |s| {
                p.configs.iter().flat_map(move |c| {
                    (0..p.seeds.len())
                        .map(move |k| Cow::Owned(task_key(s.key(), &c.label, p.seeds.get(k))))
                })
            })),
        }
    }

    /// Whether any task shares its key with another. A product's keys are distinct when its
    /// sources' keys, its labels and its seeds are, and no label holds the `|` that separates
    /// a key's parts (then a key tells its parts apart): that is checked without making a key.
    pub(crate) fn check_distinct_keys(&self) -> Result<(), EngineError> {
        let check_all = |keys: &mut dyn Iterator<Item = Cow<'_, str>>| {
            let mut seen = FxHashSet::default();
            for k in keys {
                if !seen.insert(k.clone()) {
                    return Err(EngineError::DuplicateKey(k.into_owned()));
                }
            }
            Ok(())
        };
        let Repr::Product(p) = &self.0 else {
            return check_all(&mut self.keys());
        };
        let mut labels = FxHashSet::default();
        let plain_labels = p
            .configs
            .iter()
            .all(|c| !c.label.contains('|') && labels.insert(c.label.as_str()));
        if !(plain_labels && p.seeds.distinct()) {
            return check_all(&mut self.keys());
        }
        let mut seen = FxHashSet::default();
        for s in &p.sources {
            if !seen.insert(s.key()) {
                // The first task of the repeated source has a key seen before.
                let c = &p.configs[0];
                return Err(EngineError::DuplicateKey(task_key(
                    s.key(),
                    &c.label,
                    p.seeds.get(0),
                )));
            }
        }
        Ok(())
    }

    /// The tasks whose source is in `shard` (a shard splits by [`Source::ladder_key`]).
    pub(crate) fn shard(self, shard: Shard) -> Tasks {
        match self.0 {
            Repr::Listed(t) => Tasks(Repr::Listed(
                t.into_iter()
                    .filter(|t| shard.contains(t.source.ladder_key()))
                    .collect(),
            )),
            Repr::Product(mut p) => {
                p.sources.retain(|s| shard.contains(s.ladder_key()));
                Tasks(Repr::Product(p))
            }
        }
    }
}

/// The tasks, taken one at a time (see [`Tasks::product`] for the order).
pub struct IntoIter(IterRepr);

enum IterRepr {
    Listed(std::vec::IntoIter<Task>),
    Product {
        product: Product,
        sources: std::vec::IntoIter<Source>,
        /// The source being expanded, and the index of its next task.
        current: Option<(Source, usize)>,
    },
}

impl Iterator for IntoIter {
    type Item = Task;

    fn next(&mut self) -> Option<Task> {
        match &mut self.0 {
            IterRepr::Listed(t) => t.next(),
            IterRepr::Product {
                product,
                sources,
                current,
            } => loop {
                match current {
                    Some((source, j)) if *j < product.per_source() => {
                        let task = product.task(source, *j);
                        *j += 1;
                        return Some(task);
                    }
                    // The iterator lets go of a source once its tasks are made: its problem
                    // lives only as long as its last task.
                    _ => *current = Some((sources.next()?, 0)),
                }
            },
        }
    }
}

impl IntoIterator for Tasks {
    type Item = Task;
    type IntoIter = IntoIter;

    fn into_iter(self) -> IntoIter {
        IntoIter(match self.0 {
            Repr::Listed(t) => IterRepr::Listed(t.into_iter()),
            Repr::Product(mut p) => {
                let sources = std::mem::take(&mut p.sources).into_iter();
                IterRepr::Product {
                    product: p,
                    sources,
                    current: None,
                }
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn product(seeds: Seeds, labels: &[&str]) -> Tasks {
        let sources = ["a.json", "b.json"]
            .iter()
            .map(|f| Source::file(*f, None))
            .collect();
        let configs = labels
            .iter()
            .map(|l| Config {
                label: l.to_string(),
                algorithm: "seq".into(),
                settings: Settings::default(),
            })
            .collect();
        Tasks::product(sources, configs, seeds)
    }

    #[test]
    fn a_product_makes_the_tasks_of_the_nested_loops_in_order() {
        let tasks = product(Seeds::Range { first: 4, count: 2 }, &["x", "y"]);
        assert_eq!(tasks.len(), 8);
        let keys: Vec<String> = tasks.keys().map(Cow::into_owned).collect();
        let mut expected = Vec::new();
        for s in ["a.json", "b.json"] {
            for c in ["x", "y"] {
                for seed in [4, 5] {
                    let t = Task::new(
                        Source::file(s, None),
                        "seq",
                        Some(c.into()),
                        Settings {
                            seed,
                            ..Settings::default()
                        },
                    );
                    expected.push(t.key);
                }
            }
        }
        assert_eq!(keys, expected);
        let made: Vec<(String, u64)> = tasks
            .into_iter()
            .map(|t| (t.key, t.settings.seed))
            .collect();
        assert_eq!(
            made.iter().map(|m| &m.0).collect::<Vec<_>>(),
            expected.iter().collect::<Vec<_>>()
        );
        assert_eq!(made[1].1, 5);
        assert!(
            product(Seeds::List(vec![]), &["x"])
                .into_iter()
                .next()
                .is_none()
        );
    }

    #[test]
    fn duplicate_keys_are_found_without_making_them_and_with() {
        let ok = product(Seeds::List(vec![1, 2]), &["x", "y"]);
        assert!(ok.check_distinct_keys().is_ok());
        let seeds = product(Seeds::List(vec![1, 2, 1]), &["x"]);
        assert!(
            matches!(seeds.check_distinct_keys(), Err(EngineError::DuplicateKey(k)) if k == "a.json|x|seed=1")
        );
        let labels = product(Seeds::List(vec![1]), &["x", "x"]);
        assert!(labels.check_distinct_keys().is_err());
        // Labels holding `|` are checked key by key: these are distinct.
        let bars = product(Seeds::List(vec![1]), &["x|y", "x"]);
        assert!(bars.check_distinct_keys().is_ok());
        let sources = vec![Source::file("a.json", None), Source::file("a.json", None)];
        let config = Config {
            label: "x".into(),
            algorithm: "seq".into(),
            settings: Settings::default(),
        };
        let twice = Tasks::product(sources, vec![config], Seeds::Range { first: 1, count: 3 });
        assert!(
            matches!(twice.check_distinct_keys(), Err(EngineError::DuplicateKey(k)) if k == "a.json|x|seed=1")
        );
    }

    #[test]
    fn a_shard_of_a_product_keeps_its_sources_share() {
        let shard = Shard { index: 0, count: 2 };
        let whole: Vec<String> = product(Seeds::Range { first: 1, count: 3 }, &["x"])
            .into_iter()
            .filter(|t| shard.contains(t.source.ladder_key()))
            .map(|t| t.key)
            .collect();
        let share = product(Seeds::Range { first: 1, count: 3 }, &["x"]).shard(shard);
        assert_eq!(share.len(), whole.len());
        let keys: Vec<String> = share.into_iter().map(|t| t.key).collect();
        assert_eq!(keys, whole);
    }
}
