//! The search machinery several algorithms share and no user selects by name: the pieces an
//! algorithm in [`crate::algorithms`] is built from.
//!
//! - [`spacetime`] — one agent's cheapest path under the separation rule around what
//!   constrains it (time-expanded A\* and SIPP), and the path table of the others' paths;
//!   the low level of pp, CBS, ID, LNS and LaCAM's guide paths.
//! - [`joint`] — A\* over the joint states of a group of agents (joint moves or operator
//!   decomposition), shared by `ja`, `od`, `odid` and `oa`.
//! - [`conflicts`] — the first step at which two paths break the separation rule.
//! - [`independence`] — Standley's independence detection over groups planned with
//!   [`joint`], shared by `odid` and `oa`.
//! - [`retime`] — a plan made under the classic rule executed under a finer separation.

pub mod conflicts;
pub mod independence;
pub mod joint;
pub mod retime;
pub mod spacetime;
