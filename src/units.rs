//! Numbers as people type them, in command-line options and in the app's entry fields:
//! decimals, multiples of π and degrees (all angles end up in radians).

use std::f64::consts::PI;

/// A token that is not a number in any accepted form.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{what}: cannot read '{text}' as a number (use decimals such as -0.5, or pi/2, 2*pi/3, 90deg)")]
pub struct NumberError {
    /// What was being read (an option or field name).
    pub what: &'static str,
    /// The token.
    pub text: String,
}

/// Parses one number: a decimal (`-0.5`, `1e-3`), a multiple of π (`pi`, `-pi/2`, `2*pi/3`,
/// `0.5pi`) or degrees (`90deg`, converted to radians). `nan`/`inf` parse (and are refused
/// later with a clear message by the kinematics).
///
/// ```
/// use jaclab::units::parse_number;
/// assert_eq!(parse_number("q", "-pi/2").unwrap(), -std::f64::consts::FRAC_PI_2);
/// assert_eq!(parse_number("q", "180deg").unwrap(), std::f64::consts::PI);
/// assert_eq!(parse_number("q", "0.25").unwrap(), 0.25);
/// assert!(parse_number("q", "half").is_err());
/// ```
pub fn parse_number(what: &'static str, token: &str) -> Result<f64, NumberError> {
    let bad = || NumberError { what, text: token.to_owned() };
    let t = token.trim();
    if let Ok(x) = t.parse::<f64>() {
        return Ok(x);
    }
    if let Some(deg) = t.strip_suffix("deg") {
        return deg.trim().parse::<f64>().map(|x| x * PI / 180.0).map_err(|_| bad());
    }
    let lower = t.to_ascii_lowercase();
    let Some(at) = lower.find("pi") else { return Err(bad()) };
    let (before, after) = (&lower[..at], &lower[at + 2..]);
    let factor = match before.trim_end_matches('*').trim() {
        "" | "+" => 1.0,
        "-" => -1.0,
        f => f.parse::<f64>().map_err(|_| bad())?,
    };
    let divisor = match after.trim() {
        "" => 1.0,
        d => d.strip_prefix('/').ok_or_else(bad)?.trim().parse::<f64>().map_err(|_| bad())?,
    };
    Ok(factor * PI / divisor)
}
