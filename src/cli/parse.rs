//! Parsing of the command line's number lists: `--q`, `--point`, `--param`.

use std::f64::consts::PI;

use super::CliError;

/// Parses one number: a decimal (`-0.5`, `1e-3`), a multiple of π (`pi`, `-pi/2`, `2*pi/3`,
/// `0.5pi`) or degrees (`90deg`, converted to radians). `nan`/`inf` parse (and are refused
/// later with a clear message by the kinematics).
///
/// ```
/// use jaclab::cli::parse_number;
/// assert_eq!(parse_number("q", "-pi/2").unwrap(), -std::f64::consts::FRAC_PI_2);
/// assert_eq!(parse_number("q", "180deg").unwrap(), std::f64::consts::PI);
/// assert_eq!(parse_number("q", "0.25").unwrap(), 0.25);
/// ```
pub fn parse_number(what: &'static str, token: &str) -> Result<f64, CliError> {
    let bad = || CliError::BadNumber { what, text: token.to_owned() };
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

/// Parses a comma-separated list; `expected` checks its length.
pub fn parse_vector(what: &'static str, text: &str, expected: Option<usize>) -> Result<Vec<f64>, CliError> {
    let values: Vec<f64> = if text.trim().is_empty() {
        Vec::new()
    } else {
        text.split(',').map(|t| parse_number(what, t)).collect::<Result<_, _>>()?
    };
    if let Some(n) = expected {
        if values.len() != n {
            return Err(CliError::WrongLength { what, expected: n, got: values.len() });
        }
        if !values.iter().all(|v| v.is_finite()) {
            return Err(CliError::BadNumber { what, text: text.to_owned() });
        }
    }
    Ok(values)
}

/// Parses `--param name=value[,name=value...]` options (each may be repeated).
pub fn parse_params(options: &[String]) -> Result<Vec<(String, f64)>, CliError> {
    let mut params = Vec::new();
    for option in options {
        for entry in option.split(',').filter(|e| !e.trim().is_empty()) {
            let Some((name, value)) = entry.split_once('=') else {
                return Err(CliError::BadParam { text: entry.to_owned() });
            };
            let name = name.trim();
            if name.is_empty() {
                return Err(CliError::BadParam { text: entry.to_owned() });
            }
            params.push((name.to_owned(), parse_number("--param", value)?));
        }
    }
    Ok(params)
}
