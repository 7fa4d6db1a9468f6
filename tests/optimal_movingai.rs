//! The proved optima on Moving AI scenarios at separation 0.5 (the classic vertex + swap
//! rule) against the published classic sums of costs.

use std::path::Path;
use std::time::Duration;

use marrt::{Problem, Settings, Status, load_scenario, solve_by_name};

/// Published optimal classic sums of costs of random-32-32-20, first k = 1..5 agents.
const PUBLISHED: [(&str, [u64; 5]); 2] = [
    ("random-32-32-20-even-1.scen", [4, 11, 29, 66, 102]),
    ("random-32-32-20-random-1.scen", [36, 52, 81, 101, 132]),
];

#[test]
fn proved_optima_are_at_most_the_published_sums_of_costs() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/movingai/random-32-32-20");
    let map = dir.join("random-32-32-20.map");
    let (mut equal, mut proved) = (0, 0);
    for (scen, published) in PUBLISHED {
        for (k, &soc) in (1..=5).zip(&published) {
            let inst = load_scenario(&map, &dir.join(scen), k, 0.5).unwrap();
            let problem = Problem::new(inst);
            // ODID and OA on every size; JA and OD where the joint space is small enough.
            let algos: &[&str] = if k <= 3 {
                &["ja", "od", "odid", "oa"]
            } else {
                &["od", "odid", "oa"]
            };
            let mut costs = Vec::new();
            for algo in algos {
                let settings = Settings {
                    time_limit: Duration::from_secs(3),
                    ..Settings::default()
                };
                let r = solve_by_name(&problem, algo, &settings).unwrap();
                assert_eq!(
                    r.status,
                    Status::Solved,
                    "{algo} {scen} k={k}: {:?}",
                    r.error
                );
                if r.optimal {
                    costs.push(r.cost.unwrap());
                    // The paper cost never exceeds the soc of the same plan.
                    assert!(r.cost <= r.soc);
                }
            }
            assert!(!costs.is_empty(), "{scen} k={k}: no optimum proved");
            assert!(
                costs.iter().all(|&c| c == costs[0]),
                "{scen} k={k}: {costs:?}"
            );
            let cost = costs[0];
            assert!(
                cost <= soc,
                "{scen} k={k}: optimum {cost} > published {soc}"
            );
            eprintln!("{scen} k={k}: optimum {cost}, published soc {soc}");
            proved += 1;
            equal += (cost == soc) as usize;
        }
    }
    eprintln!("{equal} of {proved} equal to the published sums of costs");
    assert!(
        equal * 2 > proved,
        "usually equal: only {equal} of {proved}"
    );
}
