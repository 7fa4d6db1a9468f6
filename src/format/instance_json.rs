//! The instance JSON format, as a file or as one line of a JSON-lines stream.
//!
//! ```json
//! {
//!   "name": "paper-30x30-n5-017",
//!   "map": ["..@...",
//!           "......"],
//!   "agents": [{"start": [0, 0], "goal": [5, 1]},
//!              {"start": [5, 0], "goal": [0, 1]}],
//!   "separation": 0.8
//! }
//! ```
//!
//! - `map`: the grid's rows, top to bottom, all of one length; `.` `G` `S` are free cells,
//!   `@` `O` `T` `W` blocked (the Moving AI characters). Instead of `map`, `map_file` may
//!   name a Moving AI `.map` file, relative to the instance file (not allowed in streams).
//! - `agents`: at least one; `start` and `goal` are `[x, y]`, `x` the column from the left,
//!   `y` the row from the top, on free cells. Starts must be pairwise more than the
//!   separation apart, and so must goals (see [`crate::model`]).
//! - `name`: optional (default: the file stem; in a stream, `line-N`).
//! - `separation`: optional, a positive finite number (default
//!   [`DEFAULT_SEPARATION`] = 0.8); `--separation` overrides it.
//! - `id`: optional, any JSON value, echoed in the instance's result line.
//! - Any other field is an error naming it. A stream line may also carry `algorithm`,
//!   `time_limit_ms` and `seed` for its own solve ([`crate::engine::stream`]).
//!
//! The object is read through `serde_json::Value` rather than a derived struct, so that
//! every error names the exact field (`agents[2].goal`) and unknown fields are rejected by
//! name; the same reader serves files and stream lines.
//!
//! ```
//! use marrt::format::{ReadOptions, parse_instance};
//!
//! let text = r#"{"map": ["...", ".@."], "agents": [{"start": [0, 0], "goal": [2, 1]}]}"#;
//! let opts = ReadOptions {
//!     source: "example".into(),
//!     base_dir: None,
//!     default_name: "example".into(),
//!     separation_override: None,
//!     extra_fields: vec![],
//! };
//! let instance = parse_instance(text, &opts)?;
//! assert_eq!((instance.grid().width(), instance.separation()), (3, 0.8));
//! let bad = text.replace("[2, 1]", "[1, 1]"); // an obstacle
//! let e = parse_instance(&bad, &opts).unwrap_err().to_string();
//! assert!(e.contains("agents[0].goal"), "{e}");
//! # Ok::<(), marrt::FormatError>(())
//! ```

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde_json::{Map, Value};

use super::error::{FormatError, Location};
use super::movingai::{grid_from_rows, load_map, read_text};
use crate::model::{DEFAULT_SEPARATION, Instance, InstanceError};

/// The fields an instance object may have.
pub const INSTANCE_FIELDS: [&str; 5] = ["name", "map", "map_file", "agents", "separation"];

/// How to read one instance object.
#[derive(Clone, Debug)]
pub struct ReadOptions {
    /// The input's name in error messages (a path, `<stdin> line 3`).
    pub source: String,
    /// The directory `map_file` is relative to (`None`: `map_file` is not allowed).
    pub base_dir: Option<PathBuf>,
    /// The name when the object has none (a file's stem).
    pub default_name: String,
    /// A separation that overrides the instance's own (`--separation`).
    pub separation_override: Option<f64>,
    /// Fields besides [`INSTANCE_FIELDS`] that the caller handles (`id` in streams).
    pub extra_fields: Vec<&'static str>,
}

/// Loads an instance file (`.json`, the format of the [module docs](self)). The name defaults to the file stem. An `id`
/// field is allowed (front ends echo it: see [`load_instance_with_id`]); any other unknown
/// field is an error.
pub fn load_instance(
    path: &Path,
    separation_override: Option<f64>,
) -> Result<Instance, FormatError> {
    load_instance_with_id(path, separation_override).map(|(instance, _)| instance)
}

/// [`load_instance`], also returning the file's `id` field, which result lines echo.
pub fn load_instance_with_id(
    path: &Path,
    separation_override: Option<f64>,
) -> Result<(Instance, Option<Value>), FormatError> {
    let text = read_text(path)?;
    let opts = ReadOptions {
        source: path.display().to_string(),
        base_dir: Some(path.parent().map(Path::to_path_buf).unwrap_or_default()),
        default_name: path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
        separation_override,
        extra_fields: vec!["id"],
    };
    let value: Value =
        serde_json::from_str(&text).map_err(|e| json_syntax_error(&opts.source, &e))?;
    let instance = instance_from_value(&value, &opts)?;
    Ok((instance, value.get("id").cloned()))
}

/// Parses JSON text holding one instance object.
pub fn parse_instance(text: &str, opts: &ReadOptions) -> Result<Instance, FormatError> {
    let value: Value =
        serde_json::from_str(text).map_err(|e| json_syntax_error(&opts.source, &e))?;
    instance_from_value(&value, opts)
}

/// The error for malformed JSON, at its line and column.
pub fn json_syntax_error(source: &str, e: &serde_json::Error) -> FormatError {
    FormatError {
        input: source.to_owned(),
        location: Location::Line(e.line(), Some(e.column())),
        message: format!("invalid JSON: {}", json_problem(e)),
    }
}

/// What is wrong with malformed JSON, in words a person reads (serde's "expected ident" is
/// its tokenizer's view of a bare word), without serde's "at line L column C" suffix.
pub fn json_problem(e: &serde_json::Error) -> String {
    let msg = e.to_string();
    let msg = msg.split(" at line ").next().unwrap_or(&msg);
    match msg {
        "expected ident" => "a bare word; text must be a \"quoted string\", and the only \
                             bare words are true, false and null"
            .to_owned(),
        "expected value" => "expected a value here: an object {…}, array […], \"string\", \
                             number, true, false or null"
            .to_owned(),
        "EOF while parsing an object" | "EOF while parsing a list" => {
            format!("{msg}: the text ends before the closing bracket")
        }
        _ => msg.to_owned(),
    }
}

/// Builds an instance from a parsed JSON object.
pub fn instance_from_value(value: &Value, opts: &ReadOptions) -> Result<Instance, FormatError> {
    let src = opts.source.as_str();
    let obj = value
        .as_object()
        .ok_or_else(|| FormatError::whole(src, "an instance must be a JSON object"))?;
    for key in obj.keys() {
        if !INSTANCE_FIELDS.contains(&key.as_str()) && !opts.extra_fields.contains(&key.as_str()) {
            let mut known: Vec<&str> = INSTANCE_FIELDS.to_vec();
            known.extend(&opts.extra_fields);
            return Err(FormatError::field(
                src,
                key,
                format!("unknown field (known: {})", known.join(", ")),
            ));
        }
    }
    let name = match obj.get("name") {
        None | Some(Value::Null) => opts.default_name.clone(),
        Some(Value::String(s)) => s.clone(),
        Some(_) => return Err(FormatError::field(src, "name", "must be a string")),
    };
    let grid = Arc::new(match (obj.get("map"), obj.get("map_file")) {
        (Some(_), Some(_)) => {
            return Err(FormatError::whole(
                src,
                "give `map` or `map_file`, not both",
            ));
        }
        (None, None) => return Err(FormatError::whole(src, "missing `map` (or `map_file`)")),
        (Some(map), None) => {
            let rows = map.as_array().ok_or_else(|| {
                FormatError::field(src, "map", "must be an array of strings, one per row")
            })?;
            let rows: Vec<&str> = rows
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    r.as_str().ok_or_else(|| {
                        FormatError::field(src, format!("map[{i}]"), "must be a string")
                    })
                })
                .collect::<Result<_, _>>()?;
            grid_from_rows(&rows, |r, c, m| {
                let field = match c {
                    Some(c) => format!("map[{r}], column {c}"),
                    None => format!("map[{r}]"),
                };
                FormatError::field(src, field, m)
            })?
        }
        (None, Some(file)) => {
            let file = file
                .as_str()
                .ok_or_else(|| FormatError::field(src, "map_file", "must be a string"))?;
            let Some(base) = &opts.base_dir else {
                return Err(FormatError::field(
                    src,
                    "map_file",
                    "is only allowed in instance files; give `map` inline",
                ));
            };
            load_map(&base.join(file))
                .map_err(|e| FormatError::field(src, "map_file", e.to_string()))?
        }
    });
    let agents = obj
        .get("agents")
        .ok_or_else(|| FormatError::whole(src, "missing `agents`"))?
        .as_array()
        .ok_or_else(|| {
            FormatError::field(
                src,
                "agents",
                "must be an array of {\"start\": [x, y], \"goal\": [x, y]}",
            )
        })?;
    let mut coords = Vec::with_capacity(agents.len());
    for (i, a) in agents.iter().enumerate() {
        let a = a.as_object().ok_or_else(|| {
            FormatError::field(
                src,
                format!("agents[{i}]"),
                "must be an object with `start` and `goal`",
            )
        })?;
        for key in a.keys() {
            if key != "start" && key != "goal" {
                return Err(FormatError::field(
                    src,
                    format!("agents[{i}].{key}"),
                    "unknown field (known: start, goal)",
                ));
            }
        }
        coords.push((point(src, a, i, "start")?, point(src, a, i, "goal")?));
    }
    let separation = match (opts.separation_override, obj.get("separation")) {
        (Some(d), _) => d,
        (None, None | Some(Value::Null)) => DEFAULT_SEPARATION,
        (None, Some(v)) => v
            .as_f64()
            .ok_or_else(|| FormatError::field(src, "separation", "must be a number"))?,
    };
    Instance::from_coords(name, grid, &coords, separation).map_err(|e| instance_error(src, e))
}

fn point(
    src: &str,
    agent: &Map<String, Value>,
    i: usize,
    key: &str,
) -> Result<[i64; 2], FormatError> {
    let field = format!("agents[{i}].{key}");
    let v = agent
        .get(key)
        .ok_or_else(|| FormatError::field(src, &field, "missing"))?;
    match v.as_array().map(Vec::as_slice) {
        Some([x, y]) => match (x.as_i64(), y.as_i64()) {
            (Some(x), Some(y)) => Ok([x, y]),
            _ => Err(FormatError::field(
                src,
                field,
                "coordinates must be whole numbers",
            )),
        },
        _ => Err(FormatError::field(src, field, "must be [x, y]")),
    }
}

/// An instance error as a format error (its message already names the field).
pub fn instance_error(src: &str, e: InstanceError) -> FormatError {
    FormatError::whole(src, e.to_string())
}

/// The instance as a JSON object value (inline `map`).
pub fn instance_to_value(instance: &Instance) -> Value {
    let grid = instance.grid();
    let xy = |c| {
        let (x, y) = grid.xy(c);
        Value::from(vec![x, y])
    };
    let agents: Vec<Value> = instance
        .agents()
        .iter()
        .map(|a| {
            let mut m = Map::new();
            m.insert("start".into(), xy(a.start));
            m.insert("goal".into(), xy(a.goal));
            Value::Object(m)
        })
        .collect();
    let mut m = Map::new();
    m.insert("name".into(), instance.name().into());
    m.insert("map".into(), grid.to_rows().into());
    m.insert("agents".into(), agents.into());
    m.insert("separation".into(), instance.separation().into());
    Value::Object(m)
}

/// The instance on one line, for JSON-lines streams.
pub fn instance_to_json_line(instance: &Instance) -> String {
    instance_to_value(instance).to_string()
}

/// The instance as a readable file: one map row and one agent per line.
pub fn instance_to_json_pretty(instance: &Instance) -> String {
    let grid = instance.grid();
    let mut s = String::new();
    s.push_str("{\n");
    s.push_str(&format!("  \"name\": {},\n", Value::from(instance.name())));
    s.push_str("  \"map\": [\n");
    let rows = grid.to_rows();
    for (i, row) in rows.iter().enumerate() {
        let comma = if i + 1 < rows.len() { "," } else { "" };
        s.push_str(&format!("    \"{row}\"{comma}\n"));
    }
    s.push_str("  ],\n  \"agents\": [\n");
    for (i, a) in instance.agents().iter().enumerate() {
        let (sx, sy) = grid.xy(a.start);
        let (gx, gy) = grid.xy(a.goal);
        let comma = if i + 1 < instance.num_agents() {
            ","
        } else {
            ""
        };
        s.push_str(&format!(
            "    {{\"start\": [{sx}, {sy}], \"goal\": [{gx}, {gy}]}}{comma}\n"
        ));
    }
    s.push_str(&format!(
        "  ],\n  \"separation\": {}\n}}\n",
        Value::from(instance.separation())
    ));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts() -> ReadOptions {
        ReadOptions {
            source: "t.json".into(),
            base_dir: None,
            default_name: "t".into(),
            separation_override: None,
            extra_fields: vec![],
        }
    }

    #[test]
    fn round_trips_through_both_layouts() {
        let text = r#"{"map": ["..@", "..."], "agents": [{"start": [0,0], "goal": [2,1]}]}"#;
        let inst = parse_instance(text, &opts()).unwrap();
        assert_eq!(inst.name(), "t");
        assert_eq!(inst.separation(), DEFAULT_SEPARATION);
        for text in [instance_to_json_pretty(&inst), instance_to_json_line(&inst)] {
            let back = parse_instance(&text, &opts()).unwrap();
            assert_eq!(back.agents(), inst.agents());
            assert_eq!(back.grid(), inst.grid());
        }
    }

    #[test]
    fn errors_name_the_field() {
        let e = |t: &str| parse_instance(t, &opts()).unwrap_err().to_string();
        assert_eq!(
            e(r#"{"map": ["..", ".."], "agents": [{"start": [0,0], "goal": [5,1]}]}"#),
            "t.json: agents[0].goal: [5, 1] is outside the 2×2 map"
        );
        assert!(
            e(r#"{"map": [".."], "agents": [], "colour": 1}"#).contains("colour: unknown field")
        );
        assert!(e("{\"map\": [\"..\"],\n \"agents\": [}").starts_with("t.json:2:"));
    }
}
