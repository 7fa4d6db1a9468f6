//! The documentation says what the code declares: every registered solver has its block in
//! `docs/algorithms.md` — objectives, capabilities and the table of its parameters, between
//! `<!-- params:NAME -->` and `<!-- /params:NAME -->` — and each block is exactly what
//! `marrt algorithms --markdown` generates from the solver's declaration.
//!
//! `MARRT_UPDATE_DOCS=1 cargo test --test docs` writes the generated blocks into the file.

use std::path::Path;

const DOC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/algorithms.md");

/// The byte range of the block of `name`, markers included.
fn block(text: &str, name: &str) -> Option<std::ops::Range<usize>> {
    let open = format!("\n<!-- params:{name} -->\n");
    let close = format!("<!-- /params:{name} -->\n");
    let start = text.find(&open)? + 1;
    let end = start + text[start..].find(&close)? + close.len();
    Some(start..end)
}

#[test]
fn every_solver_has_its_generated_block_in_algorithms_md() {
    let mut text = std::fs::read_to_string(DOC).expect("docs/algorithms.md");
    let mut stale = Vec::new();
    let mut missing = Vec::new();
    for solver in marrt::algorithms::REGISTRY {
        let d = solver.declaration();
        let generated = d.markdown();
        match block(&text, d.name) {
            None => missing.push(d.name),
            Some(r) if text[r.clone()] != generated => {
                stale.push(d.name);
                text.replace_range(r, &generated);
            }
            Some(_) => {}
        }
    }
    if std::env::var_os("MARRT_UPDATE_DOCS").is_some() && missing.is_empty() {
        std::fs::write(Path::new(DOC), &text).unwrap();
        return;
    }
    assert!(
        missing.is_empty(),
        "docs/algorithms.md has no `<!-- params:NAME -->` block for {missing:?}: add one where \
         the solver is described, with `marrt algorithms NAME --markdown`'s block"
    );
    assert!(
        stale.is_empty(),
        "docs/algorithms.md's blocks for {stale:?} differ from the declarations: run \
         `MARRT_UPDATE_DOCS=1 cargo test --test docs` (or paste `marrt algorithms NAME \
         --markdown`'s block)"
    );
}

#[test]
fn every_block_in_algorithms_md_is_a_registered_solver() {
    let text = std::fs::read_to_string(DOC).unwrap();
    // A block's marker opens a line (the prose around may name the markers).
    for (at, _) in text.match_indices("\n<!-- params:") {
        let name = &text[at + "\n<!-- params:".len()..];
        let name = &name[..name.find(" -->").unwrap()];
        assert!(
            marrt::algorithms::find(name).is_ok(),
            "docs/algorithms.md has a block for `{name}`, which is not a registered solver"
        );
    }
}

/// The command prints the same blocks the test compares.
#[test]
fn marrt_algorithms_markdown_prints_the_blocks() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_marrt"))
        .args(["algorithms", "--markdown"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for solver in marrt::algorithms::REGISTRY {
        let d = solver.declaration();
        assert!(text.contains(&d.markdown()), "{}", d.name);
        assert!(text.contains(&format!("## `{}`", d.name)), "{}", d.name);
    }
    let lacam = marrt::algorithms::find("lacam")
        .unwrap()
        .declaration()
        .markdown();
    assert!(
        lacam.contains("| `draws` | `10` | a whole number from 1 to 4294967295 | PIBT steps"),
        "{lacam}"
    );
}
