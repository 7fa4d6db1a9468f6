//! Named choices: the one way an enum whose values a user writes by name (an objective, a
//! parameter such as `neighbours=knn`, `--parallel instances`) is read and written.
//!
//! `choices!` declares the names once, for both directions: it gives the enum `ALL` and
//! `NAMES` (in the order help texts list them), `name()`, `Display` and a `FromStr` whose
//! error, a [`ChoiceError`], says what was written and lists what would have been accepted.
//! A solver's parameter declares its choices with the same `NAMES`, so the value check run
//! when settings are built and the parser the solver reads with cannot disagree.

/// A name that is none of a choice's names.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{text}` is not {what} (write {})", list(names))]
pub struct ChoiceError {
    /// What was written.
    pub text: String,
    /// What the choice is, with its article: `an objective`.
    pub what: &'static str,
    /// The names accepted.
    pub names: &'static [&'static str],
}

/// `` `a` ``, `` `a` or `b` ``, `` `a`, `b` or `c` ``.
pub fn list(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

/// The value of `all` whose name, by `name`, is `text` (surrounding blanks ignored): what
/// every `choices!` `FromStr` runs.
pub fn parse<T: Copy>(
    text: &str,
    all: &[T],
    names: &'static [&'static str],
    what: &'static str,
) -> Result<T, ChoiceError> {
    let t = text.trim();
    names
        .iter()
        .position(|n| *n == t)
        .map(|i| all[i])
        .ok_or_else(|| ChoiceError {
            text: text.to_owned(),
            what,
            names,
        })
}

/// Declares the names of an enum's values:
/// `choices!(Objective, "an objective", { Cost => "cost", Soc => "soc" });` gives
/// `Objective::ALL`, `Objective::NAMES`, `Objective::name`, `Display` and `FromStr`
/// (see the [module docs](self)).
macro_rules! choices {
    ($ty:ident, $what:literal, { $($var:ident => $name:literal),+ $(,)? }) => {
        impl $ty {
            /// Every value, in the order help texts list them.
            pub const ALL: [$ty; [$($name),+].len()] = [$($ty::$var),+];

            /// Every value's name, in the order of `ALL`.
            pub const NAMES: [&'static str; [$($name),+].len()] = [$($name),+];

            /// The value's name: what a user writes and what result lines say.
            pub fn name(self) -> &'static str {
                match self {
                    $($ty::$var => $name),+
                }
            }
        }

        impl ::std::fmt::Display for $ty {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl ::std::str::FromStr for $ty {
            type Err = $crate::choice::ChoiceError;

            fn from_str(text: &str) -> Result<$ty, $crate::choice::ChoiceError> {
                $crate::choice::parse(text, &$ty::ALL, &$ty::NAMES, $what)
            }
        }
    };
}
pub(crate) use choices;

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    enum Colour {
        Red,
        Green,
        Blue,
    }
    choices!(Colour, "a colour", { Red => "red", Green => "green", Blue => "blue" });

    #[test]
    fn names_round_trip_and_a_wrong_one_lists_them_all() {
        for c in Colour::ALL {
            assert_eq!(c.name().parse::<Colour>(), Ok(c));
            assert_eq!(c.to_string(), c.name());
        }
        assert_eq!(" green ".parse::<Colour>(), Ok(Colour::Green));
        let e = "teal".parse::<Colour>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "`teal` is not a colour (write `red`, `green` or `blue`)"
        );
        assert_eq!(list(&["a", "b"]), "`a` or `b`");
    }
}
