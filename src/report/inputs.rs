//! The inputs of `marrt report`: result-line files and other solvers' output files, told
//! apart by their content, each line tagged with the series the scale report draws it in.
//!
//! - A file of JSON lines holds marrt's result lines. From one such file the series is the
//!   line's label, else its algorithm; when several are given side by side
//!   (`marrt report a.jsonl b.jsonl`), each file is a series of its own, named by its path
//!   (and by its algorithm too when a file holds several).
//! - Any other file is a peer's run ([`crate::format::peer_run`]): its series is the tool
//!   (`lacam`, `lacam3`), or for a path file, which does not say who wrote it, the directory it
//!   is in.

use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

use super::peers::{MovingAiFiles, peer_result};
use super::scale::label_or_algorithm;
use crate::format::movingai::{parse_instance_name, read_text};
use crate::format::{FormatError, PeerKind, SolveResult, parse_peer_run};
use crate::limits::{BoundedLine, MAX_LINE_BYTES, read_line_bounded};

/// One line of the inputs and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Tagged {
    /// The series it is drawn in.
    pub series: String,
    /// The line (a peer's run made into one).
    pub line: SolveResult,
    /// Whether it came from a peer's file.
    pub peer: bool,
}

/// Everything `marrt report` was given.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Inputs {
    /// Every line, in input order.
    pub lines: Vec<Tagged>,
    /// How many of them came from peers' files.
    pub peer_runs: usize,
}

impl Inputs {
    /// Whether a line belongs in the scale report: a peer's run, or a line of a Moving AI
    /// scenario (its name `<map>-random-<n>-k<agents>`, see
    /// [`crate::format::movingai::InstanceName`]). The rest is the paper's report's.
    pub fn is_scale(t: &Tagged) -> bool {
        t.peer || parse_instance_name(&t.line.name).is_some()
    }
}

/// Reads every file; `instances` are the directories of the maps and scenarios the peers'
/// runs were solved on. A bad line or file is an error naming it and its line.
pub fn read_inputs(paths: &[PathBuf], instances: &[PathBuf]) -> Result<Inputs, FormatError> {
    let mut files = MovingAiFiles::scan(instances)?;
    let mut inputs = Inputs::default();
    let mut marrt_files: Vec<(&Path, Vec<SolveResult>)> = Vec::new();
    for path in paths {
        let name = path.display().to_string();
        if starts_as_json(path)? {
            marrt_files.push((path, read_result_lines(path)?));
            continue;
        }
        let text = read_text(path)?;
        let Some(run) = parse_peer_run(&text, &name)? else {
            return Err(FormatError::whole(
                &name,
                "neither result lines (JSON) nor a lacam result.txt nor an `Agent i:` path file",
            ));
        };
        let line = peer_result(&run, path, &mut files)?;
        let series = match run.kind {
            PeerKind::PathFile => path.parent().and_then(Path::file_name).map_or_else(
                || "paths (peer)".to_owned(),
                |d| format!("{} (peer)", d.to_string_lossy()),
            ),
            k => format!("{} (peer)", k.name()),
        };
        inputs.lines.push(Tagged {
            series,
            line,
            peer: true,
        });
        inputs.peer_runs += 1;
    }
    let by_file = marrt_files.len() > 1;
    for (path, lines) in marrt_files {
        let mut keys: Vec<String> = lines.iter().map(label_or_algorithm).collect();
        keys.sort();
        keys.dedup();
        for line in lines {
            let series = match (by_file, keys.len()) {
                (false, _) => label_or_algorithm(&line),
                (true, 1) => path.display().to_string(),
                (true, _) => format!("{} {}", path.display(), label_or_algorithm(&line)),
            };
            inputs.lines.push(Tagged {
                series,
                line,
                peer: false,
            });
        }
    }
    Ok(inputs)
}

fn open(path: &Path) -> Result<std::fs::File, FormatError> {
    let name = path.display().to_string();
    let file = std::fs::File::open(path)
        .map_err(|e| FormatError::whole(&name, format!("cannot read: {e}")))?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err(FormatError::whole(&name, "cannot read: a directory"));
    }
    Ok(file)
}

/// Whether the file's first non-blank byte opens a JSON object (result lines), judged from
/// its first 4 KiB.
fn starts_as_json(path: &Path) -> Result<bool, FormatError> {
    let mut head = Vec::with_capacity(4096);
    open(path)?
        .take(4096)
        .read_to_end(&mut head)
        .map_err(|e| FormatError::whole(path.display().to_string(), format!("cannot read: {e}")))?;
    Ok(head.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'{'))
}

/// Reads a file of result lines one line at a time (a results file may be far larger than
/// any one input file, so it is never read whole); a line over
/// [`MAX_LINE_BYTES`](crate::limits::MAX_LINE_BYTES) or one that is not a result line is an
/// error naming the file and the line.
pub fn read_result_lines(path: &Path) -> Result<Vec<SolveResult>, FormatError> {
    let name = path.display().to_string();
    let mut input = BufReader::new(open(path)?);
    let mut out = Vec::new();
    let mut number = 0;
    loop {
        number += 1;
        let line = read_line_bounded(&mut input, MAX_LINE_BYTES)
            .map_err(|e| FormatError::line(&name, number, format!("cannot read: {e}")))?;
        let bytes = match line {
            None => return Ok(out),
            Some((BoundedLine::Line(b), _)) => b,
            Some((BoundedLine::TooLong, _)) => {
                return Err(FormatError::line(
                    &name,
                    number,
                    format!(
                        "the line is longer than MAX_LINE_BYTES ({})",
                        crate::limits::bytes(MAX_LINE_BYTES as u64)
                    ),
                ));
            }
        };
        let text = String::from_utf8_lossy(&bytes);
        if text.trim().is_empty() {
            continue;
        }
        let r = SolveResult::from_json_line(&text)
            .map_err(|e| FormatError::line(&name, number, format!("not a result line: {e}")))?;
        out.push(r);
    }
}
