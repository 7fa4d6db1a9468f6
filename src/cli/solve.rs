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

/// Loads every instance first (a bad one is an error on stderr naming its file and reason),
/// then solves the good ones in parallel, printing each line as soon as it and all before it
/// are done. Exits 1 when any instance could not be read or any solve ended in `error`.
pub fn run(args: SolveArgs) -> anyhow::Result<ExitCode> {
    if args.instances.is_empty() {
        anyhow::bail!("no instances: name instance files, or --map M --scen S --agents K");
    }
    let settings = args.solver.settings()?;
    let mut tasks = Vec::new();
    let mut bad = 0;
    for r in args.instances.load() {
        match r {
            Ok((inst, id)) => {
                let mut t = Task::new(
                    Source::instance(inst),
                    &args.solver.algorithm,
                    None,
                    settings.clone(),
                );
                t.id = id;
                tasks.push(t);
            }
            Err(e) => {
                eprintln!("marrt: error: {e}");
                bad += 1;
            }
        }
    }
    // Results arrive in completion order; they leave in command-line order.
    struct Order {
        next: usize,
        pending: BTreeMap<usize, marrt::SolveResult>,
        errors: usize,
    }
    let order = Mutex::new(Order {
        next: 0,
        pending: BTreeMap::new(),
        errors: 0,
    });
    // Keys are positions among the good instances (unique even when a file is named twice),
    // so that no line waits for a missing one.
    for (k, t) in tasks.iter_mut().enumerate() {
        t.key = k.to_string();
    }
    let good = tasks.len();
    execute(
        tasks,
        args.solver.threads,
        args.parallel.parallel,
        |task, mut r| {
            r.key = None;
            let mut o = order.lock();
            o.errors += usize::from(r.status == marrt::Status::Error);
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
    if let Some(code) = super::interrupted_exit(
        "solve",
        "the lines printed are whole; the unfinished solves are not printed",
    ) {
        return Ok(code);
    }
    if bad > 0 {
        eprintln!(
            "marrt solve: {bad} of {} instances could not be read (see above)",
            bad + good
        );
        return Ok(ExitCode::FAILURE);
    }
    let errors = order.into_inner().errors;
    if errors > 0 {
        eprintln!(
            "marrt solve: {} ended in error (their lines say why): exit 1",
            super::stream::plural(errors, "solve")
        );
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}
