//! What one frame draws, whatever the GPU API: the globals, the mesh instances in batches
//! (opaque sorted by mesh, translucent far to near) and the grid's line vertices, made on the
//! CPU from a [`Scene`] and a camera. Both renderers take it: [`super::renderer::SceneRenderer`]
//! (wgpu) and, in the WebGL2 fallback bundle, `render::webgl::WebGlRenderer` (the browser's
//! WebGL2 API). It also holds the chunking both use to upload a big mesh over several frames.

use super::camera::OrbitCamera;
use super::gpu_types::{Globals, LineVertex, MeshInstance};
use super::mesh::MeshData;
use super::scene::{DrawItem, MeshKey, Scene};

/// The clear colour behind the robot (a soft slide white), linear RGBA.
pub const BACKGROUND: [f64; 4] = [0.91, 0.925, 0.945, 1.0];

/// The sRGB encoding of a linear colour channel (what an sRGB target stores for it): the clear
/// colour of a target that is not sRGB.
pub fn srgb_encode(c: f64) -> f64 {
    if c <= 0.0031308 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

/// The ambient light level of every frame.
pub const AMBIENT: f64 = 0.22;

/// Consecutive instances of one mesh: `count` instances from `first` in [`DrawList::instances`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Batch {
    /// The mesh drawn.
    pub mesh: MeshKey,
    /// Index of its first instance.
    pub first: u32,
    /// Number of instances.
    pub count: u32,
}

/// One frame's draws.
#[derive(Debug, Clone)]
pub struct DrawList {
    /// The shaders' per-frame values.
    pub globals: Globals,
    /// Every mesh instance: the opaque batches' first, then the translucent ones'.
    pub instances: Vec<MeshInstance>,
    /// Opaque batches (sorted by mesh, so each mesh is bound once).
    pub opaque: Vec<Batch>,
    /// Translucent batches, far to near from the camera, so that blending composes.
    pub translucent: Vec<Batch>,
    /// The line list (two vertices per line).
    pub lines: Vec<LineVertex>,
}

impl DrawList {
    /// The draws of `scene` seen by `camera` at `aspect` (width / height); `encode_gamma` when
    /// the target is not sRGB and the shaders encode their output themselves.
    pub fn new(scene: &Scene, camera: &OrbitCamera, aspect: f64, encode_gamma: bool) -> Self {
        // Headlight-ish key light from above the camera's shoulder.
        let eye_dir = (camera.eye() - camera.target).normalize();
        let key = (eye_dir + nalgebra::Vector3::new(0.0, 0.0, 0.8)).normalize();
        let globals = Globals::new(&camera.clip_from_world(aspect), &camera.eye(), &key, AMBIENT, encode_gamma);
        let mut instances = Vec::with_capacity(scene.opaque.len() + scene.translucent.len());
        let eye = camera.eye();
        let mut batch = |items: &[DrawItem], opaque: bool| {
            let mut order: Vec<&DrawItem> = items.iter().collect();
            if opaque {
                order.sort_by_key(|item| item.mesh);
            } else {
                order.sort_by(|a, b| {
                    let da = (a.world_from_model.column(3).xyz() - eye.coords).norm();
                    let db = (b.world_from_model.column(3).xyz() - eye.coords).norm();
                    db.total_cmp(&da)
                });
            }
            let mut batches: Vec<Batch> = Vec::new();
            for item in order {
                let index = instances.len() as u32;
                instances.push(MeshInstance::new(&item.world_from_model, item.color, item.glow));
                match batches.last_mut() {
                    Some(last) if last.mesh == item.mesh => last.count += 1,
                    _ => batches.push(Batch { mesh: item.mesh, first: index, count: 1 }),
                }
            }
            batches
        };
        let opaque = batch(&scene.opaque, true);
        let translucent = batch(&scene.translucent, false);
        let lines = scene.lines.iter().flat_map(|(a, b, c)| [LineVertex::new(a, *c), LineVertex::new(b, *c)]).collect();
        Self { globals, instances, opaque, translucent, lines }
    }
}

/// The bytes of a mesh's vertex and index data.
pub fn mesh_bytes(mesh: &MeshData) -> (&[u8], &[u8]) {
    (bytemuck::cast_slice(&mesh.vertices), bytemuck::cast_slice(&mesh.indices))
}

/// A per-frame upload budget of `bytes` (`None`: every mesh at once), rounded down to whole
/// 4-byte words and at least one, so that every chunk [`upload_chunks`] writes is too.
pub fn upload_budget(bytes: Option<u64>) -> Option<u64> {
    bytes.map(|b| (b / 4 * 4).max(4))
}

/// Whether `mesh` is uploaded over several frames under `budget` (its bytes are more than one
/// frame's budget), rather than at once.
pub fn uploads_in_chunks(mesh: &MeshData, budget: Option<u64>) -> bool {
    let (vertices, indices) = mesh_bytes(mesh);
    budget.is_some_and(|b| (vertices.len() + indices.len()) as u64 > b)
}

/// Where a mesh's bytes go: its vertex or its index buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshBuffer {
    /// The vertex buffer.
    Vertices,
    /// The index buffer.
    Indices,
}

/// Writes up to `budget` more bytes of `mesh` (vertices, then indices) through `write`
/// (buffer, byte offset, bytes), `left` being the bytes still to write (0 once it can be
/// drawn); returns the bytes written, or `None` when `mesh` is not the one of `index_count`
/// indices and `left` bytes to go that the buffers were made for (it was freed meanwhile).
/// Every chunk is a whole multiple of 4 bytes when `budget` is.
pub fn upload_chunks(
    mesh: &MeshData,
    index_count: u32,
    left: &mut u64,
    budget: u64,
    mut write: impl FnMut(MeshBuffer, u64, &[u8]),
) -> Option<u64> {
    let (vertices, indices) = mesh_bytes(mesh);
    let total = (vertices.len() + indices.len()) as u64;
    if mesh.indices.len() as u32 != index_count || *left > total {
        return None;
    }
    let mut written = 0;
    while *left > 0 && written < budget {
        let done = total - *left;
        let (buffer, data, at) = if done < vertices.len() as u64 {
            (MeshBuffer::Vertices, vertices, done)
        } else {
            (MeshBuffer::Indices, indices, done - vertices.len() as u64)
        };
        let n = (data.len() as u64 - at).min(budget - written);
        write(buffer, at, &data[at as usize..(at + n) as usize]);
        *left -= n;
        written += n;
    }
    Some(written)
}

/// Shares `budget` bytes among the meshes `pending` still being uploaded, lowest index first:
/// each takes what `upload(index, bytes left)` writes, until none is left. Returns the indices
/// whose upload answered `None` (freed meanwhile: their buffers are to be dropped).
pub fn share_upload_budget(
    mut pending: Vec<usize>,
    budget: u64,
    mut upload: impl FnMut(usize, u64) -> Option<u64>,
) -> Vec<usize> {
    pending.sort_unstable();
    let mut left = budget;
    let mut gone = Vec::new();
    for i in pending {
        match upload(i, left) {
            Some(n) => left = left.saturating_sub(n),
            None => gone.push(i),
        }
        if left == 0 {
            break;
        }
    }
    gone
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::scene::{MeshLibrary, SceneOptions, build_scene};

    #[test]
    fn batches_cover_every_instance_once_in_order() {
        let spec = crate::robots::builtin::find("ur5").expect("built in");
        let robot = crate::robots::Robot::new(spec.chain(&[]).expect("chain"));
        let mut library = MeshLibrary::default();
        let show =
            crate::render::show::Show { arm: true, axes: true, ellipsoids: true, screws: true, ..Default::default() };
        let options = SceneOptions { show, ..Default::default() };
        let scene = build_scene(&robot, &[0.3, -1.2, 1.4, -1.6, -1.4, 0.2], &options, &mut library).expect("scene");
        let camera = OrbitCamera::framing(&scene.bounds.0, &scene.bounds.1, 1.5, 0.6, 0.4);
        let list = DrawList::new(&scene, &camera, 1.5, false);
        assert_eq!(list.instances.len(), scene.opaque.len() + scene.translucent.len());
        assert_eq!(list.lines.len(), 2 * scene.lines.len());
        let mut next = 0;
        for b in list.opaque.iter().chain(&list.translucent) {
            assert_eq!(b.first, next);
            assert!(b.count > 0);
            next += b.count;
        }
        assert_eq!(next as usize, list.instances.len());
        // Opaque: each mesh in one batch; translucent: far to near.
        let mut meshes: Vec<MeshKey> = list.opaque.iter().map(|b| b.mesh).collect();
        meshes.dedup();
        assert_eq!(meshes.len(), list.opaque.len());
        let eye = camera.eye();
        let distances: Vec<f64> = list.instances[scene.opaque.len()..]
            .iter()
            .map(|i| {
                let c = i.world_from_model[3];
                ((f64::from(c[0]) - eye.x).powi(2)
                    + (f64::from(c[1]) - eye.y).powi(2)
                    + (f64::from(c[2]) - eye.z).powi(2))
                .sqrt()
            })
            .collect();
        assert!(!distances.is_empty());
        assert!(distances.windows(2).all(|w| w[0] >= w[1] - 1e-5), "{distances:?}");
    }

    #[test]
    fn chunks_write_every_byte_once_within_the_budget() {
        let mesh = MeshData::unit_sphere();
        let (vertices, indices) = mesh_bytes(&mesh);
        let mut left = (vertices.len() + indices.len()) as u64;
        let mut copy = (vec![0u8; vertices.len()], vec![0u8; indices.len()]);
        let mut calls = 0;
        while left > 0 {
            let n = upload_chunks(&mesh, mesh.indices.len() as u32, &mut left, 1000, |buffer, at, bytes| {
                assert_eq!(bytes.len() % 4, 0);
                let to = match buffer {
                    MeshBuffer::Vertices => &mut copy.0,
                    MeshBuffer::Indices => &mut copy.1,
                };
                to[at as usize..at as usize + bytes.len()].copy_from_slice(bytes);
            })
            .expect("same mesh");
            assert!(n <= 1000 && n > 0);
            calls += 1;
        }
        assert_eq!((copy.0.as_slice(), copy.1.as_slice()), (vertices, indices));
        assert_eq!(calls, (vertices.len() + indices.len()).div_ceil(1000));
        // Another mesh (a different index count) is refused.
        let mut left = 4;
        assert_eq!(upload_chunks(&mesh, 3, &mut left, 1000, |_, _, _| {}), None);
    }

    #[test]
    fn budgets_are_whole_words_and_only_bigger_meshes_wait() {
        assert_eq!(
            [None, Some(0), Some(3), Some(4), Some(1001)].map(upload_budget),
            [None, Some(4), Some(4), Some(4), Some(1000)]
        );
        let mesh = MeshData::unit_sphere();
        let (vertices, indices) = mesh_bytes(&mesh);
        let size = (vertices.len() + indices.len()) as u64;
        assert!(!uploads_in_chunks(&mesh, None));
        assert!(!uploads_in_chunks(&mesh, Some(size)));
        assert!(uploads_in_chunks(&mesh, Some(size - 4)));
    }

    #[test]
    fn the_budget_goes_to_the_lowest_indices_first() {
        // Meshes 7 (600 bytes to go), 2 (freed), 5 (300): 5 takes 300 and 7 the other 400.
        let mut to_go = std::collections::HashMap::from([(7, 600u64), (5, 300)]);
        let mut order = Vec::new();
        let gone = share_upload_budget(vec![7, 2, 5], 700, |i, left| {
            order.push(i);
            let go = to_go.get_mut(&i)?;
            let n = (*go).min(left);
            *go -= n;
            Some(n)
        });
        assert_eq!((gone, order), (vec![2], vec![2, 5, 7]));
        assert_eq!((to_go[&5], to_go[&7]), (0, 200));
    }
}
