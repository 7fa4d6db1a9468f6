//! `marrt solve`: solve the named instances, one result line each on stdout, in order.

use std::collections::BTreeMap;
use std::io::Write;
use std::process::ExitCode;

use clap::Args;
use parking_lot::Mutex;

use super::UsageError;
use super::args::{FormatArgs, InstanceArgs, ParallelArgs, SolverArgs};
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
    /// How the results are printed.
    #[command(flatten)]
    pub format: FormatArgs,
}

/// Loads every instance first (a bad one is an error on stderr naming its file and reason),
/// then solves the good ones in parallel, printing each line as soon as it and all before it
/// are done. Exits 1 when any instance could not be read or any solve ended in `error`.
pub fn run(args: SolveArgs) -> anyhow::Result<ExitCode> {
    if args.instances.is_empty() {
        anyhow::bail!("no instances: name instance files, or --map M --scen S --agents K");
    }
    let settings = args.solver.settings()?;
    if args
        .instances
        .files
        .iter()
        .filter(|f| f.as_os_str() == "-")
        .count()
        > 1
    {
        return Err(UsageError("`-` (standard input) can be named once".into()).into());
    }
    let separation = args.solver.separation(args.instances.named.separation);
    let named = &args.instances.named;
    let mut tasks = Vec::new();
    let mut bad = 0;
    let mut scenario_task = None;
    for (i, r) in args.instances.load(separation).into_iter().enumerate() {
        match r {
            Ok((inst, id)) => {
                if i == args.instances.files.len() {
                    scenario_task = Some(tasks.len());
                }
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
    // A scenario's lines name its map and scenario, as a batch's do.
    let stems = named
        .map
        .as_deref()
        .zip(named.scen.as_deref())
        .map(|(m, s)| {
            let stem =
                |p: &std::path::Path| p.file_stem().map(|s| s.to_string_lossy().into_owned());
            (stem(m), stem(s))
        });
    let format = args.format.format;
    if let Some(header) = format.header() {
        super::print_stdout(&header)?;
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
    let write_error: Mutex<Option<std::io::Error>> = Mutex::new(None);
    execute(
        tasks,
        args.solver.threads,
        args.parallel.parallel,
        |task, mut r| {
            if scenario_task.is_some_and(|k| task.key == k.to_string())
                && let Some((map, scen)) = &stems
            {
                r.map = map.clone();
                r.scen = scen.clone();
            }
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
                if let Err(e) = out
                    .write_all(format.line(&r).as_bytes())
                    .and_then(|_| out.flush())
                {
                    // A closed stdout (`| head`) ends the command quietly; any other write
                    // error (a full disk) is the command's failure.
                    if e.kind() != std::io::ErrorKind::BrokenPipe {
                        write_error.lock().get_or_insert(e);
                    }
                    return false;
                }
            }
            true
        },
    )?;
    if let Some(e) = write_error.into_inner() {
        return Err(anyhow::Error::new(e).context("cannot write a result line to stdout"));
    }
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
