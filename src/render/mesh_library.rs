//! Mesh files loaded once and shared by every frame. Where the library is made
//! [`MeshLibrary::sliced`] (the app), big binary STL files are read a slice per frame
//! ([`super::stl_slices`]) and big COLLADA files a share of their numbers per frame after the
//! frame that parses their XML ([`super::collada::ColladaReader`]); the files read whole (OBJ,
//! small STL and COLLADA) and the XML of big COLLADA files are read a few per frame, up to
//! [`WHOLE_BYTES_PER_FRAME`] of them, so a description of many big meshes does not hold the
//! page's thread for the length of all of them. A library that [`MeshLibrary::defer_reads`]
//! reads nothing when a frame asks for a mesh: the files asked for are read by
//! [`MeshLibrary::advance`], which its owner may call outside the frame (the WebGL2 page on a
//! software renderer calls it in a task between two frames: `app::loading`).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::collada::{self, ColladaReader};
use super::mesh::{MAX_MESH_TRIANGLES, MeshData, source_bytes};
use super::simplify;
use super::stl_slices::{self, StlReader};
use crate::robots::visual::MeshSource;

/// Bytes of files read whole (or, for a big COLLADA file, parsed as XML) that a sliced library
/// reads in one frame (between two [`MeshLibrary::advance`] calls); a bigger file is read alone
/// in its frame. Half a megabyte: a WebGL2 frame under SwiftShader costs 60–70 ms before any
/// reading (`web/tests/upload.mjs`, benches/README.md).
pub const WHOLE_BYTES_PER_FRAME: u64 = 512 << 10;

/// A COLLADA file up to this size is read whole in its frame (a sliced library); a bigger one
/// has its XML parsed in its frame and its numbers read over the following ones.
pub const WHOLE_COLLADA_BYTES: u64 = 256 << 10;

/// Which mesh file: the upload's id (0 for files on disk) and the path.
type Key = (u64, PathBuf);

/// Why [`MeshLibrary::get`] has no mesh to draw.
#[derive(Debug, Clone, PartialEq)]
pub enum MeshMiss {
    /// A big STL still being read (drawn once [`MeshLibrary::advance`] has read its last
    /// slice), or, in a sliced library, a file waiting for a later frame to be read whole.
    Reading,
    /// The file could not be read or is not a mesh: the reason.
    Failed(String),
}

/// Mesh files loaded once and shared by every frame.
///
/// Indices only grow (a renderer caches GPU buffers by them), so switching robots keeps earlier
/// meshes; an upload's files are keyed by the upload's id, so two uploads with the same paths
/// never share a mesh.
#[derive(Debug, Default)]
pub struct MeshLibrary {
    meshes: Vec<MeshData>,
    index: HashMap<Key, Result<usize, String>>,
    /// Big binary STL and COLLADA files being read, oldest first.
    reading: Vec<(Key, Reading)>,
    /// Triangles per slice; `None`: every mesh is read at once (the CLI, snapshots).
    slice: Option<usize>,
    /// Bytes of files read whole since the last [`MeshLibrary::advance`] (sliced library).
    whole_bytes: u64,
    /// Files asked for since the last advance that wait for a later frame (sliced library).
    waiting: Vec<Key>,
    /// The stand-in of each big mesh, by index (a sliced library: [`MeshLibrary::simplified`]).
    simplified: HashMap<usize, usize>,
    /// Big meshes whose stand-in is still to be made (one a frame), oldest first.
    unsimplified: Vec<usize>,
    /// Reads are left to [`MeshLibrary::advance`] ([`MeshLibrary::defer_reads`]).
    deferred: bool,
    /// Files asked for and not read yet, oldest first (a deferring library).
    queued: Vec<(Key, MeshSource)>,
}

impl MeshLibrary {
    /// A library that reads a binary STL of more than `triangles` triangles a slice of
    /// `triangles` per [`MeshLibrary::advance`] (the app: one slice per frame).
    pub fn sliced(triangles: usize) -> Self {
        Self { slice: Some(triangles.max(1)), ..Self::default() }
    }

    /// From now on a sliced library reads nothing in [`MeshLibrary::get`]: every file asked
    /// for is queued (a miss, [`MeshMiss::Reading`]) and read by the next
    /// [`MeshLibrary::advance`] calls, within the same budgets (a frame's whole reads, a slice,
    /// a stand-in) as a frame that reads. The meshes and errors are the same.
    pub fn defer_reads(&mut self) {
        self.deferred = true;
    }

    /// The mesh at `source`, loading it the first time (or starting to read it, for a big STL
    /// in a sliced library; or queueing it, in a library that defers its reads).
    pub fn get(&mut self, source: &MeshSource) -> Result<usize, MeshMiss> {
        let key = match source {
            MeshSource::File(path) => (0, path.clone()),
            MeshSource::Memory { files, path } => (files.id(), PathBuf::from(path)),
        };
        if let Some(entry) = self.index.get(&key) {
            return entry.clone().map_err(MeshMiss::Failed);
        }
        if self.reading.iter().any(|(k, _)| *k == key) {
            return Err(MeshMiss::Reading);
        }
        if self.deferred && self.slice.is_some() {
            if !self.queued.iter().any(|(k, _)| *k == key) {
                self.queued.push((key, source.clone()));
            }
            return Err(MeshMiss::Reading);
        }
        match self.take_in(key.clone(), source) {
            Some(entry) => entry,
            None => {
                if !self.waiting.contains(&key) {
                    self.waiting.push(key);
                }
                Err(MeshMiss::Reading)
            }
        }
    }

    /// Reads the file at `source` (not in the library yet) or starts reading it (a big STL or
    /// COLLADA file in a sliced library); `None` where a sliced library's whole reads since the
    /// last [`MeshLibrary::advance`] leave no room for it (it waits for the next).
    fn take_in(&mut self, key: Key, source: &MeshSource) -> Option<Result<usize, MeshMiss>> {
        let extension =
            |e: &str| source.path().extension().and_then(|x| x.to_str()).is_some_and(|x| x.eq_ignore_ascii_case(e));
        if let Some(slice) = self.slice
            && extension("stl")
        {
            match start_reading(source, slice) {
                Ok(Some(reader)) => {
                    self.reading.push((key, Reading::Stl(reader)));
                    return Some(Err(MeshMiss::Reading));
                }
                Ok(None) => {}
                Err(e) => {
                    self.index.insert(key, Err(e.clone()));
                    return Some(Err(MeshMiss::Failed(e)));
                }
            }
        }
        if self.slice.is_some() {
            // A file's turn: the first of a frame, or while the frame's bytes allow it.
            let size = source_size(source).unwrap_or(0);
            if self.whole_bytes > 0 && self.whole_bytes.saturating_add(size) > WHOLE_BYTES_PER_FRAME {
                return None;
            }
            self.whole_bytes = self.whole_bytes.saturating_add(size.max(1));
            if extension("dae") && size > WHOLE_COLLADA_BYTES {
                match start_collada(source) {
                    Ok(reader) => {
                        let path = source.path().to_owned();
                        self.reading.push((key, Reading::Collada { path, reader }));
                        return Some(Err(MeshMiss::Reading));
                    }
                    Err(e) => {
                        self.index.insert(key, Err(e.clone()));
                        return Some(Err(MeshMiss::Failed(e)));
                    }
                }
            }
        }
        let entry = MeshData::load_source(source).map_err(|e| e.to_string()).map(|mesh| self.add(mesh));
        self.index.insert(key, entry.clone());
        Some(entry.map_err(MeshMiss::Failed))
    }

    /// Adds a loaded mesh, its index; in a sliced library a big one's stand-in for moving views
    /// is made in a later frame ([`MeshLibrary::advance`]).
    fn add(&mut self, mesh: MeshData) -> usize {
        let big = mesh.indices.len() / 3 > 2 * simplify::SIMPLIFIED_TRIANGLES;
        self.meshes.push(mesh);
        let index = self.meshes.len() - 1;
        if self.slice.is_some() && big {
            self.unsimplified.push(index);
        }
        index
    }

    /// The index of mesh `index`'s stand-in with fewer triangles, drawn in a moving view's
    /// reduced picture ([`super::simplify`]; a sliced library makes one, in the frame after the
    /// mesh is read, for each mesh of more than twice [`simplify::SIMPLIFIED_TRIANGLES`]).
    pub fn simplified(&self, index: usize) -> Option<usize> {
        self.simplified.get(&index).copied()
    }

    /// Files asked for since the last [`MeshLibrary::advance`] that wait for a later frame to
    /// be read whole (a sliced library reads at most [`WHOLE_BYTES_PER_FRAME`] a frame), or,
    /// in a library that defers its reads, files asked for and not read yet.
    pub fn waiting(&self) -> usize {
        self.waiting.len() + self.queued.len()
    }

    /// Whether a file is left to read or a stand-in to make: what [`MeshLibrary::advance`]
    /// would return, without doing the work.
    pub fn pending(&self) -> bool {
        !self.queued.is_empty() || !self.reading.is_empty() || !self.unsimplified.is_empty()
    }

    /// Starts a frame: makes the stand-in of the oldest mesh waiting for one or else reads the
    /// next slice of the oldest file being read (an STL's triangles or a COLLADA file's numbers),
    /// and lets files wait no longer for their turn to be read whole; `true` while any file is
    /// left to read or stand-in to make. A library that defers its reads reads the files
    /// queued since, up to [`WHOLE_BYTES_PER_FRAME`] (or one bigger file), before anything else.
    pub fn advance(&mut self) -> bool {
        let Some(slice) = self.slice else { return false };
        self.whole_bytes = 0;
        self.waiting.clear();
        if !self.queued.is_empty() {
            while let Some((key, source)) = self.queued.first().cloned() {
                let known = self.index.contains_key(&key) || self.reading.iter().any(|(k, _)| *k == key);
                if !known && self.take_in(key, &source).is_none() {
                    break;
                }
                self.queued.remove(0);
            }
            return self.pending();
        }
        if !self.unsimplified.is_empty() {
            let index = self.unsimplified.remove(0);
            let stand_in = self.meshes.get(index).and_then(|m| simplify::simplified(m, simplify::SIMPLIFIED_TRIANGLES));
            if let Some(stand_in) = stand_in {
                self.meshes.push(stand_in);
                self.simplified.insert(index, self.meshes.len() - 1);
            }
            return true;
        }
        let Some((_, reader)) = self.reading.first_mut() else { return false };
        let done = match reader {
            Reading::Stl(stl) => Ok(stl.step(slice)),
            Reading::Collada { path, reader } => {
                reader.step(collada::SLICE_NUMBERS).map_err(|error| collada_error(path, error))
            }
        };
        if !matches!(done, Ok(false)) {
            let (key, reader) = self.reading.remove(0);
            let entry = done.and_then(|_| reader.finish()).map(|mesh| self.add(mesh));
            self.index.insert(key, entry);
        }
        self.pending()
    }

    /// The files being read: path, fraction read (0 to 1) and triangles (an STL's; a COLLADA
    /// file's are known once it is read).
    pub fn reading(&self) -> Vec<(&Path, f32, Option<usize>)> {
        self.reading.iter().map(|(_, r)| (r.path(), r.fraction(), r.triangles())).collect()
    }

    /// Mesh `i`.
    pub fn mesh(&self, i: usize) -> Option<&MeshData> {
        self.meshes.get(i)
    }

    /// Frees the meshes of every upload except `keep` (the shown robot's, if it came from
    /// one), so reopening an edited URDF again and again does not pile up copies; readings of
    /// their files stop. Indices stay taken (renderers cache by index); the freed indices are
    /// returned so a renderer can drop its GPU buffers too
    /// ([`super::renderer::SceneRenderer::forget`]).
    pub fn release_uploads_except(&mut self, keep: Option<u64>) -> Vec<usize> {
        let stays = |upload: u64| upload == 0 || Some(upload) == keep;
        self.reading.retain(|((upload, _), _)| stays(*upload));
        self.waiting.retain(|(upload, _)| stays(*upload));
        self.queued.retain(|((upload, _), _)| stays(*upload));
        let mut freed = Vec::new();
        self.index.retain(|(upload, _), entry| {
            let kept = stays(*upload);
            if !kept && let Ok(i) = entry {
                freed.push(*i);
            }
            kept
        });
        // (A freed mesh's stand-in goes with it.)
        self.unsimplified.retain(|i| !freed.contains(i));
        let stand_ins: Vec<usize> = freed.iter().filter_map(|i| self.simplified.remove(i)).collect();
        freed.extend(stand_ins);
        for &i in &freed {
            if let Some(mesh) = self.meshes.get_mut(i) {
                *mesh = MeshData::default();
            }
        }
        freed
    }
}

/// A big file being read a slice per frame.
#[derive(Debug)]
enum Reading {
    Stl(StlReader),
    Collada { path: PathBuf, reader: ColladaReader },
}

impl Reading {
    fn path(&self) -> &Path {
        match self {
            Self::Stl(r) => r.path(),
            Self::Collada { path, .. } => path,
        }
    }

    fn fraction(&self) -> f32 {
        match self {
            Self::Stl(r) => r.fraction(),
            Self::Collada { reader, .. } => reader.fraction(),
        }
    }

    fn triangles(&self) -> Option<usize> {
        match self {
            Self::Stl(r) => Some(r.triangles()),
            Self::Collada { .. } => None,
        }
    }

    /// The mesh, checked as [`MeshData::load_source`] checks it (what is left read first), or
    /// the error that reading the file whole gives.
    fn finish(self) -> Result<MeshData, String> {
        match self {
            Self::Stl(r) => r.finish().map_err(|e| e.to_string()),
            Self::Collada { path, reader } => {
                let triangles = reader.finish().map_err(|error| collada_error(&path, error))?;
                MeshData::from_triangles(&triangles).checked(&path).map_err(|e| e.to_string())
            }
        }
    }
}

/// A reader of the COLLADA file at `source`, its XML parsed (the error of reading it whole
/// where it cannot be).
fn start_collada(source: &MeshSource) -> Result<ColladaReader, String> {
    let bytes = source_bytes(source).map_err(|e| e.to_string())?;
    ColladaReader::start(&bytes, MAX_MESH_TRIANGLES).map_err(|error| collada_error(source.path(), error))
}

/// The message of a COLLADA file's error, as reading it whole gives it.
fn collada_error(path: &Path, source: collada::ColladaError) -> String {
    super::RenderError::Collada { path: path.to_owned(), source }.to_string()
}

/// A reader of the STL at `source` when it is a big binary one (`Ok(None)`: read it at once).
/// A file too short to hold more than `slice` triangles is not read here at all.
fn start_reading(source: &MeshSource, slice: usize) -> Result<Option<StlReader>, String> {
    let path = source.path();
    let size = source_size(source);
    // (A file that cannot be read is left to MeshData::load_source, which says why.)
    if size.is_none_or(|n| n < stl_slices::smallest_sliced(slice)) {
        return Ok(None);
    }
    let bytes = source_bytes(source).map_err(|e| e.to_string())?;
    StlReader::start(path, bytes, slice).map_err(|e| e.to_string())
}

/// The size of the file at `source` in bytes (`None` when it cannot be found).
fn source_size(source: &MeshSource) -> Option<u64> {
    match source {
        MeshSource::File(p) => std::fs::metadata(p).map(|m| m.len()).ok(),
        MeshSource::Memory { files, .. } => files.get(&source.path().to_string_lossy()).map(|b| b.len() as u64),
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::robots::files::FileSet;

    fn stl(n: usize) -> Vec<u8> {
        let mut bytes = vec![0u8; 80];
        bytes.extend((n as u32).to_le_bytes());
        for i in 0..n {
            let x = i as f32;
            for f in [0.0, 0.0, 1.0, x, 0.0, 0.0, x + 1.0, 0.0, 0.0, x, 1.0, 0.0] {
                bytes.extend(f32::to_le_bytes(f));
            }
            bytes.extend([0, 0]);
        }
        bytes
    }

    #[test]
    fn a_big_stl_is_read_a_slice_per_advance_and_equals_one_read_at_once() {
        let mut files = FileSet::new("up");
        files.add("big.stl", stl(250)).unwrap();
        files.add("small.stl", stl(40)).unwrap();
        let files = Arc::new(files);
        let big = MeshSource::Memory { files: files.clone(), path: "big.stl".to_owned() };
        let small = MeshSource::Memory { files: files.clone(), path: "small.stl".to_owned() };
        let mut whole = MeshLibrary::default();
        let at_once = whole.get(&big).unwrap();
        let expected = whole.mesh(at_once).unwrap().clone();

        let mut library = MeshLibrary::sliced(100);
        assert_eq!(library.get(&big), Err(MeshMiss::Reading));
        assert_eq!(library.get(&big), Err(MeshMiss::Reading), "asked again: still one reading");
        let small_index = library.get(&small).expect("a small STL is read at once");
        assert_eq!(library.reading(), vec![(Path::new("big.stl"), 0.0, Some(250))]);
        assert!(library.advance());
        assert_eq!(library.reading()[0].1, 0.4);
        assert!(library.advance());
        assert!(!library.advance(), "the third slice is the last");
        assert!(library.reading().is_empty());
        let index = library.get(&big).unwrap();
        assert_ne!(index, small_index);
        assert_eq!(library.mesh(index), Some(&expected));
        assert!(!library.advance());
    }

    /// A COLLADA file of `n` triangles in a row (about 45 bytes each), one of whose numbers is
    /// `bad` when given.
    fn dae(n: usize, bad: Option<&str>) -> Vec<u8> {
        let mut positions = String::new();
        let mut indices = String::new();
        for i in 0..n {
            let x = i as f32;
            positions += &format!("{x} 0 0 {} 0 0 {x} 1 0.5\n", x + 1.0);
            indices += &format!("{} {} {} ", 3 * i, 3 * i + 1, 3 * i + 2);
        }
        if let Some(bad) = bad {
            positions = positions.replacen("0.5", bad, 1);
        }
        format!(
            r##"<?xml version="1.0"?><COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
            <library_geometries><geometry id="g"><mesh>
              <source id="pos"><float_array id="pa" count="{}">{positions}</float_array>
                <technique_common><accessor source="#pa" count="{}" stride="3">
                  <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
                </accessor></technique_common></source>
              <vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>
              <triangles count="{n}"><input semantic="VERTEX" source="#v" offset="0"/><p>{indices}</p></triangles>
            </mesh></geometry></library_geometries></COLLADA>"##,
            9 * n,
            3 * n
        )
        .into_bytes()
    }

    #[test]
    fn a_big_collada_file_is_read_over_frames_and_equals_one_read_at_once() {
        let mut files = FileSet::new("up");
        files.add("big.dae", dae(12_000, None)).unwrap();
        files.add("bad.dae", dae(12_000, Some("x"))).unwrap();
        files.add("small.dae", dae(100, None)).unwrap();
        let files = Arc::new(files);
        let source = |path: &str| MeshSource::Memory { files: files.clone(), path: path.to_owned() };
        assert!(source_size(&source("big.dae")).unwrap() > WHOLE_COLLADA_BYTES);
        let mut whole = MeshLibrary::default();
        let at_once = whole.get(&source("big.dae")).unwrap();
        let expected = whole.mesh(at_once).unwrap().clone();
        assert_eq!(expected.indices.len(), 3 * 12_000);
        let Err(MeshMiss::Failed(refused)) = whole.get(&source("bad.dae")) else { panic!("bad.dae is read") };
        assert!(refused.contains("'x' is not a number"), "{refused}");

        let mut library = MeshLibrary::sliced(100);
        library.get(&source("small.dae")).expect("a small COLLADA file is read in its frame");
        assert!(!library.advance(), "a new frame, nothing being read");
        assert_eq!(library.get(&source("big.dae")), Err(MeshMiss::Reading), "its XML is parsed");
        assert_eq!(library.get(&source("bad.dae")), Err(MeshMiss::Reading), "the next frame's file");
        assert_eq!(library.waiting(), 1);
        assert_eq!(library.reading(), vec![(Path::new("big.dae"), 0.0, None)]);
        // 144 000 numbers and one instance: a frame's share.
        assert!(library.advance(), "read in a frame; its stand-in is left to make");
        assert!(library.get(&source("big.dae")).is_ok());
        assert_eq!(library.get(&source("bad.dae")), Err(MeshMiss::Reading), "its XML is parsed");
        assert!(library.advance(), "the stand-in's frame");
        assert!(!library.advance(), "the bad file's error comes with its numbers");
        assert_eq!(library.get(&source("bad.dae")), Err(MeshMiss::Failed(refused)));
        let index = library.get(&source("big.dae")).unwrap();
        assert_eq!(library.mesh(index), Some(&expected));
    }

    #[test]
    fn a_sliced_library_reads_files_whole_up_to_a_frames_bytes_and_the_rest_in_later_frames() {
        // 8 000 triangles: 400 084 bytes each, two of them more than a frame's bytes.
        let mut files = FileSet::new("up");
        for name in ["a.stl", "b.stl", "c.stl"] {
            files.add(name, stl(8_000)).unwrap();
        }
        files.add("small.stl", stl(40)).unwrap();
        let files = Arc::new(files);
        let source = |path: &str| MeshSource::Memory { files: files.clone(), path: path.to_owned() };
        // Slices bigger than any file here: every one of them is read whole.
        let mut library = MeshLibrary::sliced(1_000_000);
        let a = library.get(&source("a.stl")).expect("the first file of a frame is read");
        assert_eq!(library.get(&source("small.stl")).map(|_| ()), Ok(()), "2 084 more bytes fit the frame");
        assert_eq!(library.get(&source("b.stl")), Err(MeshMiss::Reading));
        assert_eq!(library.get(&source("c.stl")), Err(MeshMiss::Reading));
        assert_eq!(library.get(&source("b.stl")), Err(MeshMiss::Reading), "asked again: still waiting");
        assert_eq!(library.waiting(), 2);
        assert_eq!(library.get(&source("a.stl")), Ok(a), "a file read is not read again");
        assert!(!library.advance(), "no STL is being read in slices");
        assert_eq!(library.waiting(), 0);
        let b = library.get(&source("b.stl")).expect("the next frame reads the next file");
        assert_eq!(library.get(&source("c.stl")), Err(MeshMiss::Reading));
        library.advance();
        let c = library.get(&source("c.stl")).unwrap();
        assert_eq!(library.mesh(b), library.mesh(c), "the same bytes, the same mesh");
        assert_eq!(library.mesh(a).map(|m| m.indices.len()), Some(24_000));
        // Without slicing (the CLI, snapshots) everything is read at once.
        let mut whole = MeshLibrary::default();
        for name in ["a.stl", "b.stl", "c.stl"] {
            assert!(whole.get(&source(name)).is_ok());
        }
        assert_eq!(whole.waiting(), 0);
    }

    #[test]
    fn a_deferring_library_reads_in_advance_only_and_gives_the_same_meshes_and_errors() {
        // Three files read whole (8 000 triangles, 400 084 bytes each: one a step), a big STL
        // read in slices of 10 000 triangles, a big COLLADA file and a bad one.
        let mut files = FileSet::new("up");
        for name in ["a.stl", "b.stl", "c.stl"] {
            files.add(name, stl(8_000)).unwrap();
        }
        files.add("sliced.stl", stl(25_000)).unwrap();
        files.add("big.dae", dae(12_000, None)).unwrap();
        files.add("bad.dae", dae(100, Some("x"))).unwrap();
        let files = Arc::new(files);
        let source = |path: &str| MeshSource::Memory { files: files.clone(), path: path.to_owned() };
        let names = ["a.stl", "b.stl", "c.stl", "sliced.stl", "big.dae", "bad.dae"];
        let mut whole = MeshLibrary::default();
        let expected: Vec<Result<MeshData, MeshMiss>> =
            names.iter().map(|n| whole.get(&source(n)).map(|i| whole.mesh(i).unwrap().clone())).collect();
        assert!(matches!(&expected[5], Err(MeshMiss::Failed(e)) if e.contains("'x' is not a number")));

        let mut library = MeshLibrary::sliced(10_000);
        library.defer_reads();
        assert!(!library.pending());
        for name in names {
            assert_eq!(library.get(&source(name)), Err(MeshMiss::Reading), "{name}: queued, not read");
        }
        assert_eq!(library.get(&source("a.stl")), Err(MeshMiss::Reading), "asked again: queued once");
        assert_eq!(library.waiting(), 6);
        assert!(library.pending());
        assert!(library.meshes.is_empty(), "a frame's get reads nothing");
        // The first step reads a.stl whole (the next file does not fit its bytes).
        assert!(library.advance());
        assert_eq!(library.waiting(), 5);
        assert!(library.get(&source("a.stl")).is_ok());
        let mut steps = 1;
        while library.advance() {
            steps += 1;
            assert!(steps < 100, "the reading ends");
        }
        assert!(!library.pending());
        assert_eq!(library.waiting(), 0);
        // b; c with sliced.stl's start; big.dae's XML; bad.dae; the STL's three slices and
        // big.dae's numbers (and the stand-ins of those meshes that get one).
        assert!(steps >= 7, "{steps} steps");
        for (name, expected) in names.iter().zip(&expected) {
            let got = library.get(&source(name)).map(|i| library.mesh(i).unwrap().clone());
            assert_eq!(&got, expected, "{name}");
        }
        // An upload released while its files are queued: nothing of it is read.
        let mut library = MeshLibrary::sliced(100);
        library.defer_reads();
        assert_eq!(library.get(&source("a.stl")), Err(MeshMiss::Reading));
        assert!(library.release_uploads_except(None).is_empty());
        assert!(!library.pending());
        assert!(!library.advance());
        assert!(library.meshes.is_empty());
    }

    /// A binary STL of a unit sphere in `rings` × `segments` quads.
    fn sphere_stl(rings: u32, segments: u32) -> Vec<u8> {
        let point = |r: u32, s: u32| {
            let (theta, phi) =
                (std::f32::consts::PI * r as f32 / rings as f32, std::f32::consts::TAU * s as f32 / segments as f32);
            [theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()]
        };
        let mut facets = Vec::new();
        for r in 0..rings {
            for s in 0..segments {
                let (a, b, c, d) = (point(r, s), point(r, s + 1), point(r + 1, s + 1), point(r + 1, s));
                facets.extend([[a, d, c], [a, c, b]]);
            }
        }
        let mut bytes = vec![0u8; 80];
        bytes.extend((facets.len() as u32).to_le_bytes());
        for corners in facets {
            let normal = corners[0];
            for v in [normal, corners[0], corners[1], corners[2]] {
                bytes.extend(v.iter().flat_map(|x| x.to_le_bytes()));
            }
            bytes.extend([0, 0]);
        }
        bytes
    }

    #[test]
    fn a_sliced_library_makes_stand_ins_for_big_meshes_and_frees_them_with_their_upload() {
        let mut files = FileSet::new("up");
        files.add("big.stl", sphere_stl(100, 100)).unwrap();
        files.add("small.stl", sphere_stl(20, 20)).unwrap();
        let files = Arc::new(files);
        let source = |path: &str| MeshSource::Memory { files: files.clone(), path: path.to_owned() };
        let mut library = MeshLibrary::sliced(1_000_000);
        let big = library.get(&source("big.stl")).unwrap();
        assert_eq!(library.simplified(big), None, "made in the next frame");
        assert!(library.advance(), "the stand-in is made");
        assert!(!library.advance());
        let small = library.get(&source("small.stl")).unwrap();
        let stand_in = library.simplified(big).expect("a stand-in for 20 000 triangles");
        assert!(![big, small].contains(&stand_in));
        let kept = library.mesh(stand_in).map_or(0, |m| m.indices.len() / 3);
        assert!((500..=simplify::SIMPLIFIED_TRIANGLES).contains(&kept), "{kept} triangles");
        assert_eq!(library.simplified(stand_in), None);
        assert_eq!(library.simplified(small), None, "800 triangles");
        // A scene drawing the big mesh: its reduced picture draws the stand-in.
        let item = |i| super::super::scene::DrawItem {
            mesh: super::super::scene::MeshKey::File(i),
            world_from_model: nalgebra::Matrix4::identity(),
            color: [1.0; 4],
            glow: [0.0; 3],
        };
        let scene = super::super::scene::Scene { opaque: vec![item(big), item(small)], ..Default::default() };
        let reduced = scene.simplified(&library).expect("one mesh has a stand-in");
        assert_eq!(reduced.opaque, vec![item(stand_in), item(small)]);
        let only_small = super::super::scene::Scene { opaque: vec![item(small)], ..Default::default() };
        assert_eq!(only_small.simplified(&library), None);
        // Without slicing (the CLI, snapshots) there are none.
        let mut whole = MeshLibrary::default();
        let i = whole.get(&source("big.stl")).unwrap();
        assert_eq!(whole.simplified(i), None);
        // Releasing the upload frees the stand-in too.
        let freed = library.release_uploads_except(None);
        assert!(freed.contains(&stand_in) && library.simplified(big).is_none(), "{freed:?}");
    }

    #[test]
    fn releasing_an_upload_stops_its_reading_and_a_bad_file_is_a_reason() {
        let mut files = FileSet::new("up");
        files.add("big.stl", stl(250)).unwrap();
        let mut truncated = stl(250);
        truncated.truncate(84 + 50 * 120 + 7);
        files.add("bad.stl", truncated).unwrap();
        let files = Arc::new(files);
        let mut library = MeshLibrary::sliced(100);
        let big = MeshSource::Memory { files: files.clone(), path: "big.stl".to_owned() };
        assert_eq!(library.get(&big), Err(MeshMiss::Reading));
        assert!(library.release_uploads_except(None).is_empty());
        assert!(library.reading().is_empty());
        let bad = MeshSource::Memory { files: files.clone(), path: "bad.stl".to_owned() };
        assert!(matches!(library.get(&bad), Err(MeshMiss::Failed(reason)) if reason.contains("bad.stl")));
    }
}
