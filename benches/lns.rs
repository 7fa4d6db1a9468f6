//! Benchmarks of large neighbourhood search: one destroy–repair iteration (a neighbourhood of
//! 8 agents replanned with SIPP) on a plan of a Moving AI instance, starting from pp's first
//! plan and improving as the benchmark runs.
//!
//! Run: `cargo bench --bench lns`. CI runs every benchmark once with `cargo bench -- --test`.

#[path = "../tests/common/bundled.rs"]
mod bundled;

use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use bundled::movingai_problem;
use marrt::algorithms::lns::neighbourhood::{Kind, Picker};
use marrt::algorithms::lns::size::{Size, Sizer};
use marrt::algorithms::lns::worker::Worker;
use marrt::algorithms::pp::first_plan;
use marrt::rng::rng_for;
use marrt::solver::StopCheck;
use marrt::{Objective, Settings, SolveContext};

fn main() {
    divan::main();
}

/// One adaptive LNS iteration; `case` is `map:agents:separation`.
#[divan::bench(args = ["random-32-32-10:200:0.5", "random-32-32-10:100:0.8", "warehouse-10-20-10-2-1:150:0.8"])]
fn iteration(b: divan::Bencher, case: &str) {
    let parts: Vec<&str> = case.split(':').collect();
    let problem = movingai_problem(
        parts[0],
        parts[1].parse().unwrap(),
        parts[2].parse().unwrap(),
    );
    let settings = Settings {
        time_limit: Duration::from_secs(3600),
        ..Settings::default()
    };
    let ctx = SolveContext::new(&problem, &settings, Arc::new(AtomicBool::new(false)));
    let plan = first_plan(&problem, &ctx, &settings).expect("pp plans this instance");
    let picker = Picker::new(&problem, Kind::Adaptive, (0, 1));
    let sizer = Sizer::new(Size::Fixed(8), problem.num_agents());
    let mut stop = StopCheck::new(&ctx, None);
    let mut worker = Worker::new(
        &problem,
        Objective::Cost,
        &plan,
        (picker, sizer),
        rng_for(1, &[0]),
        usize::MAX,
        &mut stop,
    )
    .expect("an hour is enough to table a plan");
    b.bench_local(|| worker.step(&mut stop));
}
