//! An instance file's `id` — the one field besides the instance format's own that input may
//! carry — is echoed in its result line by `solve` and `batch`; any other unknown field is
//! still an error.

mod common;
use common::cli::marrt_in;

const INSTANCE: &str = r#"{"id": {"job": 7, "tag": "a"}, "map": ["...", "..."],
  "agents": [{"start": [0, 0], "goal": [2, 1]}]}"#;

#[test]
fn solve_and_batch_echo_a_files_id() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    std::fs::create_dir(p.join("set")).unwrap();
    std::fs::write(p.join("set/a.json"), INSTANCE).unwrap();
    let want = serde_json::json!({"job": 7, "tag": "a"});

    let (code, out, err) = marrt_in(&["solve", "set/a.json", "-a", "pp"], p);
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(r["id"], want);
    assert_eq!(r["status"], "solved");

    let (code, _, err) = marrt_in(
        &[
            "batch",
            "set",
            "-a",
            "pp",
            "--out",
            "r.jsonl",
            "--progress",
            "off",
        ],
        p,
    );
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value =
        serde_json::from_str(std::fs::read_to_string(p.join("r.jsonl")).unwrap().trim()).unwrap();
    assert_eq!(r["id"], want);

    // A file without an id gets none; another unknown field is still refused.
    std::fs::write(
        p.join("b.json"),
        INSTANCE.replace(r#""id": {"job": 7, "tag": "a"}, "#, ""),
    )
    .unwrap();
    let (_, out, _) = marrt_in(&["solve", "b.json", "-a", "pp"], p);
    assert!(!out.contains("\"id\""), "{out}");
    std::fs::write(p.join("c.json"), INSTANCE.replace("\"id\"", "\"ident\"")).unwrap();
    let (code, _, err) = marrt_in(&["solve", "c.json", "-a", "pp"], p);
    assert_eq!(code, 1);
    assert!(err.contains("c.json: ident: unknown field"), "{err}");
}
