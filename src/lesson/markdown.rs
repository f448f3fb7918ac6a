//! The small markdown subset of lesson texts: paragraphs (separated by a blank line),
//! `**bold**`, `*italic*`, `` `code` ``, bullets (`- `) and numbered items (`1. `). Anything else
//! is plain text; an unclosed marker is kept as written.

/// A run of text with one style.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Span {
    /// The text.
    pub text: String,
    /// `**bold**`.
    pub bold: bool,
    /// `*italic*`.
    pub italic: bool,
    /// `` `code` ``.
    pub code: bool,
}

/// A block of text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Block {
    /// A paragraph.
    Paragraph(Vec<Span>),
    /// A bullet item.
    Bullet(Vec<Span>),
    /// A numbered item with its number.
    Numbered(u32, Vec<Span>),
}

/// Splits `text` into styled spans.
pub fn inline(text: &str) -> Vec<Span> {
    let mut spans = Vec::new();
    let mut rest = text;
    let mut plain = String::new();
    let flush = |plain: &mut String, spans: &mut Vec<Span>| {
        if !plain.is_empty() {
            spans.push(Span { text: std::mem::take(plain), ..Span::default() });
        }
    };
    while let Some(c) = rest.chars().next() {
        let styled = if let Some(after) = rest.strip_prefix("**") {
            after
                .find("**")
                .filter(|&end| end > 0)
                .map(|end| (Span { text: after[..end].to_owned(), bold: true, ..Span::default() }, 4 + end))
        } else if c == '`' {
            rest[1..]
                .find('`')
                .filter(|&end| end > 0)
                .map(|end| (Span { text: rest[1..1 + end].to_owned(), code: true, ..Span::default() }, 2 + end))
        } else if c == '*' {
            rest[1..]
                .find('*')
                .filter(|&end| end > 0 && !rest[1..].starts_with(' '))
                .map(|end| (Span { text: rest[1..1 + end].to_owned(), italic: true, ..Span::default() }, 2 + end))
        } else {
            None
        };
        match styled {
            Some((span, used)) => {
                flush(&mut plain, &mut spans);
                spans.push(span);
                rest = &rest[used..];
            }
            None => {
                plain.push(c);
                rest = &rest[c.len_utf8()..];
            }
        }
    }
    flush(&mut plain, &mut spans);
    spans
}

/// Parses a lesson text into blocks.
pub fn parse(text: &str) -> Vec<Block> {
    let mut blocks = Vec::new();
    let mut paragraph: Vec<&str> = Vec::new();
    let flush = |paragraph: &mut Vec<&str>, blocks: &mut Vec<Block>| {
        if !paragraph.is_empty() {
            blocks.push(Block::Paragraph(inline(&paragraph.join(" "))));
            paragraph.clear();
        }
    };
    for line in text.lines() {
        let trimmed = line.trim();
        if trimmed.is_empty() {
            flush(&mut paragraph, &mut blocks);
        } else if let Some(item) = trimmed.strip_prefix("- ").or_else(|| trimmed.strip_prefix("* ")) {
            flush(&mut paragraph, &mut blocks);
            blocks.push(Block::Bullet(inline(item.trim())));
        } else if let Some((number, item)) = trimmed.split_once(". ")
            && let Ok(n) = number.parse::<u32>()
        {
            flush(&mut paragraph, &mut blocks);
            blocks.push(Block::Numbered(n, inline(item.trim())));
        } else {
            paragraph.push(trimmed);
        }
    }
    flush(&mut paragraph, &mut blocks);
    blocks
}

/// Escapes `<`, `>`, `&` and `"` for HTML.
pub fn escape_html(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn spans_html(spans: &[Span]) -> String {
    spans
        .iter()
        .map(|s| {
            let mut t = escape_html(&s.text);
            if s.code {
                t = format!("<code>{t}</code>");
            }
            if s.italic {
                t = format!("<em>{t}</em>");
            }
            if s.bold {
                t = format!("<strong>{t}</strong>");
            }
            t
        })
        .collect()
}

/// The text as HTML (paragraphs, `<ul>` and `<ol>` lists).
pub fn to_html(text: &str) -> String {
    let mut out = String::new();
    let mut open: Option<&str> = None;
    for block in parse(text) {
        let wanted = match block {
            Block::Bullet(_) => Some("ul"),
            Block::Numbered(..) => Some("ol"),
            Block::Paragraph(_) => None,
        };
        if open != wanted {
            if let Some(tag) = open {
                out.push_str(&format!("</{tag}>\n"));
            }
            if let Some(tag) = wanted {
                out.push_str(&format!("<{tag}>\n"));
            }
            open = wanted;
        }
        match block {
            Block::Paragraph(s) => out.push_str(&format!("<p>{}</p>\n", spans_html(&s))),
            Block::Bullet(s) | Block::Numbered(_, s) => out.push_str(&format!("<li>{}</li>\n", spans_html(&s))),
        }
    }
    if let Some(tag) = open {
        out.push_str(&format!("</{tag}>\n"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_subset_parses_and_unclosed_markers_stay() {
        let blocks = parse(
            "One **bold** and `Ad(g)`\nsame paragraph.\n\n- first *item*\n- second\n2. numbered\n\n3 * 4 is *unclosed",
        );
        assert_eq!(blocks.len(), 5);
        let Block::Paragraph(p) = &blocks[0] else { panic!() };
        assert_eq!(p.iter().map(|s| s.text.as_str()).collect::<String>(), "One bold and Ad(g) same paragraph.");
        assert!(p[1].bold && p[3].code);
        assert!(matches!(&blocks[1], Block::Bullet(s) if s[1].italic && s[1].text == "item"));
        assert!(matches!(&blocks[3], Block::Numbered(2, _)));
        let Block::Paragraph(last) = &blocks[4] else { panic!() };
        assert_eq!(last.iter().map(|s| s.text.as_str()).collect::<String>(), "3 * 4 is *unclosed");
        assert_eq!(
            to_html("a <b>\n\n- x\n- **y**"),
            "<p>a &lt;b&gt;</p>\n<ul>\n<li>x</li>\n<li><strong>y</strong></li>\n</ul>\n"
        );
        assert_eq!(inline("**"), vec![Span { text: "**".to_owned(), ..Span::default() }]);
    }
}
