//! Benchmarks of the foundation: the separation check, BFS tables, parsing.
//!
//! Run: `cargo bench --bench model`. CI runs every benchmark once with `cargo bench -- --test`.

use std::hint::black_box;

use marrt::format::{ReadOptions, instance_to_json_pretty, parse_instance, parse_map};
use marrt::generate::{SetSpec, paper_instance};
use marrt::model::separation::conflicts_exact;
use marrt::{DistanceTable, Move, Problem, SeparationRule};

fn main() {
    divan::main();
}

/// All 25 move pairs at all offsets within reach: the table lookup…
#[divan::bench]
fn separation_table(b: divan::Bencher) {
    let rule = SeparationRule::new(0.8);
    b.bench(|| {
        let mut n = 0u32;
        for dy in -2..=2 {
            for dx in -2..=2 {
                for ma in Move::ALL {
                    for mb in Move::ALL {
                        n += rule.conflict_moves(black_box(dx), black_box(dy), ma, mb) as u32;
                    }
                }
            }
        }
        n
    });
}

/// …against evaluating the exact formula each time.
#[divan::bench]
fn separation_formula(b: divan::Bencher) {
    b.bench(|| {
        let mut n = 0u32;
        for dy in -2i64..=2 {
            for dx in -2i64..=2 {
                for ma in Move::ALL {
                    for mb in Move::ALL {
                        let (ax, ay) = ma.delta();
                        let (bx, by) = mb.delta();
                        let v = ((ax - bx) as i64, (ay - by) as i64);
                        n += conflicts_exact((black_box(dx), black_box(dy)), v, 0.64) as u32;
                    }
                }
            }
        }
        n
    });
}

fn paper_90() -> marrt::Instance {
    paper_instance(90, 10, 0, &SetSpec::paper(1, 1)).unwrap()
}

/// One BFS distance table on a 90×90 paper map.
#[divan::bench]
fn bfs_90x90(b: divan::Bencher) {
    let inst = paper_90();
    let goal = inst.agents()[0].goal;
    b.bench(|| DistanceTable::new(black_box(inst.grid()), goal));
}

/// A whole problem on 90×90 (the separation table and the component labelling; the 10 BFS
/// tables are built on first read).
#[divan::bench]
fn problem_90x90_n10(b: divan::Bencher) {
    let inst = paper_90();
    b.bench(|| Problem::new(black_box(inst.clone())));
}

/// Reading a 90×90 instance JSON file's text.
#[divan::bench]
fn parse_instance_90x90(b: divan::Bencher) {
    let text = instance_to_json_pretty(&paper_90());
    let opts = ReadOptions {
        source: "bench".into(),
        base_dir: None,
        default_name: "bench".into(),
        separation_override: None,
        extra_fields: vec![],
    };
    b.bench(|| parse_instance(black_box(&text), &opts).unwrap());
}

/// Reading a Moving AI map (warehouse, 161×63).
#[divan::bench]
fn parse_movingai_map(b: divan::Bencher) {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/movingai/warehouse-10-20-10-2-1/warehouse-10-20-10-2-1.map"
    ))
    .unwrap();
    b.bench(|| parse_map(black_box(&text), "bench").unwrap());
}
