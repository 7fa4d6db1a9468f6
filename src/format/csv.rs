//! Result lines as CSV: one header row, then one row per result (`--format csv`).
//!
//! The columns are [`CSV_COLUMNS`], the [result line](super::result_line)'s fields under their
//! JSON names — but `agents`, the line's `num_agents` — without its `paths`, `trace` and
//! `stats`: the row a spreadsheet or a plotting script wants, as MAPF-LNS2 and CBSH2-RTC
//! write one per run. `map` and `scen` are the file stems of a Moving AI instance
//! (`random-32-32-10`, `random-32-32-10-random-1`), empty for other instances; an absent
//! value is an empty field. Fields are quoted as RFC 4180 says: a field holding a comma, a
//! double quote or a line break is wrapped in double quotes, its quotes doubled. Rows end in
//! `\n`.

use std::borrow::Cow;

use super::SolveResult;

/// The columns of a results CSV, in order.
pub const CSV_COLUMNS: [&str; 19] = [
    "map",
    "scen",
    "agents",
    "name",
    "algorithm",
    "label",
    "status",
    "optimal",
    "cost",
    "soc",
    "makespan",
    "lower_bound",
    "first_cost",
    "first_solution_ms",
    "best_solution_ms",
    "time_ms",
    "seed",
    "separation",
    "error",
];

/// One field, quoted when it must be (see the module docs).
pub fn csv_field(text: &str) -> Cow<'_, str> {
    if text.contains([',', '"', '\n', '\r']) {
        Cow::Owned(format!("\"{}\"", text.replace('"', "\"\"")))
    } else {
        Cow::Borrowed(text)
    }
}

/// One row of fields, each quoted when it must be, ending in `\n`.
pub fn csv_row<S: AsRef<str>>(fields: impl IntoIterator<Item = S>) -> String {
    let fields: Vec<String> = fields
        .into_iter()
        .map(|f| csv_field(f.as_ref()).into_owned())
        .collect();
    let mut row = fields.join(",");
    row.push('\n');
    row
}

/// The header row of a results CSV.
pub fn csv_header() -> String {
    csv_row(CSV_COLUMNS)
}

/// How result lines are written: JSON lines (the default, which `--resume`, `validate` and
/// `report` read) or CSV rows (`--format csv`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ResultFormat {
    /// One JSON object per line ([`super::result_line`]).
    #[default]
    Jsonl,
    /// A header row, then one row per result (the module docs).
    Csv,
}

crate::choice::choices!(ResultFormat, "a result format", { Jsonl => "jsonl", Csv => "csv" });

impl ResultFormat {
    /// What comes before the first result: the CSV header row.
    pub fn header(self) -> Option<String> {
        match self {
            ResultFormat::Jsonl => None,
            ResultFormat::Csv => Some(csv_header()),
        }
    }

    /// One result in this format, ending in `\n`.
    pub fn line(self, r: &SolveResult) -> String {
        match self {
            ResultFormat::Jsonl => {
                let mut line = r.to_json_line();
                line.push('\n');
                line
            }
            ResultFormat::Csv => r.to_csv_row(),
        }
    }
}

fn opt<T: ToString>(v: Option<T>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

impl SolveResult {
    /// The result as a row of [`CSV_COLUMNS`], ending in `\n`.
    pub fn to_csv_row(&self) -> String {
        let cells = CSV_COLUMNS.map(|c| match c {
            "map" => opt(self.map.as_deref()),
            "scen" => opt(self.scen.as_deref()),
            "agents" => opt(self.num_agents),
            "name" => self.name.clone(),
            "algorithm" => self.algorithm.clone(),
            "label" => opt(self.label.as_deref()),
            "status" => self.status.as_str().to_owned(),
            "optimal" => self.optimal.to_string(),
            "cost" => opt(self.cost),
            "soc" => opt(self.soc),
            "makespan" => opt(self.makespan),
            "lower_bound" => opt(self.lower_bound),
            "first_cost" => opt(self.first_cost),
            "first_solution_ms" => opt(self.first_solution_ms),
            "best_solution_ms" => opt(self.best_solution_ms),
            "time_ms" => self.time_ms.to_string(),
            "seed" => self.seed.to_string(),
            "separation" => opt(self.separation),
            "error" => opt(self.error.as_deref()),
            other => unreachable!("column `{other}` has no field"),
        });
        csv_row(cells)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_column_is_a_field_of_the_result_line() {
        let mut r = SolveResult::new("x", "seq", 1);
        r.map = Some("m".into());
        r.scen = Some("s".into());
        r.label = Some("l".into());
        let line: serde_json::Value = serde_json::from_str(&r.to_json_line()).unwrap();
        for c in CSV_COLUMNS {
            let field = if c == "agents" { "num_agents" } else { c };
            assert!(
                line.get(field).is_some(),
                "column `{c}` is no field of the line"
            );
        }
    }

    #[test]
    fn quotes_what_must_be_quoted() {
        assert_eq!(csv_field("plain"), "plain");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(csv_field("two\nlines"), "\"two\nlines\"");
        assert_eq!(csv_row(["a", "b,c", ""]), "a,\"b,c\",\n");
        let mut r = SolveResult::error("n", "seq", 3, "x.scen: line 2, column 4: bad");
        r.num_agents = Some(5);
        let row = r.to_csv_row();
        assert_eq!(
            row,
            ",,5,n,seq,,error,false,,,,,,,,0,3,,\"x.scen: line 2, column 4: bad\"\n"
        );
        assert_eq!(csv_header().matches(',').count(), CSV_COLUMNS.len() - 1);
    }
}
