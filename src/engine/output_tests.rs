//! The results file's tests: torn tails, bounded reads, error lines redone, the lock, and a
//! disk that fills up mid-line.

use super::*;

fn line(key: &str, status: Status) -> String {
    let mut r = SolveResult::new(key, "seq", 1);
    r.key = Some(key.into());
    r.status = status;
    format!("{}\n", r.to_json_line())
}

#[test]
fn a_torn_last_line_is_cut_and_earlier_lines_kept() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.jsonl");
    let whole = line("ka", Status::Solved);
    let half = &whole[..whole.len() / 2];
    std::fs::write(&path, format!("{whole}{half}")).unwrap();
    assert_eq!(read_results(&path).unwrap().len(), 1);
    let o = open_output(&path, true, false).unwrap();
    assert!(o.torn && o.done.contains("ka"));
    assert_eq!(std::fs::read_to_string(&path).unwrap(), whole);
    drop(o);
    // A whole line without its newline is torn too: the newline is written with it.
    std::fs::write(&path, format!("{whole}{}", whole.trim_end())).unwrap();
    assert_eq!(read_results(&path).unwrap().len(), 1);
    // A bad line in the middle is an error naming it.
    std::fs::write(&path, format!("{{oops\n{whole}")).unwrap();
    let e = read_results(&path).unwrap_err().to_string();
    assert!(e.contains("line 1"), "{e}");
    assert!(matches!(
        open_output(&path, false, false),
        Err(EngineError::OutputExists(_))
    ));
}

#[test]
fn an_over_long_line_is_read_in_bounded_memory_and_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.jsonl");
    let whole = line("ka", Status::Solved);
    // Just above the cap, then a good line: the long one is an error naming its line.
    let long = "x".repeat(MAX_LINE_BYTES + 1);
    std::fs::write(&path, format!("{whole}{long}\n{whole}")).unwrap();
    let e = read_results(&path).unwrap_err().to_string();
    assert!(e.contains(":2:") && e.contains("MAX_LINE_BYTES"), "{e}");
    // As the last line, unterminated, it is a torn tail and is cut.
    std::fs::write(&path, format!("{whole}{long}")).unwrap();
    let o = open_output(&path, true, false).unwrap();
    assert!(o.torn);
    drop(o);
    assert_eq!(std::fs::read_to_string(&path).unwrap(), whole);
}

#[test]
fn error_lines_are_not_done_and_are_removed_when_redone() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.jsonl");
    let text = [
        line("a", Status::Solved),
        line("b", Status::Error),
        line("c", Status::Timeout),
        line("d", Status::Error),
        // An error line followed by an answer for the same key: the answer counts.
        line("c", Status::Error),
    ]
    .concat();
    std::fs::write(&path, &text).unwrap();
    let o = open_output(&path, true, false).unwrap();
    assert_eq!((o.done.len(), o.errors.len()), (2, 2));
    assert!(o.done.contains("a") && o.done.contains("c"));
    assert!(o.errors.contains("b") && o.errors.contains("d") && !o.errors.contains("a"));
    // Redo `b` only (`d` belongs to no task of this run): its line goes, the rest stay.
    let mut redo = KeySet::default();
    redo.insert("b");
    assert_eq!(o.writer.drop_error_lines(&redo).unwrap(), 1);
    let mut redone = SolveResult::new("b", "seq", 1);
    redone.key = Some("b".into());
    redone.status = Status::Solved;
    o.writer.write(&redone).unwrap();
    let keys: Vec<(String, Status)> = read_results(&path)
        .unwrap()
        .into_iter()
        .map(|r| (r.key.unwrap(), r.status))
        .collect();
    assert_eq!(
        keys,
        [
            ("a".into(), Status::Solved),
            ("c".into(), Status::Timeout),
            ("d".into(), Status::Error),
            ("c".into(), Status::Error),
            ("b".into(), Status::Solved),
        ]
    );
    // The rewritten file is still locked by this writer, and nothing is left beside it.
    assert!(matches!(
        open_output(&path, true, false),
        Err(EngineError::Locked(_))
    ));
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1, "{names:?}");
}

#[test]
fn one_writer_per_file_a_second_is_refused_until_the_first_is_done() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.jsonl");
    let first = open_output(&path, true, false).unwrap();
    let e = open_output(&path, true, false).err().unwrap().to_string();
    assert!(e.contains("r.jsonl") && e.contains("--wait"), "{e}");
    // A waiting run gets the file once the first one is done.
    let waiter = {
        let path = path.clone();
        std::thread::spawn(move || open_output(&path, true, true).map(|o| o.done.len()))
    };
    std::thread::sleep(std::time::Duration::from_millis(50));
    first
        .writer
        .write(&SolveResult::new("a", "seq", 1))
        .unwrap();
    drop(first);
    assert_eq!(waiter.join().unwrap().unwrap(), 0, "a line without a key");
}

#[cfg(unix)]
#[test]
fn only_a_regular_file_is_resumed_from() {
    let e = open_output(Path::new("/dev/zero"), true, false)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("/dev/zero") && e.contains("character device"),
        "{e}"
    );
}

/// A disk with room for `room` more bytes: a write beyond it writes what fits, then fails.
struct FullDisk {
    file: File,
    room: usize,
}

impl Write for FullDisk {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        if self.room == 0 {
            return Err(std::io::Error::from_raw_os_error(28)); // ENOSPC
        }
        let n = b.len().min(self.room);
        self.room -= n;
        self.file.write(&b[..n])
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl Sink for FullDisk {
    fn cut(&mut self, len: u64) -> std::io::Result<()> {
        self.file.set_len(len)
    }
}

#[test]
fn a_disk_that_fills_mid_line_leaves_whole_lines_and_names_the_output() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.jsonl");
    let one = line("k0", Status::Solved).len();
    for room in [0, 1, one - 1, one, one + 7, 3 * one + 1] {
        let file = OpenOptions::new()
            .create(true)
            .truncate(true)
            .write(true)
            .open(&path)
            .unwrap();
        let w = ResultWriter::with_sink(&path, Box::new(FullDisk { file, room }), 0);
        let mut written = 0;
        let error = (0..10).find_map(|i| {
            let mut r = SolveResult::new(&format!("k{i}"), "seq", 1);
            r.key = Some(format!("k{i}"));
            r.status = Status::Solved;
            match w.write(&r) {
                Ok(()) => {
                    written += 1;
                    None
                }
                Err(e) => Some(e.to_string()),
            }
        });
        let e = error.expect("the disk fills up");
        assert!(e.contains("r.jsonl") && e.contains("No space left"), "{e}");
        // Exactly the lines that fitted whole, each whole, and nothing of the one that did not.
        assert_eq!(written, room / one, "room {room}");
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text.len(), written * one, "room {room}");
        assert_eq!(read_results(&path).unwrap().len(), written);
    }
}
