//! File formats: instance JSON (SPEC §4), Moving AI maps and scenarios, result lines (§7).
//!
//! The one idea: every reader reports a [`FormatError`] that names the input, the line or
//! field, and what is wrong — so a user with thousands of files can fix the one that is bad.

pub mod error;
pub mod instance_json;
pub mod movingai;
pub mod result;

pub use error::{FormatError, Location};
pub use instance_json::{
    ReadOptions, instance_to_json_line, instance_to_json_pretty, load_instance,
    load_instance_with_id, parse_instance,
};
pub use movingai::{load_map, load_scenario, parse_map, parse_scen};
pub use result::{SolveResult, Status};
