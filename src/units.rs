//! Quantities as people write and read them: durations on the command line and in job files,
//! milliseconds in result lines.

use std::time::Duration;

/// The longest duration a time limit may be: 365 days. Far beyond any solve, and small
/// enough that a deadline `now + limit` never overflows the clock; longer ones are refused
/// by [`parse_duration`] and clamped to it by a run's deadline.
pub const MAX_DURATION: Duration = Duration::from_secs(365 * 24 * 3600);

/// Rounds milliseconds to microsecond precision, for readable result lines.
pub fn round_ms(ms: f64) -> f64 {
    (ms * 1e3).round() / 1e3
}

/// A duration in milliseconds, rounded as [`round_ms`] does: how result lines and stats
/// write times.
pub fn millis(d: Duration) -> f64 {
    round_ms(d.as_secs_f64() * 1e3)
}

/// Parses a duration written `5s`, `250ms`, `2m`, `1.5` (seconds) or `1.5s`, at most
/// [`MAX_DURATION`].
pub fn parse_duration(text: &str) -> Result<Duration, String> {
    let t = text.trim();
    let (num, scale) = if let Some(n) = t.strip_suffix("ms") {
        (n, 1e-3)
    } else if let Some(n) = t.strip_suffix("us") {
        (n, 1e-6)
    } else if let Some(n) = t.strip_suffix('s') {
        (n, 1.0)
    } else if let Some(n) = t.strip_suffix('m') {
        (n, 60.0)
    } else if let Some(n) = t.strip_suffix('h') {
        (n, 3600.0)
    } else {
        (t, 1.0)
    };
    let v: f64 = num.trim().parse().map_err(|_| {
        format!("`{text}` is not a duration (write 5s, 250ms, 2m or a number of seconds)")
    })?;
    if !(v.is_finite() && v >= 0.0) {
        return Err(format!(
            "`{text}`: a duration must be a non-negative finite number"
        ));
    }
    let secs = v * scale;
    if secs > MAX_DURATION.as_secs_f64() {
        return Err(format!(
            "`{text}` is longer than the longest time limit, 365 days"
        ));
    }
    Ok(Duration::from_secs_f64(secs))
}

/// A bare number of seconds above which [`bare_seconds_warning`] asks whether milliseconds
/// were meant: an hour.
pub const BARE_SECONDS_WARN_ABOVE: f64 = 3600.0;

/// The warning for a duration written as a bare number above [`BARE_SECONDS_WARN_ABOVE`]
/// (`5000`: 83 minutes, most likely meant as milliseconds), or `None`. A number with a unit
/// is taken as written.
pub fn bare_seconds_warning(text: &str) -> Option<String> {
    let v: f64 = text.trim().parse().ok()?;
    (v > BARE_SECONDS_WARN_ABOVE).then(|| {
        format!(
            "`{}` is a bare number, read as seconds: {:.0} minutes; write `{}ms` for \
             milliseconds, or `{}s` to keep seconds without this warning",
            text.trim(),
            v / 60.0,
            text.trim(),
            text.trim()
        )
    })
}

/// A duration given as a number of milliseconds (`time_limit_ms` of a stream line): finite,
/// non-negative, at most [`MAX_DURATION`].
pub fn duration_from_ms(ms: f64) -> Result<Duration, String> {
    if !(ms.is_finite() && ms >= 0.0) {
        return Err(format!("must be a number of milliseconds >= 0, got {ms}"));
    }
    if ms / 1e3 > MAX_DURATION.as_secs_f64() {
        return Err(format!(
            "{ms} ms is longer than the longest time limit, 365 days"
        ));
    }
    Ok(Duration::from_secs_f64(ms / 1e3))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_every_written_form() {
        assert_eq!(parse_duration("5s"), Ok(Duration::from_secs(5)));
        assert_eq!(parse_duration("250ms"), Ok(Duration::from_millis(250)));
        assert_eq!(parse_duration("1.5"), Ok(Duration::from_millis(1500)));
        assert_eq!(parse_duration("2m"), Ok(Duration::from_secs(120)));
        assert!(parse_duration("fast").is_err());
        // A bare number above an hour is read as seconds, with a warning naming the unit.
        let w = bare_seconds_warning("5000").unwrap();
        assert!(w.contains("seconds") && w.contains("83 minutes") && w.contains("5000ms"));
        for quiet in ["3600", "5000s", "5000ms", "2m", "1.5"] {
            assert_eq!(bare_seconds_warning(quiet), None, "{quiet}");
        }
        assert!(parse_duration("-1s").is_err());
    }

    #[test]
    fn refuses_what_overflows_the_clock() {
        for t in ["1e20", "1e300", "366d", "9000h", "1e12ms", "inf", "NaN"] {
            assert!(parse_duration(t).is_err(), "{t}");
        }
        assert_eq!(parse_duration("8760h"), Ok(MAX_DURATION));
        assert!(duration_from_ms(1e20).is_err());
        assert!(duration_from_ms(-1.0).is_err());
        assert_eq!(duration_from_ms(250.0), Ok(Duration::from_millis(250)));
    }
}
