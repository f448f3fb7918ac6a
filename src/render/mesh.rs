//! Triangle meshes on the CPU: the unit primitives every generated robot is made of, and
//! meshes loaded from STL and OBJ files (via `mesh-loader`) and COLLADA (.dae) files (our own
//! reader, [`super::collada`]).

use std::path::Path;

use super::RenderError;
use super::gpu_types::MeshVertex;
use crate::robots::visual::MeshSource;

/// Indexed triangles.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshData {
    /// Vertices (model coordinates).
    pub vertices: Vec<MeshVertex>,
    /// Three indices per triangle, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

/// An axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Smallest corner.
    pub min: [f32; 3],
    /// Largest corner.
    pub max: [f32; 3],
}

const SEGMENTS: u32 = 28;

/// The most triangles one mesh file may hold (2 000 000: a 100 MB binary STL); a larger one is
/// refused with [`RenderError::TooManyTriangles`] and its link drawn without it.
pub const MAX_MESH_TRIANGLES: usize = 2_000_000;

impl MeshData {
    fn push(&mut self, position: [f32; 3], normal: [f32; 3]) -> u32 {
        self.vertices.push(MeshVertex { position, normal });
        (self.vertices.len() - 1) as u32
    }

    /// The axis-aligned bounds of the vertices (`None` when empty).
    pub fn bounds(&self) -> Option<Bounds> {
        let first = self.vertices.first()?.position;
        let mut b = Bounds { min: first, max: first };
        for v in &self.vertices {
            for k in 0..3 {
                b.min[k] = b.min[k].min(v.position[k]);
                b.max[k] = b.max[k].max(v.position[k]);
            }
        }
        Some(b)
    }

    /// A cylinder of radius 1 from z = 0 to z = 1, with caps.
    pub fn unit_cylinder() -> Self {
        let mut m = Self::default();
        for i in 0..=SEGMENTS {
            let a = i as f32 / SEGMENTS as f32 * std::f32::consts::TAU;
            let (s, c) = a.sin_cos();
            m.push([c, s, 0.0], [c, s, 0.0]);
            m.push([c, s, 1.0], [c, s, 0.0]);
        }
        for i in 0..SEGMENTS {
            let (a, b, c, d) = (2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3);
            m.indices.extend_from_slice(&[a, c, b, b, c, d]);
        }
        for (z, nz) in [(0.0f32, -1.0f32), (1.0, 1.0)] {
            let centre = m.push([0.0, 0.0, z], [0.0, 0.0, nz]);
            let start = m.vertices.len() as u32;
            for i in 0..=SEGMENTS {
                let a = i as f32 / SEGMENTS as f32 * std::f32::consts::TAU;
                let (s, c) = a.sin_cos();
                m.push([c, s, z], [0.0, 0.0, nz]);
            }
            for i in 0..SEGMENTS {
                if nz > 0.0 {
                    m.indices.extend_from_slice(&[centre, start + i, start + i + 1]);
                } else {
                    m.indices.extend_from_slice(&[centre, start + i + 1, start + i]);
                }
            }
        }
        m
    }

    /// A cone of base radius 1 at z = 0 with its apex at z = 1, with a base cap.
    pub fn unit_cone() -> Self {
        let mut m = Self::default();
        let slope = std::f32::consts::FRAC_1_SQRT_2;
        for i in 0..=SEGMENTS {
            let a = i as f32 / SEGMENTS as f32 * std::f32::consts::TAU;
            let (s, c) = a.sin_cos();
            m.push([c, s, 0.0], [c * slope, s * slope, slope]);
            m.push([0.0, 0.0, 1.0], [c * slope, s * slope, slope]);
        }
        for i in 0..SEGMENTS {
            m.indices.extend_from_slice(&[2 * i, 2 * i + 2, 2 * i + 1]);
        }
        let centre = m.push([0.0, 0.0, 0.0], [0.0, 0.0, -1.0]);
        let start = m.vertices.len() as u32;
        for i in 0..=SEGMENTS {
            let a = i as f32 / SEGMENTS as f32 * std::f32::consts::TAU;
            let (s, c) = a.sin_cos();
            m.push([c, s, 0.0], [0.0, 0.0, -1.0]);
        }
        for i in 0..SEGMENTS {
            m.indices.extend_from_slice(&[centre, start + i + 1, start + i]);
        }
        m
    }

    /// A sphere of radius 1 centred at the origin.
    pub fn unit_sphere() -> Self {
        let mut m = Self::default();
        let (rings, segments) = (18u32, 36u32);
        for r in 0..=rings {
            let polar = r as f32 / rings as f32 * std::f32::consts::PI;
            let (sp, cp) = polar.sin_cos();
            for s in 0..=segments {
                let azimuth = s as f32 / segments as f32 * std::f32::consts::TAU;
                let (sa, ca) = azimuth.sin_cos();
                let p = [sp * ca, sp * sa, cp];
                m.push(p, p);
            }
        }
        let row = segments + 1;
        for r in 0..rings {
            for s in 0..segments {
                let a = r * row + s;
                let b = a + row;
                m.indices.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
            }
        }
        m
    }

    /// A cube from −½ to ½ on every axis.
    pub fn unit_cube() -> Self {
        let mut m = Self::default();
        let faces: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
            ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
            ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
            ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
            ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
            ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
            ([0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
        ];
        for (n, u, v) in faces {
            let start = m.vertices.len() as u32;
            for (a, b) in [(-0.5f32, -0.5f32), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
                let p = [
                    0.5 * n[0] + a * u[0] + b * v[0],
                    0.5 * n[1] + a * u[1] + b * v[1],
                    0.5 * n[2] + a * u[2] + b * v[2],
                ];
                m.push(p, n);
            }
            m.indices.extend_from_slice(&[start, start + 1, start + 2, start, start + 2, start + 3]);
        }
        m
    }

    /// Loads an STL, COLLADA or OBJ file (by extension), merging its meshes and computing flat
    /// normals where the file has none.
    pub fn load(path: &Path) -> Result<Self, RenderError> {
        Self::load_source(&MeshSource::File(path.to_owned()))
    }

    /// [`MeshData::load`] from a file on disk or in an upload (an OBJ's `.mtl` is read from the
    /// same place).
    pub fn load_source(source: &MeshSource) -> Result<Self, RenderError> {
        let path = source.path();
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        if !matches!(ext.as_str(), "stl" | "dae" | "obj") {
            return Err(RenderError::MeshFormat { path: path.to_owned() });
        }
        let out = if ext == "dae" { Self::from_collada(source)? } else { Self::from_mesh_loader(source)? };
        out.checked(path)
    }

    /// The checks every loaded mesh passes: triangles there, indices inside the vertices, finite
    /// positions (an error otherwise); normals that are not finite become +z.
    pub(super) fn checked(mut self, path: &Path) -> Result<Self, RenderError> {
        if self.indices.is_empty() {
            return Err(RenderError::EmptyMesh { path: path.to_owned() });
        }
        if self.indices.iter().any(|&i| i as usize >= self.vertices.len()) {
            return Err(RenderError::EmptyMesh { path: path.to_owned() });
        }
        // Found by fuzzing: STL floats can be NaN or infinite, and would poison the bounds and
        // the camera. Normals that overflow (huge but finite triangles) are only shading.
        if !self.vertices.iter().all(|v| v.position.iter().all(|x| x.is_finite())) {
            return Err(RenderError::NonFiniteMesh { path: path.to_owned() });
        }
        for v in &mut self.vertices {
            if !v.normal.iter().all(|x| x.is_finite()) {
                v.normal = [0.0, 0.0, 1.0];
            }
        }
        Ok(self)
    }

    /// A COLLADA file through [`super::collada`].
    fn from_collada(source: &MeshSource) -> Result<Self, RenderError> {
        let bytes = source_bytes(source)?;
        let triangles = super::collada::read(&bytes, MAX_MESH_TRIANGLES)
            .map_err(|error| RenderError::Collada { path: source.path().to_owned(), source: error })?;
        Ok(Self::from_triangles(&triangles))
    }

    /// The mesh of a COLLADA reader's triangles (each corner its own vertex).
    pub(super) fn from_triangles(triangles: &super::collada::Triangles) -> Self {
        let vertices: Vec<MeshVertex> = triangles
            .positions
            .iter()
            .zip(&triangles.normals)
            .map(|(p, n)| MeshVertex { position: *p, normal: *n })
            .collect();
        let indices = (0..vertices.len() as u32).collect();
        Self { vertices, indices }
    }

    /// An STL or OBJ file through `mesh-loader`.
    fn from_mesh_loader(source: &MeshSource) -> Result<Self, RenderError> {
        let path = source.path();
        let loader = mesh_loader::Loader::default().merge_meshes(true);
        let scene = match source {
            MeshSource::File(p) => loader.load(p),
            MeshSource::Memory { files, .. } => loader.load_with_reader(path, |p: &Path| in_upload(files, p)),
        };
        let scene = scene.map_err(|source| RenderError::MeshLoad { path: path.to_owned(), source })?;
        let mut out = Self::default();
        for mesh in &scene.meshes {
            let base = out.vertices.len() as u32;
            let has_normals = mesh.normals.len() == mesh.vertices.len();
            if has_normals {
                for (p, n) in mesh.vertices.iter().zip(&mesh.normals) {
                    out.vertices.push(MeshVertex { position: *p, normal: *n });
                }
                for face in &mesh.faces {
                    out.indices.extend(face.iter().map(|i| base + i));
                }
            } else {
                // Flat shading: three vertices per face with the face normal.
                for face in &mesh.faces {
                    let [a, b, c] = face.map(|i| mesh.vertices.get(i as usize).copied().unwrap_or([0.0; 3]));
                    let e1 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
                    let e2 = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
                    let n =
                        [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
                    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt().max(f32::MIN_POSITIVE);
                    let n = [n[0] / len, n[1] / len, n[2] / len];
                    for p in [a, b, c] {
                        let i = out.push(p, n);
                        out.indices.push(i);
                    }
                }
            }
        }
        if out.indices.len() / 3 > MAX_MESH_TRIANGLES {
            return Err(RenderError::TooManyTriangles { path: path.to_owned(), limit: MAX_MESH_TRIANGLES });
        }
        Ok(out)
    }
}

/// The bytes of the file at `path` in an upload (for mesh-loader also an OBJ's `.mtl`).
/// The bytes of the file at `source`, on disk or in an upload.
pub(super) fn source_bytes(source: &MeshSource) -> Result<Vec<u8>, RenderError> {
    let path = source.path();
    match source {
        MeshSource::File(p) => std::fs::read(p),
        MeshSource::Memory { files, .. } => in_upload(files, path),
    }
    .map_err(|source| RenderError::MeshLoad { path: path.to_owned(), source })
}

fn in_upload(files: &crate::robots::files::FileSet, path: &Path) -> std::io::Result<Vec<u8>> {
    files.get(&path.to_string_lossy()).map(<[u8]>::to_vec).ok_or_else(|| std::io::ErrorKind::NotFound.into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitive_bounds() {
        let b = MeshData::unit_cylinder().bounds().unwrap();
        assert_eq!((b.min[2], b.max[2]), (0.0, 1.0));
        assert!((b.max[0] - 1.0).abs() < 1e-6 && (b.min[0] + 1.0).abs() < 1e-6);
        let b = MeshData::unit_cube().bounds().unwrap();
        assert_eq!((b.min, b.max), ([-0.5; 3], [0.5; 3]));
        let b = MeshData::unit_sphere().bounds().unwrap();
        assert!((b.max[2] - 1.0).abs() < 1e-6 && (b.min[2] + 1.0).abs() < 1e-6);
        let b = MeshData::unit_cone().bounds().unwrap();
        assert_eq!((b.min[2], b.max[2]), (0.0, 1.0));
    }

    #[test]
    fn primitives_are_closed_and_outward() {
        // For a closed mesh with outward winding, the signed volume is positive.
        for (mesh, volume) in [
            (MeshData::unit_cube(), 1.0),
            (MeshData::unit_sphere(), 4.0 / 3.0 * std::f64::consts::PI),
            (MeshData::unit_cylinder(), std::f64::consts::PI),
            (MeshData::unit_cone(), std::f64::consts::PI / 3.0),
        ] {
            let mut v = 0.0f64;
            for t in mesh.indices.chunks(3) {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| mesh.vertices[i as usize].position.map(f64::from));
                v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                    + a[2] * (b[0] * c[1] - b[1] * c[0]))
                    / 6.0;
            }
            assert!((v - volume).abs() / volume < 0.02, "volume {v} vs {volume}");
        }
    }
}
