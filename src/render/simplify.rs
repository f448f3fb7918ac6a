//! Fewer triangles for a moving view: a big mesh file's stand-in, made once when the mesh is
//! loaded, that a reduced picture (a drag where the browser draws in software,
//! `app/render_quality.rs`) draws instead of the file's own triangles.
//!
//! Where the renderer is the CPU, a mesh's vertices cost as much as its pixels: Universal
//! Robots' UR5 is 96 000 triangles, and its reduced picture took 100–130 ms of SwiftShader's
//! time a frame on WebGL2, however few pixels it had (benches/README.md). At a half or three
//! quarters of the screen's pixels and moving, a few thousand triangles per mesh look the same.
//!
//! The method is vertex clustering (Rossignac and Borrel, 1993): the mesh's box is cut into
//! cubic cells, the vertices in one cell (and facing the same of six directions, so that the
//! two sides of a thin wall do not merge) become one vertex at their mean, with their mean
//! normal, and a triangle whose corners fall into fewer than three such vertices disappears.
//! The cell size comes from the surface area, so that about the wanted number of triangles is
//! left; a second, coarser cut is made in the rare case that is still too many. It is fast
//! (one pass over the vertices and one over the triangles) and the stand-in stays inside the
//! original's box, with its shape at the scale of a cell.

use std::collections::HashMap;

use super::gpu_types::MeshVertex;
use super::mesh::MeshData;

/// Triangles a stand-in aims at (at most): 4 000 per mesh file.
pub const SIMPLIFIED_TRIANGLES: usize = 4_000;

/// A stand-in for `mesh` with at most `max_triangles` triangles, or `None` when the mesh has
/// no more than twice that many (drawing it as it is costs little more) or is flat or empty.
pub fn simplified(mesh: &MeshData, max_triangles: usize) -> Option<MeshData> {
    let triangles = mesh.indices.len() / 3;
    if triangles <= 2 * max_triangles.max(1) {
        return None;
    }
    let bounds = mesh.bounds()?;
    let extent = (0..3).map(|k| bounds.max[k] - bounds.min[k]).fold(0.0f32, f32::max);
    let area = surface_area(mesh);
    if !(extent > 0.0 && extent.is_finite() && area > 0.0 && area.is_finite()) {
        return None;
    }
    // A flat surface cut by cells of side `s` keeps about 2·area/s² triangles (two per cell it
    // crosses); a curved or detailed one crosses fewer cells than its area says (on Universal
    // Robots' meshes about half as many triangles are left), so aim at 1.2 times the budget.
    let mut cell = (2.0 * area / (1.2 * max_triangles as f64)).sqrt() as f32;
    for _ in 0..4 {
        let out = cluster(mesh, bounds.min, cell.max(extent / 4096.0));
        if out.indices.len() / 3 <= max_triangles {
            return (!out.indices.is_empty()).then_some(out);
        }
        cell *= 1.5;
    }
    None
}

/// The sum of the triangles' areas (f64: many small triangles).
fn surface_area(mesh: &MeshData) -> f64 {
    let p = |i: u32| mesh.vertices.get(i as usize).map(|v| v.position.map(f64::from));
    mesh.indices
        .chunks_exact(3)
        .filter_map(|t| {
            let (a, b, c) = (p(t[0])?, p(t[1])?, p(t[2])?);
            let (u, v) = ([b[0] - a[0], b[1] - a[1], b[2] - a[2]], [c[0] - a[0], c[1] - a[1], c[2] - a[2]]);
            let n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
            Some(0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt())
        })
        .sum()
}

/// Which of the six axis directions (±x, ±y, ±z) a normal is closest to.
fn facing(n: [f32; 3]) -> u64 {
    let (axis, _) = (0..3).map(|k| (k, n[k].abs())).fold((0, -1.0f32), |best, c| if c.1 > best.1 { c } else { best });
    2 * axis as u64 + u64::from(n[axis] < 0.0)
}

/// The mesh with its vertices merged per cell of side `cell` (cells counted from `min`) and
/// facing direction.
fn cluster(mesh: &MeshData, min: [f32; 3], cell: f32) -> MeshData {
    let mut ids: HashMap<u64, u32> = HashMap::new();
    // Per merged vertex: the sums of positions and normals, and how many.
    let mut sums: Vec<([f64; 3], [f64; 3], u32)> = Vec::new();
    let remap: Vec<u32> = mesh
        .vertices
        .iter()
        .map(|v| {
            // 20 bits per axis (the cell is at least 1/4096 of the box) and 3 for the facing.
            let index = |k: usize| (((v.position[k] - min[k]) / cell).floor().clamp(0.0, 1_048_575.0)) as u64;
            let key = (index(0) << 43) | (index(1) << 23) | (index(2) << 3) | facing(v.normal);
            let id = *ids.entry(key).or_insert_with(|| {
                sums.push(([0.0; 3], [0.0; 3], 0));
                (sums.len() - 1) as u32
            });
            let (p, n, count) = &mut sums[id as usize];
            for k in 0..3 {
                p[k] += f64::from(v.position[k]);
                n[k] += f64::from(v.normal[k]);
            }
            *count += 1;
            id
        })
        .collect();
    let mut indices = Vec::new();
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| remap.get(i as usize).copied().unwrap_or(u32::MAX));
        if a != b && b != c && a != c && a != u32::MAX && b != u32::MAX && c != u32::MAX {
            indices.extend_from_slice(&[a, b, c]);
        }
    }
    let vertices = sums
        .iter()
        .map(|(p, n, count)| {
            let count = f64::from((*count).max(1));
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            let normal = if len > 1e-12 { n.map(|x| (x / len) as f32) } else { [0.0, 0.0, 1.0] };
            MeshVertex { position: p.map(|x| (x / count) as f32), normal }
        })
        .collect();
    MeshData { vertices, indices }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sphere of radius 1 made of `rings` × `segments` quads (two triangles each).
    fn sphere(rings: u32, segments: u32) -> MeshData {
        let mut mesh = MeshData::default();
        for r in 0..=rings {
            let theta = std::f32::consts::PI * r as f32 / rings as f32;
            for s in 0..segments {
                let phi = std::f32::consts::TAU * s as f32 / segments as f32;
                let n = [theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()];
                mesh.vertices.push(MeshVertex { position: n, normal: n });
            }
        }
        for r in 0..rings {
            for s in 0..segments {
                let at = |r: u32, s: u32| r * segments + s % segments;
                let (a, b, c, d) = (at(r, s), at(r, s + 1), at(r + 1, s + 1), at(r + 1, s));
                mesh.indices.extend_from_slice(&[a, d, c, a, c, b]);
            }
        }
        mesh
    }

    #[test]
    fn a_big_sphere_keeps_its_shape_in_fewer_triangles() {
        let mesh = sphere(200, 200);
        assert_eq!(mesh.indices.len() / 3, 80_000);
        let out = simplified(&mesh, SIMPLIFIED_TRIANGLES).expect("simplified");
        let n = out.indices.len() / 3;
        assert!((1_000..=SIMPLIFIED_TRIANGLES).contains(&n), "{n} triangles");
        // Every vertex is near the sphere (within a cell), every normal points out, and the
        // triangles still face out (their winding follows the normals).
        for v in &out.vertices {
            let r = v.position.iter().map(|x| x * x).sum::<f32>().sqrt();
            assert!((r - 1.0).abs() < 0.08, "radius {r}");
            let dot: f32 = (0..3).map(|k| v.position[k] * v.normal[k]).sum();
            assert!(dot > 0.8, "normal {:?} at {:?}", v.normal, v.position);
        }
        let mut outward = 0;
        for t in out.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| out.vertices[i as usize].position);
            let (u, w) = ([b[0] - a[0], b[1] - a[1], b[2] - a[2]], [c[0] - a[0], c[1] - a[1], c[2] - a[2]]);
            let face = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
            outward += usize::from((0..3).map(|k| face[k] * a[k]).sum::<f32>() > 0.0);
        }
        assert!(outward * 100 >= 99 * n, "{outward} of {n} face out");
        // The surface area is about the sphere's (4π).
        let area = surface_area(&out);
        assert!((area - 4.0 * std::f64::consts::PI).abs() < 0.6, "area {area}");
    }

    #[test]
    fn small_flat_or_empty_meshes_are_left_alone() {
        assert!(simplified(&sphere(20, 20), SIMPLIFIED_TRIANGLES).is_none(), "800 triangles");
        assert!(simplified(&MeshData::default(), 10).is_none());
        // Many triangles of no area (every vertex at one point).
        let point = MeshVertex { position: [1.0, 2.0, 3.0], normal: [0.0, 0.0, 1.0] };
        let flat = MeshData { vertices: vec![point; 300], indices: (0..300).collect() };
        assert!(simplified(&flat, 10).is_none());
        // Indices past the vertices are dropped, not followed.
        let mut broken = sphere(100, 100);
        broken.indices.extend_from_slice(&[0, 1, 999_999]);
        assert!(simplified(&broken, 1000).is_some_and(|m| m.indices.iter().all(|&i| (i as usize) < m.vertices.len())));
    }

    #[test]
    fn the_two_sides_of_a_thin_wall_stay_apart() {
        // Two sheets 1e-4 apart facing away from each other, each finely cut.
        let mut mesh = MeshData::default();
        for (z, up) in [(0.0f32, false), (1e-4, true)] {
            let normal = [0.0, 0.0, if up { 1.0 } else { -1.0 }];
            let base = mesh.vertices.len() as u32;
            let n = 100;
            for i in 0..=n {
                for j in 0..=n {
                    mesh.vertices.push(MeshVertex { position: [i as f32 / n as f32, j as f32 / n as f32, z], normal });
                }
            }
            for i in 0..n {
                for j in 0..n {
                    let at = |i: u32, j: u32| base + i * (n + 1) + j;
                    let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                    if up {
                        mesh.indices.extend_from_slice(&[a, b, c, a, c, d]);
                    } else {
                        mesh.indices.extend_from_slice(&[a, c, b, a, d, c]);
                    }
                }
            }
        }
        let out = simplified(&mesh, 2_000).expect("simplified");
        let up = out.vertices.iter().filter(|v| v.normal[2] > 0.99).count();
        let down = out.vertices.iter().filter(|v| v.normal[2] < -0.99).count();
        assert_eq!(up + down, out.vertices.len(), "no normal averaged across the wall");
        assert!(up > 100 && down > 100, "{up} up, {down} down");
    }
}
