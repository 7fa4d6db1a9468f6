//! What a solver declares about itself, as one constant: its [`Declaration`] — name,
//! description, [`Capabilities`], parameters and objectives. Front ends check settings
//! against it, a portfolio chooses among solvers by it without knowing their names, and
//! `marrt algorithms` (with `--markdown`, the parameter tables of `docs/algorithms.md`)
//! prints it.

use std::fmt;

use super::{Param, SolveError};
use crate::model::Objective;

/// Everything a solver declares about itself: data, written once — a registered solver's
/// [`super::Algorithm::DECLARATION`] — and read through [`super::Solver::declaration`].
#[derive(Clone, Copy, Debug)]
pub struct Declaration {
    /// The name used by `--algorithm` and in result lines.
    pub name: &'static str,
    /// One line for `marrt algorithms` and the docs.
    pub description: &'static str,
    /// What it declares about its search (proofs, anytime, warm starts, agent counts).
    pub capabilities: Capabilities,
    /// The parameters it accepts in [`super::Settings::params`]; any other, and any value a
    /// parameter does not accept, is refused before the solve starts.
    pub params: &'static [Param],
    /// The objectives it can minimise.
    pub objectives: &'static [Objective],
}

impl Declaration {
    /// A solver called `name` that declares nothing more: [`Capabilities::DEFAULT`], no
    /// parameters, the paper's cost alone. The rest is changed with struct update syntax,
    /// `Declaration { params: &[…], ..Declaration::new(name, description) }`.
    pub const fn new(name: &'static str, description: &'static str) -> Declaration {
        Declaration {
            name,
            description,
            capabilities: Capabilities::DEFAULT,
            params: &[],
            objectives: &[Objective::Cost],
        }
    }

    /// The parameter called `name`.
    pub fn param(&self, name: &str) -> Option<&'static Param> {
        self.params.iter().find(|p| p.name == name)
    }

    /// Its objectives, comma-separated: `cost, soc`.
    pub fn objective_names(&self) -> String {
        let names: Vec<&str> = self.objectives.iter().map(|o| o.name()).collect();
        names.join(", ")
    }

    /// Its block of `docs/algorithms.md`, markers included: the objectives and capabilities
    /// line, then the table of its parameters (name, default, what it accepts, what it
    /// does). `marrt algorithms --markdown` prints these; a test holds the docs to them.
    pub fn markdown(&self) -> String {
        let mut md = format!("<!-- params:{} -->\n", self.name);
        md += &format!(
            "Objectives: {}. Capabilities: {}.\n\n",
            self.objective_names(),
            self.capabilities
        );
        if self.params.is_empty() {
            md += "No `-P` parameters.\n";
        } else {
            md += "| parameter | default | accepts | what it does |\n| --- | --- | --- | --- |\n";
            for p in self.params {
                let cell = |t: &str| t.replace('|', "\\|");
                md += &format!(
                    "| `{}` | `{}` | {} | {} |\n",
                    p.name,
                    p.default,
                    cell(&p.kind.accepts()),
                    cell(p.help)
                );
            }
        }
        md += &format!("<!-- /params:{} -->\n", self.name);
        md
    }
}

/// How a solver treats a plan already in its run when it starts (the run's incumbent).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Incumbent {
    /// It ignores it beyond the shared best cost (it offers only cheaper plans).
    Ignored,
    /// It prunes its search against the incumbent's cost.
    Prunes,
    /// It starts from the incumbent plan itself when given these parameters (a warm start).
    WarmStarts(&'static [(&'static str, &'static str)]),
}

/// A solver's declared capabilities ([`Declaration::capabilities`]). The objectives it
/// minimises are declared beside them ([`Declaration::objectives`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capabilities {
    /// When its search finishes, the best plan is proved optimal (or the instance infeasible).
    pub proves_optimality: bool,
    /// It offers ever cheaper plans until stopped, not only one at the end.
    pub anytime: bool,
    /// It usually finds a first plan within milliseconds: a portfolio asks it first, alone,
    /// for the plan every other member then starts from.
    pub fast_first_plan: bool,
    /// What it does with the run's incumbent.
    pub incumbent: Incumbent,
    /// One run of it puts every thread it is given ([`super::Settings::threads`]) to work on
    /// one search: a portfolio gives it all its threads at once.
    pub parallel: bool,
    /// The agent counts it is meant for, inclusive: outside them a portfolio leaves it out
    /// unless it is named (it may still solve such instances, only not usefully).
    pub meant_for: (usize, usize),
    /// The most agents it can handle at all; more is an `Unsupported` error before it runs.
    pub max_agents: Option<usize>,
    /// The separations it is meant for, `[from, below)`: outside them a portfolio leaves it
    /// out unless it is named.
    pub separations: (f64, f64),
    /// A solver that does what this one does, better: a portfolio choosing by capabilities
    /// takes that one instead (the paper's baselines, kept for comparison).
    pub superseded_by: Option<&'static str>,
    /// A configuration of it whose first plan comes much sooner than its defaults' on large
    /// instances, at the price of the plan's cost: a portfolio asks it first from that size.
    pub first_plan_at_scale: Option<FirstPlanAtScale>,
}

/// The cheap first-plan configuration of a solver ([`Capabilities::first_plan_at_scale`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FirstPlanAtScale {
    /// From how many agents its defaults' first plan is slow enough for this one to go first.
    pub from_agents: usize,
    /// The parameters that make it (`name`, `value`), over the solver's defaults.
    pub params: &'static [(&'static str, &'static str)],
}

impl Capabilities {
    /// What a solver that declares nothing is taken to be: a one-shot, unproving search for
    /// any number of agents.
    pub const DEFAULT: Capabilities = Capabilities {
        proves_optimality: false,
        anytime: false,
        fast_first_plan: false,
        incumbent: Incumbent::Ignored,
        parallel: false,
        meant_for: (1, usize::MAX),
        max_agents: None,
        separations: (0.0, f64::INFINITY),
        superseded_by: None,
        first_plan_at_scale: None,
    };

    /// Whether `agents` is in the range it is meant for (and within its hard limit).
    pub fn meant_for(&self, agents: usize) -> bool {
        let (lo, hi) = self.meant_for;
        (lo..=hi).contains(&agents) && self.max_agents.is_none_or(|m| agents <= m)
    }

    /// Whether `separation` is in the range it is meant for.
    pub fn meant_for_separation(&self, separation: f64) -> bool {
        let (from, below) = self.separations;
        from <= separation && separation < below
    }

    /// An error when `agents` exceeds the hard limit of the solver called `name`.
    pub fn check_agents(&self, name: &str, agents: usize) -> Result<(), SolveError> {
        match self.max_agents {
            Some(m) if agents > m => Err(SolveError::Unsupported(format!(
                "algorithm `{name}` handles at most {m} agents; this instance has {agents}"
            ))),
            _ => Ok(()),
        }
    }
}

impl Default for Capabilities {
    fn default() -> Capabilities {
        Capabilities::DEFAULT
    }
}

/// One line for `marrt algorithms`, e.g. `proves optimality, anytime; meant for 1–64 agents
/// (at most 255)`.
impl fmt::Display for Capabilities {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut kinds = Vec::new();
        if self.proves_optimality {
            kinds.push("proves optimality".to_owned());
        }
        if self.anytime {
            kinds.push("anytime".to_owned());
        }
        if self.fast_first_plan {
            kinds.push("fast first plan".to_owned());
        }
        match self.incumbent {
            Incumbent::Ignored => {}
            Incumbent::Prunes => kinds.push("prunes against the incumbent".to_owned()),
            Incumbent::WarmStarts([]) => kinds.push("warm-starts from the incumbent".to_owned()),
            Incumbent::WarmStarts(params) => {
                let p: Vec<String> = params.iter().map(|(k, v)| format!("{k}={v}")).collect();
                kinds.push(format!("warm-starts from the incumbent ({})", p.join(" ")));
            }
        }
        if self.parallel {
            kinds.push("parallel".to_owned());
        }
        if let Some(FirstPlanAtScale {
            from_agents,
            params,
        }) = self.first_plan_at_scale
        {
            let p: Vec<String> = params.iter().map(|(k, v)| format!("{k}={v}")).collect();
            kinds.push(format!(
                "from {from_agents} agents a first plan with {}",
                p.join(" ")
            ));
        }
        if kinds.is_empty() {
            kinds.push("one-shot".to_owned());
        }
        let agents = match self.meant_for {
            (1, usize::MAX) => "any number of agents".to_owned(),
            (lo, usize::MAX) => format!("{lo} agents or more"),
            (lo, hi) => format!("{lo}–{hi} agents"),
        };
        write!(f, "{}; meant for {agents}", kinds.join(", "))?;
        if let Some(m) = self.max_agents {
            write!(f, " (at most {m})")?;
        }
        match self.separations {
            (0.0, below) if below == f64::INFINITY => {}
            (from, below) if below == f64::INFINITY => write!(f, " at separations from {from:.2}")?,
            (from, below) => write!(f, " at separations in [{from:.2}, {below:.2})")?,
        }
        if let Some(s) = self.superseded_by {
            write!(f, "; superseded by `{s}`")?;
        }
        Ok(())
    }
}
