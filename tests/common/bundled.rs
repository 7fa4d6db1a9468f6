//! The Moving AI instances bundled in `data/movingai/`, shared by the tests and the benchmarks
//! (benches include this file by path).

use std::path::Path;

use marrt::{Problem, load_scenario};

/// The first `agents` agents of `map`'s `random-1` scenario in `data/movingai/`, at separation
/// `sep`.
pub fn movingai_problem(map: &str, agents: usize, sep: f64) -> Problem {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/movingai")
        .join(map);
    let inst = load_scenario(
        &dir.join(format!("{map}.map")),
        &dir.join(format!("{map}-random-1.scen")),
        agents,
        sep,
    )
    .unwrap();
    Problem::new(inst)
}
