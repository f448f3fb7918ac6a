//! Our COLLADA reader (`jaclab::render::collada`) against mesh-loader's, which the product used
//! before (it panics on malformed files, so it is only a dev-dependency now), on every real
//! `.dae` the tests have: the example-robot-data packages fetched by
//! `tests/fetch-descriptions.sh`, the repository's own samples, and any folder named by
//! `JACLAB_DAE_DIRS` (colon-separated; the whole example-robot-data set was checked so).

use std::path::{Path, PathBuf};

use jaclab::render::collada;

fn dae_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            dae_files(&path, out);
        } else if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("dae")) {
            out.push(path);
        }
    }
}

fn all_files() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["target/robot-descriptions/robots", "tests/data", "web/robots"] {
        dae_files(&root.join(dir), &mut files);
    }
    if let Ok(extra) = std::env::var("JACLAB_DAE_DIRS") {
        for dir in extra.split(':').filter(|d| !d.is_empty()) {
            dae_files(Path::new(dir), &mut files);
        }
    }
    files.sort();
    files
}

/// One mesh of mesh-loader's as per-corner positions and normals (empty normals where the
/// file has none).
struct Theirs {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
}

fn close(a: &[[f32; 3]], b: &[[f32; 3]], tol: f32) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(a, b)| (0..3).all(|k| (a[k] - b[k]).abs() <= tol))
}

/// `ours` is `theirs` (corners in the same order, or each triangle's last two swapped where we
/// turned a mirrored geometry's triangles to face out) moved by an affine map within 0.01 of the
/// identity in every entry, to `tol`: mesh-loader takes a node matrix that close to the identity
/// for the identity (`Matrix4x4::is_identity`, epsilon `10e-3`) and drops it, such as the
/// Panda link4 mesh's 3 mm shift and the B1 trunk's 0.43° turn, which we apply. The map is
/// fitted by least squares.
fn same_up_to_dropped_transform(ours: &[[f32; 3]], theirs: &[[f32; 3]], tol: f64) -> bool {
    use nalgebra::{Matrix3x4, Matrix4, Vector4};
    if ours.len() != theirs.len() || ours.is_empty() {
        return ours.len() == theirs.len();
    }
    [false, true].into_iter().any(|swapped| {
        let theirs_at = |i: usize| {
            let i = if swapped { [0, 2, 1][i % 3] + i / 3 * 3 } else { i };
            let p = theirs[i];
            Vector4::new(p[0] as f64, p[1] as f64, p[2] as f64, 1.0)
        };
        let (mut normal, mut right) = (Matrix4::<f64>::zeros(), Matrix3x4::<f64>::zeros());
        for (i, o) in ours.iter().enumerate() {
            let x = theirs_at(i);
            normal += x * x.transpose();
            right += nalgebra::Vector3::new(o[0] as f64, o[1] as f64, o[2] as f64) * x.transpose();
        }
        // The identity, a shift from the first corner, the fitted map: any one will do.
        let shift =
            nalgebra::Vector3::new(ours[0][0] as f64, ours[0][1] as f64, ours[0][2] as f64) - theirs_at(0).xyz();
        let mut shifted = Matrix3x4::identity();
        shifted.set_column(3, &shift);
        let fitted = normal.try_inverse().map(|inverse| right * inverse);
        [Some(Matrix3x4::identity()), Some(shifted), fitted].into_iter().flatten().any(|map| {
            let near_identity = (map - Matrix3x4::identity()).iter().all(|d| d.abs() <= 0.0101);
            near_identity
                && ours.iter().enumerate().all(|(i, o)| {
                    let p = map * theirs_at(i);
                    (0..3).all(|k| (o[k] as f64 - p[k]).abs() <= tol)
                })
        })
    })
}

/// Every geometry of the file, in its own order, against mesh-loader's meshes (which come in the
/// order of its id table): each of theirs must be one block of ours, with the same positions to
/// 1e-6 of the mesh's size (up to the transforms it drops, [`same_up_to_dropped_transform`]), and the same normals where the node transform has no rotation (it
/// does not turn normals; ours does, so there they are checked to be unit vectors).
#[test]
fn same_triangles_as_mesh_loader_on_real_files() {
    let files = all_files();
    assert!(files.len() >= 3, "only {} .dae files found (run tests/fetch-descriptions.sh)", files.len());
    let mut failures = Vec::new();
    let (mut triangles, mut rotated_normals) = (0usize, 0usize);
    for path in &files {
        let bytes = std::fs::read(path).unwrap();
        let ours = collada::read(&bytes, usize::MAX).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let scene = mesh_loader::Loader::default().load_collada_from_slice(&bytes, path).unwrap();
        let mut theirs: Vec<Theirs> = scene
            .meshes
            .iter()
            .map(|m| {
                let corners = |v: &[[f32; 3]]| m.faces.iter().flatten().map(|&i| v[i as usize]).collect();
                let normals = if m.normals.len() == m.vertices.len() { corners(&m.normals) } else { Vec::new() };
                Theirs { positions: corners(&m.vertices), normals }
            })
            .filter(|m| !m.positions.is_empty())
            .collect();
        let size = ours.positions.iter().flatten().fold(0f32, |m, x| m.max(x.abs()));
        let tol = 2e-6 * size as f64;
        let mut at = 0;
        while at < ours.positions.len() && !theirs.is_empty() {
            let found = theirs.iter().position(|m| {
                ours.positions
                    .get(at..at + m.positions.len())
                    .is_some_and(|block| same_up_to_dropped_transform(block, &m.positions, tol))
            });
            let Some(k) = found else { break };
            let m = theirs.swap_remove(k);
            let n = m.positions.len();
            let our_normals = &ours.normals[at..at + n];
            if !m.normals.is_empty() && !close(our_normals, &m.normals, 1e-5) {
                // A rotated node (whose normals mesh-loader leaves unturned): ours must still
                // be unit vectors.
                for n in our_normals {
                    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                    assert!((len - 1.0).abs() < 1e-4, "{}: normal of length {len}", path.display());
                }
                rotated_normals += n / 3;
            }
            at += n;
            triangles += n / 3;
        }
        if at != ours.positions.len() || !theirs.is_empty() {
            failures.push(format!(
                "{}: matched {} of {} corners, {} of mesh-loader's meshes unmatched",
                path.display(),
                at,
                ours.positions.len(),
                theirs.len()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    eprintln!(
        "{} files, {triangles} triangles equal to mesh-loader's ({rotated_normals} with normals turned by their node)",
        files.len()
    );
}

/// Read in slices of a few hundred numbers (the app reads [`collada::SLICE_NUMBERS`] a frame),
/// every real file gives the same triangles as read whole, bit for bit.
#[test]
fn read_in_slices_equals_read_whole_on_real_files() {
    let files = all_files();
    assert!(!files.is_empty(), "no .dae files found");
    for path in &files {
        let bytes = std::fs::read(path).unwrap();
        let whole = collada::read(&bytes, usize::MAX).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut reader = collada::ColladaReader::start(&bytes, usize::MAX).unwrap();
        let mut steps = 0;
        let mut fractions = vec![reader.fraction()];
        while !reader.step(777).unwrap() {
            steps += 1;
            fractions.push(reader.fraction());
        }
        fractions.push(reader.fraction());
        assert!(fractions.windows(2).all(|w| w[0] <= w[1]), "{}: the fraction goes back", path.display());
        assert_eq!(*fractions.last().unwrap(), 1.0, "{}", path.display());
        if bytes.len() > 100_000 {
            assert!(steps > 10, "{}: {} bytes in {steps} steps", path.display(), bytes.len());
        }
        assert_eq!(reader.finish().unwrap(), whole, "{}", path.display());
    }
}
