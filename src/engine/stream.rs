//! `marrt stream`: instances as JSON lines in, result lines out, in input order.
//!
//! It is three stages joined by bounded channels — one reader, a pool of workers
//! that parse and solve, and the caller's thread that puts results back in input order and
//! writes each as soon as it and all before it are done. The reader must take a token before
//! reading a line and the writer gives one back per line written, so at most `in_flight`
//! lines are between the two however long the input is or however slow one line is: memory
//! stays flat. A bad line is answered, never fatal.

use std::collections::BTreeMap;
use std::io::{BufRead, Write};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use crossbeam_channel::{bounded, unbounded};
use serde_json::Value;

use super::{Parallel, Source, Task, resolve_threads, solve_task};
use crate::format::instance_json::{ReadOptions, instance_from_value};
use crate::format::{ResultFormat, SolveResult, Status};
use crate::limits::{BoundedLine, MAX_LINE_BYTES, read_line_bounded};
use crate::solver::{Settings, SettingsBuilder};

/// The per-line fields a stream line may carry besides the instance's own.
pub const LINE_FIELDS: [&str; 5] = ["id", "algorithm", "time_limit_ms", "seed", "params"];

/// How to solve a stream.
#[derive(Clone, Debug)]
pub struct StreamOptions {
    /// The algorithm of lines that name none.
    pub algorithm: String,
    /// The settings of every line (`time_limit_ms`, `seed` and `params` of a line override
    /// them).
    pub settings: Settings,
    /// Overrides every instance's separation.
    pub separation: Option<f64>,
    /// Threads (0 = all cores).
    pub threads: usize,
    /// `Restarts`: one line at a time with all threads; otherwise (`Instances`, `Auto`) one
    /// thread per line, several lines at once — the length of a stream is not known ahead.
    pub parallel: Parallel,
    /// Lines read but not yet written, at most (0: four per worker).
    pub in_flight: usize,
    /// JSON lines, or CSV rows after a header row.
    pub format: ResultFormat,
}

impl StreamOptions {
    /// Solve with `algorithm` and `settings`, all cores, one line per thread.
    pub fn new(algorithm: impl Into<String>, settings: Settings) -> StreamOptions {
        StreamOptions {
            algorithm: algorithm.into(),
            settings,
            separation: None,
            threads: 0,
            parallel: Parallel::Auto,
            in_flight: 0,
            format: ResultFormat::Jsonl,
        }
    }
}

/// What a stream did.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct StreamSummary {
    /// Result lines written.
    pub lines: usize,
    /// Of those, `status: "error"`.
    pub errors: usize,
    /// Whether it stopped early because the output was closed (a broken pipe: the reader
    /// has what it wanted).
    pub output_closed: bool,
    /// The error that stopped it early when the output failed otherwise (a full disk): the
    /// stream's failure, unlike a closed pipe.
    pub write_error: Option<String>,
}

impl StreamSummary {
    /// Records the write error that ended the stream: a closed pipe is the reader leaving,
    /// anything else the stream's failure.
    fn stopped_by(&mut self, e: std::io::Error) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            self.output_closed = true;
        } else {
            self.write_error = Some(e.to_string());
        }
    }
}

/// Writes `text` and flushes it, so a line is out before the next one is waited for.
fn write_flushed(output: &mut impl Write, text: &str) -> std::io::Result<()> {
    output.write_all(text.as_bytes())?;
    output.flush()
}

/// Solves every line of `input`, writing one result line per input line to `output` in
/// input order, each flushed when it and all before it are done. Returns at end of input
/// once every line is written, or as soon as `output` refuses a write (a closed pipe, or
/// another error, which [`StreamSummary::write_error`] holds): then the remaining work is
/// abandoned (its threads end on their own).
pub fn run_stream<R, W>(input: R, mut output: W, opts: &StreamOptions) -> StreamSummary
where
    R: BufRead + Send + 'static,
    W: Write,
{
    let threads = resolve_threads(opts.threads);
    let (workers, solve_threads) = match opts.parallel {
        Parallel::Restarts => (1, threads),
        _ => (threads, 1),
    };
    let in_flight = if opts.in_flight > 0 {
        opts.in_flight
    } else {
        4 * workers
    };
    let (token_tx, token_rx) = bounded::<()>(in_flight);
    for _ in 0..in_flight {
        token_tx
            .send(())
            .expect("the channel has room for every token");
    }
    let (line_tx, line_rx) = bounded::<(usize, Line)>(in_flight);
    let (result_tx, result_rx) = unbounded::<(usize, SolveResult)>();
    let closed = Arc::new(AtomicBool::new(false));

    std::thread::spawn(move || read_lines(input, &token_rx, &line_tx));
    let opts = Arc::new(opts.clone());
    let pool = if solve_threads > 1 {
        rayon::ThreadPoolBuilder::new()
            .num_threads(solve_threads)
            .build()
            .ok()
    } else {
        None
    };
    let pool = pool.map(Arc::new);
    for _ in 0..workers {
        let (rx, tx, opts, closed, pool) = (
            line_rx.clone(),
            result_tx.clone(),
            opts.clone(),
            closed.clone(),
            pool.clone(),
        );
        std::thread::spawn(move || {
            for (seq, (line_no, line)) in rx {
                if closed.load(Ordering::Relaxed) {
                    return;
                }
                let solve = || solve_line(line_no, line, &opts, solve_threads);
                let r = match &pool {
                    Some(p) => p.install(solve),
                    None => solve(),
                };
                if tx.send((seq, r)).is_err() {
                    return;
                }
            }
        });
    }
    drop((line_rx, result_tx));

    let mut summary = StreamSummary::default();
    let format = opts.format;
    if let Some(header) = format.header()
        && let Err(e) = write_flushed(&mut output, &header)
    {
        closed.store(true, Ordering::Relaxed);
        summary.stopped_by(e);
        return summary;
    }
    let mut pending: BTreeMap<usize, SolveResult> = BTreeMap::new();
    let mut next = 0usize;
    for (seq, r) in result_rx {
        pending.insert(seq, r);
        while let Some(r) = pending.remove(&next) {
            if let Err(e) = write_flushed(&mut output, &format.line(&r)) {
                closed.store(true, Ordering::Relaxed);
                summary.stopped_by(e);
                return summary;
            }
            summary.lines += 1;
            summary.errors += usize::from(r.status == Status::Error);
            next += 1;
            // The line has left: the reader may take one more.
            let _ = token_tx.try_send(());
        }
    }
    summary
}

/// An input line: its number (1-based) and its text, or why it could not be read.
type Line = (usize, Result<String, String>);

/// Sends every non-blank input line, numbered in output order, with its input line number.
/// Blank lines (a trailing newline, a spacer) answer nothing and take no token. A line
/// longer than [`MAX_LINE_BYTES`] is read to its end and dropped, in bounded memory, and
/// answered with an error line: the stream goes on.
fn read_lines<R: BufRead>(
    mut input: R,
    tokens: &crossbeam_channel::Receiver<()>,
    lines: &crossbeam_channel::Sender<(usize, Line)>,
) {
    let mut seq = 0;
    for line_no in 1.. {
        let mut too_long = false;
        let (line, last) = match read_line_bounded(&mut input, MAX_LINE_BYTES) {
            Ok(None) => return,
            Ok(Some((BoundedLine::TooLong, _))) => {
                too_long = true;
                let limit = crate::limits::bytes(MAX_LINE_BYTES as u64);
                let msg = format!(
                    "the line is longer than the limit of {limit} (MAX_LINE_BYTES); it is \
                     skipped"
                );
                (Err(msg), false)
            }
            Ok(Some((BoundedLine::Line(mut buf), _))) => {
                if buf.iter().all(u8::is_ascii_whitespace) {
                    continue;
                }
                while buf.last().is_some_and(|&b| b == b'\n' || b == b'\r') {
                    buf.pop();
                }
                let text =
                    String::from_utf8(buf).map_err(|_| "the line is not valid UTF-8".to_string());
                (text, false)
            }
            // An input that fails mid-way is answered for the line it broke on, then ends.
            Err(e) => (Err(format!("cannot read the line: {e}")), true),
        };
        if tokens.recv().is_err() || lines.send((seq, (line_no, line))).is_err() || last {
            return;
        }
        seq += 1;
        // The over-long line is answered before its end is read: an input without end
        // (`/dev/zero`) is reported at once, and then read on in bounded memory.
        if too_long {
            match crate::limits::skip_line(&mut input) {
                Ok((_, true)) => {}
                Ok((_, false)) | Err(_) => return,
            }
        }
    }
}

/// Parses and solves input line `line_no` (1-based); every failure is an error result.
fn solve_line(
    line_no: usize,
    line: Result<String, String>,
    opts: &StreamOptions,
    solve_threads: usize,
) -> SolveResult {
    let src = format!("<stdin> line {line_no}");
    let fail = |name: Option<&str>, algorithm: Option<&str>, seed, msg: String| {
        let name = name.map_or_else(|| format!("line-{line_no}"), str::to_owned);
        let mut r = SolveResult::error(&name, algorithm.unwrap_or(&opts.algorithm), seed, msg);
        r.stats.insert("line".into(), line_no.into());
        r
    };
    let seed0 = opts.settings.seed;
    let text = match line {
        Ok(t) => t,
        Err(msg) => return fail(None, None, seed0, format!("{src}: {msg}")),
    };
    let value: Value = match serde_json::from_str(&text) {
        Ok(v) => v,
        Err(e) => {
            return fail(
                None,
                None,
                seed0,
                format!(
                    "{src}: not a JSON instance object (column {}: {}); expected one object per \
                     line, like {{\"map\": [\"..\"], \"agents\": [{{\"start\": [0, 0], \"goal\": [1, 0]}}]}}",
                    e.column(),
                    crate::format::instance_json::json_problem(&e)
                ),
            );
        }
    };
    let obj = value.as_object();
    let id = obj.and_then(|o| o.get("id")).cloned();
    let name = obj.and_then(|o| o.get("name")).and_then(Value::as_str);
    let algorithm = obj.and_then(|o| o.get("algorithm")).and_then(Value::as_str);
    let seed = obj
        .and_then(|o| o.get("seed"))
        .and_then(Value::as_u64)
        .unwrap_or(seed0);
    let with_id = |mut r: SolveResult| {
        r.id = id.clone();
        r
    };
    let settings = match line_settings(obj, opts, &src) {
        Ok(s) => s,
        Err(msg) => return with_id(fail(name, algorithm, seed, msg)),
    };
    let read = ReadOptions {
        source: src.clone(),
        base_dir: None,
        default_name: format!("line-{line_no}"),
        separation_override: opts.separation,
        extra_fields: LINE_FIELDS.to_vec(),
    };
    let instance = match instance_from_value(&value, &read) {
        Ok(i) => i,
        Err(e) => return with_id(fail(name, algorithm, seed, e.to_string())),
    };
    let mut settings = settings;
    settings.threads = solve_threads;
    let mut task = Task::new(
        Source::instance(instance),
        algorithm.unwrap_or(&opts.algorithm),
        None,
        settings,
    );
    task.id = id.clone();
    let mut r = solve_task(&task);
    r.key = None;
    r
}

/// The settings of one line: the stream's, with the line's `time_limit_ms`, `seed` and
/// `params` applied, built by the [`SettingsBuilder`] for the line's algorithm — so a value
/// the solver refuses is this line's error, before anything is solved.
fn line_settings(
    obj: Option<&serde_json::Map<String, Value>>,
    opts: &StreamOptions,
    src: &str,
) -> Result<Settings, String> {
    let Some(obj) = obj else {
        return Ok(opts.settings.clone()); // Not an object: the instance reader says so.
    };
    let mut b = SettingsBuilder::from(&opts.settings);
    let name = match obj.get("algorithm") {
        Some(v) => v
            .as_str()
            .ok_or_else(|| format!("{src}: algorithm: must be a string"))?,
        None => opts.algorithm.as_str(),
    };
    let solver = crate::algorithms::find(name).map_err(|e| format!("{src}: algorithm: {e}"))?;
    if let Some(v) = obj.get("time_limit_ms") {
        let ms = v.as_f64().ok_or_else(|| {
            format!("{src}: time_limit_ms: must be a number of milliseconds >= 0, got {v}")
        })?;
        b.time_limit = Some(
            crate::units::duration_from_ms(ms).map_err(|e| format!("{src}: time_limit_ms: {e}"))?,
        );
    }
    if let Some(v) = obj.get("seed") {
        b.seed = Some(
            v.as_u64()
                .ok_or_else(|| format!("{src}: seed: must be a whole number >= 0, got {v}"))?,
        );
    }
    if let Some(v) = obj.get("params") {
        let params = v
            .as_object()
            .ok_or_else(|| format!("{src}: params: must be an object of NAME: VALUE"))?;
        for (k, v) in params {
            b.param_value(k, v).map_err(|e| format!("{src}: {e}"))?;
        }
    }
    b.build(solver).map_err(|e| format!("{src}: {e}"))
}
