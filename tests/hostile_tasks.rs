//! A job at the task limit is run without its task list held whole: the heap a batch uses
//! at its start does not grow with its tasks. Measured by a counting allocator (this binary's
//! only test, so no other test's allocations are counted), not by wall-clock or RSS.

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use marrt::engine::job::parse_job;
use marrt::engine::{BatchOptions, EngineError, Progress, run_batch};

/// The system allocator, counting the bytes live and the most live since [`reset_peak`].
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's contract is `System.alloc`'s.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let live = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(live, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract is `System.dealloc`'s.
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn reset_peak() -> usize {
    let live = LIVE.load(Ordering::Relaxed);
    PEAK.store(live, Ordering::Relaxed);
    live
}

#[cfg(target_os = "linux")]
#[test]
fn a_job_of_many_tasks_starts_solving_without_making_them_all() {
    // 300 000 tasks: one instance, one configuration, 300 000 seeds. A task as a value holds
    // its key, label, algorithm and settings, a few hundred bytes: the list whole would be
    // ~100 MB. The output is a full disk, so the batch ends at its first result line.
    let base = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/data/examples"));
    let text = r#"{"sources": [{"files": ["swap.json"]}],
                   "configs": [{"algorithm": "lacam", "time_limit": "1s"}],
                   "repetitions": 300000}"#;
    let before = reset_peak();
    let job = parse_job(text, base).unwrap();
    assert_eq!(job.tasks.len(), 300_000);
    let opts = BatchOptions {
        threads: 1,
        progress: Progress::Off,
        ..BatchOptions::new("/dev/full")
    };
    let e = run_batch(job.tasks, &opts).unwrap_err();
    assert!(
        matches!(&e, EngineError::Io { path, message } if path == Path::new("/dev/full") && message.contains("write a result line")),
        "{e}"
    );
    let grew = PEAK.load(Ordering::Relaxed) - before;
    assert!(
        grew < 8 << 20,
        "the batch's heap grew by {grew} bytes for 300 000 tasks"
    );
}
