//! Hostile file trees through the file front ends, from a seeded generator: symlink loops and
//! fan-outs, deep directories, FIFOs and devices named like instance files, files above the
//! size cap, huge map headers, dangling links, a scenario whose map is a FIFO. `batch` over
//! such a tree ends (within a watchdog), never panics or aborts, writes one whole line per
//! instance it found, and solves the good instances in it.

#![cfg(unix)]

use std::os::unix::fs::symlink;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use proptest::prelude::*;

const SWAP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/examples/swap.json");

/// One hostile (or good) entry, placed in the `at`-th directory made so far.
#[derive(Clone, Debug)]
enum Entry {
    Good,
    /// A symlink to the directory `up` levels above.
    LoopUp(u8),
    /// `k` symlinks to the directory's parent: without visiting each directory once, a walk
    /// of `n` of these nested is `k^n` directories.
    FanOut(u8),
    /// A chain of nested directories.
    Deep(u8),
    Fifo(&'static str),
    Device(&'static str, &'static str),
    Sparse(&'static str),
    HugeHeader,
    Dangling,
    /// A scenario whose map, found by name next to it, is a FIFO.
    ScenWithFifoMap,
}

fn entry() -> impl Strategy<Value = (Entry, u8)> {
    let e = prop_oneof![
        Just(Entry::Good),
        (1u8..4).prop_map(Entry::LoopUp),
        (2u8..5).prop_map(Entry::FanOut),
        (1u8..40).prop_map(Entry::Deep),
        prop_oneof![Just("p.json"), Just("p.scen")].prop_map(Entry::Fifo),
        prop_oneof![
            Just(("z.json", "/dev/zero")),
            Just(("u.scen", "/dev/urandom")),
            Just(("n.json", "/dev/null"))
        ]
        .prop_map(|(n, d)| Entry::Device(n, d)),
        prop_oneof![Just("big.json"), Just("big.scen")].prop_map(Entry::Sparse),
        Just(Entry::HugeHeader),
        Just(Entry::Dangling),
        Just(Entry::ScenWithFifoMap),
    ];
    (e, any::<u8>())
}

fn mkfifo(path: &Path) {
    let ok = Command::new("mkfifo").arg(path).status().unwrap().success();
    assert!(ok, "mkfifo {}", path.display());
}

/// Builds the tree under `root`; returns how many good instances (reachable once) it holds.
fn build(root: &Path, entries: &[(Entry, u8)]) -> usize {
    let mut dirs: Vec<PathBuf> = vec![root.to_path_buf()];
    let mut good = 0;
    for (i, (e, at)) in entries.iter().enumerate() {
        let d = dirs[*at as usize % dirs.len()].clone();
        let depth = d.strip_prefix(root).unwrap().components().count();
        match e {
            Entry::Good => {
                std::fs::copy(SWAP, d.join(format!("good{i}.json"))).unwrap();
                good += 1;
            }
            Entry::LoopUp(up) => {
                let up = (*up as usize).min(depth + 1);
                let target = vec![".."; up].join("/");
                symlink(target, d.join(format!("loop{i}"))).unwrap();
            }
            Entry::FanOut(k) => {
                let sub = d.join(format!("fan{i}"));
                std::fs::create_dir(&sub).unwrap();
                for j in 0..*k {
                    symlink("..", sub.join(format!("l{j}"))).unwrap();
                }
                dirs.push(sub);
            }
            Entry::Deep(n) => {
                let mut sub = d.clone();
                for j in 0..*n {
                    sub = sub.join(format!("d{i}-{j}"));
                }
                std::fs::create_dir_all(&sub).unwrap();
                dirs.push(sub);
            }
            Entry::Fifo(name) => mkfifo(&d.join(format!("{i}{name}"))),
            Entry::Device(name, dev) => symlink(dev, d.join(format!("{i}{name}"))).unwrap(),
            Entry::Sparse(name) => {
                let f = std::fs::File::create(d.join(format!("{i}{name}"))).unwrap();
                f.set_len(marrt::limits::MAX_FILE_BYTES + 1).unwrap();
            }
            Entry::HugeHeader => {
                let map = "type octile\nheight 65535\nwidth 65535\nmap\n@@@@\n";
                std::fs::write(d.join(format!("h{i}.map")), map).unwrap();
                let scen = format!("version 1\n0\th{i}.map\t65535\t65535\t0\t0\t1\t1\t2\n");
                std::fs::write(d.join(format!("h{i}.scen")), scen).unwrap();
            }
            Entry::Dangling => symlink("nowhere", d.join(format!("gone{i}.json"))).unwrap(),
            Entry::ScenWithFifoMap => {
                mkfifo(&d.join(format!("f{i}.map")));
                let scen = format!("version 1\n0\tf{i}.map\t4\t4\t0\t0\t1\t1\t2\n");
                std::fs::write(d.join(format!("f{i}.scen")), scen).unwrap();
            }
        }
    }
    good
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn batch_over_a_hostile_tree_ends_with_one_whole_line_per_instance_found(
        entries in prop::collection::vec(entry(), 1..14)
    ) {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().join("tree");
        std::fs::create_dir(&root).unwrap();
        let good = build(&root, &entries);
        let out = dir.path().join("r.jsonl");
        let mut child = Command::new(env!("CARGO_BIN_EXE_marrt"))
            .args(["batch", "tree", "--agents", "1", "-a", "lacam", "--time-limit", "2s",
                   "--threads", "1", "--progress", "off", "--out"])
            .arg(&out)
            .current_dir(dir.path())
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let start = Instant::now();
        while child.try_wait().unwrap().is_none() {
            if start.elapsed() > Duration::from_secs(30) {
                let _ = child.kill();
                prop_assert!(false, "batch did not end: {entries:?}");
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        prop_assert!(!err.contains("panicked"), "{err}");
        let code = o.status.code();
        let text = std::fs::read_to_string(&out).unwrap_or_default();
        let lines: Vec<serde_json::Value> = text
            .lines()
            .map(|l| serde_json::from_str(l).expect("whole result lines"))
            .collect();
        if good == 0 && !text.is_empty() {
            prop_assert!(lines.iter().all(|l| l["status"] == "error"), "{text}");
        }
        match code {
            // Every instance file found is one line; the good ones are solved; the exit is 1
            // exactly when a line is an error line.
            Some(0) | Some(1) if !lines.is_empty() => {
                let solved = lines.iter().filter(|l| l["status"] == "solved").count();
                prop_assert_eq!(solved, good, "{}", text);
                let keys: std::collections::BTreeSet<&str> =
                    lines.iter().map(|l| l["key"].as_str().unwrap()).collect();
                prop_assert_eq!(keys.len(), lines.len(), "a key twice: {}", text);
                let errors = lines.iter().any(|l| l["status"] == "error");
                prop_assert_eq!(code == Some(1), errors, "{}", err);
            }
            // Nothing to solve is a message, exit 1.
            Some(1) => prop_assert!(good == 0 && err.contains("marrt: error"), "{err}"),
            c => prop_assert!(false, "exit {c:?}: {err}"),
        }
    }
}
