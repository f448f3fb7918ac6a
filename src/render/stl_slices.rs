//! Big binary STL files read a slice at a time, so that no frame waits for a whole
//! million-triangle CAD export: the app's [`super::scene::MeshLibrary`] reads one slice per
//! frame and draws the link without its mesh (the generated arm stands in) until the last
//! slice is in. The result is the same mesh, vertex for vertex, as reading the file at once
//! ([`MeshData::load_source`], through mesh-loader): the facet normal on each of the three
//! vertices of its triangle, the triangles in file order.
//!
//! Binary STL is sliced here: it is what CAD programs export, and its size says its triangle
//! count. Big COLLADA files are read in steps by [`super::collada::ColladaReader`]; ASCII STL
//! and OBJ files are read at once.

use std::path::{Path, PathBuf};

use super::RenderError;
use super::gpu_types::MeshVertex;
use super::mesh::{MAX_MESH_TRIANGLES, MeshData};

/// Triangles read per slice (per frame in the app): 100 000, 5 MB of the file, a few
/// milliseconds of work in the browser.
pub const SLICE_TRIANGLES: usize = 100_000;

const HEADER: usize = 80;
const FIRST_TRIANGLE: usize = HEADER + 4;
const TRIANGLE_BYTES: usize = 50;

/// A binary STL file being read.
#[derive(Debug)]
pub struct StlReader {
    path: PathBuf,
    bytes: Vec<u8>,
    count: usize,
    next: usize,
    out: MeshData,
    /// Every position read so far is finite.
    finite: bool,
}

/// The fewest bytes of a binary STL that [`StlReader::start`] reads in slices of `slice`
/// triangles (a shorter file holds `slice` triangles or fewer).
pub fn smallest_sliced(slice: usize) -> u64 {
    (FIRST_TRIANGLE + TRIANGLE_BYTES * (slice + 1)) as u64
}

/// The number of triangles of a binary STL file (`None` for anything else). The rules are
/// mesh-loader's, so that a big file read in slices and the same file read whole (the command
/// line, small files) are one decision: the size decides the count (a wrong count field is
/// tolerated, as are a trailing `\n` or `\r\n`), and a file that starts with `solid` is read
/// as binary only where mesh-loader falls back to binary ([`read_as_binary`]).
pub fn binary_triangle_count(bytes: &[u8]) -> Option<usize> {
    let body = bytes.len().checked_sub(FIRST_TRIANGLE)?;
    let rest = &bytes[FIRST_TRIANGLE..];
    let tolerated = match body % TRIANGLE_BYTES {
        0 => true,
        1 => rest.ends_with(b"\n"),
        2 => rest.ends_with(b"\r\n"),
        _ => false,
    };
    (tolerated && read_as_binary(bytes)).then_some(body / TRIANGLE_BYTES)
}

/// Whether mesh-loader 0.1.13 (`stl::from_slice_internal`) reads `bytes` as binary STL. A file
/// that starts with `solid` (after spaces, tabs and line breaks) is read as ASCII first, and
/// falls back to binary only when its `solid` line is not a line of text: no space or tab after
/// `solid`, no line break after that, or a byte that is not ASCII before the line break. Past a
/// text `solid` line the file is ASCII or an error, never binary (a binary header such as
/// `solid part\n` followed by triangles is refused whole, so it must not be read in slices;
/// found by fuzzing the `mesh` target, `fuzz/corpus/mesh/regression-solid-text-line-binary-size`).
fn read_as_binary(bytes: &[u8]) -> bool {
    let blank = |b: &u8| matches!(b, b' ' | b'\t' | b'\r' | b'\n');
    let start = bytes.iter().position(|b| !blank(b)).unwrap_or(bytes.len());
    let Some(after) = bytes[start..].strip_prefix(b"solid") else { return true };
    let spaces = after.iter().take_while(|&&b| b == b' ' || b == b'\t').count();
    if spaces == 0 {
        return true;
    }
    let line = &after[spaces..];
    match line.iter().position(|&b| b == b'\n' || b == b'\r') {
        None => true,
        Some(end) => !line[..end].is_ascii(),
    }
}

impl StlReader {
    /// A reader of the binary STL `bytes` (from `path`) when it holds more than `slice`
    /// triangles (`Ok(None)`: read the file at once). A file over [`MAX_MESH_TRIANGLES`] is
    /// refused before anything is allocated.
    pub fn start(path: &Path, bytes: Vec<u8>, slice: usize) -> Result<Option<Self>, RenderError> {
        let Some(count) = binary_triangle_count(&bytes).filter(|&n| n > slice) else { return Ok(None) };
        if count > MAX_MESH_TRIANGLES {
            return Err(RenderError::TooManyTriangles { path: path.to_owned(), limit: MAX_MESH_TRIANGLES });
        }
        let out = MeshData { vertices: Vec::with_capacity(3 * count), indices: Vec::with_capacity(3 * count) };
        Ok(Some(Self { path: path.to_owned(), bytes, count, next: 0, out, finite: true }))
    }

    /// Reads up to `triangles` more; `true` once every triangle is in.
    pub fn step(&mut self, triangles: usize) -> bool {
        let end = (self.next + triangles.max(1)).min(self.count);
        let from = FIRST_TRIANGLE + TRIANGLE_BYTES * self.next;
        let to = FIRST_TRIANGLE + TRIANGLE_BYTES * end;
        for triangle in self.bytes[from..to].chunks_exact(TRIANGLE_BYTES) {
            let float = |k: usize| {
                let at = 4 * k;
                f32::from_le_bytes([triangle[at], triangle[at + 1], triangle[at + 2], triangle[at + 3]])
            };
            // The checks of MeshData::load_source, as the slice comes in (the last frame does not
            // walk the whole mesh again).
            let mut normal = [float(0), float(1), float(2)];
            if !normal.iter().all(|x| x.is_finite()) {
                normal = [0.0, 0.0, 1.0];
            }
            for v in 0..3 {
                let base = 3 + 3 * v;
                let position = [float(base), float(base + 1), float(base + 2)];
                self.finite &= position.iter().all(|x| x.is_finite());
                self.out.indices.push(self.out.vertices.len() as u32);
                self.out.vertices.push(MeshVertex { position, normal });
            }
        }
        self.next = end;
        self.done()
    }

    /// Whether every triangle is in.
    pub fn done(&self) -> bool {
        self.next >= self.count
    }

    /// How much is read, 0 to 1.
    pub fn fraction(&self) -> f32 {
        self.next as f32 / self.count.max(1) as f32
    }

    /// The file's triangles.
    pub fn triangles(&self) -> usize {
        self.count
    }

    /// The file being read.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The mesh, checked as [`MeshData::load_source`] checks it (reads what is left first):
    /// a position that is not finite refuses the file, a normal that is not finite became +z.
    pub fn finish(mut self) -> Result<MeshData, RenderError> {
        while !self.step(SLICE_TRIANGLES) {}
        if !self.finite {
            return Err(RenderError::NonFiniteMesh { path: self.path });
        }
        Ok(self.out)
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::robots::files::FileSet;
    use crate::robots::visual::MeshSource;

    /// A binary STL of `n` triangles with `header` at its start (a fan around the origin, each
    /// triangle with its own made-up facet normal).
    fn stl(n: usize, header: &[u8]) -> Vec<u8> {
        let mut bytes = vec![b' '; HEADER];
        bytes[..header.len()].copy_from_slice(header);
        bytes.extend((n as u32).to_le_bytes());
        for i in 0..n {
            let a = i as f32 * 0.001;
            let floats = [a.cos(), a.sin(), 0.5, 0.0, 0.0, 0.0, a.cos(), a.sin(), 0.1, a.cos(), -a.sin(), 0.2 * a];
            for f in floats {
                bytes.extend(f.to_le_bytes());
            }
            bytes.extend([0, 0]);
        }
        bytes
    }

    fn at_once(bytes: &[u8]) -> Result<MeshData, RenderError> {
        let mut files = FileSet::new("test");
        files.add("m.stl", bytes.to_vec()).unwrap();
        MeshData::load_source(&MeshSource::Memory { files: Arc::new(files), path: "m.stl".to_owned() })
    }

    fn sliced(bytes: &[u8], slice: usize) -> Result<MeshData, RenderError> {
        let mut reader = StlReader::start(Path::new("m.stl"), bytes.to_vec(), slice)?.expect("sliced");
        let mut steps = 1;
        while !reader.step(slice) {
            steps += 1;
            assert!(reader.fraction() > 0.0 && reader.fraction() < 1.0);
        }
        assert_eq!(steps, reader.triangles().div_ceil(slice));
        reader.finish()
    }

    #[test]
    fn slices_give_the_mesh_read_at_once() {
        // Plain binary, a SolidWorks-style header that starts with "solid", a wrong count
        // field and a trailing newline: mesh-loader reads all of them as binary.
        let plain = stl(2500, b"binary");
        let solidworks = stl(2500, b"solid part1 exported by a CAD program");
        let mut wrong_count = stl(2500, b"");
        wrong_count[80..84].copy_from_slice(&7u32.to_le_bytes());
        let mut newline = stl(2500, b"");
        newline.push(b'\n');
        for bytes in [plain, solidworks, wrong_count, newline] {
            let whole = at_once(&bytes).unwrap();
            assert_eq!(whole.indices.len(), 3 * 2500);
            assert_eq!(sliced(&bytes, 1000).unwrap(), whole);
            assert_eq!(sliced(&bytes, 999).unwrap(), whole);
        }
    }

    #[test]
    fn small_ascii_and_broken_files_are_read_at_once() {
        let bytes = stl(100, b"");
        assert!(StlReader::start(Path::new("m.stl"), bytes.clone(), 100).unwrap().is_none(), "not over the slice");
        assert_eq!(bytes.len() as u64, smallest_sliced(99));
        assert!(StlReader::start(Path::new("m.stl"), bytes, 99).unwrap().is_some());
        let ascii = b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
        assert_eq!(binary_triangle_count(ascii), None);
        assert_eq!(binary_triangle_count(b"solid t\r\n  endsolid t\n"), None);
        let mut odd = stl(10, b"");
        odd.push(7);
        assert_eq!(binary_triangle_count(&odd), None, "a size no triangle count explains");
        assert_eq!(binary_triangle_count(&[0; 83]), None);
    }

    #[test]
    fn binary_or_not_is_mesh_loaders_decision() {
        // The fuzz finding: `solid =b1e` and a line break, then bytes of a 7-triangle binary
        // size. mesh-loader reads the text line as ASCII STL and refuses the rest; read in
        // slices it was taken for binary.
        let found = std::fs::read(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("fuzz/corpus/mesh/regression-solid-text-line-binary-size"),
        )
        .unwrap();
        let file = &found[1..];
        assert_eq!((file.len() - 84) % 50, 0, "the size of a binary STL");
        assert_eq!(binary_triangle_count(file), None);
        assert!(at_once(file).is_err());
        assert!(StlReader::start(Path::new("m.stl"), file.to_vec(), 1).unwrap().is_none());
        // Each way mesh-loader falls back to binary, and each way it does not.
        let with_header = |header: &[u8]| {
            let mut bytes = stl(3, b"");
            bytes[..header.len()].copy_from_slice(header);
            bytes
        };
        for (header, binary) in [
            (&b"solid\x00name"[..], true),  // no space after solid
            (b"solid binary header", true), // the triangles' bytes: not ASCII before a line break
            (b"solid n\xe9\n", true),       // not ASCII before the line break
            (b"  \t\nsolid x\n", false),    // a text line: ASCII or an error, never binary
            (b"solid part1\r\n", false),
            (b"\x0csolid x\n", true), // a form feed is not blank to mesh-loader
        ] {
            let bytes = with_header(header);
            assert_eq!(binary_triangle_count(&bytes).is_some(), binary, "{:?}", String::from_utf8_lossy(header));
            assert_eq!(
                at_once(&bytes).is_ok_and(|m| m.indices.len() == 9),
                binary,
                "{:?}",
                String::from_utf8_lossy(header)
            );
        }
    }

    #[test]
    fn a_sliced_file_is_checked_like_one_read_at_once() {
        let mut bytes = stl(300, b"");
        // The second vertex of triangle 250 is NaN.
        let at = FIRST_TRIANGLE + TRIANGLE_BYTES * 250 + 24;
        bytes[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
        assert!(matches!(at_once(&bytes), Err(RenderError::NonFiniteMesh { .. })));
        assert!(matches!(sliced(&bytes, 100), Err(RenderError::NonFiniteMesh { .. })));
        // Too many triangles: refused before anything is read or allocated.
        let mut huge = vec![0u8; FIRST_TRIANGLE];
        huge.resize(FIRST_TRIANGLE + TRIANGLE_BYTES * (MAX_MESH_TRIANGLES + 1), 0);
        assert!(matches!(
            StlReader::start(Path::new("m.stl"), huge, SLICE_TRIANGLES),
            Err(RenderError::TooManyTriangles { .. })
        ));
    }
}
