//! The engine for a caller that goes on after its runs (the Python package): problems it has
//! built solved in place (`Source::prepared`), and an interrupt of each run's own
//! (`execute_with`), which cancels that run only and leaves the next one unraised.

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use marrt::engine::{Interrupt, Parallel, Source, Task, execute_with, interrupted};
use marrt::{Problem, Settings, Status, load_instance};

fn swap() -> Arc<Problem> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/examples/swap.json");
    Arc::new(Problem::new(load_instance(&path, None).unwrap()))
}

/// `n` tasks solving `problem` with `algorithm` within `time_limit`, keyed by position.
fn tasks(problem: &Arc<Problem>, algorithm: &str, n: usize, time_limit: Duration) -> Vec<Task> {
    let settings = Settings {
        time_limit,
        ..Settings::default()
    };
    (0..n)
        .map(|i| {
            let source = Source::prepared(problem.clone());
            let mut t = Task::new(source, algorithm, None, settings.clone());
            t.key = i.to_string();
            t
        })
        .collect()
}

#[test]
fn a_prepared_source_hands_back_the_problem_it_was_given() {
    let problem = swap();
    let source = Source::prepared(problem.clone());
    assert_eq!(source.key(), "swap");
    assert!(Arc::ptr_eq(&source.problem().unwrap(), &problem));
    // A copy under another key starts unloaded and still shares the problem.
    let other = source.with_key("elsewhere");
    assert_eq!(other.key(), "elsewhere");
    assert!(Arc::ptr_eq(&other.problem().unwrap(), &problem));
}

#[test]
fn raising_a_runs_own_interrupt_cancels_that_run_only() {
    let problem = swap();
    // MA-RRT* cannot prove its answer on the swap (its cost is above the lower bound), so
    // each of these solves would run its full 60 s.
    let long = tasks(&problem, "marrt", 3, Duration::from_secs(60));
    let interrupt = Interrupt::new();
    let results = AtomicUsize::new(0);
    let start = Instant::now();
    std::thread::scope(|s| {
        s.spawn(|| {
            std::thread::sleep(Duration::from_millis(300));
            interrupt.raise(2);
        });
        execute_with(long, 2, Parallel::Instances, &interrupt, |_, _| {
            results.fetch_add(1, Ordering::SeqCst);
            true
        })
        .unwrap();
    });
    assert!(
        start.elapsed() < Duration::from_secs(10),
        "the run took {:?} after its interrupt",
        start.elapsed()
    );
    assert_eq!(
        results.load(Ordering::SeqCst),
        0,
        "a cancelled solve's result was kept"
    );
    assert_eq!(interrupt.signal(), Some(2));
    assert_eq!(interrupted(), None, "the process's interrupt was raised");

    // A fresh interrupt: the next run solves every task.
    let quick = tasks(&problem, "cbs", 2, Duration::from_secs(5));
    let solved = AtomicUsize::new(0);
    execute_with(quick, 2, Parallel::Auto, &Interrupt::new(), |_, r| {
        assert_eq!(r.status, Status::Solved, "{:?}", r.error);
        solved.fetch_add(1, Ordering::SeqCst);
        true
    })
    .unwrap();
    assert_eq!(solved.load(Ordering::SeqCst), 2);

    // An interrupt raised before the run starts no task at all.
    let raised = Interrupt::new();
    raised.raise(15);
    let one = tasks(&problem, "cbs", 1, Duration::from_secs(5));
    execute_with(one, 1, Parallel::Auto, &raised, |_, _| {
        panic!("a task ran under a raised interrupt")
    })
    .unwrap();
}
