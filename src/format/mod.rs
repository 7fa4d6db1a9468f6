//! File formats: [instance JSON](instance_json), [Moving AI maps and scenarios](movingai),
//! [result lines](result_line) and [their CSV rows](csv), the MAPF tools' [plan
//! files](plan_text), the output files of [other solvers](peer_run), and the [claims](claim)
//! a line or plan file makes — each module opening with its format's
//! definition.
//!
//! Every reader reports a [`FormatError`] that names the input, the line or field, and what
//! is wrong — so a user with thousands of files can fix the one that is bad. The concepts the
//! formats carry (cells, separation, costs) are defined in [`crate::model`].

pub mod claim;
pub mod csv;
pub mod error;
pub mod instance_json;
pub mod movingai;
pub mod peer_run;
pub mod plan_text;
pub mod result_line;

pub use csv::{CSV_COLUMNS, ResultFormat, csv_field, csv_header, csv_row};
pub use error::{FormatError, Location};
pub use instance_json::{
    ReadOptions, instance_to_json_line, instance_to_json_pretty, load_instance,
    load_instance_with_id, parse_instance,
};
pub use movingai::{load_map, load_scenario, map_to_text, parse_map, parse_scen, scen_to_text};
pub use peer_run::{PEER_SEPARATION, PeerKind, PeerRun, parse_peer_run};
pub use plan_text::{PlanText, parse_plan_text, write_plan_text};
pub use result_line::{SolveResult, Status};
