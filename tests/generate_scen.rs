//! `marrt gen --map` writes random Moving AI scenarios of any size: checked here against the
//! map independently of the generator (distinct starts, distinct goals, all in the largest
//! connected component, the stated lengths the shortest ones), reproducible by seed on any
//! thread count, a prefix of a larger one, loaded by the scenario reader, and refused with a
//! message where it cannot be made.

use std::collections::{HashSet, VecDeque};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs `marrt gen --map MAP --out OUT ARGS`: exit code, stderr, the file written.
fn gen_scen(map: &Path, out: &Path, args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_marrt"))
        .arg("gen")
        .arg("--map")
        .arg(map)
        .arg("--out")
        .arg(out)
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        std::fs::read_to_string(out).unwrap_or_default(),
    )
}

/// The rows of a Moving AI map file.
fn map_rows(path: &Path) -> Vec<Vec<bool>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    for l in lines.by_ref() {
        if l.trim() == "map" {
            break;
        }
    }
    lines
        .map(|r| r.chars().map(|c| matches!(c, '.' | 'G' | 'S')).collect())
        .collect()
}

/// BFS distances from `from` over the rows, written here independently of the library.
fn bfs(rows: &[Vec<bool>], from: (usize, usize)) -> Vec<Vec<Option<u32>>> {
    let (h, w) = (rows.len(), rows[0].len());
    let mut d = vec![vec![None; w]; h];
    d[from.1][from.0] = Some(0);
    let mut q = VecDeque::from([from]);
    while let Some((x, y)) = q.pop_front() {
        let here = d[y][x].unwrap();
        let around = [
            (x.wrapping_sub(1), y),
            (x + 1, y),
            (x, y.wrapping_sub(1)),
            (x, y + 1),
        ];
        for (nx, ny) in around {
            if ny < h && nx < w && rows[ny][nx] && d[ny][nx].is_none() {
                d[ny][nx] = Some(here + 1);
                q.push_back((nx, ny));
            }
        }
    }
    d
}

/// The size of the largest connected component of free cells.
fn largest_component(rows: &[Vec<bool>]) -> usize {
    let mut seen = HashSet::new();
    let mut best = 0;
    for (y, row) in rows.iter().enumerate() {
        for (x, &free) in row.iter().enumerate() {
            if free && !seen.contains(&(x, y)) {
                let d = bfs(rows, (x, y));
                let mut n = 0;
                for (yy, r) in d.iter().enumerate() {
                    for (xx, v) in r.iter().enumerate() {
                        if v.is_some() {
                            seen.insert((xx, yy));
                            n += 1;
                        }
                    }
                }
                best = best.max(n);
            }
        }
    }
    best
}

/// One scenario line: bucket, map, width, height, start, goal, length.
struct Line {
    bucket: u32,
    map: String,
    size: (usize, usize),
    start: (usize, usize),
    goal: (usize, usize),
    length: u32,
}

fn parse(text: &str) -> Vec<Line> {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("version 1"));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            assert_eq!(f.len(), 9, "{l}");
            let n = |k: usize| f[k].parse::<usize>().unwrap();
            Line {
                bucket: n(0) as u32,
                map: f[1].to_owned(),
                size: (n(2), n(3)),
                start: (n(4), n(5)),
                goal: (n(6), n(7)),
                length: n(8) as u32,
            }
        })
        .collect()
}

/// A map of two rooms, 3×4 = 12 cells on the left and 2×4 = 8 on the right, joined nowhere.
const TWO_ROOMS: &str = "type octile\nheight 4\nwidth 6\nmap\n...@..\n...@..\n...@..\n...@..\n";

fn den312d() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data/movingai/den312d/den312d.map")
}

#[test]
fn a_scenario_has_distinct_starts_and_goals_in_the_largest_component_with_true_lengths() {
    let dir = tempfile::tempdir().unwrap();
    let map = den312d();
    let rows = map_rows(&map);
    let out = dir.path().join("a.scen");
    let (code, err, text) = gen_scen(&map, &out, &["--agents", "600", "--seed", "3"]);
    assert_eq!(code, 0, "{err}");
    let lines = parse(&text);
    assert_eq!(lines.len(), 600);
    let starts: HashSet<_> = lines.iter().map(|l| l.start).collect();
    let goals: HashSet<_> = lines.iter().map(|l| l.goal).collect();
    assert_eq!((starts.len(), goals.len()), (600, 600), "distinct");
    // All in one component, and it is the largest: every start and goal is reached from the
    // first start, and that component is as large as any.
    let first = bfs(&rows, lines[0].start);
    let reached = first.iter().flatten().filter(|d| d.is_some()).count();
    assert_eq!(reached, largest_component(&rows));
    for l in &lines {
        assert_eq!(l.map, "den312d.map");
        assert_eq!(l.size, (rows[0].len(), rows.len()));
        assert!(first[l.start.1][l.start.0].is_some() && first[l.goal.1][l.goal.0].is_some());
        assert_eq!(l.bucket, l.length / 4);
    }
    for l in lines.iter().step_by(37) {
        let d = bfs(&rows, l.goal);
        assert_eq!(Some(l.length), d[l.start.1][l.start.0], "shortest length");
    }
    // The scenario reader takes all of it as an instance at the classic separation.
    let inst = marrt::format::load_scenario(&map, &out, 600, 0.5).unwrap();
    assert_eq!(inst.agents().len(), 600);
}

#[test]
fn a_scenario_is_a_function_of_its_seed_and_a_prefix_of_a_larger_one() {
    let dir = tempfile::tempdir().unwrap();
    let map = den312d();
    let at = |name: &str, args: &[&str]| {
        let (code, err, text) = gen_scen(&map, &dir.path().join(name), args);
        assert_eq!(code, 0, "{err}");
        text
    };
    let a = at(
        "a.scen",
        &["--agents", "300", "--seed", "5", "--threads", "1"],
    );
    let b = at(
        "b.scen",
        &["--agents", "300", "--seed", "5", "--threads", "2"],
    );
    let c = at("c.scen", &["--agents", "300", "--seed", "6"]);
    let big = at("big.scen", &["--agents", "500", "--seed", "5"]);
    assert_eq!(a, b, "same seed, other thread count: the same file");
    assert_ne!(a, c, "another seed, another scenario");
    let n = a.lines().count();
    assert_eq!(n, 301);
    assert_eq!(
        a.lines().collect::<Vec<_>>(),
        big.lines().take(n).collect::<Vec<_>>(),
        "the first 300 agents of 500 are the 300-agent scenario"
    );
}

#[test]
fn the_smaller_room_gets_no_agent_and_too_many_agents_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("rooms.map");
    std::fs::write(&map, TWO_ROOMS).unwrap();
    let out = dir.path().join("r.scen");
    let (code, err, text) = gen_scen(&map, &out, &["--agents", "12", "--seed", "1"]);
    assert_eq!(code, 0, "{err}");
    let lines = parse(&text);
    assert_eq!(lines.len(), 12);
    assert!(
        lines.iter().all(|l| l.start.0 < 3 && l.goal.0 < 3),
        "all in the 12-cell room"
    );
    let out = dir.path().join("too-many.scen");
    let (code, err, _) = gen_scen(&map, &out, &["--agents", "13", "--seed", "1"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("rooms.map") && err.contains("only 12 free cells"),
        "{err}"
    );
    assert!(!out.exists(), "nothing written");
}

#[test]
fn an_unreadable_map_and_several_agent_counts_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.scen");
    let missing = dir.path().join("missing.map");
    let (code, err, _) = gen_scen(&missing, &out, &["--agents", "5"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("missing.map") && err.contains("cannot read"),
        "{err}"
    );
    let bad = dir.path().join("bad.map");
    std::fs::write(&bad, "type octile\nheight 1\nwidth 2\nmap\n.x\n").unwrap();
    let (code, err, _) = gen_scen(&bad, &out, &["--agents", "1"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("bad.map:5:2") && err.contains("unknown map character"),
        "{err}"
    );
    let (code, err, _) = gen_scen(&den312d(), &out, &["--agents", "1,2"]);
    assert_ne!(code, 0);
    assert!(err.contains("--agents N"), "{err}");
    let (code, err, _) = gen_scen(&den312d(), &out, &["--agents", "4", "--paper"]);
    assert_ne!(code, 0);
    assert!(err.contains("cannot be used with"), "{err}");
    assert!(!out.exists());
}
