//! Benchmarks of prioritized planning: the fixed-order first plan on paper instances.
//!
//! Run: `cargo bench --bench pp`. CI runs every benchmark once with `cargo bench -- --test`.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use marrt::algorithms::pp::first_plan;
use marrt::generate::{SetSpec, paper_instance};
use marrt::{Problem, Settings, SolveContext};

fn main() {
    divan::main();
}

/// pp's first plan (longest distance first) for 10 agents on each grid size of the paper.
#[divan::bench(args = [10, 30, 50, 70, 90])]
fn first_plan_10_agents(b: divan::Bencher, size: u32) {
    let spec = SetSpec::paper(1, 1);
    let problem = Problem::new(paper_instance(size, 10, 0, &spec).unwrap());
    let settings = Settings {
        time_limit: Duration::from_secs(10),
        ..Settings::default()
    };
    b.bench(|| {
        let ctx = SolveContext::new(&problem, &settings, Arc::new(AtomicBool::new(false)));
        first_plan(&problem, &ctx, &settings)
    });
}
