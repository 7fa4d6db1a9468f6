//! `marrt validate`: check result lines against their instances, one verdict per line, and a
//! count of what was checked.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::bail;
use clap::Args;

use super::args::load_instance_file;
use marrt::format::claim::{CheckOptions, Claim, Verdict, judge};
use marrt::format::{FormatError, Status, parse_plan_text};
use marrt::{Instance, Objective};

/// Arguments of `marrt validate`.
#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// `INSTANCE RESULTS.jsonl`, or just `RESULTS.jsonl` with --map/--scen/--agents. INSTANCE
    /// may be a directory: each line is matched to the instance file of its name. RESULTS may
    /// be `-` for standard input.
    #[arg(value_name = "INSTANCE RESULTS", num_args = 1..=2, required = true)]
    pub paths: Vec<PathBuf>,
    /// A Moving AI map (with --scen and --agents) instead of INSTANCE.
    #[arg(long, requires = "scen")]
    pub map: Option<PathBuf>,
    /// A Moving AI scenario.
    #[arg(long, requires = "map")]
    pub scen: Option<PathBuf>,
    /// How many agents of the scenario. Without it each line is checked against the
    /// scenario's first `num_agents` agents (the line's own count): a whole agent ladder.
    #[arg(long, requires_all = ["map", "scen"])]
    pub agents: Option<usize>,
    /// The separation the plans were solved at, for lines that do not record one (a line
    /// that records another is reported, naming both; without this flag each line is checked
    /// at the separation it records).
    #[arg(long, value_parser = super::args::parse_separation)]
    pub separation: Option<f64>,
    /// The objective the plans were solved for, likewise: lines recording another are
    /// reported.
    #[arg(long)]
    pub objective: Option<Objective>,
}

/// The instances lines may refer to, by name.
struct Instances {
    by_name: HashMap<String, Instance>,
    single: Option<String>,
    /// `--map` and `--scen` without `--agents`: a line's instance is the scenario's first
    /// `num_agents` agents, loaded when a line asks for it.
    ladder: Option<(PathBuf, PathBuf, f64)>,
}

fn load_instances(args: &ValidateArgs) -> anyhow::Result<(Instances, PathBuf)> {
    let mut by_name = HashMap::new();
    let mut ladder = None;
    let (results, single) = match (&args.map, &args.scen, args.agents, args.paths.as_slice()) {
        (Some(m), Some(s), None, [results]) => {
            let sep = args.separation.unwrap_or(marrt::model::DEFAULT_SEPARATION);
            ladder = Some((m.clone(), s.clone(), sep));
            (results.clone(), None)
        }
        (Some(m), Some(s), Some(k), [results]) => {
            let sep = args.separation.unwrap_or(marrt::model::DEFAULT_SEPARATION);
            let inst = marrt::load_scenario(m, s, k, sep)?;
            let name = inst.name().to_owned();
            by_name.insert(name.clone(), inst);
            (results.clone(), Some(name))
        }
        (None, None, None, [inst, results]) if inst.is_dir() => {
            for path in instance_files(inst)? {
                let i = load_instance_file(&path, args.separation)?.0;
                by_name.insert(i.name().to_owned(), i);
            }
            (results.clone(), None)
        }
        (None, None, None, [inst, results]) => {
            let i = load_instance_file(inst, args.separation)?.0;
            let name = i.name().to_owned();
            by_name.insert(name.clone(), i);
            (results.clone(), Some(name))
        }
        _ => bail!("give INSTANCE RESULTS, or RESULTS with --map and --scen (and --agents)"),
    };
    Ok((
        Instances {
            by_name,
            single,
            ladder,
        },
        results,
    ))
}

/// The `.json` files under `dir`, each directory visited once however many links lead to
/// it (a link to a parent would otherwise be followed without end).
fn instance_files(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut seen = std::collections::HashSet::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        if !seen.insert(std::fs::canonicalize(&d)?) {
            continue;
        }
        for e in std::fs::read_dir(&d)
            .map_err(|e| FormatError::whole(d.display().to_string(), e.to_string()))?
        {
            let p = e?.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "json") {
                out.push(p);
            }
        }
    }
    out.sort();
    Ok(out)
}

/// Judges one claim against the instance it names.
fn check(claim: &Claim, instances: &mut Instances, opts: &CheckOptions) -> Verdict {
    if let Some((map, scen, sep)) = &instances.ladder {
        let k = claim
            .num_agents
            .map(|k| k as usize)
            .or_else(|| claim.paths.as_ref().map(Vec::len));
        let Some(k) = k else {
            return Verdict::Invalid(
                "no `num_agents` and no plan: without --agents a line must say how many agents"
                    .into(),
            );
        };
        // The instance's name, as load_scenario makes it: each rung is read once.
        let stem = scen.file_stem().map(|s| s.to_string_lossy().into_owned());
        let name = format!("{}-k{k}", stem.unwrap_or_default());
        if !instances.by_name.contains_key(&name) {
            match marrt::load_scenario(map, scen, k, *sep) {
                Ok(i) => instances.by_name.insert(name.clone(), i),
                Err(e) => return Verdict::Disagrees(format!("num_agents {k}: {e}")),
            };
        }
        instances.single = Some(name);
    }
    let inst = match (&claim.name, &instances.single) {
        (None, Some(s)) => &instances.by_name[s],
        (None, None) => {
            return Verdict::Invalid(
                "no `name`: with a directory of instances, a line must name its instance".into(),
            );
        }
        (Some(name), single) => match instances.by_name.get(name) {
            Some(i) => i,
            None => {
                return Verdict::Disagrees(match single {
                    Some(s) => format!("the line is for `{name}`, the instance is `{s}`"),
                    None => format!("no instance named `{name}`"),
                });
            }
        },
    };
    let head = match &claim.algorithm {
        Some(a) => format!("{} ({a})", inst.name()),
        None => inst.name().to_owned(),
    };
    judge(inst, claim, opts, &head)
}

/// Whether the registered algorithm `name` proves the optima it claims (`None`: not one of
/// marrt's algorithms).
fn proves_optimality(name: &str) -> Option<bool> {
    marrt::algorithms::find(name)
        .ok()
        .map(|s| s.declaration().capabilities.proves_optimality)
}

/// The verdicts of a run, counted by kind.
#[derive(Default)]
struct Tally {
    valid: usize,
    invalid: usize,
    disagree: usize,
    /// Lines without a plan, by status (`timeout`, `infeasible`, `error`), in that order.
    no_plan: [usize; 3],
    text: String,
}

impl Tally {
    fn add(&mut self, at: &str, v: Verdict) {
        let mark = match &v {
            Verdict::Valid(_) => {
                self.valid += 1;
                ""
            }
            Verdict::NoPlan(s, _) => {
                let k = match s {
                    Status::Timeout => 0,
                    Status::Infeasible => 1,
                    _ => 2,
                };
                self.no_plan[k] += 1;
                if k == 2 { "ERROR: " } else { "" }
            }
            Verdict::Invalid(_) => {
                self.invalid += 1;
                "INVALID: "
            }
            Verdict::Disagrees(_) => {
                self.disagree += 1;
                "INVALID: "
            }
        };
        self.text += &format!("{at}: {mark}{}\n", v.text());
    }

    fn lines(&self) -> usize {
        self.valid + self.invalid + self.disagree + self.no_plan.iter().sum::<usize>()
    }

    /// Passes when some line was judged and none is invalid, disagrees or is an error line.
    fn passes(&self) -> bool {
        self.lines() > 0 && self.invalid == 0 && self.disagree == 0 && self.no_plan[2] == 0
    }

    /// `12 lines: 10 plans checked (9 valid, 1 invalid); 2 without a plan (1 timeout, 1
    /// error); 0 disagree with the instance`.
    fn summary(&self) -> String {
        let no_plan: usize = self.no_plan.iter().sum();
        let by_status: Vec<String> = ["timeout", "infeasible", "error"]
            .iter()
            .zip(self.no_plan)
            .filter(|(_, n)| *n > 0)
            .map(|(s, n)| format!("{n} {s}"))
            .collect();
        format!(
            "{} lines: {} plans checked ({} valid, {} invalid); {no_plan} without a plan{}; \
             {} whose recorded fields disagree with the instance or the flags",
            self.lines(),
            self.valid + self.invalid,
            self.valid,
            self.invalid,
            if by_status.is_empty() {
                String::new()
            } else {
                format!(" ({})", by_status.join(", "))
            },
            self.disagree,
        )
    }
}

/// Prints one verdict per line (or one for a plan file) and the count; exits 0 only when
/// some line was judged and none is invalid, disagrees with its instance or is an error line.
/// Result lines are JSON; a file with a `solution=` line that does not start as JSON is a plan
/// file (lacam's output, see [`marrt::format::plan_text`]).
pub fn run(args: ValidateArgs) -> anyhow::Result<ExitCode> {
    let (mut instances, results) = load_instances(&args)?;
    let opts = CheckOptions {
        separation: args.separation,
        objective: args.objective,
        proves_optimality,
    };
    let (file, text) = if results.as_os_str() == "-" {
        let text = marrt::limits::read_text_from(std::io::stdin().lock())
            .map_err(|e| FormatError::whole("standard input", e.to_string()))?;
        ("standard input".to_owned(), text)
    } else {
        let file = results.display().to_string();
        let text = marrt::limits::read_text(&results)
            .map_err(|e| FormatError::whole(&file, e.to_string()))?;
        (file, text)
    };
    let mut tally = Tally::default();
    let first = text.lines().map(str::trim).find(|l| !l.is_empty());
    let plan_file = text
        .lines()
        .any(|l| l.trim_start().starts_with("solution="));
    if plan_file && first.is_some_and(|l| !l.starts_with('{')) {
        let plan = parse_plan_text(&text, &file)?;
        let v = match Claim::from_plan_text(&plan) {
            Ok(c) => check(&c, &mut instances, &opts),
            Err(e) => Verdict::Invalid(e),
        };
        tally.add(&file, v);
    } else {
        for (i, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let v = match Claim::from_json_line(line) {
                Ok(c) => check(&c, &mut instances, &opts),
                Err(e) => Verdict::Invalid(format!("not a result line: {e}")),
            };
            tally.add(&format!("{file} line {}", i + 1), v);
        }
    }
    super::print_stdout(&tally.text)?;
    eprintln!("marrt validate: {}", tally.summary());
    Ok(if tally.passes() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
