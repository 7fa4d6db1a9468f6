//! A solver's parameters: each declared once — name, default, the values it accepts
//! ([`ParamKind`]) and what it does — and checked by [`Param::check`] wherever settings are
//! built ([`super::check_settings`]), so a bad value is refused before any solve, naming the
//! parameter, the value and what it accepts. A solver then reads a value with
//! [`Param::read`], which cannot fail on checked settings.

use super::{SolveError, settings::Settings};
use crate::choice::list;

/// A parameter a solver accepts in [`Settings::params`]: its one declaration.
#[derive(Clone, Copy, Debug)]
pub struct Param {
    /// Its name.
    pub name: &'static str,
    /// Its default, as text; it passes its own check (the registry's tests say so).
    pub default: &'static str,
    /// The values it accepts.
    pub kind: ParamKind,
    /// One line saying what it does.
    pub help: &'static str,
}

/// The values a parameter accepts, checked on the text a user wrote.
#[derive(Clone, Copy, Debug)]
pub enum ParamKind {
    /// `true` or `false`.
    Bool,
    /// A whole number in `min..=max`.
    Int {
        /// The least accepted.
        min: u64,
        /// The largest accepted.
        max: u64,
    },
    /// A finite number in `min..=max` (never NaN or infinite).
    Float {
        /// The least accepted.
        min: f64,
        /// The largest accepted (`f64::MAX`: no bound).
        max: f64,
    },
    /// A finite number above 0.
    Positive,
    /// One of these names: the `NAMES` of an enum declared with [`crate::choice`]'s
    /// `choices!`, which then parses it.
    Choice(&'static [&'static str]),
    /// This word, or a value of the other kind (`auto` or a positive number).
    Or(&'static str, &'static ParamKind),
    /// Text a function checks, returning why it is refused; `accepts` says what it takes.
    /// For what needs more than a range, such as names of registered solvers.
    Checked {
        /// What it accepts, as the parameter tables say it.
        accepts: &'static str,
        /// The check.
        check: fn(&str) -> Result<(), String>,
    },
}

impl ParamKind {
    /// A probability: a number from 0 to 1.
    pub const PROBABILITY: ParamKind = ParamKind::Float { min: 0.0, max: 1.0 };

    /// A whole number in `min..=max`.
    pub const fn int(min: u64, max: u64) -> ParamKind {
        ParamKind::Int { min, max }
    }

    /// A whole number of at least `min`.
    pub const fn at_least(min: u64) -> ParamKind {
        ParamKind::Int { min, max: u64::MAX }
    }

    /// A finite number in `min..=max`.
    pub const fn float(min: f64, max: f64) -> ParamKind {
        ParamKind::Float { min, max }
    }

    /// What it accepts, in words: `` a whole number from 1 to 4294967295 ``, `` `knn` or
    /// `radius` ``.
    pub fn accepts(&self) -> String {
        match *self {
            ParamKind::Bool => "`true` or `false`".to_owned(),
            ParamKind::Int {
                min: 0,
                max: u64::MAX,
            } => "a whole number".to_owned(),
            ParamKind::Int { min, max: u64::MAX } => format!("a whole number of at least {min}"),
            ParamKind::Int { min, max } => format!("a whole number from {min} to {max}"),
            ParamKind::Float { min, max } if max == f64::MAX => {
                format!("a number of at least {min}")
            }
            ParamKind::Float { min, max } => format!("a number from {min} to {max}"),
            ParamKind::Positive => "a positive number".to_owned(),
            ParamKind::Choice(names) => list(names),
            ParamKind::Or(word, other) => format!("`{word}` or {}", other.accepts()),
            ParamKind::Checked { accepts, .. } => accepts.to_owned(),
        }
    }

    /// Whether `text` (already trimmed) is a value of this kind; if not, why.
    pub fn check(&self, text: &str) -> Result<(), String> {
        let refused = || Err(format!("`{text}` is not {}", self.accepts()));
        match *self {
            ParamKind::Bool => match text {
                "true" | "false" => Ok(()),
                _ => refused(),
            },
            ParamKind::Int { min, max } => match text.parse::<u64>() {
                Ok(v) if (min..=max).contains(&v) => Ok(()),
                _ => refused(),
            },
            ParamKind::Float { min, max } => match text.parse::<f64>() {
                Ok(v) if v.is_finite() && min <= v && v <= max => Ok(()),
                _ => refused(),
            },
            ParamKind::Positive => match text.parse::<f64>() {
                Ok(v) if v.is_finite() && v > 0.0 => Ok(()),
                _ => refused(),
            },
            ParamKind::Choice(names) if names.contains(&text) => Ok(()),
            ParamKind::Or(word, other) if text == word || other.check(text).is_ok() => Ok(()),
            ParamKind::Choice(_) | ParamKind::Or(..) => refused(),
            ParamKind::Checked { check, .. } => check(text),
        }
    }
}

impl Param {
    /// Checks `text` as a value of this parameter: an error naming the parameter, the value
    /// and what it accepts, e.g. ``parameter `draws`: `abc` is not a whole number from 1 to
    /// 4294967295``.
    pub fn check(&self, text: &str) -> Result<(), SolveError> {
        self.kind
            .check(text.trim())
            .map_err(|e| SolveError::Settings(format!("parameter `{}`: {e}", self.name)))
    }

    /// This parameter's value in `settings`, or its declared default when unset, parsed as a
    /// `T` (an enum-valued parameter is an enum declared with `choices!`). The value is
    /// checked first, so on settings built by [`super::SettingsBuilder`] this never fails;
    /// a value that passes the check but does not parse is a declaration that disagrees with
    /// its reader, an internal error.
    pub fn read<T>(&self, settings: &Settings) -> Result<T, SolveError>
    where
        T: std::str::FromStr,
        T::Err: std::fmt::Display,
    {
        let text = settings
            .params
            .get(self.name)
            .map_or(self.default, |s| s.as_str())
            .trim();
        self.check(text)?;
        text.parse().map_err(|e: T::Err| {
            SolveError::Internal(format!(
                "parameter `{}`: `{text}` passes its check but does not parse: {e}",
                self.name
            ))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const AUTO_OR_POSITIVE: ParamKind = ParamKind::Or("auto", &ParamKind::Positive);

    #[test]
    fn each_kind_refuses_what_it_does_not_accept_and_says_what_it_does() {
        let cases: &[(ParamKind, &[&str], &[&str], &str)] = &[
            (
                ParamKind::Bool,
                &["true", "false"],
                &["yes", "1", ""],
                "`true` or `false`",
            ),
            (
                ParamKind::Int {
                    min: 1,
                    max: u32::MAX as u64,
                },
                &["1", "4294967295"],
                &["0", "-1", "abc", "1.5", "4294967296", "1e3"],
                "a whole number from 1 to 4294967295",
            ),
            (
                ParamKind::Float { min: 0.0, max: 1.0 },
                &["0", "1", "0.25", "1e-3"],
                &["-0.1", "1.01", "NaN", "inf", "1e400", "abc"],
                "a number from 0 to 1",
            ),
            (
                ParamKind::Float {
                    min: 0.0,
                    max: f64::MAX,
                },
                &["0", "1e300"],
                &["-1", "inf", "1e400"],
                "a number of at least 0",
            ),
            (
                AUTO_OR_POSITIVE,
                &["auto", "0.5", "1e9"],
                &["0", "-2", "Auto", "NaN"],
                "`auto` or a positive number",
            ),
            (
                ParamKind::Choice(&["knn", "radius"]),
                &["knn", "radius"],
                &["KNN", "ball", ""],
                "`knn` or `radius`",
            ),
        ];
        for (kind, good, bad, accepts) in cases {
            assert_eq!(kind.accepts(), *accepts);
            for g in *good {
                assert_eq!(kind.check(g), Ok(()), "{accepts}: {g}");
            }
            for b in *bad {
                assert_eq!(
                    kind.check(b),
                    Err(format!("`{b}` is not {accepts}")),
                    "{accepts}: {b}"
                );
            }
        }
    }

    #[test]
    fn read_checks_then_parses_and_falls_back_to_the_default() {
        let draws = Param {
            name: "draws",
            default: "10",
            kind: ParamKind::Int {
                min: 1,
                max: u32::MAX as u64,
            },
            help: "",
        };
        let mut s = Settings::default();
        assert_eq!(draws.read::<u32>(&s), Ok(10));
        s.params.insert("draws".into(), " 3 ".into());
        assert_eq!(draws.read::<u32>(&s), Ok(3));
        s.params.insert("draws".into(), "abc".into());
        assert_eq!(
            draws.read::<u32>(&s),
            Err(SolveError::Settings(
                "parameter `draws`: `abc` is not a whole number from 1 to 4294967295".into()
            ))
        );
    }
}
