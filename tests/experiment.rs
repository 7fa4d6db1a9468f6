//! The experiment protocols as library calls (what `marrt experiment` runs): the scale
//! experiment on a bundled map end to end, and the paper's refusing bad configurations
//! before it writes anything.

use std::time::Duration;

use marrt::Status;
use marrt::engine::{Progress, read_results};
use marrt::experiment::paper::{PaperConfig, Preset};
use marrt::experiment::scale::ScaleConfig;
use marrt::experiment::{ExperimentError, RunOptions};

fn quiet(dir: &std::path::Path) -> RunOptions {
    RunOptions {
        threads: 2,
        progress: Progress::Off,
        ..RunOptions::new(dir)
    }
}

#[test]
fn the_scale_experiment_solves_its_ladder_and_writes_its_report() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("scale");
    let mut config = ScaleConfig::new(
        concat!(env!("CARGO_MANIFEST_DIR"), "/data/movingai"),
        3,
        quiet(&out),
    );
    config.maps = Some(vec!["empty-8-8".into()]);
    config.scenarios = vec![1];
    // 40 is beyond the scenario's 32 agents: left out.
    config.ladder = Some(vec![2, 4, 40]);
    config.algorithms = Some(vec!["pp".into(), "lacam".into()]);
    config.time_limit = Some(Duration::from_secs(5));
    let plan = marrt::experiment::scale::plan(&config).unwrap();
    assert_eq!(plan.maps, ["empty-8-8"]);
    assert_eq!(plan.run.tasks.len(), 4, "2 agent counts × 2 algorithms");
    for t in &plan.run.tasks {
        assert_eq!(t.settings.seed, 3);
        assert_eq!(t.settings.time_limit, Duration::from_secs(5));
        assert_eq!(t.settings.threads, 1);
    }
    let outcome = plan.execute().unwrap();
    assert_eq!((outcome.batch.total, outcome.batch.solved), (4, 4));
    let lines = read_results(&outcome.results).unwrap();
    assert_eq!(lines.len(), 4);
    assert!(lines.iter().all(|l| l.status == Status::Solved));
    let mut counts: Vec<usize> = lines.iter().filter_map(|l| l.num_agents).collect();
    counts.sort_unstable();
    assert_eq!(counts, [2, 2, 4, 4]);
    let table = outcome.table.expect("not interrupted");
    assert!(table.contains("empty-8-8"), "{table}");
    assert_eq!(
        std::fs::read_to_string(out.join("scale.md")).unwrap(),
        table
    );
    for f in marrt::report::scale::FIGURES {
        assert!(out.join(f).is_file(), "{f}");
    }
}

#[test]
fn the_scale_experiment_refuses_a_directory_without_the_scenarios() {
    let tmp = tempfile::tempdir().unwrap();
    let mut config = ScaleConfig::new(
        concat!(env!("CARGO_MANIFEST_DIR"), "/data/movingai"),
        1,
        quiet(tmp.path()),
    );
    config.scenarios = vec![99];
    match marrt::experiment::scale::plan(&config) {
        Err(ExperimentError::Invalid { field, message }) => {
            assert_eq!(field, "maps");
            assert!(message.contains("no map in"), "{message}");
        }
        other => panic!("expected an invalid `maps`, got {other:?}"),
    }
}

#[test]
fn the_paper_experiment_refuses_bad_configurations_before_writing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("exp");
    let mut config = PaperConfig::new(Preset::QUICK, 1, quiet(&out));
    config.per_cell = 0;
    let err = marrt::experiment::paper::plan(&config).unwrap_err();
    assert!(
        matches!(
            err,
            ExperimentError::Invalid {
                field: "per_cell",
                ..
            }
        ),
        "{err}"
    );
    config.per_cell = 1;
    config.algorithms = Some(vec!["seq".into(), "nosuch".into()]);
    let err = marrt::experiment::paper::plan(&config).unwrap_err();
    assert!(err.to_string().contains("nosuch"), "{err}");
    assert!(!out.exists(), "nothing written");
}

#[test]
fn the_paper_experiment_runs_from_the_library_and_reuses_its_results() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("exp");
    let mut config = PaperConfig::new(Preset::QUICK, 5, quiet(&out));
    config.sizes = Some(vec![10]);
    config.agents = Some(vec![1, 2]);
    config.algorithms = Some(vec!["pp".into()]);
    config.time_limit = Duration::from_millis(500);
    let plan = marrt::experiment::paper::plan(&config).unwrap();
    assert_eq!((plan.instances, plan.run.tasks.len()), (2, 2));
    assert!(!plan.reused);
    let outcome = plan.execute().unwrap();
    assert_eq!(outcome.batch.solved, 2);
    let analysis = outcome.report.expect("not interrupted");
    assert_eq!(analysis.summary.algorithms.len(), 1);
    let example = outcome.example.expect("a solved line to draw");
    assert!(example.name.contains("n02"), "{}", example.name);
    assert!(example.svg.is_file() && example.instance.is_file());

    // The same settings again: the finished results are reused, nothing is solved again.
    let again = marrt::experiment::paper::plan(&config).unwrap();
    assert!(again.reused);
    let outcome = again.execute().unwrap();
    assert_eq!((outcome.batch.skipped, outcome.batch.solved), (2, 0));

    // Other settings are refused, naming what differs.
    config.seed = 6;
    let err = marrt::experiment::paper::plan(&config).unwrap_err();
    assert!(err.to_string().contains("seed 6"), "{err}");
    config.seed = 5;
    config.algorithms = Some(vec!["pp".into(), "seq".into()]);
    let err = marrt::experiment::paper::plan(&config).unwrap_err();
    assert!(
        err.to_string().contains(r#"algorithms ["pp","seq"]"#),
        "{err}"
    );
}
