//! `marrt solve`: solve the named instances, one result line each on stdout, in order.

use std::collections::BTreeMap;
use std::io::Write;
use std::process::ExitCode;

use clap::Args;
use parking_lot::Mutex;

use super::args::{InstanceArgs, ParallelArgs, SolverArgs};
use marrt::engine::{Source, Task, execute};

/// Arguments of `marrt solve`.
#[derive(Args, Debug)]
pub struct SolveArgs {
    /// The instances.
    #[command(flatten)]
    pub instances: InstanceArgs,
    /// The solver settings.
    #[command(flatten)]
    pub solver: SolverArgs,
    /// How to spend the threads.
    #[command(flatten)]
    pub parallel: ParallelArgs,
}

/// Loads every instance first (a bad one stops the command before any solving, with its
/// file and reason), then solves them in parallel, printing each line as soon as it and all
/// before it are done.
pub fn run(args: SolveArgs) -> anyhow::Result<ExitCode> {
    if args.instances.is_empty() {
        anyhow::bail!("no instances: name instance files, or --map M --scen S --agents K");
    }
    let settings = args.solver.settings()?;
    let mut tasks = Vec::new();
    let mut bad = 0;
    for (i, r) in args.instances.load().into_iter().enumerate() {
        match r {
            Ok((inst, id)) => {
                let mut t = Task::new(
                    Source::instance(inst),
                    &args.solver.algorithm,
                    None,
                    settings.clone(),
                );
                // The position in the command line: unique even when a file is named twice.
                t.key = i.to_string();
                t.id = id;
                tasks.push(t);
            }
            Err(e) => {
                eprintln!("marrt: error: {e}");
                bad += 1;
            }
        }
    }
    if bad > 0 {
        return Ok(ExitCode::FAILURE);
    }
    // Results arrive in completion order; they leave in command-line order.
    struct Order {
        next: usize,
        pending: BTreeMap<usize, marrt::SolveResult>,
    }
    let order = Mutex::new(Order {
        next: 0,
        pending: BTreeMap::new(),
    });
    execute(
        tasks,
        args.solver.threads,
        args.parallel.parallel,
        |task, mut r| {
            r.key = None;
            let mut o = order.lock();
            o.pending
                .insert(task.key.parse().expect("keys are positions"), r);
            let mut out = std::io::stdout().lock();
            while let Some(r) = {
                let n = o.next;
                o.pending.remove(&n)
            } {
                o.next += 1;
                if writeln!(out, "{}", r.to_json_line())
                    .and_then(|_| out.flush())
                    .is_err()
                {
                    // A closed stdout (`| head`) ends the command quietly.
                    return false;
                }
            }
            true
        },
    )?;
    Ok(ExitCode::SUCCESS)
}
