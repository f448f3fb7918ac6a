//! Numbers as people type them, in command-line options, the app's entry fields, robot files
//! and pasted code: decimals, arithmetic with π, degrees, and the few functions that appear in
//! textbook robot definitions (all angles end up in radians).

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

/// Parses one number: a decimal (`-0.5`, `1e-3`), arithmetic with `+ - * / **` and parentheses
/// over decimals and `pi` (`-pi/2`, `2*pi/3`, `0.5pi`, `np.pi / 2.0`), degrees (`90deg`,
/// converted to radians), and `sqrt`, `sin`, `cos`, `tan`, `deg2rad`/`radians` (also as
/// `np.`/`math.` names, as in Lynch–Park's Python code). `nan`/`inf` parse (and are refused
/// later with a clear message by the kinematics).
///
/// ```
/// use jaclab::units::parse_number;
/// assert_eq!(parse_number("q", "-pi/2").unwrap(), -std::f64::consts::FRAC_PI_2);
/// assert_eq!(parse_number("q", "180deg").unwrap(), std::f64::consts::PI);
/// assert_eq!(parse_number("q", "0.25").unwrap(), 0.25);
/// assert_eq!(parse_number("q", "np.pi / 2.0").unwrap(), std::f64::consts::FRAC_PI_2);
/// assert_eq!(parse_number("q", "sqrt(2)/2").unwrap(), 2f64.sqrt() / 2.0);
/// assert!(parse_number("q", "half").is_err());
/// ```
pub fn parse_number(what: &'static str, token: &str) -> Result<f64, NumberError> {
    let bad = || NumberError { what, text: token.to_owned() };
    let t = token.trim();
    // Plain decimals (and nan/inf) take the standard library's exact parse.
    if let Ok(x) = t.parse::<f64>() {
        return Ok(x);
    }
    let mut parser = Parser { text: t.as_bytes(), at: 0, depth: 0 };
    let value = parser.expression().ok_or_else(bad)?;
    parser.skip_space();
    if parser.at == parser.text.len() { Ok(value) } else { Err(bad()) }
}

/// How deeply parentheses and unary signs may nest (bounded recursion on any input).
const MAX_DEPTH: usize = 64;

/// A recursive-descent parser over one expression:
/// `expr = term (± term)*`, `term = unary ((* | /) unary | implicit factor)*`,
/// `unary = ± unary | power`, `power = postfix (** unary)?`, `postfix = primary deg?`,
/// `primary = number | constant | function(expr) | (expr)`.
struct Parser<'a> {
    text: &'a [u8],
    at: usize,
    depth: usize,
}

impl Parser<'_> {
    fn skip_space(&mut self) {
        while self.text.get(self.at).is_some_and(u8::is_ascii_whitespace) {
            self.at += 1;
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.skip_space();
        self.text.get(self.at).copied()
    }

    fn eat(&mut self, token: &str) -> bool {
        self.skip_space();
        if self.text[self.at..].starts_with(token.as_bytes()) {
            self.at += token.len();
            true
        } else {
            false
        }
    }

    fn nested<T>(&mut self, f: impl FnOnce(&mut Self) -> Option<T>) -> Option<T> {
        if self.depth >= MAX_DEPTH {
            return None;
        }
        self.depth += 1;
        let value = f(self);
        self.depth -= 1;
        value
    }

    fn expression(&mut self) -> Option<f64> {
        let mut value = self.term()?;
        loop {
            if self.eat("+") {
                value += self.term()?;
            } else if self.peek() == Some(b'-') {
                self.at += 1;
                value -= self.term()?;
            } else {
                return Some(value);
            }
        }
    }

    fn term(&mut self) -> Option<f64> {
        let mut value = self.unary()?;
        loop {
            if self.eat("*") {
                value *= self.unary()?;
            } else if self.eat("/") {
                value /= self.unary()?;
            } else if matches!(self.peek(), Some(c) if c == b'(' || c.is_ascii_alphabetic() || c >= 0x80)
                && !self.at_deg()
            {
                // Implicit multiplication: `0.5pi`, `2(pi/3)`.
                value *= self.power()?;
            } else {
                return Some(value);
            }
        }
    }

    fn unary(&mut self) -> Option<f64> {
        self.nested(|p| {
            if p.eat("-") {
                p.unary().map(|x| -x)
            } else if p.eat("+") {
                p.unary()
            } else {
                p.power()
            }
        })
    }

    fn power(&mut self) -> Option<f64> {
        let base = self.postfix()?;
        if self.eat("**") || self.eat("^") { self.unary().map(|e| base.powf(e)) } else { Some(base) }
    }

    fn at_deg(&mut self) -> bool {
        self.skip_space();
        let rest = &self.text[self.at..];
        (rest.starts_with(b"deg") && !rest.get(3).is_some_and(|c| c.is_ascii_alphanumeric() || *c == b'_'))
            || rest.starts_with("°".as_bytes())
    }

    fn postfix(&mut self) -> Option<f64> {
        let value = self.primary()?;
        if self.at_deg() {
            self.at += if self.text[self.at..].starts_with(b"deg") { 3 } else { "°".len() };
            return Some(value * PI / 180.0);
        }
        Some(value)
    }

    fn primary(&mut self) -> Option<f64> {
        match self.peek()? {
            b'(' => {
                self.at += 1;
                let value = self.nested(Self::expression)?;
                self.eat(")").then_some(value)
            }
            c if c.is_ascii_digit() || c == b'.' => self.number(),
            c if c.is_ascii_alphabetic() || c == b'_' || c >= 0x80 => {
                let name = self.identifier();
                if let Some(value) = constant(&name) {
                    return Some(value);
                }
                let f = function(&name)?;
                if !self.eat("(") {
                    return None;
                }
                let argument = self.nested(Self::expression)?;
                self.eat(")").then(|| f(argument))
            }
            _ => None,
        }
    }

    fn number(&mut self) -> Option<f64> {
        let start = self.at;
        let digits = |p: &mut Self| {
            while p.text.get(p.at).is_some_and(u8::is_ascii_digit) {
                p.at += 1;
            }
        };
        digits(self);
        if self.text.get(self.at) == Some(&b'.') {
            self.at += 1;
            digits(self);
        }
        // An exponent only when digits follow (`2e3`), so that `2e` is not eaten.
        if matches!(self.text.get(self.at), Some(b'e' | b'E')) {
            let mark = self.at;
            self.at += 1;
            if matches!(self.text.get(self.at), Some(b'+' | b'-')) {
                self.at += 1;
            }
            if self.text.get(self.at).is_some_and(u8::is_ascii_digit) {
                digits(self);
            } else {
                self.at = mark;
            }
        }
        std::str::from_utf8(&self.text[start..self.at]).ok()?.parse().ok()
    }

    /// A name such as `pi`, `np.pi`, `math.sqrt` or `π`.
    fn identifier(&mut self) -> String {
        let start = self.at;
        while let Some(&c) = self.text.get(self.at) {
            if c.is_ascii_alphanumeric() || c == b'_' || c == b'.' || c >= 0x80 {
                self.at += 1;
            } else {
                break;
            }
        }
        // `π` and other multi-byte characters: back off to a char boundary if needed.
        let mut end = self.at;
        while std::str::from_utf8(&self.text[start..end]).is_err() && end > start {
            end -= 1;
        }
        self.at = end;
        String::from_utf8_lossy(&self.text[start..end]).into_owned()
    }
}

/// The names of constants: `pi` (also `π`, `np.pi`, `numpy.pi`, `math.pi`), `nan`, `inf`.
fn constant(name: &str) -> Option<f64> {
    let bare = name.strip_prefix("np.").or_else(|| name.strip_prefix("numpy.")).or_else(|| name.strip_prefix("math."));
    match bare.unwrap_or(name).to_ascii_lowercase().as_str() {
        "pi" | "π" => Some(PI),
        "nan" => Some(f64::NAN),
        "inf" | "infinity" => Some(f64::INFINITY),
        _ => None,
    }
}

/// Functions of one argument that textbook robot definitions use.
fn function(name: &str) -> Option<fn(f64) -> f64> {
    let bare = name.strip_prefix("np.").or_else(|| name.strip_prefix("numpy.")).or_else(|| name.strip_prefix("math."));
    match bare.unwrap_or(name) {
        "sqrt" => Some(f64::sqrt),
        "sin" => Some(f64::sin),
        "cos" => Some(f64::cos),
        "tan" => Some(f64::tan),
        "deg2rad" | "radians" => Some(|x| x * PI / 180.0),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn n(text: &str) -> f64 {
        parse_number("x", text).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn the_forms_people_type() {
        assert_eq!(n("pi"), PI);
        assert_eq!(n("-pi/2"), -std::f64::consts::FRAC_PI_2);
        assert_eq!(n("-2*pi/3"), -2.0 * PI / 3.0);
        assert_eq!(n("0.5pi"), 0.5 * PI);
        assert_eq!(n("2pi/3"), 2.0 * PI / 3.0);
        assert_eq!(n("30deg"), 30.0 * PI / 180.0);
        assert_eq!(n("-90 deg"), -(90.0 * PI / 180.0));
        assert_eq!(n("45°"), 45.0 * PI / 180.0);
        assert_eq!(n("π/4"), PI / 4.0);
        assert_eq!(n("2π"), 2.0 * PI);
        assert_eq!(n("np.pi / 2.0"), PI / 2.0);
        assert_eq!(n("math.pi*3/4"), PI * 3.0 / 4.0);
        assert_eq!(n("1e-3"), 1e-3);
        assert_eq!(n("2E+2 * 2"), 400.0);
        assert_eq!(n("(1 + 2) * 3 - 4 / 8"), 8.5);
        assert_eq!(n("2**3"), 8.0);
        assert_eq!(n("-2**2"), -4.0);
        assert_eq!(n("np.sqrt(2)/2"), 2f64.sqrt() / 2.0);
        assert_eq!(n("cos(pi/3)"), (PI / 3.0).cos());
        assert_eq!(n("np.deg2rad(90)"), 90.0 * PI / 180.0);
        assert!(n("nan").is_nan());
        assert_eq!(n("-inf"), f64::NEG_INFINITY);
    }

    #[test]
    fn what_is_not_a_number() {
        for text in ["", "half", "pi pi(", "2*", "(1", "1)", "sqrt 2", "e", "1..2", "deg", "* *", "2 * * 3", "--"] {
            assert!(parse_number("x", text).is_err(), "{text:?}");
        }
        // Deep nesting is refused, not a stack overflow.
        let deep = format!("{}1{}", "(".repeat(10_000), ")".repeat(10_000));
        assert!(parse_number("x", &deep).is_err());
        let signs = "-".repeat(10_000) + "1";
        assert!(parse_number("x", &signs).is_err());
    }
}
