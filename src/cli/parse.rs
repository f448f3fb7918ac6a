//! Parsing of the command line's number lists: `--q`, `--point`, `--param`.

use super::CliError;

/// [`crate::units::parse_number`] with the command line's error.
///
/// ```
/// use jaclab::cli::parse_number;
/// assert_eq!(parse_number("q", "-pi/2").unwrap(), -std::f64::consts::FRAC_PI_2);
/// ```
pub fn parse_number(what: &'static str, token: &str) -> Result<f64, CliError> {
    crate::units::parse_number(what, token).map_err(|e| CliError::BadNumber { what: e.what, text: e.text })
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
