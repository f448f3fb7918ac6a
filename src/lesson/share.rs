//! A small lesson inside its link: `#lessondata=TEXT`, where `TEXT` is the lesson file
//! deflated (raw DEFLATE, RFC 1951) and written in URL-safe base64 without padding (RFC 4648
//! §5), so the link alone is the lesson: no file to host.
//!
//! Links longer than [`MAX_LINK_CHARS`] are refused by the editor, which says to host the JSON
//! and link it with `#lesson=URL` instead: a fragment never reaches a server, but learning
//! platforms, mail and chat clip or refuse very long links.

use super::{Lesson, LessonError, MAX_LESSON_BYTES};

/// The longest `lessondata=` value the editor offers as a link (characters).
pub const MAX_LINK_CHARS: usize = 8000;

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

/// Why a `lessondata=` value cannot be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShareError {
    /// Not URL-safe base64.
    #[error("the lesson in the link is damaged: '{0}' is not a base64url character (was the link cut or changed?)")]
    BadCharacter(char),
    /// The base64 ends in the middle of a byte.
    #[error("the lesson in the link is cut short (its length is not possible for base64url)")]
    Truncated,
    /// Not DEFLATE data, or larger than a lesson may be.
    #[error("the lesson in the link cannot be unpacked: {0}")]
    Inflate(String),
}

/// `bytes` in URL-safe base64, without padding.
pub fn base64url(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], chunk.get(1).copied().unwrap_or(0), chunk.get(2).copied().unwrap_or(0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        let chars = chunk.len() + 1;
        for i in 0..chars {
            out.push(ALPHABET[((n >> (18 - 6 * i)) & 63) as usize] as char);
        }
    }
    out
}

/// Reads URL-safe base64 (padding and `+` `/` tolerated, as some tools rewrite them).
pub fn from_base64url(text: &str) -> Result<Vec<u8>, ShareError> {
    let mut out = Vec::with_capacity(text.len() * 3 / 4);
    let (mut acc, mut bits) = (0u32, 0u32);
    for c in text.trim().trim_end_matches('=').chars() {
        let v = match c {
            'A'..='Z' => c as u32 - 'A' as u32,
            'a'..='z' => c as u32 - 'a' as u32 + 26,
            '0'..='9' => c as u32 - '0' as u32 + 52,
            '-' | '+' => 62,
            '_' | '/' => 63,
            other => return Err(ShareError::BadCharacter(other)),
        };
        acc = (acc << 6) | v;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    if bits >= 6 {
        return Err(ShareError::Truncated);
    }
    Ok(out)
}

/// The `lessondata=` value of a lesson file's text.
pub fn encode(lesson_json: &str) -> String {
    base64url(&miniz_oxide::deflate::compress_to_vec(lesson_json.as_bytes(), 10))
}

/// The lesson file's text from a `lessondata=` value (at most [`MAX_LESSON_BYTES`] unpacked).
pub fn decode(value: &str) -> Result<String, ShareError> {
    let packed = from_base64url(value)?;
    let bytes = miniz_oxide::inflate::decompress_to_vec_with_limit(&packed, MAX_LESSON_BYTES)
        .map_err(|e| ShareError::Inflate(format!("{:?}", e.status)))?;
    String::from_utf8(bytes).map_err(|_| ShareError::Inflate("not UTF-8 text".to_owned()))
}

/// The lesson in a `lessondata=` value, named `name` (errors name it as the lesson).
pub fn lesson_from_link(name: &str, value: &str) -> Result<Lesson, LessonError> {
    let text = decode(value).map_err(|e| LessonError::Json { name: name.to_owned(), reason: e.to_string() })?;
    Lesson::parse(name, &text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64url_round_trips_every_length_and_matches_rfc_4648() {
        // RFC 4648 §10 test vectors (URL-safe alphabet, no padding).
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg"),
            ("fo", "Zm8"),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg"),
            ("fooba", "Zm9vYmE"),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64url(plain.as_bytes()), coded);
            assert_eq!(from_base64url(coded).unwrap(), plain.as_bytes());
        }
        let all: Vec<u8> = (0..=255).collect();
        for n in 0..all.len() {
            assert_eq!(from_base64url(&base64url(&all[..n])).unwrap(), &all[..n]);
        }
        assert_eq!(base64url(&[0xfb, 0xff]), "-_8");
        assert_eq!(from_base64url("+/8=").unwrap(), [0xfb, 0xff]);
        assert_eq!(from_base64url("Zm9v!"), Err(ShareError::BadCharacter('!')));
        assert_eq!(from_base64url("Zm9vY"), Err(ShareError::Truncated));
    }

    #[test]
    fn a_lesson_travels_in_its_link() {
        let note = Lesson::builtin("note").unwrap();
        let text = note.to_json();
        let link = encode(&text);
        assert!(link.len() < text.len() / 2, "{} of {}", link.len(), text.len());
        assert_eq!(decode(&link).unwrap(), text);
        let back = lesson_from_link("from a link", &link).unwrap();
        assert_eq!(back.steps, note.steps);
        assert!(lesson_from_link("x", "AAAA").is_err());
        let e = lesson_from_link("x", &link[..link.len() / 2]).unwrap_err().to_string();
        assert!(e.contains("cannot be unpacked") || e.contains("not valid JSON"), "{e}");
    }
}
