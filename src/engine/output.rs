//! The results file of a batch: one writer at a time, appended one whole line at a time, read
//! back line by line in bounded memory.
//!
//! Every result line is serialised first and then written with a single `write` of line +
//! newline to an unbuffered append-mode file; a write that fails part-way (a full disk) is
//! cut back to the line before it, so the file holds whole lines plus, after a crash or a
//! kill, at most one torn last line. Resuming reads the lines one at a time (each at most
//! [`MAX_LINE_BYTES`]), truncates a torn tail so the file is clean JSON lines again, skips the
//! keys whose lines are answers and redoes the keys whose lines are errors, whose old lines
//! it removes first (rewriting the file beside it and renaming it into place) so a key has
//! one line. Only a regular file is resumed from. A run holds an advisory lock on the file
//! (`flock`) from before it reads it to its end: a second run on the same file refuses, or
//! waits for it.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use parking_lot::Mutex;
use rustc_hash::FxHashSet;

use super::EngineError;
use crate::format::{ResultFormat, SolveResult, Status};
use crate::limits::{BoundedLine, MAX_LINE_BYTES, read_line_bounded};

fn io_error(path: &Path, what: &str, e: std::io::Error) -> EngineError {
    EngineError::Io {
        path: path.to_path_buf(),
        message: format!("cannot {what}: {e}"),
    }
}

/// How a scan of a results file ended: the length of its valid prefix, and whether a torn
/// last line follows it.
struct ScanEnd {
    valid_len: u64,
    torn: bool,
}

/// Reads the result lines of `input` (named `path` in errors) one at a time, each handed to
/// `each` with its raw bytes. A line without its newline, or a bad last line, is a torn tail
/// (a run killed mid-write); a bad line before the last is an error naming it.
fn scan<R: BufRead>(
    mut input: R,
    path: &Path,
    mut each: impl FnMut(SolveResult, &[u8]) -> Result<(), EngineError>,
) -> Result<ScanEnd, EngineError> {
    let mut pos = 0u64;
    let mut line_no = 0usize;
    // A bad line is an error only if another line follows it.
    let mut pending: Option<(usize, String)> = None;
    loop {
        let next =
            read_line_bounded(&mut input, MAX_LINE_BYTES).map_err(|e| io_error(path, "read", e))?;
        let Some((line, newline)) = next else {
            return Ok(ScanEnd {
                valid_len: pos,
                torn: pending.is_some(),
            });
        };
        if let Some((line, message)) = pending.take() {
            return Err(EngineError::BadOutput {
                path: path.to_path_buf(),
                line,
                message,
            });
        }
        line_no += 1;
        // A line without its newline was cut mid-write, even if it happens to parse.
        if !newline && line != BoundedLine::TooLong {
            return Ok(ScanEnd {
                valid_len: pos,
                torn: true,
            });
        }
        let bytes = match line {
            BoundedLine::Line(b) => b,
            BoundedLine::TooLong => {
                let (_, newline) =
                    crate::limits::skip_line(&mut input).map_err(|e| io_error(path, "read", e))?;
                if !newline {
                    return Ok(ScanEnd {
                        valid_len: pos,
                        torn: true,
                    });
                }
                let limit = crate::limits::bytes(MAX_LINE_BYTES as u64);
                pending = Some((
                    line_no,
                    format!("the line is longer than the limit of {limit} (MAX_LINE_BYTES)"),
                ));
                continue;
            }
        };
        let parsed = std::str::from_utf8(&bytes)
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
        match parsed {
            Ok(r) => {
                if let Some(r) = r {
                    each(r, &bytes)?;
                }
                pos += bytes.len() as u64 + 1;
            }
            Err(message) => pending = Some((line_no, message)),
        }
    }
}

/// Reads a results file: every whole, valid line, in file order. A torn or unreadable last
/// line (a run killed mid-write) is ignored; a bad line before it is an error naming it. A
/// missing file holds no results.
pub fn read_results(path: impl AsRef<Path>) -> Result<Vec<SolveResult>, EngineError> {
    let path = path.as_ref();
    let file = match File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io_error(path, "read", e)),
    };
    let mut results = Vec::new();
    scan(BufReader::new(file), path, |r, _| {
        results.push(r);
        Ok(())
    })?;
    Ok(results)
}

/// A set of result keys, each held as its 128-bit digest (FNV-1a): 16 bytes a key however
/// long the key, so the keys `--resume` reads from a results file of millions of lines stay
/// a small fraction of what the lines held. Two keys share a digest with odds of about
/// n²/2¹²⁹ for n keys: nil for any file that fits a disk.
#[derive(Clone, Debug, Default)]
pub(crate) struct KeySet(FxHashSet<u128>);

impl KeySet {
    fn digest(key: &str) -> u128 {
        let mut h: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
        for &b in key.as_bytes() {
            h ^= b as u128;
            h = h.wrapping_mul(0x0000_0000_0100_0000_0000_0000_0000_013b);
        }
        h
    }

    /// Adds `key`; whether it was new.
    pub(crate) fn insert(&mut self, key: &str) -> bool {
        self.0.insert(Self::digest(key))
    }

    /// Removes `key`; whether it was there.
    pub(crate) fn remove(&mut self, key: &str) -> bool {
        self.0.remove(&Self::digest(key))
    }

    /// Whether `key` is in the set.
    pub(crate) fn contains(&self, key: &str) -> bool {
        self.0.contains(&Self::digest(key))
    }

    /// How many keys.
    pub(crate) fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether there is none.
    pub(crate) fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// The key `--resume` matches a line by.
pub(crate) fn line_key(r: &SolveResult) -> Option<&str> {
    r.key.as_deref()
}

/// Where result lines go: a file, or in tests a file on a disk that fills up. A write that
/// fails part-way is cut back to `len`.
pub(crate) trait Sink: Write + Send {
    /// Cuts the output back to `len` bytes.
    fn cut(&mut self, len: u64) -> std::io::Result<()>;
}

impl Sink for File {
    fn cut(&mut self, len: u64) -> std::io::Result<()> {
        self.set_len(len)
    }
}

/// Standard output as the results (`--out -`): each write goes out at once. Nothing written
/// to a pipe can be taken back, so a write that fails part-way is not cut.
struct Stdout;

impl Write for Stdout {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let mut out = std::io::stdout().lock();
        let n = out.write(buf)?;
        out.flush()?;
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        std::io::stdout().lock().flush()
    }
}

impl Sink for Stdout {
    fn cut(&mut self, _len: u64) -> std::io::Result<()> {
        Ok(())
    }
}

/// Whether `path` names standard output (`--out -`).
pub(crate) fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

struct Open {
    sink: Box<dyn Sink>,
    /// Bytes of whole lines in the output.
    len: u64,
}

/// A results file open for appending, shared by the workers, locked against other runs while
/// it lives (a regular file; a device is written unlocked).
pub(crate) struct ResultWriter {
    path: PathBuf,
    open: Mutex<Open>,
    format: ResultFormat,
}

/// A results file opened for a batch: its writer and what the file already held.
pub(crate) struct Opened {
    /// The writer.
    pub writer: ResultWriter,
    /// Keys with an answer (any line but an error line).
    pub done: KeySet,
    /// Keys whose only lines are error lines: `--resume` redoes them.
    pub errors: KeySet,
    /// Whether a torn last line was cut off.
    pub torn: bool,
}

/// Opens the regular file at `path` for reading and appending (creating it), holding its
/// lock: refused when another run holds it, unless `wait`. A run that rewrote the file while
/// this one waited has renamed another file into place: then that one is opened.
fn open_locked(path: &Path, wait: bool) -> Result<File, EngineError> {
    // A lock can be held for a moment by no other run at all: a process of this program that
    // forks a child (a test harness, a Python script spawning a command) shares the locked
    // file with the child until the child's exec closes it. So a lock is another run's only
    // if it is still held after GRACE.
    const GRACE: std::time::Duration = std::time::Duration::from_millis(200);
    let since = std::time::Instant::now();
    loop {
        let file = OpenOptions::new()
            .read(true)
            .append(true)
            .create(true)
            .open(path)
            .map_err(|e| io_error(path, "open", e))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) if wait => {
                eprintln!(
                    "marrt: {}: another run is writing it; waiting for it to finish (--wait)",
                    path.display()
                );
                file.lock().map_err(|e| io_error(path, "lock", e))?;
            }
            Err(std::fs::TryLockError::WouldBlock) if since.elapsed() < GRACE => {
                std::thread::sleep(std::time::Duration::from_millis(5));
                continue;
            }
            Err(std::fs::TryLockError::WouldBlock) => return Err(EngineError::Locked(path.into())),
            Err(std::fs::TryLockError::Error(e)) => return Err(io_error(path, "lock", e)),
        }
        let held = file.metadata().map_err(|e| io_error(path, "read", e))?;
        match std::fs::metadata(path) {
            Ok(now) if super::file_identity(&now) == super::file_identity(&held) => {
                return Ok(file);
            }
            _ => continue,
        }
    }
}

/// Opens `path` for a batch. Without `resume` an existing non-empty file is an error (a rerun
/// would duplicate it); with `resume` it must be a regular file: its torn last line is cut
/// off and the keys it holds are returned. A missing directory is created, and said so on
/// stderr. The file stays locked while the writer lives (`wait`: wait for
/// another run's lock instead of refusing).
pub(crate) fn open_output(path: &Path, resume: bool, wait: bool) -> Result<Opened, EngineError> {
    if is_stdout(path) {
        if resume {
            return Err(EngineError::Invalid(
                "--resume reads the results back from their file: standard output (--out -) \
                 cannot be resumed; write to a file to resume"
                    .into(),
            ));
        }
        return Ok(Opened {
            writer: ResultWriter {
                path: "standard output".into(),
                open: Mutex::new(Open {
                    sink: Box::new(Stdout),
                    len: 0,
                }),
                format: ResultFormat::Jsonl,
            },
            done: KeySet::default(),
            errors: KeySet::default(),
            torn: false,
        });
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty())
        && !dir.exists()
    {
        std::fs::create_dir_all(dir).map_err(|e| io_error(dir, "create the directory", e))?;
        // Not silently: a typo in the path would otherwise go unnoticed until the results
        // are looked for.
        eprintln!(
            "marrt: created the directory {} for {}",
            dir.display(),
            path.display()
        );
    }
    let kind = match crate::limits::regular_file_kind(path) {
        Ok(kind) => kind,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(io_error(path, "open", e)),
    };
    let writer = |sink: Box<dyn Sink>, len| ResultWriter {
        path: path.to_path_buf(),
        open: Mutex::new(Open { sink, len }),
        format: ResultFormat::Jsonl,
    };
    let (mut done, mut errors) = (KeySet::default(), KeySet::default());
    if let Some(kind) = kind {
        if resume {
            return Err(EngineError::Io {
                path: path.to_path_buf(),
                message: format!(
                    "cannot resume from it: it is {kind}, not a regular file (--resume reads \
                     the results back and cuts a torn last line off)"
                ),
            });
        }
        let file = OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|e| io_error(path, "open", e))?;
        return Ok(Opened {
            writer: writer(Box::new(file), 0),
            done,
            errors,
            torn: false,
        });
    }
    let file = open_locked(path, wait)?;
    let mut len = file
        .metadata()
        .map_err(|e| io_error(path, "read", e))?
        .len();
    if !resume && len > 0 {
        return Err(EngineError::OutputExists(path.to_path_buf()));
    }
    let mut torn = false;
    if resume {
        let end = scan(BufReader::new(&file), path, |r, _| {
            if let Some(k) = line_key(&r) {
                if r.status == Status::Error {
                    if !done.contains(k) {
                        errors.insert(k);
                    }
                } else {
                    errors.remove(k);
                    done.insert(k);
                }
            }
            Ok(())
        })?;
        if end.torn {
            file.set_len(end.valid_len)
                .map_err(|e| io_error(path, "truncate the torn last line of", e))?;
        }
        torn = end.torn;
        len = end.valid_len;
    }
    Ok(Opened {
        writer: writer(Box::new(file), len),
        done,
        errors,
        torn,
    })
}

impl ResultWriter {
    /// A writer of `path` appending to `sink`, which holds `len` bytes of whole lines.
    #[cfg(test)]
    fn with_sink(path: &Path, sink: Box<dyn Sink>, len: u64) -> ResultWriter {
        ResultWriter {
            path: path.to_path_buf(),
            open: Mutex::new(Open { sink, len }),
            format: ResultFormat::Jsonl,
        }
    }

    /// The writer writing `format`; a CSV's header row is written now (its file is new: a
    /// CSV is not resumed).
    pub(crate) fn with_format(mut self, format: ResultFormat) -> Result<Self, EngineError> {
        self.format = format;
        if let Some(header) = format.header() {
            self.append(&header, "write the CSV header to it")?;
        }
        Ok(self)
    }

    /// Appends one line with a single write (see the module docs); a write that fails
    /// part-way is cut back, so the file still ends with a whole line.
    pub(crate) fn write(&self, r: &SolveResult) -> Result<(), EngineError> {
        self.append(&self.format.line(r), "write a result line to it")
    }

    /// Appends `line` (ending in a newline) with a single write, cut back if it fails.
    fn append(&self, line: &str, what: &str) -> Result<(), EngineError> {
        let mut open = self.open.lock();
        match open.sink.write_all(line.as_bytes()) {
            Ok(()) => {
                open.len += line.len() as u64;
                Ok(())
            }
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
                Err(EngineError::OutputClosed(self.path.clone()))
            }
            Err(e) => {
                let len = open.len;
                let _ = open.sink.cut(len);
                Err(io_error(&self.path, what, e))
            }
        }
    }

    /// Removes the error lines of `keys` (to be redone) from the file: the other lines are
    /// copied, in order, to a file beside it, which is locked, synced and renamed into place,
    /// so a crash leaves either file whole. Returns how many lines were removed.
    pub(crate) fn drop_error_lines(&self, keys: &KeySet) -> Result<usize, EngineError> {
        let path = &self.path;
        let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
        let tmp = tempfile_in(dir.unwrap_or(Path::new(".")), path)?;
        let mut removed = 0;
        let mut open = self.open.lock();
        {
            let file = File::open(path).map_err(|e| io_error(path, "read", e))?;
            let mut out = std::io::BufWriter::new(&tmp.1);
            scan(BufReader::new(file), path, |r, bytes| {
                if r.status == Status::Error && line_key(&r).is_some_and(|k| keys.contains(k)) {
                    removed += 1;
                    return Ok(());
                }
                out.write_all(bytes)
                    .and_then(|()| out.write_all(b"\n"))
                    .map_err(|e| io_error(&tmp.0, "write", e))
            })?;
            out.flush().map_err(|e| io_error(&tmp.0, "write", e))?;
        }
        let (tmp_path, file) = tmp;
        file.sync_all()
            .map_err(|e| io_error(&tmp_path, "sync", e))?;
        let len = file
            .metadata()
            .map_err(|e| io_error(&tmp_path, "read", e))?
            .len();
        std::fs::rename(&tmp_path, path).map_err(|e| io_error(path, "replace", e))?;
        // The lock moves with the new file; the old one's is released as it drops here.
        *open = Open {
            sink: Box::new(file),
            len,
        };
        Ok(removed)
    }
}

/// A new file beside `path` in `dir`, opened for appending and locked: the rewrite of
/// [`ResultWriter::drop_error_lines`].
fn tempfile_in(dir: &Path, path: &Path) -> Result<(PathBuf, File), EngineError> {
    let name = path
        .file_name()
        .map_or_else(|| "results".into(), |n| n.to_string_lossy().into_owned());
    let tmp = dir.join(format!(".{name}.{}.rewrite", std::process::id()));
    let file = OpenOptions::new()
        .read(true)
        .append(true)
        .create(true)
        .truncate(false)
        .open(&tmp)
        .map_err(|e| io_error(&tmp, "create", e))?;
    file.set_len(0).map_err(|e| io_error(&tmp, "create", e))?;
    file.lock().map_err(|e| io_error(&tmp, "lock", e))?;
    Ok((tmp, file))
}

#[cfg(test)]
#[path = "output_tests.rs"]
mod tests;
