//! The batch engine: run many solves across cores, write their result lines, lose nothing.
//!
//! Every front end that solves more than one thing (`marrt batch`, `marrt run`,
//! `marrt experiment`, `marrt stream`) reduces its input to a list of [`Task`]s — a lazily
//! loaded instance [`Source`], an algorithm, [`Settings`], a label and a stable `key` — and
//! hands them here. [`run_batch`] then does the rest once for all of them: the shard split
//! ([`Shard`], by a fixed hash of the instance key), `--resume` (skip the keys the output
//! already holds, cut a torn last line), parallelism ([`Parallel`]: many instances at once,
//! or one instance's restarts at once), one whole line appended and flushed per result, and
//! progress on stderr. What a result says depends only on its task, never on thread timing
//! (apart from its timing fields); only the order of lines in the file does.
//!
//! [`stream`] is the same machinery for an unbounded input whose results must come out in
//! input order; [`job`] expands a job file into tasks.
//!
//! ```no_run
//! use marrt::Settings;
//! use marrt::engine::{BatchOptions, Source, Task, run_batch};
//!
//! let settings = Settings { time_limit: std::time::Duration::from_millis(200), ..Settings::default() };
//! let source = Source::file("instances/a.json", None);
//! let tasks = vec![
//!     Task::new(source.clone(), "seq", None, settings.clone()),
//!     Task::new(source, "seq", Some("seq-seed2".into()), Settings { seed: 2, ..settings }),
//! ];
//! let summary = run_batch(tasks, &BatchOptions::new("results.jsonl"))?;
//! println!("{} solved of {}", summary.solved, summary.total);
//! # Ok::<(), marrt::engine::EngineError>(())
//! ```

mod interrupt;
pub mod job;
mod ladder;
mod output;
mod progress;
mod shard;
mod source;
pub mod stream;
mod tasks;

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use parking_lot::Mutex;
use rayon::prelude::*;
use serde_json::Value;

pub use interrupt::{Interrupt, interrupt, interrupted};
pub use ladder::{AgentLadder, MAX_RUNGS};
use output::KeySet;
pub use output::read_results;
pub use progress::Progress;
pub use shard::{Shard, fnv1a64};
pub use source::{
    DOWNLOAD_MAP_DIR, Found, Source, SourceOptions, find_scenario_map, scenario_sources,
    sources_in_dir,
};
pub use tasks::{Config, Seeds, Tasks};

use crate::format::{ResultFormat, SolveResult, Status};
use crate::solver::Settings;

/// One solve to do: an instance, a solver configuration, and the identity of the pair.
#[derive(Clone, Debug)]
pub struct Task {
    /// Unique within a run and stable across runs: `--resume` skips a task whose key the
    /// output holds. Written into the result line's `key`.
    pub key: String,
    /// The instance.
    pub source: Source,
    /// The registered solver's name.
    pub algorithm: String,
    /// The configuration's label (job files, experiments), copied into the result line.
    pub label: Option<String>,
    /// The solver settings. `threads` is set by the engine from [`Parallel`].
    pub settings: Settings,
    /// An `id` echoed into the result line.
    pub id: Option<Value>,
    /// For a rung of a scenario's agent ladder: `<ladder key>|<label, or algorithm>|seed=<seed>`,
    /// shared by the scenario's other rungs under the same configuration and seed. Under
    /// [`BatchOptions::stop_at_failure`] the tasks sharing it run in order of their agent
    /// counts, and stop at the first that is not solved.
    pub ladder: Option<String>,
}

impl Task {
    /// A task with the default key `<source key>|<label, or algorithm>|seed=<seed>`.
    pub fn new(
        source: Source,
        algorithm: impl Into<String>,
        label: Option<String>,
        settings: Settings,
    ) -> Task {
        let algorithm = algorithm.into();
        let config = label.as_deref().unwrap_or(&algorithm);
        let key = task_key(source.key(), config, settings.seed);
        let ladder = source
            .agents()
            .map(|_| format!("{}|{config}|seed={}", source.ladder_key(), settings.seed));
        Task {
            key,
            source,
            algorithm,
            label,
            settings,
            id: None,
            ladder,
        }
    }
}

/// A task's default key, `<source key>|<label, or algorithm>|seed=<seed>` ([`Task::new`]).
pub(crate) fn task_key(source: &str, config: &str, seed: u64) -> String {
    format!("{source}|{config}|seed={seed}")
}

/// How to spend the threads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Parallel {
    /// Throughput: many tasks at once, one thread each.
    Instances,
    /// Latency: one task at a time, all threads on its restarts (or portfolio members).
    Restarts,
    /// `Instances` when there are at least as many tasks as threads, else `Restarts`.
    #[default]
    Auto,
}

crate::choice::choices!(Parallel, "a parallel mode", {
    Instances => "instances",
    Restarts => "restarts",
    Auto => "auto",
});

impl Parallel {
    /// The concrete mode for `tasks` tasks on `threads` threads.
    pub fn resolve(self, tasks: usize, threads: usize) -> Parallel {
        match self {
            Parallel::Auto if tasks >= threads => Parallel::Instances,
            Parallel::Auto => Parallel::Restarts,
            p => p,
        }
    }
}

/// The number of threads `threads` means: itself, or all cores for 0.
pub fn resolve_threads(threads: usize) -> usize {
    if threads > 0 {
        threads
    } else {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    }
}

/// How to run a batch.
#[derive(Clone, Debug)]
pub struct BatchOptions {
    /// The results file (JSON lines), appended to; `-` is standard output (not resumable).
    pub out: PathBuf,
    /// Threads (0 = all cores).
    pub threads: usize,
    /// How to spend them.
    pub parallel: Parallel,
    /// Skip the tasks whose key `out` already holds an answer for (and redo those it holds
    /// only error lines for). Without it an existing non-empty `out` is an error.
    pub resume: bool,
    /// When another run holds `out`'s lock, wait for it instead of refusing.
    pub wait: bool,
    /// Run only this share of the tasks.
    pub shard: Option<Shard>,
    /// Progress on stderr.
    pub progress: Progress,
    /// Run each scenario's ladder in order of its agent counts, and skip its larger rungs
    /// after its first that is not solved (`--stop-at-failure`); see [`Task::ladder`].
    pub stop_at_failure: bool,
    /// How result lines are written: JSON lines, or CSV (no `resume` then).
    pub format: ResultFormat,
}

impl BatchOptions {
    /// All cores, `Parallel::Auto`, no resume, no shard, automatic progress.
    pub fn new(out: impl Into<PathBuf>) -> BatchOptions {
        BatchOptions {
            out: out.into(),
            threads: 0,
            parallel: Parallel::Auto,
            resume: false,
            wait: false,
            shard: None,
            progress: Progress::Auto,
            stop_at_failure: false,
            format: ResultFormat::Jsonl,
        }
    }
}

/// What a batch did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BatchSummary {
    /// Tasks in this run's share.
    pub total: usize,
    /// Of those, already in the output (skipped by `--resume`).
    pub skipped: usize,
    /// Of those, not run: rungs above their scenario's first unsolved one
    /// ([`BatchOptions::stop_at_failure`]).
    pub stopped: usize,
    /// Solved in this run.
    pub solved: usize,
    /// Ended without a plan.
    pub timeout: usize,
    /// Proved infeasible.
    pub infeasible: usize,
    /// Error lines (unreadable instance, bad settings, solver failure).
    pub error: usize,
    /// Of those, tasks `--resume` redid because the output held only error lines for them
    /// (those lines were removed first: a key keeps one line).
    pub redone_errors: usize,
    /// Whether `--resume` cut a torn last line off the output.
    pub repaired_torn_line: bool,

    /// The signal that interrupted the run (its unfinished tasks are not in the output).
    pub interrupted: Option<i32>,
    /// Wall-clock time of the run.
    pub elapsed: Duration,
}

impl BatchSummary {
    /// The summary in one line, for a person: `12 tasks, 2 already done; this run: 9 solved,
    /// 1 timeout, 0 infeasible, 0 error in 3.1s -> out.jsonl`.
    pub fn describe(&self, out: &std::path::Path) -> String {
        let skipped = if self.skipped > 0 {
            format!(", {} already done", self.skipped)
        } else {
            String::new()
        };
        let redone = if self.redone_errors > 0 {
            format!(
                ", {} redone whose old lines were errors (those lines removed)",
                self.redone_errors
            )
        } else {
            String::new()
        };
        let stopped = if self.stopped > 0 {
            format!(
                ", {} skipped after their scenario's first unsolved rung",
                self.stopped
            )
        } else {
            String::new()
        };
        let torn = if self.repaired_torn_line {
            " (cut a torn last line left by an interrupted run)"
        } else {
            ""
        };
        format!(
            "{} tasks{skipped}{redone}; this run: {} solved, {} timeout, {} infeasible, {} error{stopped} in {:.1}s -> {}{torn}",
            self.total,
            self.solved,
            self.timeout,
            self.infeasible,
            self.error,
            self.elapsed.as_secs_f64(),
            out.display()
        )
    }
}

/// Why a batch could not run (a bad task never stops it: it becomes an error line).
#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    /// A file could not be read, created or written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// The output exists and `resume` is off.
    #[error(
        "{}: already holds results; pass --resume to finish that run, or remove the file",
        .0.display()
    )]
    OutputExists(PathBuf),
    /// A line of an existing output is not a result line.
    #[error("{}:{line}: not a result line: {message}", path.display())]
    BadOutput {
        /// The file.
        path: PathBuf,
        /// The line (1-based).
        line: usize,
        /// Why.
        message: String,
    },
    /// Two tasks share a key.
    #[error("two tasks have the key `{0}` ({hint})", hint = duplicate_hint(.0))]
    DuplicateKey(String),
    /// Another run holds the output's lock.
    #[error(
        "{}: another marrt run is writing it (it holds the file's lock); wait for that run, \
         pass --wait to wait for it, or write to another file",
        .0.display()
    )]
    Locked(PathBuf),
    /// The output is a pipe its reader closed (`--out -` into `head`): the run stops
    /// starting tasks; the command line ends quietly, as a closed pipe ends `stream`.
    #[error("{}: the reader closed the pipe", .0.display())]
    OutputClosed(PathBuf),
    /// Invalid input to the engine (a bad job file, bad options).
    #[error("{0}")]
    Invalid(String),
    /// Settings a solver refuses (a job file's configuration with a parameter value its
    /// solver does not accept, say): a usage error, found before anything runs.
    #[error("{0}")]
    Settings(String),
}

/// A file's identity, device and inode (`None` where the platform has none): what tells a
/// directory visited twice (a symlink loop) and a results file renamed over by another run.
pub(crate) fn file_identity(m: &std::fs::Metadata) -> Option<(u64, u64)> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        Some((m.dev(), m.ino()))
    }
    #[cfg(not(unix))]
    {
        let _ = m;
        None
    }
}

/// What to do about two tasks with one key, `<instance>|<label>|seed=<seed>`: the same
/// instance under the same configuration and seed twice. Configurations' labels are checked
/// distinct where a job is read, so it is most often an instance named twice.
fn duplicate_hint(key: &str) -> String {
    let instance = key.split('|').next().unwrap_or(key);
    format!(
        "the instance `{instance}` is named twice with the same configuration and seed: name \
         each instance file once (not a file and a directory holding it), and give each \
         configuration a distinct label"
    )
}

/// Solves one task: loads its instance (once per source), looks up its solver, solves, and
/// stamps the result with the task's key, label and id. Never fails: an unreadable instance
/// or unknown algorithm is an error line naming the file or the name.
pub fn solve_task(task: &Task) -> SolveResult {
    solve_task_with_cancel(task, Arc::new(AtomicBool::new(false)))
}

/// [`solve_task`] with an external cancel flag.
fn solve_task_with_cancel(task: &Task, cancel: Arc<AtomicBool>) -> SolveResult {
    let s = &task.settings;
    // The clock starts before the instance is loaded: loading counts against the limit.
    let start = Instant::now();
    // Loading polls the deadline and the cancel flag: a map that takes longer to read than
    // the limit is a timeout on time, and a signal does not wait for it.
    let stop = || cancel.load(Ordering::Relaxed) || start.elapsed() >= s.time_limit;
    let mut r = match task.source.problem_until(crate::model::Halt::new(&stop)) {
        Err(msg) => SolveResult::error(task.source.fallback_name(), &task.algorithm, s.seed, msg),
        Ok(None) => {
            let mut r = SolveResult::new(task.source.fallback_name(), &task.algorithm, s.seed);
            r.stats = s.to_stats();
            r.time_ms = crate::units::millis(start.elapsed());
            r
        }
        Ok(Some(problem)) => match crate::algorithms::find(&task.algorithm) {
            Ok(solver) => crate::solver::solve_from(&problem, solver, s, cancel, start),
            Err(e) => SolveResult::error(
                problem.instance().name(),
                &task.algorithm,
                s.seed,
                e.to_string(),
            ),
        },
    };
    r.key = Some(task.key.clone());
    r.label = task.label.clone();
    if let Some((map, scen)) = task.source.scenario_names() {
        r.map = map;
        r.scen = Some(scen);
    }
    r.id = task.id.clone().or_else(|| task.source.file_id());
    r
}

/// Runs `tasks` on a pool of `threads` threads as `parallel` says, calling `on_result` with
/// each result as it is done (from worker threads, in completion order). When `on_result`
/// returns `false`, no further task is started. Tasks are started in list order. After an
/// [`interrupt`], in-flight solves are cancelled, their results dropped, and no task starts.
pub fn execute<F>(
    tasks: Vec<Task>,
    threads: usize,
    parallel: Parallel,
    on_result: F,
) -> Result<(), EngineError>
where
    F: Fn(&Task, SolveResult) -> bool + Sync,
{
    execute_with(tasks, threads, parallel, Interrupt::process(), on_result)
}

/// [`execute`] under `interrupt` instead of the process's: once it is raised, in-flight solves
/// are cancelled, their results dropped, and no task starts. A caller that goes on after an
/// interrupt (a Python session after Ctrl-C) passes a fresh one per run.
pub fn execute_with<F>(
    tasks: Vec<Task>,
    threads: usize,
    parallel: Parallel,
    interrupt: &Interrupt,
    on_result: F,
) -> Result<(), EngineError>
where
    F: Fn(&Task, SolveResult) -> bool + Sync,
{
    let count = tasks.len();
    execute_iter(
        tasks.into_iter(),
        count,
        threads,
        parallel,
        interrupt,
        on_result,
    )
}

/// [`execute_with`] for `count` tasks taken from `tasks` as workers are free, so a generated
/// list is never held whole ([`Tasks::product`]).
fn execute_iter<I, F>(
    tasks: I,
    count: usize,
    threads: usize,
    parallel: Parallel,
    interrupt: &Interrupt,
    on_result: F,
) -> Result<(), EngineError>
where
    I: Iterator<Item = Task> + Send,
    F: Fn(&Task, SolveResult) -> bool + Sync,
{
    let run = Runner::new(interrupt, on_result);
    // Once nothing more is to start, no more tasks are made either.
    let tasks = tasks.take_while(|_| !run.stopped());
    on_pool(tasks, count, threads, parallel, |t, n| {
        run.one(t, n);
    })
}

/// [`execute`] for chains of tasks: each chain's tasks run one after another, in order, on
/// one worker (chains run in parallel, started in list order); with `stop_at_failure` a chain
/// ends at its first result that is not `solved`. Returns how many tasks were so left out
/// (`on_stopped` hears of each chain's count as it happens).
pub fn execute_chains<F, G>(
    chains: Vec<Vec<Task>>,
    threads: usize,
    parallel: Parallel,
    stop_at_failure: bool,
    on_result: F,
    on_stopped: G,
) -> Result<usize, EngineError>
where
    F: Fn(&Task, SolveResult) -> bool + Sync,
    G: Fn(usize) + Sync,
{
    let count = chains.len();
    let run = Runner::new(Interrupt::process(), on_result);
    let stopped = std::sync::atomic::AtomicUsize::new(0);
    on_pool(chains.into_iter(), count, threads, parallel, |chain, n| {
        let len = chain.len();
        for (i, t) in chain.into_iter().enumerate() {
            match run.one(t, n) {
                Some(Status::Solved) => {}
                Some(_) if stop_at_failure => {
                    let rest = len - i - 1;
                    if rest > 0 {
                        stopped.fetch_add(rest, Ordering::Relaxed);
                        on_stopped(rest);
                    }
                    return;
                }
                Some(_) => {}
                None => return,
            }
        }
    })?;
    Ok(stopped.into_inner())
}

/// Solves single tasks for [`execute_with`] and [`execute_chains`], and stops starting them
/// when the consumer says so or on an interrupt.
struct Runner<'a, F> {
    interrupt: &'a Interrupt,
    on_result: F,
    stop: AtomicBool,
}

impl<'a, F: Fn(&Task, SolveResult) -> bool + Sync> Runner<'a, F> {
    fn new(interrupt: &'a Interrupt, on_result: F) -> Runner<'a, F> {
        Runner {
            interrupt,
            on_result,
            stop: AtomicBool::new(false),
        }
    }

    /// Whether no further task is to start: the consumer said so, or an interrupt came.
    fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed) || self.interrupt.signal().is_some()
    }

    /// Solves `task` on `threads` threads and hands its result on; the result's status, or
    /// `None` when it was not run or its result was dropped (stopped, interrupted).
    fn one(&self, mut task: Task, threads: usize) -> Option<Status> {
        if self.stopped() {
            return None;
        }
        task.settings.threads = threads;
        let flight = self.interrupt.register();
        let r = solve_task_with_cancel(&task, flight.flag.clone());
        drop(flight);
        if self.interrupt.signal().is_some() {
            return None;
        }
        let status = r.status;
        if !(self.on_result)(&task, r) {
            self.stop.store(true, Ordering::Relaxed);
            return None;
        }
        // `task` drops here: its source's problem is freed once no later task shares it.
        Some(status)
    }
}

/// Runs `work(item, solve_threads)` for every item on a pool of `threads` threads: in
/// parallel (one thread each) or one at a time with all threads, as `parallel` resolves for
/// `count` items.
fn on_pool<I, W>(
    items: I,
    count: usize,
    threads: usize,
    parallel: Parallel,
    work: W,
) -> Result<(), EngineError>
where
    I: Iterator + Send,
    I::Item: Send,
    W: Fn(I::Item, usize) + Sync,
{
    let threads = resolve_threads(threads);
    let mode = parallel.resolve(count, threads);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| EngineError::Invalid(format!("cannot start {threads} threads: {e}")))?;
    pool.install(|| match mode {
        // `par_bridge` hands items out in list order, one at a time, to whichever worker is
        // free: a killed run has done a prefix (plus the in-flight ones), and tasks sharing a
        // source run close together while its problem is cached.
        Parallel::Instances => items.par_bridge().for_each(|t| work(t, 1)),
        _ => items.for_each(|t| work(t, threads)),
    });
    Ok(())
}

/// Runs a batch: the shard's tasks not yet in `opts.out`, in parallel, each result appended
/// to `opts.out` as one flushed line (see the module docs). A killed run loses at most the
/// tasks in flight; rerunning with `resume` finishes it with no duplicates. The tasks are
/// taken one at a time as workers are free: a [`Tasks::product`] is never held whole (a
/// `stop_at_failure` run groups its ladders first, and so holds them).
pub fn run_batch(
    tasks: impl Into<Tasks>,
    opts: &BatchOptions,
) -> Result<BatchSummary, EngineError> {
    let start = Instant::now();
    if opts.format == ResultFormat::Csv && opts.resume {
        return Err(EngineError::Invalid(
            "--resume reads the keys of JSON lines, which a CSV has not: write JSON lines to \
             resume, and CSV in one go"
                .into(),
        ));
    }
    let tasks: Tasks = tasks.into();
    tasks.check_distinct_keys()?;
    let tasks = match opts.shard {
        Some(s) => tasks.shard(s),
        None => tasks,
    };
    let total = tasks.len();
    let opened = output::open_output(&opts.out, opts.resume, opts.wait)?;
    let writer = opened.writer.with_format(opts.format)?;
    let (done, errors) = (opened.done, opened.errors);
    let (plan, already, stopped_before, redo) = if opts.stop_at_failure {
        // A stopped ladder stays stopped: the rungs whose lines are answers but not plans.
        // (Error lines are not answers: they are redone.)
        let failed = if done.is_empty() {
            KeySet::default()
        } else {
            unsolved_keys(&opts.out)?
        };
        let c = ladder::chains(tasks.into_iter().collect(), &done, &failed);
        let mut redo = KeySet::default();
        for t in c.chains.iter().flatten() {
            if errors.contains(&t.key) {
                redo.insert(&t.key);
            }
        }
        let (already, stopped) = (c.done, c.stopped);
        (Todo::Chains(c.chains), already, stopped, redo)
    } else {
        // One pass over the keys (none for a new output) counts what is done and finds the
        // error lines to redo; the tasks themselves are made only as they run.
        let (mut already, mut redo) = (0, KeySet::default());
        if !(done.is_empty() && errors.is_empty()) {
            for k in tasks.keys() {
                if done.contains(&k) {
                    already += 1;
                } else if errors.contains(&k) {
                    redo.insert(&k);
                }
            }
        }
        (Todo::Tasks(tasks, done), already, 0, redo)
    };
    drop(errors);
    if !redo.is_empty() {
        writer.drop_error_lines(&redo)?;
    }
    let todo = total - already - stopped_before;
    let mode = if todo == 0 {
        Progress::Off
    } else {
        opts.progress
    };
    let reporter = progress::Reporter::start(mode, todo, already);
    let counts = reporter.counts.clone();
    let failure: Mutex<Option<EngineError>> = Mutex::new(None);
    let on_result = |_: &Task, r: SolveResult| match writer.write(&r) {
        Ok(()) => {
            counts.record(r.status);
            true
        }
        Err(e) => {
            failure.lock().get_or_insert(e);
            false
        }
    };
    let stopped = match plan {
        Todo::Chains(chains) => {
            execute_chains(chains, opts.threads, opts.parallel, true, on_result, |n| {
                counts.record_stopped(n)
            })?
        }
        Todo::Tasks(tasks, done) => {
            let todo_tasks = tasks.into_iter().filter(|t| !done.contains(&t.key));
            execute_iter(
                todo_tasks,
                todo,
                opts.threads,
                opts.parallel,
                Interrupt::process(),
                on_result,
            )
            .map(|()| 0)?
        }
    };
    reporter.finish();
    if let Some(e) = failure.into_inner() {
        return Err(e);
    }
    Ok(BatchSummary {
        total,
        skipped: already,
        stopped: stopped_before + stopped,
        solved: counts.get(Status::Solved),
        timeout: counts.get(Status::Timeout),
        infeasible: counts.get(Status::Infeasible),
        error: counts.get(Status::Error),
        redone_errors: redo.len(),
        repaired_torn_line: opened.torn,
        interrupted: interrupted(),
        elapsed: start.elapsed(),
    })
}

/// What a batch has to run: its tasks less those `done`, or its ladders' chains.
enum Todo {
    Tasks(Tasks, KeySet),
    Chains(Vec<Vec<Task>>),
}

/// The keys of the lines of `out` that are answers but not plans (`timeout`, `infeasible`):
/// where an earlier run's ladders stopped.
fn unsolved_keys(out: &std::path::Path) -> Result<KeySet, EngineError> {
    let mut keys = KeySet::default();
    for r in read_results(out)? {
        if let Some(k) = r
            .key
            .filter(|_| !matches!(r.status, Status::Solved | Status::Error))
        {
            keys.insert(&k);
        }
    }
    Ok(keys)
}
