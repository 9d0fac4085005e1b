//! The text form of settings given as `--set NAME=VALUE` (planner, gait and simulation
//! parameters alike): one reading of numbers, whole numbers and on/off switches, with the
//! same words in every error.

/// A number (`0.25`, `-3`, `1e-3`).
pub fn number(value: &str) -> Result<f64, String> {
    value
        .trim()
        .parse::<f64>()
        .map_err(|_| format!("expected a number, found {value:?}"))
}

/// A non-negative whole number.
pub fn count(value: &str) -> Result<u64, String> {
    value
        .trim()
        .parse::<u64>()
        .map_err(|_| format!("expected a non-negative whole number, found {value:?}"))
}

/// A switch: `on`/`off`, `true`/`false`, `yes`/`no` or `1`/`0`, in any case.
pub fn switch(value: &str) -> Result<bool, String> {
    match value.trim().to_ascii_lowercase().as_str() {
        "true" | "on" | "yes" | "1" => Ok(true),
        "false" | "off" | "no" | "0" => Ok(false),
        _ => Err(format!("expected on or off, found {value:?}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_parse_and_errors_quote_the_input() {
        assert_eq!(number(" 0.5 "), Ok(0.5));
        assert_eq!(count("7"), Ok(7));
        assert!(count("-1").is_err());
        assert_eq!(switch("ON"), Ok(true));
        assert_eq!(switch("0"), Ok(false));
        assert_eq!(
            switch("maybe"),
            Err("expected on or off, found \"maybe\"".to_owned())
        );
        assert!(number("x").unwrap_err().contains("\"x\""));
    }
}
