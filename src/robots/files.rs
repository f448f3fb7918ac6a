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
//! A `.zip` is unpacked by [`super::zip`] (all at once by [`FileSet::add`], an entry at a
//! time by [`FileSetBuilder`], which the web page steps a frame at a time).

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};

use super::zip::ZipEntries;
pub use super::zip::unzip;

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

fn is_zip(path: &str) -> bool {
    path.to_ascii_lowercase().ends_with(".zip")
}

fn parent(path: &str) -> &str {
    path.rsplit_once('/').map_or("", |(dir, _)| dir)
}

fn join(dir: &str, rest: &str) -> String {
    if dir.is_empty() { normalize(rest) } else { normalize(&format!("{dir}/{rest}")) }
}

/// A [`FileSet`] taken in over several steps, so that the web page answers while a big
/// upload goes in (Universal Robots' description is 25 MB in 42 mesh files, 7.9 MB as a zip):
/// [`FileSetBuilder::step`] unpacks zip entries up to a number of bytes a step. Pushing every
/// file and stepping to the end gives the set, or the error, that [`FileSet::add`] of each
/// file in the same order gives.
#[derive(Debug)]
pub struct FileSetBuilder {
    set: FileSet,
    /// Files given and not added yet, in order.
    queued: std::collections::VecDeque<(String, Vec<u8>)>,
    /// The zip being unpacked: its folder in the set and its entries.
    zip: Option<(String, ZipEntries<Vec<u8>>)>,
}

impl FileSetBuilder {
    /// An empty builder of a set called `name`.
    pub fn new(name: &str) -> Self {
        Self { set: FileSet::new(name), queued: std::collections::VecDeque::new(), zip: None }
    }

    /// Gives the next file (added, or unpacked when a `.zip`, by the coming steps).
    pub fn push(&mut self, path: &str, bytes: Vec<u8>) {
        self.queued.push_back((path.to_owned(), bytes));
    }

    /// The set's name.
    pub fn name(&self) -> &str {
        self.set.name()
    }

    /// Files in the set so far.
    pub fn files_in(&self) -> usize {
        self.set.len()
    }

    /// Adds the files given, unpacking zip entries until `bytes` have been unpacked in this
    /// step (always at least one entry); `Ok(true)` once every file is in.
    pub fn step(&mut self, bytes: u64) -> Result<bool, FilesError> {
        let mut unpacked = 0u64;
        loop {
            if let Some((dir, entries)) = &mut self.zip {
                if unpacked >= bytes.max(1) {
                    return Ok(false);
                }
                let before = entries.unpacked();
                match entries.next() {
                    Some(entry) => {
                        let (entry, data) = entry?;
                        unpacked += entries.unpacked() - before;
                        let dir = dir.clone();
                        self.set.add_zip_entry(&dir, &entry, data)?;
                    }
                    None => self.zip = None,
                }
                continue;
            }
            let Some((path, data)) = self.queued.pop_front() else { return Ok(true) };
            let path = normalize(&path);
            if is_zip(&path) {
                let budget = MAX_FILE_SET_BYTES.saturating_sub(self.set.bytes);
                self.zip = Some((parent(&path).to_owned(), ZipEntries::new(&path, data, budget)?));
            } else {
                self.set.insert(path, data)?;
            }
        }
    }

    /// The set (complete once [`FileSetBuilder::step`] has said so).
    pub fn finish(self) -> FileSet {
        self.set
    }
}

impl FileSet {
    /// An empty set called `name` (shown in messages).
    pub fn new(name: &str) -> Self {
        Self { id: NEXT_ID.fetch_add(1, Ordering::Relaxed), name: name.to_owned(), files: BTreeMap::new(), bytes: 0 }
    }

    /// Adds a file; a `.zip` is unpacked in place (its entries under the zip's folder).
    pub fn add(&mut self, path: &str, bytes: Vec<u8>) -> Result<(), FilesError> {
        let path = normalize(path);
        if is_zip(&path) {
            let dir = parent(&path).to_owned();
            for (entry, data) in unzip(&path, &bytes, MAX_FILE_SET_BYTES.saturating_sub(self.bytes))? {
                self.add_zip_entry(&dir, &entry, data)?;
            }
            return Ok(());
        }
        self.insert(path, bytes)
    }

    /// Adds a zip's entry `entry` under the zip's folder `dir`.
    fn add_zip_entry(&mut self, dir: &str, entry: &str, data: Vec<u8>) -> Result<(), FilesError> {
        // Normalised first, so `../` in an entry cannot climb out of the zip's folder; an entry
        // that normalises to nothing (`./`, `a/..`) names no file (found by fuzzing: it became
        // a file named after the folder).
        let entry = normalize(entry);
        if entry.is_empty() {
            return Ok(());
        }
        self.insert(join(dir, &entry), data)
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

#[cfg(test)]
mod tests {
    use super::super::zip::{DIRECTORY_ENTRY, END_OF_DIRECTORY, LOCAL_HEADER};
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

    /// The files of `set`, path and bytes, in order.
    fn contents(set: &FileSet) -> Vec<(String, Vec<u8>)> {
        set.paths().map(|p| (p.to_owned(), set.get(p).unwrap().to_vec())).collect()
    }

    #[test]
    fn a_builder_stepped_gives_what_adding_each_file_gives() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/zips");
        let mut zips: Vec<(String, Vec<u8>)> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "zip"))
            .map(|p| (format!("up/{}", p.file_name().unwrap().to_string_lossy()), std::fs::read(p).unwrap()))
            .collect();
        zips.sort();
        assert!(zips.len() >= 12);
        let good = stored_zip(&[("pkg/robot.urdf", b"<robot/>"), ("./", b""), ("../x.stl", b"solid")]);
        let mut broken = good.clone();
        let at = broken.windows(5).position(|w| w == b"solid").unwrap();
        broken[at] = b'S';
        let cases: Vec<Vec<(String, Vec<u8>)>> = vec![
            // Loose files, then every archive of a real tool into one set.
            [vec![("a/arm.urdf".to_owned(), b"<robot/>".to_vec()), ("a/./m/b.stl".to_owned(), b"x".to_vec())], zips]
                .concat(),
            vec![("pkg/in.zip".to_owned(), good.clone()), ("pkg/robot.urdf".to_owned(), b"<robot name='b'/>".to_vec())],
            // A damaged archive after a good one: the same error.
            vec![("one.zip".to_owned(), good), ("two.zip".to_owned(), broken), ("later.urdf".to_owned(), Vec::new())],
            vec![("not.zip".to_owned(), b"not a zip".to_vec())],
        ];
        for (i, files) in cases.iter().enumerate() {
            let mut added = FileSet::new("up");
            let expected = files.iter().try_for_each(|(p, b)| added.add(p, b.clone())).map(|()| contents(&added));
            for step in [1, 4096, u64::MAX] {
                let mut builder = FileSetBuilder::new("up");
                for (p, b) in files {
                    builder.push(p, b.clone());
                }
                let mut steps = 0;
                let got = loop {
                    steps += 1;
                    match builder.step(step) {
                        Ok(true) => break Ok(contents(&builder.finish())),
                        Ok(false) => {}
                        Err(e) => break Err(e),
                    }
                };
                assert_eq!(got, expected, "case {i}, {step} bytes a step");
                if step == 1 && i == 0 {
                    assert!(steps > 20, "one entry a step: {steps} steps");
                }
                if step == u64::MAX {
                    assert_eq!(steps, 1, "case {i}: everything in one step");
                }
            }
        }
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
