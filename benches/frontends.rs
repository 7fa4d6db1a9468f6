//! Benchmarks of the front ends: batch throughput on 1 vs 2 threads, and stream overhead per
//! line.
//!
//! Run: `cargo bench --bench frontends`. Before divan's tables it prints, measured side by
//! side in one run (alternating, median of 5 each), the batch's 2-thread/1-thread speed-up
//! and the stream's time per trivial line. CI runs each benchmark once with
//! `cargo bench -- --test` (the side-by-side report is skipped then).

use std::io::Cursor;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use marrt::Settings;
use marrt::engine::stream::{StreamOptions, run_stream};
use marrt::engine::{Parallel, Source, Task, execute};
use marrt::generate::SetSpec;

fn main() {
    if !std::env::args().any(|a| a == "--test" || a == "--list") {
        side_by_side();
    }
    divan::main();
}

/// The fixed set: 40 paper instances (30×30 and 50×50, 2–8 agents), `seq` trying 1500 agent
/// orderings each — real, CPU-bound, deterministic work of a few ms per task.
fn batch_tasks() -> Vec<Task> {
    let spec = SetSpec {
        sizes: vec![30, 50],
        agents: vec![2, 4, 6, 8],
        ..SetSpec::paper(5, 1)
    };
    let mut settings = Settings {
        time_limit: Duration::from_secs(60),
        ..Settings::default()
    };
    settings.params.insert("orderings".into(), "1500".into());
    Source::generated_set(spec)
        .into_iter()
        .map(|s| Task::new(s, "seq", None, settings.clone()))
        .collect()
}

/// Runs the tasks on `threads` threads (one per solve); returns how many solved.
fn run_batch_on(tasks: &[Task], threads: usize) -> usize {
    let solved = AtomicUsize::new(0);
    execute(tasks.to_vec(), threads, Parallel::Instances, |_, r| {
        solved.fetch_add(
            (r.status == marrt::Status::Solved) as usize,
            Ordering::Relaxed,
        );
        true
    })
    .unwrap();
    solved.into_inner()
}

/// `n` trivial stream lines: one agent crossing a 3×1 map.
fn trivial_lines(n: usize) -> String {
    (0..n)
        .map(|i| {
            format!(
                "{{\"id\": {i}, \"map\": [\"...\"], \"agents\": [{{\"start\": [0, 0], \"goal\": [2, 0]}}]}}\n"
            )
        })
        .collect()
}

fn stream_once(input: &str, threads: usize) -> usize {
    let mut opts = StreamOptions::new("seq", Settings::default());
    opts.threads = threads;
    let mut out = Vec::with_capacity(input.len() * 4);
    let s = run_stream(Cursor::new(input.to_owned().into_bytes()), &mut out, &opts);
    assert_eq!(s.errors, 0);
    s.lines
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The process's CPU time so far (user + system), from `/proc/self/stat` (Linux; zero
/// elsewhere). With the kernel's autogroup scheduling on a shared box, a process gets a fixed
/// share of the cores however many threads it runs, so wall-clock speed-up can hide real
/// scaling; CPU time tells whether the second thread did its half of the work without
/// overhead.
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // Fields after the command's closing parenthesis; utime and stime are the 12th and 13th.
    let rest = &stat[stat.rfind(')').map_or(0, |i| i + 2)..];
    let f: Vec<f64> = rest
        .split_whitespace()
        .skip(11)
        .take(2)
        .filter_map(|x| x.parse().ok())
        .collect();
    // Clock ticks: 100 per second on every Linux configuration in use.
    f.iter().sum::<f64>() / 100.0
}

fn side_by_side() {
    let tasks = batch_tasks();
    // Warm-up: generates and caches every instance's problem (the sources are shared), so
    // the runs below time solving and the engine only.
    let solved = run_batch_on(&tasks, 2);
    let (mut one, mut two) = (Vec::new(), Vec::new());
    let (mut cpu1, mut cpu2) = (Vec::new(), Vec::new());
    for _ in 0..5 {
        for (threads, v, c) in [(1, &mut one, &mut cpu1), (2, &mut two, &mut cpu2)] {
            let (t, c0) = (Instant::now(), cpu_seconds());
            assert_eq!(run_batch_on(&tasks, threads), solved);
            v.push(t.elapsed().as_secs_f64());
            c.push(cpu_seconds() - c0);
        }
    }
    let (m1, m2) = (median(one), median(two));
    let (c1, c2) = (median(cpu1), median(cpu2));
    eprintln!(
        "batch of {} tasks ({solved} solved), medians of 5 alternating runs:\n  \
         wall: 1 thread {m1:.3} s, 2 threads {m2:.3} s -> speed-up {:.2}x\n  \
         cpu:  1 thread {c1:.2} s, 2 threads {c2:.2} s -> cores busy {:.2} vs {:.2}; \
         work overhead of the 2nd thread {:+.0}% (speed-up on 2 free cores ~ {:.2}x)",
        tasks.len(),
        m1 / m2,
        c1 / m1,
        c2 / m2,
        (c2 / c1 - 1.0) * 100.0,
        2.0 * c1 / c2,
    );
    let n = 5000;
    let input = trivial_lines(n);
    for threads in [1, 2] {
        let v: Vec<f64> = (0..5)
            .map(|_| {
                let t = Instant::now();
                assert_eq!(stream_once(&input, threads), n);
                t.elapsed().as_secs_f64()
            })
            .collect();
        eprintln!(
            "stream of {n} trivial lines, {threads} thread(s): {:.1} us per line (median of 5)",
            median(v) * 1e6 / n as f64
        );
    }
}

/// The fixed batch on 1 and 2 threads.
#[divan::bench(args = [1, 2], sample_count = 3)]
fn batch_throughput(b: divan::Bencher, threads: usize) {
    let tasks = batch_tasks();
    run_batch_on(&tasks, threads);
    b.counter(divan::counter::ItemsCount::new(tasks.len()))
        .bench(|| run_batch_on(&tasks, threads));
}

/// 1000 trivial lines through `run_stream` (parse, solve, serialise, reorder, write).
#[divan::bench(args = [1, 2], sample_count = 10)]
fn stream_trivial_lines(b: divan::Bencher, threads: usize) {
    let input = trivial_lines(1000);
    b.counter(divan::counter::ItemsCount::new(1000usize))
        .bench(|| stream_once(&input, threads));
}
