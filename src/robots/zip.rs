//! The zip reader of uploads (`crate::robots::files`): stored and deflated entries (what every
//! zip tool writes by default), ZIP64 archives, data descriptors and non-UTF-8 names, each
//! entry's CRC-32 checked; encrypted entries, other compression methods (Deflate64, which
//! Windows Explorer uses only for files over 2 GB) and archives that would unpack to more than
//! a budget are refused. Entries are unpacked one at a time ([`ZipEntries`]), so the web page
//! can unpack a big archive over several frames; [`unzip`] takes them all at once. Measured
//! against the `zip` crate (fuzz/README.md): 10 % faster natively, the same in wasm, 39 kB less
//! gzipped wasm.

use super::files::{FilesError, MAX_FILE_SET_BYTES};

// Offsets come from the archive, so every sum is checked (usize is 32 bits on wasm).
fn u16_at(b: &[u8], at: usize) -> Option<u16> {
    Some(u16::from_le_bytes(b.get(at..at.checked_add(2)?)?.try_into().ok()?))
}
fn u32_at(b: &[u8], at: usize) -> Option<u32> {
    Some(u32::from_le_bytes(b.get(at..at.checked_add(4)?)?.try_into().ok()?))
}
fn u64_at(b: &[u8], at: usize) -> Option<u64> {
    Some(u64::from_le_bytes(b.get(at..at.checked_add(8)?)?.try_into().ok()?))
}
fn add(values: &[usize]) -> Option<usize> {
    values.iter().try_fold(0usize, |sum, v| sum.checked_add(*v))
}

pub(crate) const END_OF_DIRECTORY: u32 = 0x0605_4b50;
const ZIP64_END_OF_DIRECTORY: u32 = 0x0606_4b50;
const ZIP64_LOCATOR: u32 = 0x0706_4b50;
pub(crate) const DIRECTORY_ENTRY: u32 = 0x0201_4b50;
pub(crate) const LOCAL_HEADER: u32 = 0x0403_4b50;
const ZIP64_EXTRA: u16 = 0x0001;
const UNICODE_PATH_EXTRA: u16 = 0x7075;

/// The body of the extra field `id` among `extra`'s (id, length, body) records.
fn extra_field(extra: &[u8], id: u16) -> Option<&[u8]> {
    let mut i = 0;
    while let (Some(tag), Some(len)) = (u16_at(extra, i), u16_at(extra, i + 2)) {
        let body = extra.get(i + 4..add(&[i, 4, len as usize])?)?;
        if tag == id {
            return Some(body);
        }
        i += 4 + len as usize;
    }
    None
}

/// Code page 437, bytes 0x80..=0xFF (what DOS and Windows Explorer on en-US write).
const CP437_HIGH: &str = "ÇüéâäàåçêëèïîìÄÅÉæÆôöòûùÿÖÜ¢£¥₧ƒáíóúñÑªº¿⌐¬½¼¡«»░▒▓│┤╡╢╖╕╣║╗╝╜╛┐└┴┬├─┼╞╟╚╔╩╦╠═╬╧╨╤╥╙╘╒╓╫╪┘┌█▄▌▐▀αßΓπΣσµτΦΘΩδ∞φε∩≡±≥≤⌠⌡÷≈°∙·√ⁿ²■\u{a0}";

fn entry_name(raw: &[u8], flags: u16, extra: &[u8]) -> String {
    // Info-ZIP Unicode Path: version 1, CRC-32 of the header's name, the UTF-8 name.
    if let Some(up) = extra_field(extra, UNICODE_PATH_EXTRA)
        && up.first() == Some(&1)
        && u32_at(up, 1) == Some(crc32fast::hash(raw))
        && let Some(Ok(name)) = up.get(5..).map(std::str::from_utf8)
    {
        return name.to_owned();
    }
    match std::str::from_utf8(raw) {
        Ok(name) => name.to_owned(),
        Err(_) if flags & 0x0800 != 0 => String::from_utf8_lossy(raw).into_owned(),
        Err(_) => raw
            .iter()
            .map(|&b| if b < 0x80 { b as char } else { CP437_HIGH.chars().nth(b as usize - 0x80).unwrap_or('?') })
            .collect(),
    }
}

/// The files of a zip archive (folders and `__MACOSX/` skipped), at most `budget` bytes
/// unpacked in all. Reads ZIP64 archives (what `zip -fz`, streaming writers and archives of more
/// than 65 535 entries have: the ZIP64 end record and the `0x0001` extra field), data
/// descriptors (sizes are taken from the central directory) and file names in UTF-8, in the
/// Info-ZIP Unicode Path extra field (`0x7075`, what Windows Explorer adds) or else in code page
/// 437.
pub fn unzip(name: &str, zip: &[u8], budget: u64) -> Result<Vec<(String, Vec<u8>)>, FilesError> {
    ZipEntries::new(name, zip, budget)?.collect()
}

/// The files of a zip archive (`zip`: its bytes, owned or borrowed), one per
/// [`Iterator::next`], in the central directory's order, as [`unzip`] gives them; after an
/// error, nothing more.
#[derive(Debug)]
pub struct ZipEntries<B> {
    name: String,
    zip: B,
    /// Bytes the archive may unpack to, in all.
    budget: u64,
    /// Central directory entries not read yet (folders included).
    left: u64,
    /// Where the next central directory entry starts.
    at: usize,
    /// Bytes unpacked so far.
    unpacked: u64,
    failed: bool,
}

impl<B: AsRef<[u8]>> ZipEntries<B> {
    /// The archive `name` (for messages) of `zip`'s bytes, its end record and directory found,
    /// to unpack to at most `budget` bytes.
    pub fn new(name: &str, zip: B, budget: u64) -> Result<Self, FilesError> {
        let bad = |reason: &str| FilesError::BadZip { name: name.to_owned(), reason: reason.to_owned() };
        let (count, directory) = {
            let zip = zip.as_ref();
            // The end-of-directory record is in the last 22 + 65535 bytes (its comment is at most 64 KiB).
            let search_from = zip.len().saturating_sub(22 + 0xFFFF);
            let end = (search_from..zip.len().saturating_sub(21))
                .rev()
                .find(|&i| u32_at(zip, i) == Some(END_OF_DIRECTORY))
                .ok_or_else(|| bad("no end-of-directory record"))?;
            let mut count = u16_at(zip, end + 10).ok_or_else(|| bad("truncated"))? as u64;
            let mut directory = u32_at(zip, end + 16).ok_or_else(|| bad("truncated"))? as u64;
            if count == 0xFFFF || directory == 0xFFFF_FFFF {
                // ZIP64: the locator (20 bytes, just before the end record) gives the ZIP64 end record's
                // offset; that record holds the 64-bit entry count (at 32) and directory offset (at 48).
                let locator = end.checked_sub(20).filter(|&l| u32_at(zip, l) == Some(ZIP64_LOCATOR));
                let record = locator
                    .and_then(|l| u64_at(zip, l + 8))
                    .and_then(|r| usize::try_from(r).ok())
                    .filter(|&r| u32_at(zip, r) == Some(ZIP64_END_OF_DIRECTORY))
                    .ok_or_else(|| bad("damaged ZIP64 end-of-directory record"))?;
                count = u64_at(zip, record + 32).ok_or_else(|| bad("truncated"))?;
                directory = u64_at(zip, record + 48).ok_or_else(|| bad("truncated"))?;
            }
            (count, directory)
        };
        let at = usize::try_from(directory).map_err(|_| bad("truncated"))?;
        Ok(Self { name: name.to_owned(), zip, budget, left: count, at, unpacked: 0, failed: false })
    }

    /// Bytes unpacked so far (the sizes the directory gives of the entries read).
    pub fn unpacked(&self) -> u64 {
        self.unpacked
    }

    /// The next central directory entry: `Ok(None)` for one that names no file (a folder, a
    /// `__MACOSX/` twin).
    fn entry(&mut self) -> Result<Option<(String, Vec<u8>)>, FilesError> {
        let name = self.name.as_str();
        let zip = self.zip.as_ref();
        let bad = |reason: &str| FilesError::BadZip { name: name.to_owned(), reason: reason.to_owned() };
        let unsupported = |entry: &str, feature: &str| FilesError::UnsupportedZip {
            name: name.to_owned(),
            entry: entry.to_owned(),
            feature: feature.to_owned(),
        };
        if u32_at(zip, self.at) != Some(DIRECTORY_ENTRY) {
            return Err(bad("damaged central directory"));
        }
        let field =
            |offset: usize| add(&[self.at, offset]).and_then(|i| u16_at(zip, i)).ok_or_else(|| bad("truncated"));
        let field32 =
            |offset: usize| add(&[self.at, offset]).and_then(|i| u32_at(zip, i)).ok_or_else(|| bad("truncated"));
        let (flags, method) = (field(8)?, field(10)?);
        let (crc, mut packed, mut size) = (field32(16)?, field32(20)? as u64, field32(24)? as u64);
        let (name_len, extra_len, comment_len) = (field(28)? as usize, field(30)? as usize, field(32)? as usize);
        let mut local = field32(42)? as u64;
        let name_start = add(&[self.at, 46]).ok_or_else(|| bad("truncated"))?;
        let name_end = add(&[name_start, name_len]).ok_or_else(|| bad("truncated"))?;
        let extra_end = add(&[name_end, extra_len]).ok_or_else(|| bad("truncated"))?;
        let entry_bytes = zip.get(name_start..name_end).ok_or_else(|| bad("truncated"))?;
        let extra = zip.get(name_end..extra_end).ok_or_else(|| bad("truncated"))?;
        let entry = entry_name(entry_bytes, flags, extra);
        self.at = add(&[extra_end, comment_len]).ok_or_else(|| bad("truncated"))?;
        // Folders, and the `__MACOSX/` AppleDouble twins (`._base.stl`) that macOS Finder adds.
        if entry.ends_with('/') || entry.starts_with("__MACOSX/") {
            return Ok(None);
        }
        if flags & 1 != 0 {
            return Err(unsupported(&entry, "encryption"));
        }
        if size == 0xFFFF_FFFF || packed == 0xFFFF_FFFF || local == 0xFFFF_FFFF {
            // ZIP64 extra: 8-byte values in this order, only for the fields set to 0xFFFFFFFF.
            let mut values = extra_field(extra, ZIP64_EXTRA)
                .ok_or_else(|| bad(&format!("entry '{entry}' lacks its ZIP64 extra field")))?
                .chunks_exact(8)
                .map(|v| u64::from_le_bytes(v.try_into().unwrap_or_default()));
            for value in [&mut size, &mut packed, &mut local] {
                if *value == 0xFFFF_FFFF {
                    *value =
                        values.next().ok_or_else(|| bad(&format!("entry '{entry}' has a short ZIP64 extra field")))?;
                }
            }
        }
        self.unpacked = self.unpacked.saturating_add(size);
        if self.unpacked > self.budget {
            return Err(FilesError::TooLarge { name: name.to_owned(), limit: MAX_FILE_SET_BYTES });
        }
        let (local, packed) = match (usize::try_from(local), usize::try_from(packed)) {
            (Ok(local), Ok(packed)) => (local, packed),
            _ => return Err(bad("entry runs past the end")),
        };
        if u32_at(zip, local) != Some(LOCAL_HEADER) {
            return Err(bad("damaged local header"));
        }
        let local_field =
            |offset: usize| add(&[local, offset]).and_then(|i| u16_at(zip, i)).ok_or_else(|| bad("truncated"));
        let start =
            add(&[local, 30, local_field(26)? as usize, local_field(28)? as usize]).ok_or_else(|| bad("truncated"))?;
        let data_end = add(&[start, packed]).ok_or_else(|| bad("entry runs past the end"))?;
        let data = zip.get(start..data_end).ok_or_else(|| bad("entry runs past the end"))?;
        let bytes = match method {
            0 => data.to_vec(),
            8 => miniz_oxide::inflate::decompress_to_vec_with_limit(data, size as usize)
                .map_err(|_| bad(&format!("entry '{entry}' does not inflate")))?,
            other => return Err(unsupported(&entry, &format!("compression method {other}"))),
        };
        if bytes.len() as u64 != size || crc32fast::hash(&bytes) != crc {
            return Err(bad(&format!("entry '{entry}' fails its CRC-32 check")));
        }
        Ok(Some((entry, bytes)))
    }
}

impl<B: AsRef<[u8]>> Iterator for ZipEntries<B> {
    type Item = Result<(String, Vec<u8>), FilesError>;

    fn next(&mut self) -> Option<Self::Item> {
        while self.left > 0 && !self.failed {
            self.left -= 1;
            match self.entry() {
                Ok(Some(file)) => return Some(Ok(file)),
                Ok(None) => {}
                Err(e) => {
                    self.failed = true;
                    return Some(Err(e));
                }
            }
        }
        None
    }
}
