//! Bad input, as a table: every case gets one clear message naming the file and the line or
//! field, and a non-zero exit — never a panic.

mod common;
use common::cli::{Marrt, marrt_in, result_lines};

const MAP_4X3: &str = r#"["....", ".@..", "...."]"#;

fn instance(map: &str, agents: &str, extra: &str) -> String {
    format!(r#"{{"map": {map}, "agents": {agents}{extra}}}"#)
}

#[test]
fn every_bad_instance_file_is_named_and_explained() {
    let ok_agents = r#"[{"start": [0, 0], "goal": [3, 2]}]"#;
    // (case, file content, what the message must contain)
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "json syntax",
            "{\"map\": [\"..\"],\n  \"agents\": [}".into(),
            "bad.json:2:",
        ),
        ("not an object", "[1, 2]".into(), "must be a JSON object"),
        (
            "ragged map",
            instance(r#"["....", "...", "...."]"#, ok_agents, ""),
            "map[1]: ragged map",
        ),
        (
            "unknown map char",
            instance(r#"["....", ".x..", "...."]"#, ok_agents, ""),
            "map[1], column 1: unknown map character 'x'",
        ),
        (
            "empty map",
            instance("[]", ok_agents, ""),
            "the map has no rows",
        ),
        (
            "no agents",
            instance(MAP_4X3, "[]", ""),
            "the instance has no agents",
        ),
        (
            "start outside",
            instance(MAP_4X3, r#"[{"start": [4, 0], "goal": [0, 0]}]"#, ""),
            "agents[0].start: [4, 0] is outside the 4×3 map",
        ),
        (
            "goal outside",
            instance(MAP_4X3, r#"[{"start": [0, 0], "goal": [0, -1]}]"#, ""),
            "agents[0].goal: [0, -1] is outside",
        ),
        (
            "start blocked",
            instance(MAP_4X3, r#"[{"start": [1, 1], "goal": [0, 0]}]"#, ""),
            "agents[0].start: [1, 1] is a blocked cell",
        ),
        (
            "goal blocked",
            instance(MAP_4X3, r#"[{"start": [0, 0], "goal": [1, 1]}]"#, ""),
            "agents[0].goal: [1, 1] is a blocked cell",
        ),
        (
            "two starts on one cell",
            instance(
                MAP_4X3,
                r#"[{"start": [0, 0], "goal": [3, 2]}, {"start": [0, 0], "goal": [2, 2]}]"#,
                "",
            ),
            "agents[0].start and agents[1].start are not more than the separation 0.8 apart",
        ),
        (
            "two goals adjacent at separation 1",
            instance(
                MAP_4X3,
                r#"[{"start": [0, 0], "goal": [3, 2]}, {"start": [2, 0], "goal": [2, 2]}]"#,
                r#", "separation": 1.0"#,
            ),
            "agents[0].goal and agents[1].goal are not more than the separation 1 apart",
        ),
        (
            "zero separation",
            instance(MAP_4X3, ok_agents, r#", "separation": 0"#),
            "separation must be a positive finite number",
        ),
        (
            "negative separation",
            instance(MAP_4X3, ok_agents, r#", "separation": -0.5"#),
            "separation must be a positive finite number",
        ),
        (
            "huge separation, one agent",
            instance(MAP_4X3, ok_agents, r#", "separation": 1e9"#),
            "separation 1000000000 is above the maximum of 100 cells",
        ),
        (
            "separation 100000",
            instance(MAP_4X3, ok_agents, r#", "separation": 100000"#),
            "is above the maximum",
        ),
        (
            "separation 2^31, starts 3 apart",
            instance(
                MAP_4X3,
                r#"[{"start": [0, 0], "goal": [3, 2]}, {"start": [3, 0], "goal": [0, 2]}]"#,
                r#", "separation": 2147483648"#,
            ),
            "agents[0].start and agents[1].start are not more than the separation 2147483648 apart",
        ),
        (
            "separation 2^63, starts 3 apart",
            instance(
                MAP_4X3,
                r#"[{"start": [0, 0], "goal": [3, 2]}, {"start": [3, 0], "goal": [0, 2]}]"#,
                r#", "separation": 9223372036854775808"#,
            ),
            "agents[0].start and agents[1].start are not more than the separation",
        ),
        (
            "text separation",
            instance(MAP_4X3, ok_agents, r#", "separation": "wide""#),
            "separation: must be a number",
        ),
        (
            "unknown field",
            instance(MAP_4X3, ok_agents, r#", "colour": "red""#),
            "colour: unknown field",
        ),
        (
            "unknown agent field",
            instance(
                MAP_4X3,
                r#"[{"start": [0, 0], "goal": [3, 2], "speed": 2}]"#,
                "",
            ),
            "agents[0].speed: unknown field",
        ),
        (
            "fractional coordinate",
            instance(MAP_4X3, r#"[{"start": [0.5, 0], "goal": [3, 2]}]"#, ""),
            "agents[0].start: coordinates must be whole numbers",
        ),
        (
            "missing goal",
            instance(MAP_4X3, r#"[{"start": [0, 0]}]"#, ""),
            "agents[0].goal: missing",
        ),
        ("missing map", r#"{"agents": []}"#.into(), "missing `map`"),
        (
            "missing map file",
            r#"{"map_file": "nowhere.map", "agents": []}"#.into(),
            "nowhere.map: cannot read",
        ),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (case, content, want) in cases {
        std::fs::write(dir.path().join("bad.json"), &content).unwrap();
        let (code, _, err) = marrt_in(
            &[
                "solve",
                "bad.json",
                "--algorithm",
                marrt::algorithms::names().first().copied().unwrap_or("ja"),
            ],
            dir.path(),
        );
        // Loading happens before solving: an unknown algorithm would be reported first, so
        // check the instance through `validate`, which needs no solver.
        let (vcode, _, verr) = marrt_in(&["validate", "bad.json", "bad.json"], dir.path());
        for (c, e) in [(code, &err), (vcode, &verr)] {
            assert!(c != 0 && c != 101, "{case}: exit {c}, stderr {e}");
            assert!(!e.contains("panicked"), "{case}: {e}");
        }
        assert!(
            verr.contains("bad.json") && verr.contains(want),
            "{case}: expected {want:?} in {verr:?}"
        );
    }
}

#[test]
fn bad_moving_ai_inputs_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    std::fs::write(
        p.join("m.map"),
        "type octile\nheight 2\nwidth 3\nmap\n...\n...\n",
    )
    .unwrap();
    std::fs::write(
        p.join("s.scen"),
        "version 1\n0\tm.map\t3\t2\t0\t0\t2\t1\t2\n0\tm.map\t3\t2\t2\t0\t0\t1\t2\n",
    )
    .unwrap();
    std::fs::write(
        p.join("wrong.scen"),
        "version 1\n0\tm.map\t32\t32\t0\t0\t2\t1\t2\n",
    )
    .unwrap();
    std::fs::write(p.join("r.jsonl"), "").unwrap();
    let cases = [
        (
            vec!["--scen", "s.scen", "--agents", "3"],
            "s.scen: asks for 3 agents but the scenario has only 2",
        ),
        (
            vec!["--scen", "s.scen", "--agents", "0"],
            "--agents must be at least 1",
        ),
        (
            vec!["--scen", "wrong.scen", "--agents", "1"],
            "wrong.scen:2: names a 32×32 map but m.map is 3×2",
        ),
    ];
    for (extra, want) in cases {
        let mut args = vec!["validate", "r.jsonl", "--map", "m.map"];
        args.extend(extra);
        let (code, _, err) = marrt_in(&args, p);
        assert!(code != 0 && code != 101, "{want}: exit {code}");
        assert!(err.contains(want), "expected {want:?} in {err:?}");
    }
    let (code, _, err) = marrt_in(
        &[
            "validate", "r.jsonl", "--map", "nope.map", "--scen", "s.scen", "--agents", "1",
        ],
        p,
    );
    assert!(code == 1 && err.contains("nope.map: cannot read"), "{err}");
}

#[test]
fn bad_flags_are_usage_errors() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    std::fs::write(
        p.join("i.json"),
        instance(MAP_4X3, r#"[{"start": [0, 0], "goal": [3, 2]}]"#, ""),
    )
    .unwrap();
    std::fs::create_dir(p.join("empty")).unwrap();
    for (args, want) in [
        (
            vec!["solve", "i.json", "--time-limit", "fast"],
            "not a duration",
        ),
        (
            vec!["solve", "i.json", "--separation", "-1"],
            "not a positive finite number",
        ),
        (
            vec!["solve", "i.json", "--algorithm", "nonesuch"],
            "unknown algorithm `nonesuch`",
        ),
        (vec!["gen", "--agents", "0", "--out", "x"], "agent counts"),
        (
            vec!["solve", "i.json", "--time-limit", "1e20"],
            "longer than the longest time limit, 365 days",
        ),
        (
            vec!["solve", "i.json", "--time-limit", "1e300ms"],
            "longer than the longest time limit",
        ),
        (vec!["solve", "i.json", "--time-limit", "inf"], "finite"),
        (
            vec!["solve", "i.json", "--separation", "1e9"],
            "is above the maximum of 100 cells",
        ),
        (
            vec!["gen", "--sizes", "65535", "--agents", "1", "--out", "g"],
            "grid size 65535 is out of range 1..=4096",
        ),
        (
            vec!["solve", "i.json", "--shard", "3/2"],
            "unexpected argument",
        ),
        (
            vec!["batch", "i.json", "--out", "o", "--shard", "3/2"],
            "write the shard as i/n",
        ),
        (vec!["solve", "i.json", "-P", "orders"], "write NAME=VALUE"),
        (
            vec!["solve", "i.json", "-a", "pp", "-P", "colour=red"],
            "has no parameter `colour`",
        ),
        (
            vec!["batch", "empty", "--out", "o.jsonl"],
            "no instance files (.json, or .scen with --agents) found in empty",
        ),
    ] {
        let (code, _, err) = marrt_in(&args, p);
        assert!(code != 0 && code != 101, "{args:?}: exit {code}");
        assert!(err.contains(want), "{args:?}: expected {want:?} in {err:?}");
    }
}

#[test]
fn solve_prints_the_good_instances_and_names_the_missing_one() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let good = instance(MAP_4X3, r#"[{"start": [0, 0], "goal": [3, 2]}]"#, "");
    std::fs::write(p.join("good.json"), good).unwrap();
    let (code, stdout, stderr) = marrt_in(
        &[
            "solve",
            "good.json",
            "missing.json",
            "good.json",
            "-a",
            "pp",
        ],
        p,
    );
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("missing.json: cannot read"), "{stderr}");
    let lines = result_lines(&stdout);
    assert_eq!(lines.len(), 2, "{stdout}");
    for r in lines {
        assert_eq!((r.name.as_str(), r.status), ("good", marrt::Status::Solved));
    }
}

#[test]
fn stream_skips_blank_lines_and_explains_garbage() {
    let good = instance(MAP_4X3, r#"[{"start": [0, 0], "goal": [3, 2]}]"#, "");
    let huge = instance(
        MAP_4X3,
        r#"[{"start": [0, 0], "goal": [3, 2]}]"#,
        r#", "separation": 1e9"#,
    );
    let input = format!("\n{good}\n   \n\r\nnonsense\n{huge}\n{good}\n\n");
    let (_, stdout, stderr) = Marrt::new(&["stream", "-a", "pp"]).stdin(input).run();
    let lines = result_lines(&stdout);
    let status: Vec<marrt::Status> = lines.iter().map(|r| r.status).collect();
    use marrt::Status::{Error, Solved};
    assert_eq!(status, [Solved, Error, Error, Solved], "{stdout}");
    let msg = lines[2].error.as_deref().unwrap();
    assert!(
        msg.contains("line 6: separation 1000000000 is above"),
        "{msg}"
    );
    let msg = lines[1].error.as_deref().unwrap();
    assert!(
        msg.starts_with("<stdin> line 5: not a JSON instance object"),
        "{msg}"
    );
    assert!(!msg.contains("expected ident"), "{msg}");
    assert!(msg.contains("bare word"), "{msg}");
    assert!(stderr.contains("4 lines, 2 of them errors"), "{stderr}");
}
