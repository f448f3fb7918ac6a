//! Mesh files loaded once and shared by every frame, big binary STL files a slice per frame
//! ([`super::stl_slices`]) where the library is made [`MeshLibrary::sliced`] (the app).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::mesh::MeshData;
use super::stl_slices::{self, StlReader};
use crate::robots::visual::MeshSource;

/// Which mesh file: the upload's id (0 for files on disk) and the path.
type Key = (u64, PathBuf);

/// Why [`MeshLibrary::get`] has no mesh to draw.
#[derive(Debug, Clone, PartialEq)]
pub enum MeshMiss {
    /// A big STL still being read (drawn once [`MeshLibrary::advance`] has read its last slice).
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
        let entry = MeshData::load_source(source).map_err(|e| e.to_string()).map(|mesh| {
            self.meshes.push(mesh);
            self.meshes.len() - 1
        });
        self.index.insert(key, entry.clone());
        entry.map_err(MeshMiss::Failed)
    }

    /// Reads the next slice of the oldest STL being read; `true` while any is left to read.
    pub fn advance(&mut self) -> bool {
        let Some(slice) = self.slice else { return false };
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
    let size = match source {
        MeshSource::File(p) => std::fs::metadata(p).map(|m| m.len()).ok(),
        MeshSource::Memory { files, .. } => files.get(&path.to_string_lossy()).map(|b| b.len() as u64),
    };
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
