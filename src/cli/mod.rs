//! The command line: clap definitions and one module per subcommand.
//!
//! The binary is a thin layer. Every subcommand parses its arguments into the
//! library's types ([`marrt::Settings`], instances) and calls the library; what it adds is
//! only the edge's concerns — files, exit codes, messages a person reads.

pub mod algorithms;
pub mod args;
pub mod batch;
pub mod completions;
pub mod experiment;
pub mod export;
pub mod generate;
pub mod render;
pub mod report;
pub mod run;
pub mod solve;
pub mod stream;
pub mod validate;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// The exit codes of the commands that solve (`solve`, `stream`, `batch`, `run`,
/// `experiment`), as their `--help` states them: a string literal, for `concat!`.
macro_rules! exit_status {
    () => {
        "Exit status:\n  \
        0  every task ran: `solved`, `timeout` and `infeasible` are answers\n  \
        1  a task ended in `error` (its line says why: an unreadable instance, a missing map, \
        a solver failure), or a file could not be read or written\n  \
        2  a usage or settings error: a bad flag, an unknown algorithm, a parameter or setting \
        the solver refuses (in a job file too); nothing was solved or written\n  \
        130, 143  interrupted by SIGINT or SIGTERM: the lines written are whole"
    };
}

/// marrt — cooperative pathfinding with Multi-agent RRT* and its baselines.
///
/// Finds collision-free, separated paths for a team of agents on a grid at the lowest total
/// cost (README, "The problem"). Results are JSON lines, one per solve.
#[derive(Parser, Debug)]
#[command(
    name = "marrt",
    version,
    about,
    long_about = None,
    propagate_version = true,
    after_help = concat!(
        exit_status!(),
        "\n\nThe other commands exit 0 when done, 1 on an error (an unreadable file, an output \
        that cannot be written, an invalid plan for `validate`), 2 on a usage error."
    )
)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Solve instance files (or a Moving AI scenario) and print one result line each.
    #[command(after_help = concat!(
        "Examples:\n  marrt solve data/examples/swap.json --algorithm ja\n  \
        marrt solve --map data/movingai/random-32-32-20/random-32-32-20.map \\\n    \
        --scen data/movingai/random-32-32-20/random-32-32-20-even-1.scen --agents 5 \\\n    \
        --separation 0.5 --algorithm ismarrt --time-limit 1s\n\n",
        exit_status!()
    ))]
    Solve(solve::SolveArgs),
    /// Solve instances read as JSON lines on stdin; results in input order on stdout.
    #[command(after_help = concat!(
        "Example:\n  marrt gen --paper --per-cell 1 --jsonl | marrt stream --algorithm ismarrt\n\n",
        exit_status!()
    ))]
    Stream(stream::StreamArgs),
    /// Solve every instance file under directories into a JSON-lines file, resumably.
    #[command(after_help = concat!(
        "Examples:\n  marrt batch instances/ --out results.jsonl --resume\n  \
        marrt batch mapf-benchmark/ --agents 10..100:10 --stop-at-failure --classic \\\n    \
        --format csv --out results.csv   (the Moving AI download: mapf-map/, scen-random/)\n\n",
        exit_status!()
    ))]
    Batch(batch::BatchArgs),
    /// Run an experiment job file: instance sources × solver configurations.
    #[command(after_help = concat!(
        "Example:\n  marrt run data/jobs/example.json\n\n",
        exit_status!()
    ))]
    Run(run::RunArgs),
    /// Generate the paper's instance set (docs/guide.md, "Re-running the paper's experiment")
    /// or a variant of it, or a random Moving AI scenario of any size on a map (`--map`).
    #[command(
        after_help = "Examples:\n  marrt gen --paper --per-cell 4 --seed 1 --out instances/\n  \
        marrt gen --sizes 10,20 --agents 2,4 --per-cell 3 --out small/\n  \
        marrt gen --map data/movingai/random-32-32-20/random-32-32-20.map --agents 100 --seed 1 --out r100.scen"
    )]
    Gen(generate::GenArgs),
    /// Check result lines against an instance: paths, separation and reported costs, each
    /// line at the separation and objective it records.
    #[command(
        after_help = "Examples:\n  marrt validate instance.json results.jsonl\n  \
        marrt validate instances/ results.jsonl   (matches each line to its instance by name)\n  \
        marrt solve ... | marrt validate --map M.map --scen S.scen --agents 50 -\n\n\
        Exit status: 0 when some line was judged and none is invalid, disagrees with its \
        instance or is an `error` line (timeouts are answers); 1 otherwise; 2 for a usage error."
    )]
    Validate(validate::ValidateArgs),
    /// Re-run the paper's experiment and write its report.
    #[command(after_help = concat!(
        "Examples:\n  marrt experiment                 (quick: 50 instances, 1 s each, into experiment/)\n  \
        marrt experiment --scale paper --shard 0/4 --out exp-0   (machine 1 of 4)\n  \
        marrt report exp-*/results.jsonl --out paper-report/     (then, all shards together)\n\n",
        exit_status!()
    ))]
    Experiment(experiment::ExperimentArgs),
    /// Write the report (tables and figures) from result files and other solvers' output:
    /// per Moving AI map and agent count for Moving AI runs, the paper's tables for the rest.
    #[command(
        after_help = "Examples:\n  marrt report experiment/results.jsonl --out report/\n  \
        marrt report marrt.jsonl lacam3-out/*.txt --instances data/movingai --csv summary.csv"
    )]
    Report(report::ReportArgs),
    /// Draw one solution as an animated SVG: map, starts, goals and every agent's path.
    #[command(
        after_help = "Examples:\n  marrt render instance.json result.jsonl --out plan.svg\n  \
        marrt render --map M.map --scen S.scen --agents 20 results.jsonl --out plan.svg"
    )]
    Render(render::RenderArgs),
    /// Write one solution as a plan file for the MAPF tools (lacam's output format, which
    /// mapf-visualizer draws); `marrt validate` reads such files back.
    #[command(
        after_help = "Example:\n  marrt export instance.json result.jsonl --out plan.txt\n  \
        mapf-visualizer map.map plan.txt"
    )]
    Export(export::ExportArgs),
    /// List the algorithms: what each does, its objectives and its `-P` parameters.
    #[command(after_help = "Examples:\n  marrt algorithms\n  marrt algorithms ismarrt")]
    Algorithms(algorithms::AlgorithmsArgs),
    /// Print a shell's completion script (bash, zsh or fish) for every subcommand and flag.
    #[command(after_help = "Examples:\n  source <(marrt completions bash)\n  \
        marrt completions zsh > ~/.zfunc/_marrt\n  \
        marrt completions fish > ~/.config/fish/completions/marrt.fish")]
    Completions(completions::CompletionsArgs),
}

/// Runs the command line and returns the process's exit code.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    if matches!(
        cli.command,
        Command::Batch(_) | Command::Run(_) | Command::Experiment(_) | Command::Solve(_)
    ) {
        catch_interrupts();
    }
    let outcome = match cli.command {
        Command::Solve(a) => solve::run(a),
        Command::Gen(a) => generate::run(a),
        Command::Validate(a) => validate::run(a),
        Command::Stream(a) => stream::run(a),
        Command::Batch(a) => batch::run(a),
        Command::Run(a) => run::run(a),
        Command::Experiment(a) => experiment::run(a),
        Command::Report(a) => report::run(a),
        Command::Render(a) => render::run(a),
        Command::Export(a) => export::run(a),
        Command::Algorithms(a) => algorithms::run(a),
        Command::Completions(a) => completions::run(a),
    };
    match outcome {
        Ok(code) => code,
        Err(e) => {
            eprintln!("marrt: error: {e:#}");
            if is_usage_error(&e) {
                USAGE_ERROR.into()
            } else {
                ExitCode::FAILURE
            }
        }
    }
}

/// The exit code of a usage or settings error, as clap's own usage errors have it.
pub const USAGE_ERROR: u8 = 2;

/// A flag's value a subcommand refuses itself (clap refuses the malformed ones): a usage
/// error, exit 2.
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// Whether `e` is a refusal of what the user asked for, before anything ran: settings a
/// solver refuses (a [`marrt::SolveError`], from the one settings builder), a job file's
/// configuration it refuses, or a [`UsageError`].
fn is_usage_error(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.is::<marrt::SolveError>()
            || c.is::<UsageError>()
            || matches!(
                c.downcast_ref::<marrt::engine::EngineError>(),
                Some(marrt::engine::EngineError::Settings(_))
            )
    })
}

/// On SIGINT or SIGTERM, stops the solves in flight and starts no more (the engine drops
/// their results, so the output holds only whole, finished lines and `--resume` completes
/// the rest); a second signal ends the process at once. If the handler cannot be installed
/// the default (immediate exit) stays, which loses nothing either.
fn catch_interrupts() {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
        return;
    };
    std::thread::spawn(move || {
        for sig in signals.forever() {
            if marrt::engine::interrupted().is_some() {
                std::process::exit(128 + sig);
            }
            eprintln!("marrt: interrupted: stopping the solves in flight (again to quit at once)");
            marrt::engine::interrupt(sig);
        }
    });
}

/// The exit code of a run that was interrupted (`128 + signal`: 130 for SIGINT, 143 for
/// SIGTERM), after saying what became of it (`then`: how to finish it).
pub fn interrupted_exit(what: &str, then: &str) -> Option<ExitCode> {
    let sig = marrt::engine::interrupted()?;
    eprintln!("marrt {what}: interrupted; {then}");
    Some(ExitCode::from((128 + sig).clamp(0, 255) as u8))
}

/// The exit code of a batch that ran to its end: 1 when any of this run's tasks ended in
/// `error` (an unreadable instance, a missing map, a solver failure), said on stderr; else
/// 0 — `timeout` and `infeasible` are answers.
pub fn batch_exit(what: &str, s: &marrt::engine::BatchSummary) -> ExitCode {
    if s.error == 0 {
        return ExitCode::SUCCESS;
    }
    eprintln!(
        "marrt {what}: {} ended in error (their lines say why): exit 1",
        stream::plural(s.error, "task")
    );
    ExitCode::FAILURE
}

/// Says on stderr how many ladder rungs were left out for asking more agents than their
/// scenario has.
pub fn note_rungs_above_size(what: &str, n: usize) {
    if n > 0 {
        eprintln!(
            "marrt {what}: left out {} above their scenario's number of agents",
            stream::plural(n, "agent count")
        );
    }
}

/// Prints a batch's summary line on stderr: the one summary of `batch`, `run` and `experiment`.
pub fn print_summary(what: &str, out: &std::path::Path, s: &marrt::engine::BatchSummary) {
    eprintln!("marrt {what}: {}", s.describe(out));
}

/// Prints a written report: its table on stdout, its warnings and the files on stderr (the
/// report of `marrt report` and `marrt experiment`).
pub fn print_report(
    analysis: &marrt::report::Analysis,
    out: &std::path::Path,
) -> anyhow::Result<()> {
    let table = marrt::report::table::terminal(&analysis.summary);
    print_stdout(&format!("{table}\n"))?;
    for w in &analysis.summary.warnings {
        eprintln!("marrt report: WARNING: {w}");
    }
    let files: Vec<String> = marrt::report::REPORT_FILES
        .iter()
        .map(|f| out.join(f).display().to_string())
        .collect();
    eprintln!("marrt report: wrote {}", files.join(", "));
    Ok(())
}

/// Writes `text` to stdout. A closed stdout (`marrt algorithms | head`) is not an error — the
/// reader has what it wanted — so the command ends quietly instead of panicking as `print!`
/// does; any other write error is reported.
pub fn print_stdout(text: &str) -> anyhow::Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(anyhow::Error::new(e).context("cannot write to stdout"))
        }
        _ => Ok(()),
    }
}
