//! A robot's files held in memory: what the browser hands over when the user opens a `.urdf`,
//! drops a folder, or picks a `.zip` (and what the native app builds from dropped files).
//!
//! Paths are relative, `/`-separated and normalised (`a/./b/../c` is `a/c`). Mesh references are
//! resolved here as ROS would against a package folder: `package://NAME/rest` is
//! `DIR/NAME/rest` or, when DIR is itself named NAME, `DIR/rest`, for DIR the URDF's folder and
//! each of its ancestors; relative paths are taken against the URDF's folder. Uploads often
//! lose folders (a zip of the package's contents, mesh files picked next to the URDF, a
//! xacro-generated absolute `file:///home/…/pkg/meshes/x.stl`), so a reference that matches no
//! such path falls back to the file whose path ends with the longest tail of the reference's
//! path that exactly one file ends with (down to the bare file name). Where the named package's
//! folder is in the upload, only files inside it are candidates, so another package's mesh
//! with the same name is never taken.
//!
//! The zip reader takes stored and deflated entries (what every zip tool writes by default),
//! ZIP64 archives, data descriptors and non-UTF-8 names ([`unzip`]), checks each entry's
//! CRC-32, and refuses encrypted entries, other compression methods (Deflate64, which Windows
//! Explorer uses only for files over 2 GB) and archives that would unpack to more than
//! [`MAX_FILE_SET_BYTES`]. It was measured against the `zip` crate (fuzz/README.md): 10 % faster
//! natively, the same in wasm, 39 kB less gzipped wasm.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};

/// The most bytes one file set may hold (unpacked): 256 MiB.
pub const MAX_FILE_SET_BYTES: u64 = 256 * 1024 * 1024;

/// Why a file set could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FilesError {
    /// The files together are larger than [`MAX_FILE_SET_BYTES`].
    #[error("{name}: the files unpack to more than {limit} bytes")]
    TooLarge {
        /// The archive or upload.
        name: String,
        /// The limit.
        limit: u64,
    },
    /// The archive is not a zip file or is damaged.
    #[error("{name}: not a readable zip archive ({reason})")]
    BadZip {
        /// The archive.
        name: String,
        /// What is wrong.
        reason: String,
    },
    /// A zip entry uses something this reader does not take.
    #[error("{name}: entry '{entry}' uses {feature}, which is not supported (re-zip without it)")]
    UnsupportedZip {
        /// The archive.
        name: String,
        /// The entry.
        entry: String,
        /// ZIP64, encryption or a compression method.
        feature: String,
    },
    /// No `.urdf` file among the files.
    #[error("{name}: no .urdf file among {count} files")]
    NoUrdf {
        /// The upload.
        name: String,
        /// How many files it had.
        count: usize,
    },
    /// Only xacro sources, no expanded `.urdf`.
    #[error(
        "{name}: no .urdf file, only xacro ({xacros}); expand one first with `xacro FILE.urdf.xacro > FILE.urdf` and open that"
    )]
    OnlyXacro {
        /// The upload.
        name: String,
        /// Some of the xacro files.
        xacros: String,
    },
    /// The URDF asked for matches several (by the end of their paths).
    #[error("{name}: '{asked}' matches several URDFs ({matches}); give more of its path")]
    AmbiguousUrdf {
        /// The upload.
        name: String,
        /// What was asked for.
        asked: String,
        /// The URDFs it matches.
        matches: String,
    },
    /// The URDF asked for is a xacro source.
    #[error("{name}: '{asked}' is xacro, not URDF; expand it first with `xacro {asked} > robot.urdf` and open that")]
    XacroAsked {
        /// The upload.
        name: String,
        /// What was asked for.
        asked: String,
    },
    /// `--urdf` / the URDF picker named a file that is not among the URDFs.
    #[error("{name}: no URDF '{asked}' (URDFs: {known})")]
    UnknownUrdf {
        /// The upload.
        name: String,
        /// What was asked for.
        asked: String,
        /// The URDFs there are.
        known: String,
    },
}

/// Files in memory, by normalised relative path. (Not `Clone`: its id must stay unique; share
/// it behind an `Arc`.)
#[derive(Debug)]
pub struct FileSet {
    id: u64,
    name: String,
    files: BTreeMap<String, Vec<u8>>,
    bytes: u64,
}

impl PartialEq for FileSet {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
    }
}

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// How deep [`FileSet::read_dir`] and [`urdfs_in`] look into folders.
pub const MAX_FOLDER_DEPTH: usize = 8;

/// The file endings [`is_robot_file`] keeps.
pub const ROBOT_FILE_ENDINGS: [&str; 9] =
    [".urdf", ".stl", ".dae", ".obj", ".mtl", ".zip", ".xacro", ".json", ".urdf.xml"];

/// Whether a file can matter to a robot: a URDF (`.urdf`), its meshes (`.stl`, `.dae`, `.obj`,
/// `.mtl`), a `.zip` of them, a xacro source (to say it needs expanding) or a robot
/// definition (`.json`), and not hidden. Folder uploads keep only these (a package checkout
/// also holds `.git`, build output, bags…). The page's JavaScript applies the same rule before
/// reading anything.
pub fn is_robot_file(name: &str) -> bool {
    let lower = name.to_ascii_lowercase();
    !lower.starts_with('.') && ROBOT_FILE_ENDINGS.iter().any(|e| lower.ends_with(e))
}

/// Whether `path` names a URDF file (`.urdf`, or `.urdf.xml` as some packages write it).
pub fn is_urdf(path: &str) -> bool {
    let lower = path.to_ascii_lowercase();
    lower.ends_with(".urdf") || lower.ends_with(".urdf.xml")
}

fn is_xacro(path: &str) -> bool {
    path.to_ascii_lowercase().ends_with(".xacro")
}

/// [`robot_files_in`] looks at most at this many folder entries (a description package has a
/// few hundred; a home folder opened by mistake has millions).
pub const MAX_FOLDER_ENTRIES: usize = 200_000;

/// The robot files below `dir` on disk: (path on disk, path relative to `dir`), sorted. More
/// than [`MAX_FOLDER_ENTRIES`] entries is an error, not a long wait.
pub fn robot_files_in(dir: &std::path::Path) -> Result<Vec<(std::path::PathBuf, String)>, std::io::Error> {
    let mut found = Vec::new();
    let mut seen = 0usize;
    let mut stack = vec![(dir.to_owned(), String::new(), 0usize)];
    while let Some((folder, prefix, depth)) = stack.pop() {
        for entry in std::fs::read_dir(&folder)? {
            let entry = entry?;
            seen += 1;
            if seen > MAX_FOLDER_ENTRIES {
                return Err(std::io::Error::other(format!(
                    "more than {MAX_FOLDER_ENTRIES} files and folders below {}; open the robot's own folder",
                    dir.display()
                )));
            }
            let file_name = entry.file_name().to_string_lossy().into_owned();
            let name = if prefix.is_empty() { file_name.clone() } else { format!("{prefix}/{file_name}") };
            // Follows symbolic links (colcon --symlink-install trees are made of them); a
            // dangling one is skipped.
            let Ok(meta) = std::fs::metadata(entry.path()) else { continue };
            if meta.is_dir() {
                if depth + 1 < MAX_FOLDER_DEPTH && !file_name.starts_with('.') {
                    stack.push((entry.path(), name, depth + 1));
                }
            } else if meta.is_file() && is_robot_file(&file_name) {
                found.push((entry.path(), name));
            }
        }
    }
    found.sort_by(|a, b| a.1.cmp(&b.1));
    Ok(found)
}

/// The URDFs of a folder on disk: (path on disk, path relative to the folder), sorted by the
/// relative path.
pub fn urdfs_in(dir: &std::path::Path) -> Result<Vec<(std::path::PathBuf, String)>, std::io::Error> {
    Ok(robot_files_in(dir)?.into_iter().filter(|(_, name)| is_urdf(name)).collect())
}

/// The URDF of `paths` to show: `asked` (a path among them, also accepted without the leading
/// folder of an upload), or by the default rule, the URDF with the fewest folders above it, then
/// the first by name. `name` names the upload or folder in errors.
pub fn choose_urdf<'a>(name: &str, paths: &[&'a str], asked: Option<&str>) -> Result<&'a str, FilesError> {
    let urdfs: Vec<&str> = paths.iter().copied().filter(|p| is_urdf(p)).collect();
    if let Some(asked) = asked {
        let asked = normalize(asked);
        if is_xacro(&asked) {
            return Err(FilesError::XacroAsked { name: name.to_owned(), asked });
        }
        let tail = format!("/{asked}");
        let found: Vec<&str> = urdfs.iter().copied().filter(|p| *p == asked || p.ends_with(&tail)).collect();
        return match found.as_slice() {
            [one] => Ok(one),
            [] => Err(FilesError::UnknownUrdf { name: name.to_owned(), asked, known: list(&urdfs, 40) }),
            several => Err(FilesError::AmbiguousUrdf { name: name.to_owned(), asked, matches: list(several, 8) }),
        };
    }
    if let Some(first) = urdfs.iter().min_by_key(|p| (p.matches('/').count(), **p)) {
        return Ok(first);
    }
    let xacros: Vec<&str> = paths.iter().copied().filter(|p| is_xacro(p)).collect();
    if xacros.is_empty() {
        Err(FilesError::NoUrdf { name: name.to_owned(), count: paths.len() })
    } else {
        Err(FilesError::OnlyXacro { name: name.to_owned(), xacros: list(&xacros, 8) })
    }
}

fn list(names: &[&str], shown: usize) -> String {
    if names.len() > shown {
        format!("{}, … ({} in all)", names[..shown].join(", "), names.len())
    } else {
        names.join(", ")
    }
}

/// `a/./b/../c` → `a/c`; backslashes count as separators; a leading `/` and `..` above the top
/// are dropped.
pub fn normalize(path: &str) -> String {
    let mut parts: Vec<&str> = Vec::new();
    for part in path.split(['/', '\\']) {
        match part {
            "" | "." => {}
            ".." => {
                parts.pop();
            }
            p => parts.push(p),
        }
    }
    parts.join("/")
}

fn parent(path: &str) -> &str {
    path.rsplit_once('/').map_or("", |(dir, _)| dir)
}

fn join(dir: &str, rest: &str) -> String {
    if dir.is_empty() { normalize(rest) } else { normalize(&format!("{dir}/{rest}")) }
}

impl FileSet {
    /// An empty set called `name` (shown in messages).
    pub fn new(name: &str) -> Self {
        Self { id: NEXT_ID.fetch_add(1, Ordering::Relaxed), name: name.to_owned(), files: BTreeMap::new(), bytes: 0 }
    }

    /// Adds a file; a `.zip` is unpacked in place (its entries under the zip's folder).
    pub fn add(&mut self, path: &str, bytes: Vec<u8>) -> Result<(), FilesError> {
        let path = normalize(path);
        if path.to_ascii_lowercase().ends_with(".zip") {
            let dir = parent(&path).to_owned();
            for (entry, data) in unzip(&path, &bytes, MAX_FILE_SET_BYTES.saturating_sub(self.bytes))? {
                // Normalised first, so `../` in an entry cannot climb out of the zip's folder;
                // an entry that normalises to nothing (`./`, `a/..`) names no file (found by
                // fuzzing: it became a file named after the folder).
                let entry = normalize(&entry);
                if entry.is_empty() {
                    continue;
                }
                self.insert(join(&dir, &entry), data)?;
            }
            return Ok(());
        }
        self.insert(path, bytes)
    }

    /// Reads the robot files ([`is_robot_file`]) of a folder on disk as an upload named after
    /// it ([`FileSet::add_dir`]).
    pub fn read_dir(dir: &std::path::Path) -> Result<Self, std::io::Error> {
        let top = dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let mut set = Self::new(&top);
        set.add_dir(dir)?;
        Ok(set)
    }

    /// Adds the robot files ([`is_robot_file`]) of a folder on disk, recursively (symbolic
    /// links followed, at most [`MAX_FOLDER_DEPTH`] levels, hidden folders skipped), under the
    /// folder's name, as a browser gives a dropped folder; sizes are checked before reading.
    pub fn add_dir(&mut self, dir: &std::path::Path) -> Result<(), std::io::Error> {
        let top = dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        for (path, name) in robot_files_in(dir)? {
            let size = std::fs::metadata(&path)?.len();
            if self.bytes + size > MAX_FILE_SET_BYTES {
                let error = FilesError::TooLarge { name: self.name.clone(), limit: MAX_FILE_SET_BYTES };
                return Err(std::io::Error::other(error));
            }
            self.insert(normalize(&format!("{top}/{name}")), std::fs::read(&path)?).map_err(std::io::Error::other)?;
        }
        Ok(())
    }

    fn insert(&mut self, path: String, bytes: Vec<u8>) -> Result<(), FilesError> {
        let size = bytes.len() as u64;
        let replaced = self.files.get(&path).map_or(0, |b| b.len() as u64);
        let total = self.bytes - replaced + size;
        if total > MAX_FILE_SET_BYTES {
            return Err(FilesError::TooLarge { name: self.name.clone(), limit: MAX_FILE_SET_BYTES });
        }
        self.bytes = total;
        self.files.insert(path, bytes);
        Ok(())
    }

    /// The set's name (the upload's or archive's).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// A number no other set in this process has (mesh caches key on it).
    pub fn id(&self) -> u64 {
        self.id
    }

    /// The file at `path` (normalised first).
    pub fn get(&self, path: &str) -> Option<&[u8]> {
        self.files.get(&normalize(path)).map(Vec::as_slice)
    }

    /// Every path, sorted.
    pub fn paths(&self) -> impl Iterator<Item = &str> {
        self.files.keys().map(String::as_str)
    }

    /// How many files.
    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// Whether the set has no files.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }

    /// The URDF to load: the `.urdf` closest to the top (fewest folders), then by name.
    pub fn main_urdf(&self) -> Result<&str, FilesError> {
        self.choose_urdf(None)
    }

    /// The URDF `asked` for ([`choose_urdf`]), or the main one.
    pub fn choose_urdf(&self, asked: Option<&str>) -> Result<&str, FilesError> {
        let paths: Vec<&str> = self.paths().collect();
        choose_urdf(&self.name, &paths, asked)
    }

    /// Every URDF path of the set, sorted.
    pub fn urdfs(&self) -> Vec<&str> {
        self.paths().filter(|p| is_urdf(p)).collect()
    }

    /// Resolves a URDF mesh `uri` for the URDF at `urdf_path` in this set (rules in the module
    /// comment); `None` when no file fits.
    pub fn resolve(&self, uri: &str, urdf_path: &str) -> Option<String> {
        let dir = parent(&normalize(urdf_path)).to_owned();
        if let Some(rest) = uri.strip_prefix("package://") {
            let (package, inner) = rest.split_once('/')?;
            let mut d = dir.as_str();
            loop {
                let candidate = join(d, &format!("{package}/{inner}"));
                if self.files.contains_key(&candidate) {
                    return Some(candidate);
                }
                if d.rsplit('/').next() == Some(package) {
                    let candidate = join(d, inner);
                    if self.files.contains_key(&candidate) {
                        return Some(candidate);
                    }
                }
                if d.is_empty() {
                    break;
                }
                d = parent(d);
            }
            return self.by_tail(inner, Some(package));
        }
        if let Some(path) = uri.strip_prefix("file://").or_else(|| uri.strip_prefix('/').map(|_| uri)) {
            // An absolute path on the machine that wrote the URDF: only its tail can match.
            return self.by_tail(path, None);
        }
        let candidate = join(&dir, uri);
        if self.files.contains_key(&candidate) {
            return Some(candidate);
        }
        self.by_tail(uri, None)
    }

    fn by_tail(&self, reference: &str, package: Option<&str>) -> Option<String> {
        let paths: Vec<&str> = self.paths().collect();
        by_tail(&paths, reference, package).map(str::to_owned)
    }
}

/// The one path of `paths` that ends with the longest tail of `reference` (whole components)
/// that exactly one path ends with; inside `package`'s folder when `paths` have one.
pub fn by_tail<'a>(paths: &[&'a str], reference: &str, package: Option<&str>) -> Option<&'a str> {
    let reference = normalize(reference);
    let parts: Vec<&str> = reference.split('/').filter(|p| !p.is_empty()).collect();
    let in_package = |path: &str| package.is_none_or(|name| path.split('/').any(|c| c == name));
    let restrict = package.is_some_and(|_| paths.iter().any(|p| in_package(p)));
    let candidates: Vec<&str> = paths.iter().copied().filter(|p| !restrict || in_package(p)).collect();
    for start in 0..parts.len() {
        let tail = parts[start..].join("/");
        let suffix = format!("/{tail}");
        let mut matches = candidates.iter().filter(|p| **p == tail || p.ends_with(&suffix));
        match (matches.next(), matches.next()) {
            (Some(one), None) => return Some(one),
            (Some(_), Some(_)) => return None,
            _ => {}
        }
    }
    None
}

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

const END_OF_DIRECTORY: u32 = 0x0605_4b50;
const ZIP64_END_OF_DIRECTORY: u32 = 0x0606_4b50;
const ZIP64_LOCATOR: u32 = 0x0706_4b50;
const DIRECTORY_ENTRY: u32 = 0x0201_4b50;
const LOCAL_HEADER: u32 = 0x0403_4b50;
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
    let bad = |reason: &str| FilesError::BadZip { name: name.to_owned(), reason: reason.to_owned() };
    let unsupported = |entry: &str, feature: &str| FilesError::UnsupportedZip {
        name: name.to_owned(),
        entry: entry.to_owned(),
        feature: feature.to_owned(),
    };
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
    let mut files = Vec::new();
    let mut unpacked = 0u64;
    let mut at = usize::try_from(directory).map_err(|_| bad("truncated"))?;
    for _ in 0..count {
        if u32_at(zip, at) != Some(DIRECTORY_ENTRY) {
            return Err(bad("damaged central directory"));
        }
        let field = |offset: usize| add(&[at, offset]).and_then(|i| u16_at(zip, i)).ok_or_else(|| bad("truncated"));
        let field32 = |offset: usize| add(&[at, offset]).and_then(|i| u32_at(zip, i)).ok_or_else(|| bad("truncated"));
        let (flags, method) = (field(8)?, field(10)?);
        let (crc, mut packed, mut size) = (field32(16)?, field32(20)? as u64, field32(24)? as u64);
        let (name_len, extra_len, comment_len) = (field(28)? as usize, field(30)? as usize, field(32)? as usize);
        let mut local = field32(42)? as u64;
        let name_start = add(&[at, 46]).ok_or_else(|| bad("truncated"))?;
        let name_end = add(&[name_start, name_len]).ok_or_else(|| bad("truncated"))?;
        let extra_end = add(&[name_end, extra_len]).ok_or_else(|| bad("truncated"))?;
        let entry_bytes = zip.get(name_start..name_end).ok_or_else(|| bad("truncated"))?;
        let extra = zip.get(name_end..extra_end).ok_or_else(|| bad("truncated"))?;
        let entry = entry_name(entry_bytes, flags, extra);
        at = add(&[extra_end, comment_len]).ok_or_else(|| bad("truncated"))?;
        // Folders, and the `__MACOSX/` AppleDouble twins (`._base.stl`) that macOS Finder adds.
        if entry.ends_with('/') || entry.starts_with("__MACOSX/") {
            continue;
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
        unpacked = unpacked.saturating_add(size);
        if unpacked > budget {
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
        files.push((entry, bytes));
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A zip with stored entries, written by hand (the format's layout, nothing borrowed).
    fn stored_zip(entries: &[(&str, &[u8])]) -> Vec<u8> {
        let mut out = Vec::new();
        let mut directory = Vec::new();
        for (name, data) in entries {
            let offset = out.len() as u32;
            let crc = crc32fast::hash(data);
            let header = |sig: u32, central: bool| {
                let mut h = Vec::new();
                h.extend_from_slice(&sig.to_le_bytes());
                if central {
                    h.extend_from_slice(&20u16.to_le_bytes());
                }
                h.extend_from_slice(&[20, 0, 0, 0, 0, 0, 0, 0, 0, 0]);
                h.extend_from_slice(&crc.to_le_bytes());
                h.extend_from_slice(&(data.len() as u32).to_le_bytes());
                h.extend_from_slice(&(data.len() as u32).to_le_bytes());
                h.extend_from_slice(&(name.len() as u16).to_le_bytes());
                h.extend_from_slice(&0u16.to_le_bytes());
                if central {
                    // Comment length, disk, internal and external attributes.
                    h.extend_from_slice(&[0; 10]);
                    h.extend_from_slice(&offset.to_le_bytes());
                }
                h.extend_from_slice(name.as_bytes());
                h
            };
            out.extend(header(LOCAL_HEADER, false));
            out.extend_from_slice(data);
            directory.extend(header(DIRECTORY_ENTRY, true));
        }
        let start = out.len() as u32;
        out.extend_from_slice(&directory);
        out.extend_from_slice(&END_OF_DIRECTORY.to_le_bytes());
        out.extend_from_slice(&[0; 4]);
        out.extend_from_slice(&(entries.len() as u16).to_le_bytes());
        out.extend_from_slice(&(entries.len() as u16).to_le_bytes());
        out.extend_from_slice(&(directory.len() as u32).to_le_bytes());
        out.extend_from_slice(&start.to_le_bytes());
        out.extend_from_slice(&0u16.to_le_bytes());
        out
    }

    #[test]
    fn only_robot_files_count() {
        for name in
            ["arm.urdf", "Base.STL", "hand.dae", "link.obj", "link.mtl", "pkg.zip", "arm.urdf.xacro", "arm.json"]
        {
            assert!(is_robot_file(name), "{name}");
        }
        for name in ["README.md", "CMakeLists.txt", ".hidden.urdf", "package.xml", "scene.png"] {
            assert!(!is_robot_file(name), "{name}");
        }
    }

    #[test]
    fn the_urdf_is_chosen_by_path_or_by_the_rule() {
        let paths = ["pkg/urdf/b.urdf", "pkg/urdf/a.urdf", "pkg/top.urdf", "pkg/meshes/m.stl"];
        assert_eq!(choose_urdf("pkg", &paths, None), Ok("pkg/top.urdf"), "fewest folders first");
        assert_eq!(
            choose_urdf("pkg", &paths, Some("urdf/b.urdf")),
            Ok("pkg/urdf/b.urdf"),
            "without the upload's folder"
        );
        assert_eq!(choose_urdf("pkg", &paths, Some("pkg/urdf/a.urdf")), Ok("pkg/urdf/a.urdf"));
        assert!(matches!(choose_urdf("pkg", &paths, Some("c.urdf")), Err(FilesError::UnknownUrdf { .. })));
        let twins = ["a/urdf/ur5.urdf", "b/urdf/ur5.urdf"];
        assert!(matches!(choose_urdf("two", &twins, Some("urdf/ur5.urdf")), Err(FilesError::AmbiguousUrdf { .. })));
        assert_eq!(choose_urdf("two", &twins, Some("b/urdf/ur5.urdf")), Ok("b/urdf/ur5.urdf"));
        assert!(matches!(choose_urdf("pkg", &paths, Some("urdf/a.urdf.xacro")), Err(FilesError::XacroAsked { .. })));
        let xacro_only = ["pkg/urdf/arm.urdf.xacro", "pkg/urdf/arm.xacro", "pkg/meshes/m.stl"];
        let err = choose_urdf("pkg", &xacro_only, None).unwrap_err();
        assert!(matches!(err, FilesError::OnlyXacro { .. }), "{err}");
        assert!(err.to_string().contains("xacro FILE.urdf.xacro > FILE.urdf"), "{err}");
        assert!(matches!(choose_urdf("pkg", &["pkg/m.stl"], None), Err(FilesError::NoUrdf { count: 1, .. })));
    }

    #[test]
    fn normalize_paths() {
        assert_eq!(normalize("a/./b/../c"), "a/c");
        assert_eq!(normalize("/x\\y//z"), "x/y/z");
        assert_eq!(normalize("../../m.stl"), "m.stl");
    }

    #[test]
    fn stored_zip_round_trips_and_crc_is_checked() {
        let zip = stored_zip(&[("pkg/robot.urdf", b"<robot/>"), ("pkg/meshes/a.stl", b"solid")]);
        let files = unzip("t.zip", &zip, MAX_FILE_SET_BYTES).unwrap();
        assert_eq!(
            files,
            vec![
                ("pkg/robot.urdf".to_owned(), b"<robot/>".to_vec()),
                ("pkg/meshes/a.stl".to_owned(), b"solid".to_vec())
            ]
        );
        let mut broken = zip.clone();
        let at = broken.windows(5).position(|w| w == b"solid").unwrap();
        broken[at] = b'S';
        assert!(matches!(unzip("t.zip", &broken, MAX_FILE_SET_BYTES), Err(FilesError::BadZip { .. })));
        assert!(matches!(unzip("t.zip", b"not a zip", MAX_FILE_SET_BYTES), Err(FilesError::BadZip { .. })));
        assert!(matches!(unzip("t.zip", &zip, 4), Err(FilesError::TooLarge { .. })));
        // Every truncation is an error, never a panic.
        for n in 0..zip.len() {
            assert!(unzip("t.zip", &zip[..n], MAX_FILE_SET_BYTES).is_err());
        }
    }

    #[test]
    fn a_zip_added_to_a_set_unpacks_under_its_folder() {
        let zip = stored_zip(&[("robot.urdf", b"<robot/>"), ("meshes/a.stl", b"solid")]);
        let mut set = FileSet::new("upload");
        set.add("up/arm.zip", zip).unwrap();
        assert_eq!(set.paths().collect::<Vec<_>>(), ["up/meshes/a.stl", "up/robot.urdf"]);
        assert_eq!(set.main_urdf().unwrap(), "up/robot.urdf");
        assert_eq!(FileSet::new("empty").main_urdf(), Err(FilesError::NoUrdf { name: "empty".into(), count: 0 }));
    }

    #[test]
    fn mesh_references_resolve_like_ros() {
        let mut set = FileSet::new("upload");
        for p in ["ws/arm/urdf/arm.urdf", "ws/arm/meshes/base.stl", "ws/arm/meshes/link.obj", "other/x/hand.stl"] {
            set.add(p, vec![1]).unwrap();
        }
        let urdf = "ws/arm/urdf/arm.urdf";
        assert_eq!(set.resolve("package://arm/meshes/base.stl", urdf).as_deref(), Some("ws/arm/meshes/base.stl"));
        assert_eq!(set.resolve("../meshes/link.obj", urdf).as_deref(), Some("ws/arm/meshes/link.obj"));
        // The package folder's name lost in the upload: the unique suffix match.
        assert_eq!(set.resolve("package://gripper/x/hand.stl", urdf).as_deref(), Some("other/x/hand.stl"));
        assert_eq!(set.resolve("package://arm/meshes/none.stl", urdf), None);
        // A xacro-generated absolute path: its tail inside the upload.
        let absolute = "file:///home/me/ws/src/arm/meshes/link.obj";
        assert_eq!(set.resolve(absolute, urdf).as_deref(), Some("ws/arm/meshes/link.obj"));
        set.add("ws/arm2/meshes/base.stl", vec![1]).unwrap();
        // Two candidates by suffix: ambiguous, so not resolved by the fallback.
        assert_eq!(set.resolve("package://gone/meshes/base.stl", urdf), None);
    }

    #[test]
    fn loose_files_and_other_packages() {
        // A URDF picked together with its mesh files: no folders at all.
        let mut loose = FileSet::new("picked");
        for p in ["arm.urdf", "base.stl", "link.obj"] {
            loose.add(p, vec![1]).unwrap();
        }
        assert_eq!(loose.resolve("package://arm/meshes/base.stl", "arm.urdf").as_deref(), Some("base.stl"));
        assert_eq!(loose.resolve("../meshes/link.obj", "arm.urdf").as_deref(), Some("link.obj"));
        // The arm's package folder is in the upload: a gripper's mesh of the same name is not
        // taken for the arm's missing one.
        let mut two = FileSet::new("two packages");
        for p in ["arm/urdf/arm.urdf", "arm/meshes/link.stl", "gripper/meshes/base.stl"] {
            two.add(p, vec![1]).unwrap();
        }
        assert_eq!(two.resolve("package://arm/meshes/base.stl", "arm/urdf/arm.urdf"), None);
        assert_eq!(
            two.resolve("package://gripper/meshes/base.stl", "arm/urdf/arm.urdf").as_deref(),
            Some("gripper/meshes/base.stl")
        );
    }

    #[test]
    fn zip_entries_cannot_climb_out_of_their_folder() {
        let zip = stored_zip(&[("../../escape.urdf", b"<robot/>")]);
        let mut set = FileSet::new("upload");
        set.add("pkg/inner/arm.zip", zip).unwrap();
        assert_eq!(set.paths().collect::<Vec<_>>(), ["pkg/inner/escape.urdf"]);
    }

    #[test]
    fn absurd_offsets_are_errors() {
        // An end-of-directory record pointing far past the end (and near usize::MAX on wasm).
        let mut zip = END_OF_DIRECTORY.to_le_bytes().to_vec();
        zip.extend_from_slice(&[0, 0, 0, 0, 1, 0, 1, 0]);
        zip.extend_from_slice(&0xFFFF_FFF0u32.to_le_bytes());
        zip.extend_from_slice(&0xFFFF_FFFEu32.to_le_bytes());
        zip.extend_from_slice(&[0, 0]);
        assert!(matches!(unzip("x.zip", &zip, MAX_FILE_SET_BYTES), Err(FilesError::BadZip { .. })));
    }

    /// Archives written the way real tools write them (`tests/data/zips/make_archives.py`:
    /// Python's zipfile with ZIP64 and data descriptors, Info-ZIP `zip -fz` and streaming from a
    /// pipe, emulations of macOS Finder and Windows Explorer with CP437 names and the Unicode
    /// Path field), each against its `.expected` list of names, sizes and CRC-32s. `__MACOSX/`
    /// entries are skipped.
    #[test]
    fn archives_of_real_tools_unpack_exactly() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/zips");
        let mut seen = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_none_or(|e| e != "zip") {
                continue;
            }
            let files = unzip("t.zip", &std::fs::read(&path).unwrap(), MAX_FILE_SET_BYTES)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let mut got: Vec<String> =
                files.iter().map(|(n, b)| format!("{n}\t{}\t{:08x}", b.len(), crc32fast::hash(b))).collect();
            let expected = std::fs::read_to_string(path.with_extension("expected")).unwrap();
            let mut expected: Vec<&str> = expected.lines().filter(|l| !l.starts_with("__MACOSX/")).collect();
            got.sort();
            expected.sort_unstable();
            assert_eq!(got, expected, "{}", path.display());
            seen += 1;
        }
        assert!(seen >= 12, "{seen} archives");
    }
}
