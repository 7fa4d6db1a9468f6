//! Where parallel LNS threads post the changes they accepted, round by round, and take the
//! others' — one round late, so that a thread waits only for a thread a whole round behind.
//!
//! Thread `w` ends its round `r` by taking every other thread's round `r − 1` post (waiting
//! for it if need be) and then posting its own round `r`. So the threads may drift a round
//! apart without waiting for each other, and what each takes is fixed by the rounds, not by
//! when it gets there: with rounds of fixed work (see [`super`]) a run under an iteration cap
//! is a function of the instance, the settings and the seed. A thread that stops posts its
//! last round as such; the others then stop asking it (under a cap each thread stops at its
//! own count, and the others go on to theirs).
//!
//! Every few rounds (`resync`, see [`super`]) a post also carries a [`Snapshot`] of its
//! thread's plan, so that the threads can converge on the cheapest one.
//!
//! A post lives in a ring of three per thread. Taking `r − 1` before posting `r` keeps every
//! thread at most one round ahead of the slowest post it still needs, so when `w` takes
//! `v`'s round `r − 1`, `v` has posted at most round `r`, and the ring still holds `r − 1`.

use std::sync::Arc;

use parking_lot::{Condvar, Mutex};

use super::worker::Change;
use crate::model::Cell;

/// One thread's round: the changes it accepted, in order, and on a round of convergence its
/// plan as it stood when posted.
pub(super) struct Round {
    pub(super) changes: Vec<Change>,
    pub(super) snapshot: Option<Snapshot>,
}

/// A thread's plan at the end of a round: its paths (final waits trimmed) and their total.
pub(super) struct Snapshot {
    pub(super) total: u64,
    pub(super) paths: Vec<Vec<Cell>>,
}

/// A posted round, shared by the threads that take it.
pub(super) type Post = Arc<Round>;

/// A thread's recent posts.
#[derive(Default)]
struct Posts {
    /// Round `r`'s post in slot `r % 3`, with its round.
    ring: [Option<(u64, Post)>; 3],
    /// The round of its last post, if it stopped after it.
    last: Option<u64>,
}

/// The posts of every thread of one LNS solve.
pub(super) struct Board {
    posts: Mutex<Vec<Posts>>,
    posted: Condvar,
}

impl Board {
    /// A board for `threads` threads, with nothing posted.
    pub(super) fn new(threads: usize) -> Board {
        Board {
            posts: Mutex::new((0..threads).map(|_| Posts::default()).collect()),
            posted: Condvar::new(),
        }
    }

    /// Posts thread `w`'s round `round` (its rounds are posted in order from 0); `last` when
    /// the thread stops after it.
    pub(super) fn post(&self, w: usize, round: u64, post: Post, last: bool) {
        let mut posts = self.posts.lock();
        let p = &mut posts[w];
        p.ring[(round % 3) as usize] = Some((round, post));
        if last {
            p.last = Some(round);
        }
        drop(posts);
        self.posted.notify_all();
    }

    /// Every other thread's round `round` post with the thread's index, in thread order,
    /// waiting for those not posted yet; a thread whose last post came before `round` gives
    /// nothing.
    pub(super) fn take(&self, w: usize, round: u64) -> Vec<(usize, Post)> {
        let mut posts = self.posts.lock();
        let mut out = Vec::new();
        for v in (0..posts.len()).filter(|&v| v != w) {
            loop {
                let p = &posts[v];
                if let Some((r, post)) = &p.ring[(round % 3) as usize]
                    && *r == round
                {
                    out.push((v, Arc::clone(post)));
                    break;
                }
                if p.last.is_some_and(|l| l < round) {
                    break;
                }
                self.posted.wait(&mut posts);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn change(agent: u32) -> Post {
        Arc::new(Round {
            changes: vec![Change {
                agents: vec![agent],
                paths: Vec::new(),
                old: Vec::new(),
            }],
            snapshot: None,
        })
    }

    #[test]
    fn a_thread_takes_the_others_round_once_posted_and_nothing_after_their_last() {
        let board = Board::new(3);
        board.post(1, 0, change(1), false);
        board.post(2, 0, change(2), true);
        let posts = board.take(0, 0);
        let agents: Vec<(usize, u32)> = posts
            .iter()
            .map(|(v, p)| (*v, p.changes[0].agents[0]))
            .collect();
        assert_eq!(agents, [(1, 1), (2, 2)]);
        // Thread 2 stopped after round 0; thread 1's round 1 comes from another thread.
        std::thread::scope(|s| {
            s.spawn(|| board.post(1, 1, change(11), false));
            let posts = board.take(0, 1);
            assert_eq!(posts.len(), 1);
            assert_eq!(posts[0].1.changes[0].agents, [11]);
        });
    }
}
