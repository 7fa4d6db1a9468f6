//! The results file of a batch: appended one whole line at a time, read back tolerantly.
//!
//! Every result line is serialised first and then written with a single
//! `write` of line + newline to an unbuffered append-mode file, so after a crash or Ctrl-C the
//! file holds whole lines plus at most one torn last line. Resuming reads the valid prefix,
//! truncates the torn tail so the file is clean JSON lines again, and skips the keys it holds.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use parking_lot::Mutex;
use rustc_hash::FxHashSet;

use super::EngineError;
use crate::format::{ResultFormat, SolveResult};

/// The valid lines of a results file and the byte length of the prefix they fill.
struct Scan {
    results: Vec<SolveResult>,
    valid_len: u64,
    torn: bool,
}

fn io_error(path: &Path, what: &str, e: std::io::Error) -> EngineError {
    EngineError::Io {
        path: path.to_path_buf(),
        message: format!("cannot {what}: {e}"),
    }
}

fn scan(path: &Path) -> Result<Scan, EngineError> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
        Err(e) => return Err(io_error(path, "read", e)),
    };
    let mut results = Vec::new();
    let mut pos = 0usize;
    let mut line_no = 0usize;
    while pos < bytes.len() {
        line_no += 1;
        let end = bytes[pos..]
            .iter()
            .position(|&b| b == b'\n')
            .map(|i| pos + i);
        let line = &bytes[pos..end.unwrap_or(bytes.len())];
        let parsed = std::str::from_utf8(line)
            .map_err(|e| e.to_string())
            .and_then(|l| {
                if l.trim().is_empty() {
                    Ok(None)
                } else {
                    SolveResult::from_json_line(l)
                        .map(Some)
                        .map_err(|e| e.to_string())
                }
            });
        let last = end.is_none_or(|e| e + 1 == bytes.len());
        match (parsed, end) {
            // A line without its newline was cut mid-write, even if it happens to parse.
            (_, None) => {
                return Ok(Scan {
                    results,
                    valid_len: pos as u64,
                    torn: true,
                });
            }
            (Ok(r), Some(e)) => {
                results.extend(r);
                pos = e + 1;
            }
            (Err(_), Some(_)) if last => {
                return Ok(Scan {
                    results,
                    valid_len: pos as u64,
                    torn: true,
                });
            }
            (Err(message), Some(_)) => {
                return Err(EngineError::BadOutput {
                    path: path.to_path_buf(),
                    line: line_no,
                    message,
                });
            }
        }
    }
    Ok(Scan {
        results,
        valid_len: pos as u64,
        torn: false,
    })
}

/// Reads a results file: every whole, valid line, in file order. A torn or unreadable last
/// line (a run killed mid-write) is ignored; a bad line before it is an error naming it. A
/// missing file holds no results.
pub fn read_results(path: impl AsRef<Path>) -> Result<Vec<SolveResult>, EngineError> {
    scan(path.as_ref()).map(|s| s.results)
}

/// The key `--resume` matches a line by.
pub(crate) fn line_key(r: &SolveResult) -> Option<&str> {
    r.key.as_deref()
}

/// A results file open for appending, shared by the workers.
pub(crate) struct ResultWriter {
    path: PathBuf,
    file: Mutex<File>,
    format: ResultFormat,
}

/// Opens `path` for a batch. Without `resume` an existing non-empty file is an error (a rerun
/// would duplicate it); with `resume` its torn last line is cut off and the keys it holds are
/// returned.
pub(crate) fn open_output(
    path: &Path,
    resume: bool,
) -> Result<(ResultWriter, FxHashSet<String>, bool), EngineError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| io_error(dir, "create the directory", e))?;
    }
    let mut done = FxHashSet::default();
    let mut torn = false;
    if resume {
        let s = scan(path)?;
        torn = s.torn;
        if s.torn {
            let f = OpenOptions::new()
                .write(true)
                .open(path)
                .map_err(|e| io_error(path, "open", e))?;
            f.set_len(s.valid_len)
                .map_err(|e| io_error(path, "truncate the torn last line of", e))?;
        }
        done.extend(s.results.iter().filter_map(line_key).map(str::to_owned));
    } else if std::fs::metadata(path).is_ok_and(|m| m.len() > 0) {
        return Err(EngineError::OutputExists(path.to_path_buf()));
    }
    let file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map_err(|e| io_error(path, "open", e))?;
    Ok((
        ResultWriter {
            path: path.to_path_buf(),
            file: Mutex::new(file),
            format: ResultFormat::Jsonl,
        },
        done,
        torn,
    ))
}

impl ResultWriter {
    /// The writer writing `format`; a CSV's header row is written now (its file is new: a
    /// CSV is not resumed).
    pub(crate) fn with_format(mut self, format: ResultFormat) -> Result<Self, EngineError> {
        self.format = format;
        if let Some(header) = format.header() {
            self.file
                .lock()
                .write_all(header.as_bytes())
                .map_err(|e| io_error(&self.path, "write", e))?;
        }
        Ok(self)
    }

    /// Appends one line with a single write (see the module docs).
    pub(crate) fn write(&self, r: &SolveResult) -> Result<(), EngineError> {
        let line = self.format.line(r);
        self.file
            .lock()
            .write_all(line.as_bytes())
            .map_err(|e| io_error(&self.path, "write", e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_torn_last_line_is_cut_and_earlier_lines_kept() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.jsonl");
        let mut a = SolveResult::new("a", "seq", 1);
        a.key = Some("ka".into());
        let whole = format!("{}\n", a.to_json_line());
        let line = a.to_json_line();
        std::fs::write(&path, format!("{whole}{}", &line[..line.len() / 2])).unwrap();
        assert_eq!(read_results(&path).unwrap().len(), 1);
        let (_w, done, torn) = open_output(&path, true).unwrap();
        assert!(torn && done.contains("ka"));
        assert_eq!(std::fs::read_to_string(&path).unwrap(), whole);
        // A whole line without its newline is torn too: the newline is written with it.
        std::fs::write(&path, format!("{whole}{line}")).unwrap();
        assert_eq!(read_results(&path).unwrap().len(), 1);
        // A bad line in the middle is an error naming it.
        std::fs::write(&path, format!("{{oops\n{whole}")).unwrap();
        let e = read_results(&path).unwrap_err().to_string();
        assert!(e.contains("line 1"), "{e}");
        assert!(matches!(
            open_output(&path, false),
            Err(EngineError::OutputExists(_))
        ));
    }
}
