//! `marrt validate`: check result lines against their instances, one verdict per line.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::bail;
use clap::Args;

use marrt::format::{FormatError, SolveResult, Status};
use marrt::{Instance, Problem, validate_coords};

/// Arguments of `marrt validate`.
#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// `INSTANCE RESULTS.jsonl`, or just `RESULTS.jsonl` with --map/--scen/--agents. INSTANCE
    /// may be a directory: each line is matched to the instance file of its name.
    #[arg(value_name = "INSTANCE RESULTS", num_args = 1..=2, required = true)]
    pub paths: Vec<PathBuf>,
    /// A Moving AI map (with --scen and --agents) instead of INSTANCE.
    #[arg(long, requires_all = ["scen", "agents"])]
    pub map: Option<PathBuf>,
    /// A Moving AI scenario.
    #[arg(long, requires_all = ["map", "agents"])]
    pub scen: Option<PathBuf>,
    /// How many agents of the scenario.
    #[arg(long, requires_all = ["map", "scen"])]
    pub agents: Option<usize>,
    /// Override the instances' separation (as the solve did).
    #[arg(long, value_parser = super::args::parse_separation)]
    pub separation: Option<f64>,
}

/// The instances lines may refer to, by name.
struct Instances {
    by_name: HashMap<String, Instance>,
    single: Option<String>,
}

fn load_instances(args: &ValidateArgs) -> anyhow::Result<(Instances, PathBuf)> {
    let mut by_name = HashMap::new();
    let (results, single) = match (&args.map, &args.scen, args.agents, args.paths.as_slice()) {
        (Some(m), Some(s), Some(k), [results]) => {
            let sep = args.separation.unwrap_or(marrt::model::DEFAULT_SEPARATION);
            let inst = marrt::load_scenario(m, s, k, sep)?;
            let name = inst.name().to_owned();
            by_name.insert(name.clone(), inst);
            (results.clone(), Some(name))
        }
        (None, None, None, [inst, results]) if inst.is_dir() => {
            for path in instance_files(inst)? {
                let i = marrt::load_instance(&path, args.separation)?;
                by_name.insert(i.name().to_owned(), i);
            }
            (results.clone(), None)
        }
        (None, None, None, [inst, results]) => {
            let i = marrt::load_instance(inst, args.separation)?;
            let name = i.name().to_owned();
            by_name.insert(name.clone(), i);
            (results.clone(), Some(name))
        }
        _ => bail!("give INSTANCE RESULTS, or RESULTS with --map, --scen and --agents"),
    };
    Ok((Instances { by_name, single }, results))
}

fn instance_files(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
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

/// Checks one result line; `Ok` holds the verdict text of a valid line.
fn check_line(line: &str, instances: &Instances) -> Result<String, String> {
    let r = SolveResult::from_json_line(line).map_err(|e| format!("not a result line: {e}"))?;
    let inst = match instances.by_name.get(&r.name) {
        Some(i) => i,
        None => match &instances.single {
            Some(s) => {
                return Err(format!(
                    "the line is for `{}`, the instance is `{s}`",
                    r.name
                ));
            }
            None => return Err(format!("no instance named `{}`", r.name)),
        },
    };
    let head = format!("{} ({})", r.name, r.algorithm);
    match (r.status, &r.paths) {
        (Status::Solved, None) => Err(format!("{head}: status solved but no paths")),
        (Status::Solved, Some(paths)) => {
            let m = validate_coords(inst, paths).map_err(|e| format!("{head}: {e}"))?;
            for (field, got, want) in [
                ("cost", r.cost, m.cost),
                ("soc", r.soc, m.soc),
                ("makespan", r.makespan, m.makespan),
            ] {
                if let Some(got) = got
                    && got != want
                {
                    return Err(format!(
                        "{head}: reports {field} {got}, the paths give {want}"
                    ));
                }
            }
            let lb = Problem::new(inst.clone()).lower_bound();
            if r.lower_bound.is_some() && r.lower_bound != lb {
                return Err(format!(
                    "{head}: reports lower_bound {:?}, it is {lb:?}",
                    r.lower_bound
                ));
            }
            if lb.is_some_and(|lb| m.cost < lb) {
                return Err(format!(
                    "{head}: cost {} is below the lower bound {lb:?}",
                    m.cost
                ));
            }
            if r.trace
                .windows(2)
                .any(|w| w[1].1 >= w[0].1 || w[1].0 < w[0].0)
            {
                return Err(format!(
                    "{head}: trace is not strictly improving in time order"
                ));
            }
            Ok(format!(
                "{head}: valid (cost {}, soc {}, makespan {})",
                m.cost, m.soc, m.makespan
            ))
        }
        (status, _) => Ok(format!(
            "{head}: no plan to check (status {})",
            status.as_str()
        )),
    }
}

/// Prints one verdict per line; exits 0 only when every line is valid.
pub fn run(args: ValidateArgs) -> anyhow::Result<ExitCode> {
    let (instances, results) = load_instances(&args)?;
    let text = std::fs::read_to_string(&results).map_err(|e| {
        FormatError::whole(results.display().to_string(), format!("cannot read: {e}"))
    })?;
    let (mut ok, mut bad) = (0usize, 0usize);
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        match check_line(line, &instances) {
            Ok(v) => {
                ok += 1;
                println!("line {}: {v}", i + 1);
            }
            Err(v) => {
                bad += 1;
                println!("line {}: INVALID: {v}", i + 1);
            }
        }
    }
    eprintln!("marrt validate: {ok} valid, {bad} invalid");
    Ok(if bad == 0 && ok > 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
