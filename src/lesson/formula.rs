//! The formulas in lesson and construction texts: the note writes them in Unicode with one piece
//! of markup, `^{…}` for an exponent (`e^{ξ̂₁θ₁}`). Here they are split into pieces for drawing
//! (the exponent raised and small, its braces gone) and read aloud for a screen reader
//! ("e to the power ξ hat 1 θ 1"), so that no one is given raw markup.

/// A run of a formula: normal text, or an exponent.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Piece {
    /// The text, without the exponent's braces.
    pub text: String,
    /// An exponent (drawn raised and small).
    pub raised: bool,
}

/// Splits `text` at its exponents: `x^{a}` and `x^a` (one character). Nested braces inside an
/// exponent are kept as text; an unclosed `^{` is text.
pub fn pieces(text: &str) -> Vec<Piece> {
    let mut out: Vec<Piece> = Vec::new();
    let mut plain = String::new();
    let mut rest = text;
    let push_plain = |plain: &mut String, out: &mut Vec<Piece>| {
        if !plain.is_empty() {
            out.push(Piece { text: std::mem::take(plain), raised: false });
        }
    };
    while let Some(c) = rest.chars().next() {
        if c == '^' {
            let after = &rest[1..];
            if let Some(inner) = after.strip_prefix('{') {
                // The matching brace, counting nested ones.
                let mut depth = 1usize;
                let mut end = None;
                for (i, ch) in inner.char_indices() {
                    match ch {
                        '{' => depth += 1,
                        '}' => {
                            depth -= 1;
                            if depth == 0 {
                                end = Some(i);
                                break;
                            }
                        }
                        _ => {}
                    }
                }
                if let Some(end) = end {
                    push_plain(&mut plain, &mut out);
                    out.push(Piece { text: inner[..end].to_owned(), raised: true });
                    rest = &inner[end + 1..];
                    continue;
                }
            } else if let Some(next) = after.chars().next().filter(|n| n.is_alphanumeric() || *n == '-' || *n == '−')
            {
                push_plain(&mut plain, &mut out);
                out.push(Piece { text: next.to_string(), raised: true });
                rest = &after[next.len_utf8()..];
                continue;
            }
        }
        plain.push(c);
        rest = &rest[c.len_utf8()..];
    }
    push_plain(&mut plain, &mut out);
    out
}

/// How a character is read, where a screen reader would read it badly or not at all: the
/// combining marks of the note (ξ̂, q̇, x̄), sub- and superscripts, and its operators. Greek
/// letters and digits are left to the screen reader.
fn spoken_char(c: char) -> Option<&'static str> {
    Some(match c {
        '\u{0302}' => " hat",
        '\u{0307}' => " dot",
        '\u{0304}' => " bar",
        '₀' => " 0",
        '₁' => " 1",
        '₂' => " 2",
        '₃' => " 3",
        '₄' => " 4",
        '₅' => " 5",
        '₆' => " 6",
        '₇' => " 7",
        '₈' => " 8",
        '₉' => " 9",
        'ᵢ' => " i",
        'ⱼ' => " j",
        'ₙ' => " n",
        'ₖ' => " k",
        'ₐ' => " a",
        'ₒ' => " o",
        'ₚ' => " p",
        'ₛ' => " s",
        '₋' => " minus ",
        '₊' => " plus ",
        '⁰' => " to the power 0",
        '¹' => " to the power 1",
        '²' => " squared",
        '³' => " cubed",
        '⁶' => " to the power 6",
        'ⁿ' => " to the power n",
        '⁺' => " plus",
        '⁻' => " minus",
        'ᵀ' => " transpose",
        'ᵇ' => " b",
        'ˢ' => " s",
        '⋯' | '…' => " dot dot dot ",
        '×' => " cross ",
        '·' => " times ",
        '−' => " minus ",
        '±' => " plus or minus ",
        '√' => " square root of ",
        '≈' => " approximately ",
        '≠' => " not equal to ",
        '≤' => " at most ",
        '≲' => " at most about ",
        '∝' => " proportional to ",
        '∈' => " in ",
        '→' => " to ",
        '←' => " from ",
        '↦' => " maps to ",
        '∂' => " partial ",
        '∨' => " or ",
        'ℝ' => " R ",
        '†' => " dagger",
        '–' => " to ",
        _ => return None,
    })
}

/// `text` as a screen reader should say it: exponents as "to the power …", combining marks
/// and sub- and superscripts as words, runs of spaces as one.
pub fn spoken(text: &str) -> String {
    let mut out = String::with_capacity(text.len() * 2);
    for piece in pieces(text) {
        if piece.raised {
            out.push_str(" to the power ");
        }
        for c in piece.text.chars() {
            match spoken_char(c) {
                Some(words) => {
                    out.push_str(words);
                    out.push(' ');
                }
                None => out.push(c),
            }
        }
        if piece.raised {
            out.push_str(", ");
        }
    }
    // One space between words, none before punctuation.
    let mut tidy = String::with_capacity(out.len());
    for word in out.split_whitespace() {
        if !tidy.is_empty() && !matches!(word.chars().next(), Some(',' | '.' | ';' | ':' | ')')) {
            tidy.push(' ');
        }
        tidy.push_str(word);
    }
    let tidy = tidy.replace(",,", ",").replace(",.", ".").replace(",;", ";").replace(",)", ")");
    tidy.trim_end_matches(',').to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponents_are_raised_and_their_braces_go() {
        assert_eq!(
            pieces("g = e^{ξ̂₁θ₁} ⋯ e^{ξ̂ᵢ₋₁θᵢ₋₁}; x^2"),
            vec![
                Piece { text: "g = e".to_owned(), raised: false },
                Piece { text: "ξ̂₁θ₁".to_owned(), raised: true },
                Piece { text: " ⋯ e".to_owned(), raised: false },
                Piece { text: "ξ̂ᵢ₋₁θᵢ₋₁".to_owned(), raised: true },
                Piece { text: "; x".to_owned(), raised: false },
                Piece { text: "2".to_owned(), raised: true },
            ]
        );
        assert_eq!(pieces("a ^{ unclosed"), vec![Piece { text: "a ^{ unclosed".to_owned(), raised: false }]);
        assert_eq!(pieces("2 ^ 3"), vec![Piece { text: "2 ^ 3".to_owned(), raised: false }]);
    }

    #[test]
    fn formulas_are_read_as_words() {
        assert_eq!(
            spoken("g = e^{ξ̂₁θ₁} ⋯ e^{ξ̂ᵢ₋₁θᵢ₋₁}"),
            "g = e to the power ξ hat 1 θ 1, dot dot dot e to the power ξ hat i minus 1 θ i minus 1"
        );
        assert_eq!(spoken("q̇ ∈ ℝⁿ, Jᵀ"), "q dot in R to the power n, J transpose");
        assert_eq!(spoken("(e^{x})."), "(e to the power x).");
        assert!(!spoken("e^{ξ̂₁θ₁}").contains('^') && !spoken("e^{ξ̂₁θ₁}").contains('{'));
    }
}
