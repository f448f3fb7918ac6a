//! Mesh files loaded once and shared by every frame, big binary STL files a slice per frame
//! ([`super::stl_slices`]) where the library is made [`MeshLibrary::sliced`] (the app); there
//! the files read whole (COLLADA, OBJ, small STL) are read a few per frame too, up to
//! [`WHOLE_BYTES_PER_FRAME`] of them, so a description of many big meshes does not hold the
//! page's thread for the length of all of them.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::mesh::MeshData;
use super::stl_slices::{self, StlReader};
use crate::robots::visual::MeshSource;

/// Bytes of files read whole that a sliced library reads in one frame (between two
/// [`MeshLibrary::advance`] calls); a bigger file is read alone in its frame. With it,
/// Universal Robots' description (42 mesh files, the biggest 2.4 MB of COLLADA) opens in the
/// WebGPU page from its folder with no task over 100 ms (`web/tests/upload.mjs`, benches/README.md).
pub const WHOLE_BYTES_PER_FRAME: u64 = 1 << 20;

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
    /// Big binary STL files being read, oldest first.
    reading: Vec<(Key, StlReader)>,
    /// Triangles per slice; `None`: every mesh is read at once (the CLI, snapshots).
    slice: Option<usize>,
    /// Bytes of files read whole since the last [`MeshLibrary::advance`] (sliced library).
    whole_bytes: u64,
    /// Files asked for since the last advance that wait for a later frame (sliced library).
    waiting: Vec<Key>,
}

impl MeshLibrary {
    /// A library that reads a binary STL of more than `triangles` triangles a slice of
    /// `triangles` per [`MeshLibrary::advance`] (the app: one slice per frame).
    pub fn sliced(triangles: usize) -> Self {
        Self { slice: Some(triangles.max(1)), ..Self::default() }
    }

    /// The mesh at `source`, loading it the first time (or starting to read it, for a big STL
    /// in a sliced library).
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
        if let Some(slice) = self.slice
            && source.path().extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("stl"))
        {
            match start_reading(source, slice) {
                Ok(Some(reader)) => {
                    self.reading.push((key, reader));
                    return Err(MeshMiss::Reading);
                }
                Ok(None) => {}
                Err(e) => {
                    self.index.insert(key, Err(e.clone()));
                    return Err(MeshMiss::Failed(e));
                }
            }
        }
        if self.slice.is_some() {
            // A file's turn: the first of a frame, or while the frame's bytes allow it.
            let size = source_size(source).unwrap_or(0);
            if self.whole_bytes > 0 && self.whole_bytes.saturating_add(size) > WHOLE_BYTES_PER_FRAME {
                if !self.waiting.contains(&key) {
                    self.waiting.push(key);
                }
                return Err(MeshMiss::Reading);
            }
            self.whole_bytes = self.whole_bytes.saturating_add(size.max(1));
        }
        let entry = MeshData::load_source(source).map_err(|e| e.to_string()).map(|mesh| {
            self.meshes.push(mesh);
            self.meshes.len() - 1
        });
        self.index.insert(key, entry.clone());
        entry.map_err(MeshMiss::Failed)
    }

    /// Files asked for since the last [`MeshLibrary::advance`] that wait for a later frame to
    /// be read whole (a sliced library reads at most [`WHOLE_BYTES_PER_FRAME`] a frame).
    pub fn waiting(&self) -> usize {
        self.waiting.len()
    }

    /// Starts a frame: reads the next slice of the oldest STL being read, and lets files wait
    /// no longer for their turn to be read whole; `true` while any STL is left to read.
    pub fn advance(&mut self) -> bool {
        let Some(slice) = self.slice else { return false };
        self.whole_bytes = 0;
        self.waiting.clear();
        let Some((_, reader)) = self.reading.first_mut() else { return false };
        if reader.step(slice) {
            let (key, reader) = self.reading.remove(0);
            let entry = reader.finish().map_err(|e| e.to_string()).map(|mesh| {
                self.meshes.push(mesh);
                self.meshes.len() - 1
            });
            self.index.insert(key, entry);
        }
        !self.reading.is_empty()
    }

    /// The STL files being read: path, fraction read (0 to 1) and triangles.
    pub fn reading(&self) -> Vec<(&Path, f32, usize)> {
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
        let mut freed = Vec::new();
        self.index.retain(|(upload, _), entry| {
            let kept = stays(*upload);
            if !kept && let Ok(i) = entry {
                freed.push(*i);
            }
            kept
        });
        for &i in &freed {
            if let Some(mesh) = self.meshes.get_mut(i) {
                *mesh = MeshData::default();
            }
        }
        freed
    }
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
    let bytes = match source {
        MeshSource::File(p) => std::fs::read(p),
        MeshSource::Memory { files, .. } => super::mesh::in_upload(files, path),
    }
    .map_err(|source| super::RenderError::MeshLoad { path: path.to_owned(), source }.to_string())?;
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
        assert_eq!(library.reading(), vec![(Path::new("big.stl"), 0.0, 250)]);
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

    #[test]
    fn a_sliced_library_reads_files_whole_up_to_a_frames_bytes_and_the_rest_in_later_frames() {
        // 12 000 triangles: 600 084 bytes each, two of them more than a frame's bytes.
        let mut files = FileSet::new("up");
        for name in ["a.stl", "b.stl", "c.stl"] {
            files.add(name, stl(12_000)).unwrap();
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
        assert_eq!(library.mesh(a).map(|m| m.indices.len()), Some(36_000));
        // Without slicing (the CLI, snapshots) everything is read at once.
        let mut whole = MeshLibrary::default();
        for name in ["a.stl", "b.stl", "c.stl"] {
            assert!(whole.get(&source(name)).is_ok());
        }
        assert_eq!(whole.waiting(), 0);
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
