//! `Slist`/`Blist` and `M` pasted as written in Lynch–Park's *Modern Robotics* code, turned
//! into a [`PoeDefinition`].
//!
//! Python (the book's `modern_robotics` package):
//! `M = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]])` and
//! `Slist = np.array([[0, 0, 1, 4, 0, 0], [0, 0, 0, 0, 1, 0]]).T` (each inner list is one screw
//! `[ω; v]`; `.T` makes them the columns of the 6×n matrix). MATLAB (the book's other code):
//! `Slist = [[0; 0; 1; 4; 0; 0], [0; 0; 0; 0; 1; 0]];` and `M = [[-1, 0, 0, 0]; …];`, with `'`
//! for a transpose and `...` to continue a line. Numbers may be expressions of numbers and `pi`
//! (`np.pi / 2`, `-0.1`, `sqrt(2)/2`); other names are not known, so write their values.
//! Other lines (`thetalist = …`, comments) are ignored. `Slist` wins over `Blist` when both are
//! given.

use nalgebra::Matrix4;

use super::definition::{PoeDefinition, ScrewFrame, TwistOrder, rigid};

/// Why pasted code could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PasteError {
    /// A variable is not assigned in the text.
    #[error("no `{name} = …` in the pasted text")]
    Missing {
        /// `M` or `Slist` / `Blist`.
        name: &'static str,
    },
    /// The matrix could not be read.
    #[error("{name}: {reason}")]
    Syntax {
        /// The variable.
        name: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The matrix has the wrong shape.
    #[error("{name} is {rows}×{cols}; expected {expected}")]
    Shape {
        /// The variable.
        name: &'static str,
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
        /// What it should be.
        expected: &'static str,
    },
    /// `M` is not a rigid transform.
    #[error("M: {0}")]
    NotRigid(String),
}

/// A dense matrix by rows.
type Rows = Vec<Vec<f64>>;

/// How deeply brackets may nest in a paste (a matrix needs 2, MATLAB blocks 3).
const MAX_NESTING: usize = 8;

fn clip(text: &str) -> String {
    let clipped: String = text.chars().take(30).collect();
    if clipped.len() < text.len() { format!("{clipped}…") } else { clipped }
}

/// Reads `M` and `Slist` (or `Blist`) from pasted Python or MATLAB code (module docs).
pub fn parse_pasted(text: &str, name: &str) -> Result<PoeDefinition, PasteError> {
    let text = strip_comments(text);
    let home = matrix_of(&text, "M")?.ok_or(PasteError::Missing { name: "M" })?;
    if home.len() != 4 || home.iter().any(|r| r.len() != 4) {
        let (rows, cols) = shape(&home);
        return Err(PasteError::Shape { name: "M", rows, cols, expected: "4×4" });
    }
    let m = Matrix4::from_fn(|r, c| home[r][c]);
    rigid(&m).map_err(PasteError::NotRigid)?;
    let (list, frame) = match matrix_of(&text, "Slist")? {
        Some(s) => (s, ScrewFrame::Space),
        None => match matrix_of(&text, "Blist")? {
            Some(b) => (b, ScrewFrame::Body),
            None => return Err(PasteError::Missing { name: "Slist (or Blist)" }),
        },
    };
    let (rows, cols) = shape(&list);
    if rows != 6 || list.iter().any(|r| r.len() != cols) || cols == 0 {
        return Err(PasteError::Shape {
            name: if frame == ScrewFrame::Space { "Slist" } else { "Blist" },
            rows,
            cols,
            expected: "6×n, one screw [ω; v] per column (Python: np.array([[…], …]).T)",
        });
    }
    let screws = (0..cols).map(|c| std::array::from_fn(|r| list[r][c])).collect();
    Ok(PoeDefinition {
        name: name.to_owned(),
        home: m,
        frame,
        order: TwistOrder::Wv,
        screws,
        limits: None,
        joint_names: None,
    })
}

fn shape(rows: &Rows) -> (usize, usize) {
    (rows.len(), rows.first().map_or(0, Vec::len))
}

/// The text without `#` (Python) and `%` (MATLAB) comments and MATLAB's `...` continuations.
fn strip_comments(text: &str) -> String {
    text.lines()
        .map(|l| l.split(['#', '%']).next().unwrap_or_default().replace("...", " "))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The matrix assigned to `name` (`name = …`), if it is assigned.
fn matrix_of(text: &str, name: &'static str) -> Result<Option<Rows>, PasteError> {
    let bytes = text.as_bytes();
    let mut from = 0;
    while let Some(found) = text[from..].find(name) {
        let at = from + found;
        from = at + name.len();
        let before_ok =
            at == 0 || !(bytes[at - 1].is_ascii_alphanumeric() || bytes[at - 1] == b'_' || bytes[at - 1] == b'.');
        let rest = text[from..].trim_start();
        let after_ok = rest.starts_with('=') && !rest.starts_with("==");
        if before_ok && after_ok {
            let expression = rest[1..].trim_start();
            let mut parser = MatrixParser { text: expression, at: 0, name };
            return parser.assignment().map(Some);
        }
    }
    Ok(None)
}

struct MatrixParser<'a> {
    text: &'a str,
    at: usize,
    name: &'static str,
}

impl MatrixParser<'_> {
    fn error(&self, reason: impl Into<String>) -> PasteError {
        PasteError::Syntax { name: self.name, reason: reason.into() }
    }

    fn rest(&self) -> &str {
        &self.text[self.at..]
    }

    fn skip_space(&mut self) {
        let trimmed = self.rest().trim_start();
        self.at = self.text.len() - trimmed.len();
    }

    fn eat(&mut self, token: &str) -> bool {
        self.skip_space();
        if self.rest().starts_with(token) {
            self.at += token.len();
            true
        } else {
            false
        }
    }

    /// `np.array(BRACKETS)` or `BRACKETS`, then `.T` or `'` transposes.
    fn assignment(&mut self) -> Result<Rows, PasteError> {
        let wrapped = ["np.array(", "numpy.array(", "array(", "np.asarray("].iter().any(|w| self.eat(w));
        self.skip_space();
        if !self.rest().starts_with('[') {
            return Err(self.error("expected a matrix in brackets"));
        }
        let end = self.matching_bracket().ok_or_else(|| self.error("a '[' is never closed"))?;
        let body = &self.text[self.at..=end];
        let matlab = body.contains(';');
        let mut rows = if matlab { self.matlab(body, 0)? } else { self.python(body, 0)? };
        self.at = end + 1;
        if wrapped && !self.eat(")") {
            return Err(self.error("np.array( is not closed"));
        }
        while self.eat(".T") || self.eat("'") || self.eat(".transpose()") {
            rows = transpose(&rows).ok_or_else(|| self.error("rows of different lengths"))?;
        }
        Ok(rows)
    }

    fn matching_bracket(&self) -> Option<usize> {
        let mut depth = 0usize;
        for (i, c) in self.rest().char_indices() {
            match c {
                '[' => depth += 1,
                ']' => {
                    depth = depth.checked_sub(1)?;
                    if depth == 0 {
                        return Some(self.at + i);
                    }
                }
                _ => {}
            }
        }
        None
    }

    /// The text inside the brackets of `body` (`[…]`), or an error.
    fn inside<'b>(&self, body: &'b str, depth: usize) -> Result<&'b str, PasteError> {
        if depth > MAX_NESTING {
            return Err(self.error(format!("brackets nested more than {MAX_NESTING} deep")));
        }
        body.trim()
            .strip_prefix('[')
            .and_then(|b| b.strip_suffix(']'))
            .ok_or_else(|| self.error(format!("'{}' is not a bracketed list", clip(body))))
    }

    /// Python lists: `[a, b]` is a row, `[[…], […]]` stacks rows.
    fn python(&self, body: &str, depth: usize) -> Result<Rows, PasteError> {
        let inner = self.inside(body, depth)?;
        let items = split_top(inner, ',');
        let items: Vec<&str> = items.iter().map(|s| s.trim()).filter(|s| !s.is_empty()).collect();
        if items.iter().all(|i| i.starts_with('[')) && !items.is_empty() {
            let mut rows = Vec::new();
            for item in items {
                let sub = self.python(item, depth + 1)?;
                if sub.len() != 1 {
                    return Err(self.error("lists nested deeper than rows of numbers"));
                }
                rows.extend(sub);
            }
            return Ok(rows);
        }
        Ok(vec![items.iter().map(|t| self.number(t)).collect::<Result<_, _>>()?])
    }

    /// MATLAB brackets: `;` separates rows, `,` (or spaces) columns; an element may itself be a
    /// bracketed matrix, concatenated in place.
    fn matlab(&self, body: &str, depth: usize) -> Result<Rows, PasteError> {
        let inner = self.inside(body, depth)?;
        let mut out: Rows = Vec::new();
        for row_text in split_top(inner, ';') {
            let row_text = row_text.trim();
            if row_text.is_empty() {
                continue;
            }
            let mut elements = split_top(row_text, ',');
            if elements.len() == 1 && !row_text.starts_with('[') {
                elements = row_text.split_whitespace().collect();
            }
            let mut block: Rows = Vec::new();
            for element in elements.iter().map(|e| e.trim()).filter(|e| !e.is_empty()) {
                let part = if element.starts_with('[') {
                    let (text, transposed) = match element.strip_suffix('\'') {
                        Some(t) => (t.trim_end(), true),
                        None => (element, false),
                    };
                    let m = self.matlab(text, depth + 1)?;
                    if transposed { transpose(&m).ok_or_else(|| self.error("rows of different lengths"))? } else { m }
                } else {
                    vec![vec![self.number(element)?]]
                };
                // Horizontal concatenation.
                if block.is_empty() {
                    block = part;
                } else if block.len() == part.len() {
                    for (row, extra) in block.iter_mut().zip(part) {
                        row.extend(extra);
                    }
                } else {
                    return Err(self.error("matrices side by side must have the same number of rows"));
                }
            }
            if let (Some(first), Some(next)) = (out.first(), block.first())
                && first.len() != next.len()
            {
                return Err(self.error("rows of different lengths"));
            }
            out.extend(block);
        }
        Ok(out)
    }

    fn number(&self, token: &str) -> Result<f64, PasteError> {
        let x = crate::units::parse_number("value", token)
            .map_err(|_| self.error(format!("cannot read '{token}' as a number")))?;
        if x.is_finite() { Ok(x) } else { Err(self.error(format!("'{token}' is not finite"))) }
    }
}

/// Splits at `separator` outside brackets and parentheses.
fn split_top(text: &str, separator: char) -> Vec<&str> {
    let mut parts = Vec::new();
    let mut depth = 0i32;
    let mut start = 0;
    for (i, c) in text.char_indices() {
        match c {
            '[' | '(' => depth += 1,
            ']' | ')' => depth -= 1,
            c if c == separator && depth == 0 => {
                parts.push(&text[start..i]);
                start = i + c.len_utf8();
            }
            _ => {}
        }
    }
    parts.push(&text[start..]);
    parts
}

fn transpose(rows: &Rows) -> Option<Rows> {
    let cols = rows.first().map_or(0, Vec::len);
    if rows.iter().any(|r| r.len() != cols) {
        return None;
    }
    Some((0..cols).map(|c| rows.iter().map(|r| r[c]).collect()).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `modern_robotics.FKinSpace`'s docstring example.
    const PYTHON: &str = "
        import numpy as np
        M = np.array([[-1, 0,  0, 0],
                      [ 0, 1,  0, 6],
                      [ 0, 0, -1, 2],
                      [ 0, 0,  0, 1]])
        Slist = np.array([[0, 0,  1,  4, 0,    0],
                          [0, 0,  0,  0, 1,    0],
                          [0, 0, -1, -6, 0, -0.1]]).T  # screws as columns
        thetalist = np.array([np.pi / 2.0, 3, np.pi])
    ";

    #[test]
    fn python_and_matlab_give_the_same_robot() {
        let python = parse_pasted(PYTHON, "pasted").unwrap();
        assert_eq!(
            python.screws,
            [[0.0, 0.0, 1.0, 4.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [0.0, 0.0, -1.0, -6.0, 0.0, -0.1]]
        );
        assert_eq!((python.frame, python.order), (ScrewFrame::Space, TwistOrder::Wv));
        assert_eq!(python.home[(1, 3)], 6.0);
        let matlab = parse_pasted(
            "M = [[-1, 0, 0, 0]; [0, 1, 0, 6]; [0, 0, -1, 2]; [0, 0, 0, 1]];
             Slist = [[0; 0;  1;  4; 0;    0], ...
                      [0; 0;  0;  0; 1;    0], [0; 0; -1; -6; 0; -0.1]];  % columns",
            "pasted",
        );
        assert_eq!(matlab.unwrap(), python);
        let spaces = parse_pasted(
            "M = [-1 0 0 0; 0 1 0 6; 0 0 -1 2; 0 0 0 1];
             Slist = [0 0 1 4 0 0; 0 0 0 0 1 0; 0 0 -1 -6 0 -0.1]';",
            "pasted",
        );
        assert_eq!(spaces.unwrap(), python);
        let body = parse_pasted(&PYTHON.replace("Slist", "Blist"), "pasted").unwrap();
        assert_eq!(body.frame, ScrewFrame::Body);
    }

    #[test]
    fn bad_pastes_say_what_is_wrong() {
        assert_eq!(parse_pasted("Slist = np.array([[0,0,1,0,0,0]]).T", "p"), Err(PasteError::Missing { name: "M" }));
        let no_t = PYTHON.replace(").T", ")");
        assert!(matches!(parse_pasted(&no_t, "p"), Err(PasteError::Shape { name: "Slist", rows: 3, cols: 6, .. })));
        let bad = PYTHON.replace("-0.1", "-L");
        assert!(matches!(parse_pasted(&bad, "p"), Err(PasteError::Syntax { name: "Slist", .. })));
        let not_rigid = PYTHON.replace("[ 0, 1,  0, 6]", "[ 0, 2,  0, 6]");
        assert!(matches!(parse_pasted(&not_rigid, "p"), Err(PasteError::NotRigid(_))));
        assert!(matches!(parse_pasted("M = np.array([[1, 2]", "p"), Err(PasteError::Syntax { .. })));
        // Text copied from web pages and PDFs: a zero-width space, a curly quote; deep brackets.
        for text in [
            "M = np.array([[1,0,0,0]\u{200B}, [0,1,0,0], [0,0,1,0], [0,0,0,1]])",
            "M = [[1;0;0;0]’, [0;1;0;0]]",
            &format!("M = {}1{}", "[".repeat(10_000), "]".repeat(10_000)),
        ] {
            assert!(matches!(parse_pasted(text, "p"), Err(PasteError::Syntax { .. })), "{text:.40}");
        }
    }
}
