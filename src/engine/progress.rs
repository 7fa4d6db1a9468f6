//! The progress line of a batch on stderr: count, rate, ETA, and how many are solved so far.
//!
//! Workers only bump atomic counters; one reporter thread reads them on a clock
//! and draws. On a terminal it redraws one line in place several times a second; otherwise
//! (a log file, a Slurm job) it prints a plain line every few seconds, so logs stay short.
//! Nothing the workers do waits on the display.

use std::io::{IsTerminal, Write};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crossbeam_channel::{Receiver, RecvTimeoutError, Sender, bounded};

use crate::format::Status;

/// Whether and how to report progress on stderr.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Progress {
    /// A redrawn line on a terminal, a plain line every few seconds otherwise.
    #[default]
    Auto,
    /// A plain line every few seconds, even on a terminal.
    Plain,
    /// Nothing.
    Off,
}
crate::choice::choices!(Progress, "a progress mode", { Auto => "auto", Plain => "plain", Off => "off" });

/// The counters workers bump.
#[derive(Default)]
pub(crate) struct Counts {
    done: AtomicUsize,
    by_status: [AtomicUsize; 4],
}

impl Counts {
    pub(crate) fn record(&self, status: Status) {
        let i = status_index(status);
        self.by_status[i].fetch_add(1, Ordering::Relaxed);
        self.done.fetch_add(1, Ordering::Relaxed);
    }

    /// Counts `n` tasks as done without a result (skipped by `--stop-at-failure`).
    pub(crate) fn record_stopped(&self, n: usize) {
        self.done.fetch_add(n, Ordering::Relaxed);
    }

    pub(crate) fn get(&self, status: Status) -> usize {
        self.by_status[status_index(status)].load(Ordering::Relaxed)
    }
}

fn status_index(s: Status) -> usize {
    match s {
        Status::Solved => 0,
        Status::Timeout => 1,
        Status::Infeasible => 2,
        Status::Error => 3,
    }
}

/// A running reporter; [`Reporter::finish`] draws the last line and stops it.
pub(crate) struct Reporter {
    pub(crate) counts: Arc<Counts>,
    stop: Option<Sender<()>>,
    thread: Option<JoinHandle<()>>,
}

impl Reporter {
    /// Starts reporting on `total` tasks (`skipped` more were done by an earlier run).
    pub(crate) fn start(mode: Progress, total: usize, skipped: usize) -> Reporter {
        let counts = Arc::new(Counts::default());
        let tty = std::io::stderr().is_terminal();
        let (interval, redraw) = match mode {
            Progress::Off => {
                return Reporter {
                    counts,
                    stop: None,
                    thread: None,
                };
            }
            Progress::Auto if tty => (Duration::from_millis(250), true),
            _ => (Duration::from_secs(5), false),
        };
        let (tx, rx) = bounded::<()>(0);
        let c = counts.clone();
        let thread = std::thread::spawn(move || report(rx, &c, total, skipped, interval, redraw));
        Reporter {
            counts,
            stop: Some(tx),
            thread: Some(thread),
        }
    }

    /// Stops the reporter after one last line.
    pub(crate) fn finish(mut self) {
        self.stop_thread();
    }

    fn stop_thread(&mut self) {
        drop(self.stop.take());
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for Reporter {
    fn drop(&mut self) {
        self.stop_thread();
    }
}

fn report(
    stop: Receiver<()>,
    c: &Counts,
    total: usize,
    skipped: usize,
    interval: Duration,
    redraw: bool,
) {
    let start = Instant::now();
    loop {
        let last = matches!(
            stop.recv_timeout(interval),
            Err(RecvTimeoutError::Disconnected) | Ok(())
        );
        let line = progress_line(c, total, skipped, start.elapsed());
        let mut err = std::io::stderr().lock();
        let _ = if redraw {
            write!(err, "\r\x1b[2K{line}{}", if last { "\n" } else { "" })
        } else {
            writeln!(err, "{line}")
        };
        let _ = err.flush();
        if last {
            return;
        }
    }
}

/// `[ 120/1000] 12.0/s ETA 1m13s | solved 100 timeout 15 infeasible 3 error 2`.
fn progress_line(c: &Counts, total: usize, skipped: usize, elapsed: Duration) -> String {
    let done = c.done.load(Ordering::Relaxed);
    let secs = elapsed.as_secs_f64();
    let rate = if secs > 0.0 { done as f64 / secs } else { 0.0 };
    let eta = if done == 0 {
        "?".to_string()
    } else {
        fmt_secs((total - done.min(total)) as f64 / rate)
    };
    let skip = if skipped > 0 {
        format!(" (+{skipped} done before)")
    } else {
        String::new()
    };
    let w = total.to_string().len();
    format!(
        "marrt: [{done:>w$}/{total}]{skip} {rate:.1}/s, {} elapsed, ETA {eta} | solved {} timeout {} infeasible {} error {}",
        fmt_secs(secs),
        c.get(Status::Solved),
        c.get(Status::Timeout),
        c.get(Status::Infeasible),
        c.get(Status::Error),
    )
}

fn fmt_secs(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    match s {
        0..60 => format!("{s}s"),
        60..3600 => format!("{}m{:02}s", s / 60, s % 60),
        _ => format!("{}h{:02}m", s / 3600, (s % 3600) / 60),
    }
}
