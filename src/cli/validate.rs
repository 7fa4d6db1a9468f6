//! `marrt validate`: check result lines against their instances, one verdict per line.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::bail;
use clap::Args;

use marrt::Instance;
use marrt::format::claim::{Claim, check_claim};
use marrt::format::{FormatError, parse_plan_text};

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

/// Checks one claim; `Ok` holds the verdict text of a valid one.
fn check(claim: &Claim, instances: &Instances) -> Result<String, String> {
    let inst = match (&claim.name, &instances.single) {
        (None, Some(s)) => &instances.by_name[s],
        (None, None) => {
            return Err(
                "no `name`: with a directory of instances, a line must name its instance".into(),
            );
        }
        (Some(name), single) => match instances.by_name.get(name) {
            Some(i) => i,
            None => match single {
                Some(s) => return Err(format!("the line is for `{name}`, the instance is `{s}`")),
                None => return Err(format!("no instance named `{name}`")),
            },
        },
    };
    let head = match &claim.algorithm {
        Some(a) => format!("{} ({a})", inst.name()),
        None => inst.name().to_owned(),
    };
    check_claim(inst, claim, &head)
}

/// Prints one verdict per line (or one for a plan file); exits 0 only when every one is
/// valid. Result lines are JSON; a file with a `solution=` line that does not start as JSON
/// is a plan file (lacam's output, see [`marrt::format::plan_text`]).
pub fn run(args: ValidateArgs) -> anyhow::Result<ExitCode> {
    let (instances, results) = load_instances(&args)?;
    let file = results.display().to_string();
    let text = std::fs::read_to_string(&results)
        .map_err(|e| FormatError::whole(&file, format!("cannot read: {e}")))?;
    let (mut ok, mut bad) = (0usize, 0usize);
    let mut verdicts = String::new();
    let mut verdict = |at: String, v: Result<String, String>| match v {
        Ok(v) => {
            ok += 1;
            verdicts += &format!("{at}: {v}\n");
        }
        Err(v) => {
            bad += 1;
            verdicts += &format!("{at}: INVALID: {v}\n");
        }
    };
    let first = text.lines().map(str::trim).find(|l| !l.is_empty());
    let plan_file = text
        .lines()
        .any(|l| l.trim_start().starts_with("solution="));
    if plan_file && first.is_some_and(|l| !l.starts_with('{')) {
        let plan = parse_plan_text(&text, &file)?;
        let v = Claim::from_plan_text(&plan).and_then(|c| check(&c, &instances));
        verdict(file.clone(), v);
    } else {
        for (i, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let v = Claim::from_json_line(line)
                .map_err(|e| format!("not a result line: {e}"))
                .and_then(|c| check(&c, &instances));
            verdict(format!("{file} line {}", i + 1), v);
        }
    }
    super::print_stdout(&verdicts)?;
    eprintln!("marrt validate: {ok} valid, {bad} invalid");
    Ok(if bad == 0 && ok > 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
