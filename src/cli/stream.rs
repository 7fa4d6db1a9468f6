//! `marrt stream`: instances as JSON lines on stdin, result lines in input order on stdout.

use std::process::ExitCode;

use clap::Args;

use super::args::{FormatArgs, ParallelArgs, SolverArgs, parse_separation};
use marrt::engine::stream::{StreamOptions, run_stream};

/// Arguments of `marrt stream`.
#[derive(Args, Debug)]
pub struct StreamArgs {
    /// The settings of every line; a line's own `algorithm`, `time_limit_ms` and `seed`
    /// override them.
    #[command(flatten)]
    pub solver: SolverArgs,
    /// How to spend the threads (`auto` is `instances`: a stream's length is not known).
    #[command(flatten)]
    pub parallel: ParallelArgs,
    /// Override every instance's separation.
    #[arg(long, value_name = "D", value_parser = parse_separation)]
    pub separation: Option<f64>,
    /// Lines read ahead of the output, at most (0: four per thread).
    #[arg(long, default_value_t = 0)]
    pub in_flight: usize,
    /// How the results are printed.
    #[command(flatten)]
    pub format: FormatArgs,
}

/// Streams stdin to stdout; a bad line is an error line, never the end of the stream.
pub fn run(args: StreamArgs) -> anyhow::Result<ExitCode> {
    let settings = args.solver.settings()?;
    let mut opts = StreamOptions::new(&args.solver.algorithm, settings);
    opts.separation = args.solver.separation(args.separation);
    opts.format = args.format.format;
    opts.threads = args.solver.threads;
    opts.parallel = args.parallel.parallel;
    opts.in_flight = args.in_flight;
    let stdin = std::io::BufReader::with_capacity(1 << 16, std::io::stdin());
    // Unbuffered by us: every line is flushed as it is written anyway.
    let summary = run_stream(stdin, std::io::stdout().lock(), &opts);
    if let Some(e) = &summary.write_error {
        anyhow::bail!(
            "cannot write a result line to stdout: {e} ({} written before)",
            plural(summary.lines, "line")
        );
    }
    if summary.output_closed {
        // A closed stdout (`| head`) ends the stream quietly; in-flight solves are abandoned.
        return Ok(ExitCode::SUCCESS);
    }
    if summary.errors > 0 {
        eprintln!(
            "marrt stream: {}, {} of them {}",
            plural(summary.lines, "line"),
            summary.errors,
            if summary.errors == 1 {
                "an error"
            } else {
                "errors"
            }
        );
        // Each bad line had its error line and the stream went on; the exit says it happened.
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}

/// `1 line`, `2 lines`.
pub fn plural(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}
