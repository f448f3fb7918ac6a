//! The one snapshot comparison of every image test (renderer scenes and app screens): a pixel
//! differs when a channel differs by more than [`CHANNEL_TOLERANCE`], and at most
//! [`MAX_DIFFERENT_FRACTION`] of the pixels may. `UPDATE_SNAPSHOTS=1` rewrites references; a
//! missing reference is a failure; a failing image is written to `target/snapshot-failures/`.

use std::path::{Path, PathBuf};

use jaclab::render::RenderedImage;

/// A pixel differs when any channel differs by more than this.
pub const CHANNEL_TOLERANCE: u8 = 24;
/// At most this fraction of pixels may differ.
pub const MAX_DIFFERENT_FRACTION: f64 = 0.002;
/// Whether `UPDATE_SNAPSHOTS=1` asks to rewrite the references.
pub fn updating() -> bool {
    std::env::var_os("UPDATE_SNAPSHOTS").is_some_and(|v| v == "1")
}

pub fn snapshot_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots")
}

pub fn decode(bytes: &[u8]) -> Result<(u32, u32, Vec<u8>), String> {
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().map_err(|e| e.to_string())?;
    let mut buf = vec![0; reader.output_buffer_size().ok_or("image too large")?];
    let info = reader.next_frame(&mut buf).map_err(|e| e.to_string())?;
    if info.color_type != png::ColorType::Rgba || info.bit_depth != png::BitDepth::Eight {
        return Err(format!("reference is {:?} {:?}, expected 8-bit RGBA", info.color_type, info.bit_depth));
    }
    buf.truncate(info.buffer_size());
    Ok((info.width, info.height, buf))
}

/// Compares `image` with the reference `dir/NAME.png` (or rewrites it when `update`).
pub fn check_snapshot(dir: &Path, name: &str, image: &RenderedImage, update: bool) -> Result<(), String> {
    let path = dir.join(format!("{name}.png"));
    let png = image.png().map_err(|e| e.to_string())?;
    if update {
        std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
        std::fs::write(&path, &png).map_err(|e| e.to_string())?;
        return Ok(());
    }
    let fail = |why: String| {
        let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/snapshot-failures");
        let _ = std::fs::create_dir_all(&out);
        let _ = std::fs::write(out.join(format!("{name}.png")), &png);
        Err(format!("snapshot {name}: {why} (new image in target/snapshot-failures/{name}.png)"))
    };
    let Ok(reference) = std::fs::read(&path) else {
        return fail(format!("no reference {}; create it with UPDATE_SNAPSHOTS=1", path.display()));
    };
    let (w, h, expected) = decode(&reference)?;
    if (w, h) != (image.width, image.height) {
        return fail(format!("size {}×{} differs from the reference {w}×{h}", image.width, image.height));
    }
    let different = expected
        .chunks(4)
        .zip(image.rgba.chunks(4))
        .filter(|(a, b)| a.iter().zip(b.iter()).any(|(x, y)| x.abs_diff(*y) > CHANNEL_TOLERANCE))
        .count();
    let fraction = different as f64 / f64::from(w * h);
    if fraction > MAX_DIFFERENT_FRACTION {
        return fail(format!("{different} pixels ({:.3} %) differ", fraction * 100.0));
    }
    Ok(())
}
