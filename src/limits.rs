//! The resource limits: every cap on what an input may make the program allocate or read,
//! each a named constant, checked before the allocation it bounds, and refused with a
//! [`LimitError`] that names the limit.
//!
//! A hostile or careless input (a device without end, a line without a newline, a typo in a
//! count) must be refused with a message, never end in an allocation failure or the kernel's
//! OOM killer. These constants are that promise, written once; docs/guide.md ("Limits")
//! lists them.

use std::io::Read;
use std::path::Path;

/// The longest line a line-oriented input may have: a `marrt stream` line, a line of a
/// results file read back by `--resume`. 64 MiB holds a 4096×4096 map's instance with room
/// to spare; a longer line is an error line (its bytes are read and discarded, never held).
pub const MAX_LINE_BYTES: usize = 64 << 20;

/// The largest input file read whole: an instance, a Moving AI map or scenario, a job file.
/// A 4096×4096 map is 16 MiB of text; a file above the cap is refused before it is read.
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// The most agents an instance may have. Every agent owns a distance table and a path, so
/// the count is refused before any of them is allocated.
pub const MAX_AGENTS: usize = 1 << 20;

/// The most tasks a job may expand to: ten million result lines is far beyond any one
/// experiment, and a typo (`"repetitions": 1e9`) is refused before it exhausts memory.
pub const MAX_TASKS: u64 = 10_000_000;

/// The most restarts one solve may run. Each restart keeps its own planner and a slot for
/// its plan, so a count is bounded before that bookkeeping is allocated; 65 536 restarts is
/// far more than any machine runs side by side.
pub const MAX_RESTARTS: usize = 1 << 16;

/// The most memory the per-agent tables of one problem may reserve up front (each agent's
/// distance-table index on the map, before any BFS): agents × map cells are checked
/// against it before the first table is made.
pub const MAX_TABLE_BYTES: u64 = 4 << 30;

/// A limit an input would exceed: which limit, its value, and what asked for more.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{what} is above the limit of {limit} ({name})")]
pub struct LimitError {
    /// The constant's name, e.g. `MAX_LINE_BYTES`.
    pub name: &'static str,
    /// The limit, in words: `64 MiB`, `1048576 agents`.
    pub limit: String,
    /// What exceeded it: `the line`, `2000000 agents`.
    pub what: String,
}

/// A size in bytes for a message: `64 MiB`, `1.5 GiB`, `312 bytes`.
pub fn bytes(n: u64) -> String {
    const MIB: u64 = 1 << 20;
    match n {
        n if n >= 1 << 30 => format!("{:.1} GiB", n as f64 / (1u64 << 30) as f64),
        n if n >= MIB && n % MIB == 0 => format!("{} MiB", n / MIB),
        n if n >= MIB => format!("{:.1} MiB", n as f64 / MIB as f64),
        n => format!("{n} bytes"),
    }
}

/// Checks `count` against the limit `max` called `name`, of things called `unit`.
pub fn check_count(name: &'static str, count: u64, max: u64, unit: &str) -> Result<(), LimitError> {
    if count > max {
        return Err(LimitError {
            name,
            limit: format!("{max} {unit}"),
            what: format!("{count} {unit}"),
        });
    }
    Ok(())
}

/// Why a file could not be read whole.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// It is a directory, a device or a socket: nothing a reader may read to its end.
    #[error("not a regular file (it is {0})")]
    NotAFile(&'static str),
    /// It is larger than [`MAX_FILE_BYTES`].
    #[error(transparent)]
    TooLarge(#[from] LimitError),
    /// The operating system's error.
    #[error("cannot read: {0}")]
    Io(#[from] std::io::Error),
}

/// What kind of file `meta` describes, for a message, when it is not a regular file or a pipe.
fn refused_kind(meta: &std::fs::Metadata) -> Option<&'static str> {
    let t = meta.file_type();
    if t.is_file() {
        return None;
    }
    if t.is_dir() {
        return Some("a directory");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return None;
        }
        if t.is_char_device() {
            return Some("a character device");
        }
        if t.is_block_device() {
            return Some("a block device");
        }
        if t.is_socket() {
            return Some("a socket");
        }
    }
    Some("not a regular file")
}

/// Reads the file at `path` whole, at most [`MAX_FILE_BYTES`]: a regular file above the cap
/// is refused from its size before a byte is read, a pipe is read up to the cap and refused
/// beyond it, and a directory, device or socket is refused unread.
pub fn read_file(path: &Path) -> Result<Vec<u8>, ReadError> {
    let file = std::fs::File::open(path)?;
    let meta = file.metadata()?;
    if let Some(kind) = refused_kind(&meta) {
        return Err(ReadError::NotAFile(kind));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(too_large(format!("the file's {}", bytes(meta.len()))).into());
    }
    read_bounded(file, meta.len())
}

fn too_large(what: String) -> LimitError {
    LimitError {
        name: "MAX_FILE_BYTES",
        limit: bytes(MAX_FILE_BYTES),
        what,
    }
}

/// Reads `input` to its end, at most [`MAX_FILE_BYTES`] (standard input, a pipe): refused as
/// soon as it passes the cap, so an input without end (`< /dev/zero`) is not held. `expected`
/// is the size to reserve, when known.
pub fn read_bounded(input: impl Read, expected: u64) -> Result<Vec<u8>, ReadError> {
    let mut out = Vec::with_capacity(expected.min(MAX_FILE_BYTES) as usize);
    input.take(MAX_FILE_BYTES + 1).read_to_end(&mut out)?;
    if out.len() as u64 > MAX_FILE_BYTES {
        return Err(too_large("the input".into()).into());
    }
    Ok(out)
}

/// [`read_file`] as UTF-8 text.
pub fn read_text(path: &Path) -> Result<String, ReadError> {
    utf8(read_file(path)?)
}

/// [`read_bounded`] as UTF-8 text.
pub fn read_text_from(input: impl Read) -> Result<String, ReadError> {
    utf8(read_bounded(input, 0)?)
}

fn utf8(bytes: Vec<u8>) -> Result<String, ReadError> {
    String::from_utf8(bytes).map_err(|e| {
        ReadError::Io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        ))
    })
}

/// The buffered bytes of `input` (filling the buffer when it is empty; empty at end of
/// input), retrying a read a signal interrupted: the one place the line readers fill.
fn fill<R: std::io::BufRead>(input: &mut R) -> std::io::Result<&[u8]> {
    loop {
        match input.fill_buf() {
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
            Ok(_) => break,
        }
    }
    // Filled: this call returns the buffer without reading.
    input.fill_buf()
}

/// Whether `path` is a regular file (symlinks followed): what a reader that must see the end
/// of its input, or cut it back (`--resume`), may open. A missing file is `Ok(None)`.
pub fn regular_file_kind(path: &Path) -> std::io::Result<Option<&'static str>> {
    match std::fs::metadata(path) {
        Ok(m) if m.file_type().is_file() => Ok(None),
        Ok(m) => Ok(Some(refused_kind(&m).unwrap_or("a pipe"))),
        Err(e) => Err(e),
    }
}

/// One line of a bounded line reader: its bytes (without the newline), or the sign that it
/// went over the cap.
#[derive(Debug, PartialEq, Eq)]
pub enum BoundedLine {
    /// A line within the cap, without its `\n`.
    Line(Vec<u8>),
    /// A line over the cap: more than the cap was read and dropped, and the rest of the line
    /// is still unread ([`skip_line`] drops it).
    TooLong,
}

/// Reads the next line of `input`, holding at most `max` bytes of it: `Ok(None)` at end of
/// input. The second value says whether the line ended with a newline. A longer line is
/// [`BoundedLine::TooLong`] as soon as it passes `max`, so a line without end (`/dev/zero`)
/// is reported without waiting for it.
pub fn read_line_bounded<R: std::io::BufRead>(
    input: &mut R,
    max: usize,
) -> std::io::Result<Option<(BoundedLine, bool)>> {
    let mut line = Vec::new();
    loop {
        let buf = fill(input)?;
        if buf.is_empty() {
            return Ok((!line.is_empty()).then_some((BoundedLine::Line(line), false)));
        }
        let (chunk, newline) = match buf.iter().position(|&b| b == b'\n') {
            Some(i) => (&buf[..i], true),
            None => (buf, false),
        };
        if line.len() + chunk.len() > max {
            let n = chunk.len();
            input.consume(n);
            return Ok(Some((BoundedLine::TooLong, false)));
        }
        line.extend_from_slice(chunk);
        let used = chunk.len() + usize::from(newline);
        input.consume(used);
        if newline {
            return Ok(Some((BoundedLine::Line(line), true)));
        }
    }
}

/// Drops the rest of the current line of `input`, its newline included, in bounded memory.
/// Returns the bytes dropped and whether a newline ended them (`false`: end of input).
pub fn skip_line<R: std::io::BufRead>(input: &mut R) -> std::io::Result<(u64, bool)> {
    let mut dropped = 0u64;
    loop {
        let buf = fill(input)?;
        if buf.is_empty() {
            return Ok((dropped, false));
        }
        match buf.iter().position(|&b| b == b'\n') {
            Some(i) => {
                input.consume(i + 1);
                return Ok((dropped + i as u64, true));
            }
            None => {
                let n = buf.len();
                input.consume(n);
                dropped += n as u64;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bounded_reader_drops_an_over_long_line_and_goes_on() {
        let text = format!("ab\n{}\ncd", "x".repeat(100));
        let mut r = std::io::BufReader::with_capacity(7, text.as_bytes());
        let next = |r: &mut std::io::BufReader<&[u8]>| read_line_bounded(r, 10).unwrap();
        assert_eq!(
            next(&mut r),
            Some((BoundedLine::Line(b"ab".to_vec()), true))
        );
        assert_eq!(next(&mut r), Some((BoundedLine::TooLong, false)));
        let (dropped, newline) = skip_line(&mut r).unwrap();
        assert!(newline && dropped < 100, "{dropped}");
        assert_eq!(
            next(&mut r),
            Some((BoundedLine::Line(b"cd".to_vec()), false))
        );
        assert_eq!(next(&mut r), None);
        // Exactly the cap is within it.
        let mut r = std::io::BufReader::new(&b"0123456789\n"[..]);
        assert_eq!(
            next(&mut r),
            Some((BoundedLine::Line(b"0123456789".to_vec()), true))
        );
    }

    #[test]
    fn a_file_is_refused_by_kind_and_size_before_it_is_read() {
        let dir = tempfile::tempdir().unwrap();
        let e = read_file(dir.path()).unwrap_err().to_string();
        assert_eq!(e, "not a regular file (it is a directory)");
        #[cfg(unix)]
        {
            let e = read_file(Path::new("/dev/zero")).unwrap_err().to_string();
            assert_eq!(e, "not a regular file (it is a character device)");
        }
        let big = dir.path().join("big");
        let f = std::fs::File::create(&big).unwrap();
        f.set_len(MAX_FILE_BYTES + 1).unwrap(); // sparse: no disk used
        let e = read_file(&big).unwrap_err().to_string();
        assert!(e.contains("MAX_FILE_BYTES") && e.contains("64 MiB"), "{e}");
    }
}
