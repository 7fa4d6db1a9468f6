//! `marrt solve`: solve the named instances, one result line each on stdout.

use std::io::Write;
use std::process::ExitCode;

use clap::Args;

use super::args::{InstanceArgs, SolverArgs};
use marrt::Problem;

/// Arguments of `marrt solve`.
#[derive(Args, Debug)]
pub struct SolveArgs {
    /// The instances.
    #[command(flatten)]
    pub instances: InstanceArgs,
    /// The solver settings.
    #[command(flatten)]
    pub solver: SolverArgs,
}

/// Loads every instance first (a bad one stops the command before any solving, with its
/// file and reason), then solves them in order, flushing each line as it is done.
pub fn run(args: SolveArgs) -> anyhow::Result<ExitCode> {
    if args.instances.is_empty() {
        anyhow::bail!("no instances: name instance files, or --map M --scen S --agents K");
    }
    let settings = args.solver.settings()?;
    let solver = marrt::solvers::find(&args.solver.algorithm)?;
    let mut instances = Vec::new();
    let mut bad = 0;
    for r in args.instances.load() {
        match r {
            Ok(i) => instances.push(i),
            Err(e) => {
                eprintln!("marrt: error: {e}");
                bad += 1;
            }
        }
    }
    if bad > 0 {
        return Ok(ExitCode::FAILURE);
    }
    let stdout = std::io::stdout();
    for inst in instances {
        let result = marrt::solve(&Problem::new(inst), solver, &settings);
        let mut out = stdout.lock();
        if writeln!(out, "{}", result.to_json_line())
            .and_then(|_| out.flush())
            .is_err()
        {
            // A closed stdout (`| head`) ends the command quietly.
            return Ok(ExitCode::SUCCESS);
        }
    }
    Ok(ExitCode::SUCCESS)
}
