//! `marrt gen` writes the paper's set (see `marrt::generate`): checked independently of the generator, and
//! byte-identical across runs and thread counts.

use std::collections::{BTreeMap, HashSet, VecDeque};
use std::path::Path;
use std::process::Command;

use serde_json::Value;

fn generate_paper(dir: &Path, extra: &[&str]) {
    let status = Command::new(env!("CARGO_BIN_EXE_marrt"))
        .args(["gen", "--paper", "--per-cell", "2", "--seed", "7", "--out"])
        .arg(dir)
        .args(extra)
        .status()
        .unwrap();
    assert!(status.success());
}

fn read_all(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect()
}

/// Reachability by BFS over the map rows, written here independently of the library.
fn reachable(rows: &[&str], s: (usize, usize), g: (usize, usize)) -> bool {
    let (h, w) = (rows.len(), rows[0].len());
    let free = |x: usize, y: usize| rows[y].as_bytes()[x] == b'.';
    let mut seen = vec![false; w * h];
    let mut q = VecDeque::from([s]);
    seen[s.1 * w + s.0] = true;
    while let Some((x, y)) = q.pop_front() {
        if (x, y) == g {
            return true;
        }
        let mut next = vec![];
        if x > 0 {
            next.push((x - 1, y));
        }
        if y > 0 {
            next.push((x, y - 1));
        }
        if x + 1 < w {
            next.push((x + 1, y));
        }
        if y + 1 < h {
            next.push((x, y + 1));
        }
        for (nx, ny) in next {
            if free(nx, ny) && !seen[ny * w + nx] {
                seen[ny * w + nx] = true;
                q.push_back((nx, ny));
            }
        }
    }
    false
}

#[test]
fn the_paper_set_is_what_spec_says_and_reproducible() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    generate_paper(a.path(), &["--threads", "1"]);
    generate_paper(b.path(), &["--threads", "2"]);
    let files = read_all(a.path());
    assert_eq!(files, read_all(b.path()), "threads must not change a byte");
    assert_eq!(files.len(), 5 * 10 * 2);

    for (name, bytes) in &files {
        let v: Value = serde_json::from_slice(bytes).unwrap();
        let rows: Vec<&str> = v["map"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r.as_str().unwrap())
            .collect();
        let (h, w) = (rows.len(), rows[0].len());
        assert_eq!(h, w, "{name}: square");
        assert!([10, 30, 50, 70, 90].contains(&w));
        let n = v["agents"].as_array().unwrap().len();
        assert_eq!(
            name,
            &format!(
                "paper-{w}x{w}-n{n:02}-{}.json",
                &name[name.len() - 8..name.len() - 5]
            )
        );
        let blocked: usize = rows
            .iter()
            .map(|r| r.bytes().filter(|&c| c == b'@').count())
            .sum();
        assert_eq!(
            blocked,
            (0.1 * (w * h) as f64).round() as usize,
            "{name}: obstacle count"
        );
        assert_eq!(v["separation"].as_f64(), Some(0.8));
        let mut starts = HashSet::new();
        let mut goals = HashSet::new();
        for a in v["agents"].as_array().unwrap() {
            let p = |k: &str| {
                (
                    a[k][0].as_u64().unwrap() as usize,
                    a[k][1].as_u64().unwrap() as usize,
                )
            };
            let (s, g) = (p("start"), p("goal"));
            assert!(starts.insert(s), "{name}: distinct starts");
            assert!(goals.insert(g), "{name}: distinct goals");
            assert_eq!(rows[s.1].as_bytes()[s.0], b'.', "{name}: free start");
            assert_eq!(rows[g.1].as_bytes()[g.0], b'.', "{name}: free goal");
            assert!(reachable(&rows, s, g), "{name}: goal reachable");
        }
    }
}

#[test]
fn other_seeds_give_other_instances_and_more_per_cell_keeps_the_first() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let run = |dir: &Path, seed: &str, per_cell: &str| {
        let ok = Command::new(env!("CARGO_BIN_EXE_marrt"))
            .args([
                "gen",
                "--sizes",
                "10",
                "--agents",
                "3",
                "--per-cell",
                per_cell,
                "--seed",
                seed,
                "--out",
            ])
            .arg(dir)
            .status()
            .unwrap()
            .success();
        assert!(ok);
        read_all(dir)
    };
    let two = run(a.path(), "1", "2");
    let three = run(b.path(), "1", "3");
    assert_eq!(three.len(), 3);
    for (k, v) in &two {
        assert_eq!(three.get(k), Some(v), "growing the set keeps {k}");
    }
    let c = tempfile::tempdir().unwrap();
    let other = run(c.path(), "2", "2");
    assert_ne!(other, two);
}
