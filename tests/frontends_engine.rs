//! The engine as a library (what `marrt experiment` calls): tasks in memory, shared sources,
//! resume by key, duplicate keys refused, every result line stamped with key and label.

use std::time::Duration;

use marrt::engine::{
    AgentLadder, BatchOptions, EngineError, Parallel, Progress, Source, SourceOptions, Task,
    read_results, run_batch, sources_in_dir,
};
use marrt::generate::SetSpec;
use marrt::{Settings, Status};

fn tasks() -> Vec<Task> {
    let spec = SetSpec {
        sizes: vec![10],
        agents: vec![1, 2, 3],
        ..SetSpec::paper(3, 5)
    };
    let settings = Settings {
        time_limit: Duration::from_millis(500),
        ..Settings::default()
    };
    let mut out = Vec::new();
    for source in Source::generated_set(spec) {
        // Two configurations share each source: its problem is built once.
        for (label, orderings) in [("plain", "1"), ("orders8", "8")] {
            let mut s = settings.clone();
            s.params.insert("orderings".into(), orderings.into());
            out.push(Task::new(source.clone(), "seq", Some(label.into()), s));
        }
    }
    out
}

#[test]
fn run_batch_resumes_by_key_and_stamps_each_line() {
    let dir = tempfile::tempdir().unwrap();
    let mut opts = BatchOptions::new(dir.path().join("sub/r.jsonl"));
    opts.threads = 2;
    opts.progress = Progress::Off;
    let all = tasks();
    let n = all.len();
    // First half only, as if the run had stopped there.
    let first: Vec<Task> = all[..n / 2].to_vec();
    let s = run_batch(first, &opts).unwrap();
    assert_eq!((s.total, s.skipped), (n / 2, 0));
    assert!(matches!(
        run_batch(tasks(), &opts),
        Err(EngineError::OutputExists(_))
    ));
    opts.resume = true;
    opts.parallel = Parallel::Restarts;
    let s = run_batch(tasks(), &opts).unwrap();
    assert_eq!((s.total, s.skipped), (n, n / 2));
    assert_eq!(s.solved + s.timeout + s.infeasible + s.error, n - n / 2);
    let r = read_results(&opts.out).unwrap();
    assert_eq!(r.len(), n);
    let mut keys: Vec<&str> = r.iter().map(|r| r.key.as_deref().unwrap()).collect();
    keys.sort();
    keys.dedup();
    assert_eq!(keys.len(), n);
    for line in &r {
        let label = line.label.as_deref().unwrap();
        assert!(line.key.as_deref().unwrap().contains(label));
        assert_ne!(line.status, Status::Error, "{:?}", line.error);
        // Trying more orders never gives a worse plan than the instance's own order.
        if label == "orders8" {
            let plain = r
                .iter()
                .find(|p| p.name == line.name && p.label.as_deref() == Some("plain"))
                .unwrap();
            if let (Some(a), Some(b)) = (plain.cost, line.cost) {
                assert!(b <= a, "{}: {b} > {a}", line.name);
            }
        }
    }
}

#[test]
fn duplicate_keys_and_unknown_algorithms() {
    let dir = tempfile::tempdir().unwrap();
    let mut opts = BatchOptions::new(dir.path().join("r.jsonl"));
    opts.progress = Progress::Off;
    let mut t = tasks();
    t.push(t[0].clone());
    assert!(matches!(
        run_batch(t, &opts),
        Err(EngineError::DuplicateKey(_))
    ));
    // An unknown algorithm or a missing file is an error line, not an error.
    let settings = Settings::default();
    let t = vec![
        Task::new(tasks()[0].source.clone(), "nosuch", None, settings.clone()),
        Task::new(
            Source::file(dir.path().join("missing.json"), None),
            "seq",
            None,
            settings,
        ),
    ];
    let s = run_batch(t, &opts).unwrap();
    assert_eq!(s.error, 2);
    let r = read_results(&opts.out).unwrap();
    assert!(
        r[0].error.as_deref().unwrap().contains("nosuch")
            || r[1].error.as_deref().unwrap().contains("nosuch")
    );
    assert!(
        r.iter()
            .any(|l| l.name == "missing" && l.error.as_deref().unwrap().contains("missing.json"))
    );
}

/// `marrt experiment` run twice: the rerun reuses the finished results and rewrites the
/// report; a different setting is refused, naming it.
#[test]
fn experiment_reruns_reuse_results_and_other_settings_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let run = |limit: &str| {
        let args = [
            "experiment",
            "--sizes",
            "10",
            "--agents",
            "1,2",
            "--per-cell",
            "1",
            "--algorithms",
            "pp",
            "--time-limit",
            limit,
            "--out",
            "exp",
            "--progress",
            "off",
        ];
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_marrt"))
            .args(args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        (
            out.status.code().unwrap(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (code, err) = run("200ms");
    assert_eq!(code, 0, "{err}");
    let results = dir.path().join("exp/results.jsonl");
    let first = std::fs::read_to_string(&results).unwrap();
    std::fs::remove_file(dir.path().join("exp/summary.md")).unwrap();
    let (code, err) = run("200ms");
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("reusing its finished results"), "{err}");
    assert!(
        err.contains("2 already done") || err.contains("2 skipped"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(&results).unwrap(),
        first,
        "nothing re-solved"
    );
    assert!(
        dir.path().join("exp/summary.md").exists(),
        "the report is rewritten"
    );
    let (code, err) = run("300ms");
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("holds results of other settings: time_limit_ms 300"),
        "{err}"
    );
    assert!(err.contains("have 200"), "{err}");
}

/// One scenario at two separations is two tasks (two keys), and each result line says which
/// separation it was solved at.
#[test]
fn a_scenario_at_two_separations_is_two_tasks() {
    let dir = tempfile::tempdir().unwrap();
    let mut opts = BatchOptions::new(dir.path().join("r.jsonl"));
    opts.progress = Progress::Off;
    let scen = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/movingai/empty-8-8/empty-8-8-random-1.scen"
    );
    let t: Vec<Task> = [0.5, 0.8]
        .into_iter()
        .map(|d| {
            let source = Source::scenario(None, scen, 4, Some(d));
            Task::new(source, "pp", None, Settings::default())
        })
        .collect();
    assert_ne!(t[0].key, t[1].key);
    // Sources found in a directory are keyed relative to it, and keep the separation too.
    let dir_key = |d| {
        let opts = SourceOptions {
            agents: AgentLadder::from_counts(&[4]).unwrap(),
            separation: Some(d),
            maps: None,
        };
        let found =
            sources_in_dir(std::path::Path::new(scen).parent().unwrap(), "d", &opts).unwrap();
        found.sources[0].key().to_owned()
    };
    assert_ne!(dir_key(0.5), dir_key(0.8));
    let s = run_batch(t, &opts).unwrap();
    assert_eq!(s.error, 0);
    let mut seps: Vec<f64> = read_results(&opts.out)
        .unwrap()
        .iter()
        .map(|r| r.separation.unwrap())
        .collect();
    seps.sort_by(f64::total_cmp);
    assert_eq!(seps, [0.5, 0.8]);
}
