//! Running the built `marrt` binary from the integration tests, and reading what it writes.
//!
//! One runner for every test that drives the command line, so that each of them feeds stdin
//! the same way (on a thread: a child that answers before reading everything cannot deadlock
//! the test) and reports a signal death the same way (exit code -1).

use std::ffi::OsStr;
use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};

use marrt::SolveResult;

/// The binary Cargo built for these tests.
pub const BIN: &str = env!("CARGO_BIN_EXE_marrt");

/// One invocation of the binary, configured by the builder methods and ended by [`Marrt::run`].
/// Stdin is empty (`/dev/null`) unless [`Marrt::stdin`] gives it text; stdout and stderr are
/// captured unless [`Marrt::stdout`] sends stdout elsewhere.
pub struct Marrt {
    cmd: Command,
    stdin: Option<Vec<u8>>,
}

impl Marrt {
    /// `marrt ARGS…`, run in the test's working directory.
    pub fn new<S: AsRef<OsStr>>(args: &[S]) -> Marrt {
        let mut cmd = Command::new(BIN);
        cmd.args(args).stdout(Stdio::piped()).stderr(Stdio::piped());
        Marrt { cmd, stdin: None }
    }

    /// Runs a command a test built itself (extra arguments, a working directory), with
    /// stdout and stderr captured.
    pub fn from_command(mut cmd: Command) -> Marrt {
        cmd.stdout(Stdio::piped()).stderr(Stdio::piped());
        Marrt { cmd, stdin: None }
    }

    /// Runs in `dir`, so relative paths in the arguments and the output are resolved there.
    pub fn dir(mut self, dir: &Path) -> Marrt {
        self.cmd.current_dir(dir);
        self
    }

    /// Feeds `text` on stdin, then closes it. A command that exits without reading it all is
    /// fine: the closed pipe is ignored.
    pub fn stdin(mut self, text: impl Into<Vec<u8>>) -> Marrt {
        self.stdin = Some(text.into());
        self
    }

    /// Sends stdout to `to` (a file, `/dev/full`, …) instead of capturing it; the captured
    /// stdout is then empty.
    pub fn stdout(mut self, to: impl Into<Stdio>) -> Marrt {
        self.cmd.stdout(to);
        self
    }

    /// Sets an environment variable of the child.
    pub fn env(mut self, key: &str, value: impl AsRef<OsStr>) -> Marrt {
        self.cmd.env(key, value);
        self
    }

    /// Runs to the end: (exit code, or -1 when a signal ended it; stdout; stderr), the text
    /// decoded lossily so a test of hostile input still gets to its assertion.
    pub fn run(mut self) -> (i32, String, String) {
        self.cmd.stdin(match self.stdin {
            Some(_) => Stdio::piped(),
            None => Stdio::null(),
        });
        let mut child = self.cmd.spawn().expect("the marrt binary starts");
        let feeder = self.stdin.map(|text| {
            let mut pipe = child.stdin.take().expect("stdin is piped");
            std::thread::spawn(move || {
                let _ = pipe.write_all(&text);
            })
        });
        let out = child.wait_with_output().expect("the marrt binary runs");
        if let Some(feeder) = feeder {
            feeder.join().expect("the stdin feeder ends");
        }
        (
            out.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    }
}

/// `marrt ARGS…` in `dir` with empty stdin: (exit code, stdout, stderr).
pub fn marrt_in(args: &[&str], dir: &Path) -> (i32, String, String) {
    Marrt::new(args).dir(dir).run()
}

/// `marrt ARGS…` in the test's working directory with empty stdin: (exit code, stdout, stderr).
pub fn marrt(args: &[&str]) -> (i32, String, String) {
    Marrt::new(args).run()
}

/// Every line of `text` as a result line; panics naming the line that is not one.
pub fn result_lines(text: &str) -> Vec<SolveResult> {
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            SolveResult::from_json_line(l)
                .unwrap_or_else(|e| panic!("line {} is not a result line: {e}: {l}", i + 1))
        })
        .collect()
}

/// The result lines of the file at `path`, which must end in a whole line (a torn last line
/// fails the test); a missing file has none.
pub fn result_file(path: &Path) -> Vec<SolveResult> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        text.is_empty() || text.ends_with('\n'),
        "{} ends in a torn line",
        path.display()
    );
    result_lines(&text)
}
