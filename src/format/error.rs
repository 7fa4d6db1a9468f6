//! The error every reader returns: which input, where in it, and what is wrong.

use std::fmt;

/// Where in an input a problem is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Location {
    /// Nowhere in particular (the file as a whole).
    Whole,
    /// A line (1-based), and a column (1-based) when known.
    Line(usize, Option<usize>),
    /// A field of a JSON object, as a path like `agents[2].goal`.
    Field(String),
}

/// A bad input, named precisely enough to fix it: `file:line:col: message`,
/// `file: field: message` or `file: message`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct FormatError {
    /// The input: a file path, or a name like `<stdin> line 12`.
    pub input: String,
    /// Where in it.
    pub location: Location,
    /// What is wrong.
    pub message: String,
}

impl FormatError {
    /// An error about the input as a whole.
    pub fn whole(source: impl Into<String>, message: impl Into<String>) -> FormatError {
        FormatError {
            input: source.into(),
            location: Location::Whole,
            message: message.into(),
        }
    }

    /// An error at a line (1-based).
    pub fn line(source: impl Into<String>, line: usize, message: impl Into<String>) -> FormatError {
        FormatError {
            input: source.into(),
            location: Location::Line(line, None),
            message: message.into(),
        }
    }

    /// An error in a JSON field.
    pub fn field(
        source: impl Into<String>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> FormatError {
        FormatError {
            input: source.into(),
            location: Location::Field(field.into()),
            message: message.into(),
        }
    }
}

impl fmt::Display for FormatError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.location {
            Location::Whole => write!(f, "{}: {}", self.input, self.message),
            Location::Line(l, None) => write!(f, "{}:{}: {}", self.input, l, self.message),
            Location::Line(l, Some(c)) => write!(f, "{}:{}:{}: {}", self.input, l, c, self.message),
            Location::Field(field) => write!(f, "{}: {}: {}", self.input, field, self.message),
        }
    }
}
