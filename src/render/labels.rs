//! Where the scene's text tags ([`SceneLabel`]) land on an image, and a small pixel font that
//! stamps them into headless images (the app paints them with its own font over the view).
//!
//! A pattern joint or a lit column is thus named (`wrist_1`, `column 3`: the names the panels
//! use), not only coloured, and a
//! frame's axes are lettered x, y, z (WCAG 1.4.1, use of colour). Axis letters are left out
//! where the axis is shorter than [`MIN_AXIS_PIXELS`] on screen: there they would only crowd.

use nalgebra::{Matrix4, Point3};

use super::scene::{LabelKind, Scene, SceneLabel};

/// Axes shorter than this on screen (pixels) are not lettered.
pub const MIN_AXIS_PIXELS: f64 = 28.0;

/// A label placed on an image of `width` × `height` pixels (top-left origin, y down).
#[derive(Debug, Clone, PartialEq)]
pub struct Placed<'a> {
    /// The label.
    pub label: &'a SceneLabel,
    /// Where its point lands (pixels).
    pub at: [f64; 2],
}

/// Where `point` lands on the image, or `None` behind the camera.
pub fn project(clip_from_world: &Matrix4<f64>, width: f64, height: f64, point: &Point3<f64>) -> Option<[f64; 2]> {
    let clip = clip_from_world * point.to_homogeneous();
    if clip.w <= 0.0 {
        return None;
    }
    Some([width * (clip.x / clip.w + 1.0) / 2.0, height * (1.0 - clip.y / clip.w) / 2.0])
}

/// The labels of `scene` that land on the image, axis letters only where their axis is long
/// enough on screen.
pub fn place<'a>(scene: &'a Scene, clip_from_world: &Matrix4<f64>, width: f64, height: f64) -> Vec<Placed<'a>> {
    scene
        .labels
        .iter()
        .filter_map(|label| {
            let at = project(clip_from_world, width, height, &label.at)?;
            if let LabelKind::Axis { from } = label.kind {
                let start = project(clip_from_world, width, height, &from)?;
                if (at[0] - start[0]).hypot(at[1] - start[1]) < MIN_AXIS_PIXELS {
                    return None;
                }
            }
            let inside = (0.0..width).contains(&at[0]) && (0.0..height).contains(&at[1]);
            inside.then_some(Placed { label, at })
        })
        .collect()
}

/// The 3 × 5 glyphs of the pixel font, rows top first, bit 2 the left column: digits, `a`–`z`
/// (capitals drawn as these), `_ . - + :`; `None` for a character it lacks.
pub fn glyph(c: char) -> Option<[u8; 5]> {
    Some(match c.to_ascii_lowercase() {
        '0' => [7, 5, 5, 5, 7],
        '1' => [2, 6, 2, 2, 7],
        '2' => [7, 1, 7, 4, 7],
        '3' => [7, 1, 7, 1, 7],
        '4' => [5, 5, 7, 1, 1],
        '5' => [7, 4, 7, 1, 7],
        '6' => [7, 4, 7, 5, 7],
        '7' => [7, 1, 1, 1, 1],
        '8' => [7, 5, 7, 5, 7],
        '9' => [7, 5, 7, 1, 7],
        '.' => [0, 0, 0, 0, 2],
        '-' => [0, 0, 7, 0, 0],
        '+' => [0, 2, 7, 2, 0],
        ':' => [0, 2, 0, 2, 0],
        '_' => [0, 0, 0, 0, 7],
        'a' => [0, 6, 3, 5, 7],
        'b' => [4, 4, 7, 5, 7],
        'c' => [0, 7, 4, 4, 7],
        'd' => [1, 1, 7, 5, 7],
        'e' => [0, 7, 7, 4, 7],
        'f' => [3, 4, 7, 4, 4],
        'g' => [0, 7, 4, 5, 7],
        'h' => [4, 4, 7, 5, 5],
        'i' => [2, 0, 2, 2, 2],
        'j' => [1, 0, 1, 5, 7],
        'k' => [4, 5, 6, 5, 5],
        'l' => [6, 2, 2, 2, 7],
        'm' => [0, 7, 7, 5, 5],
        'n' => [0, 6, 5, 5, 5],
        'o' => [0, 7, 5, 5, 7],
        'p' => [0, 7, 5, 7, 4],
        'q' => [0, 3, 5, 3, 1],
        'r' => [0, 5, 6, 4, 4],
        's' => [0, 3, 6, 1, 6],
        't' => [2, 7, 2, 2, 3],
        'u' => [0, 5, 5, 5, 7],
        'v' => [0, 5, 5, 5, 2],
        'w' => [0, 5, 5, 7, 7],
        'x' => [0, 5, 2, 5, 5],
        'y' => [0, 5, 7, 1, 7],
        'z' => [0, 7, 2, 4, 7],
        _ => return None,
    })
}

/// Pixels per glyph pixel in stamped labels.
const SCALE: usize = 2;
/// Padding around a stamped label's text (pixels).
const PAD: usize = 3;

/// Stamps `placed` into the `width` × `height` RGBA image: white text on a near-black tag just
/// up and right of each point (contrast 18:1 whatever the scene behind).
pub fn stamp(rgba: &mut [u8], width: usize, height: usize, placed: &[Placed<'_>]) {
    let mut put = |x: usize, y: usize, colour: [u8; 3]| {
        if x < width && y < height {
            let i = (y * width + x) * 4;
            if let Some(pixel) = rgba.get_mut(i..i + 4) {
                pixel.copy_from_slice(&[colour[0], colour[1], colour[2], 255]);
            }
        }
    };
    for p in placed {
        let chars: Vec<char> = p.label.text.chars().collect();
        let text_w = chars.len() * 4 * SCALE - SCALE;
        let (w, h) = (text_w + 2 * PAD, 5 * SCALE + 2 * PAD);
        let left = (p.at[0] + 6.0).clamp(0.0, width.saturating_sub(w) as f64) as usize;
        let top = (p.at[1] - 6.0 - h as f64).clamp(0.0, height.saturating_sub(h) as f64) as usize;
        for y in top..top + h {
            for x in left..left + w {
                put(x, y, [20, 20, 20]);
            }
        }
        for (k, c) in chars.iter().enumerate() {
            let Some(rows) = glyph(*c) else { continue };
            for (r, bits) in rows.iter().enumerate() {
                for col in 0..3 {
                    if bits & (4 >> col) != 0 {
                        for dy in 0..SCALE {
                            for dx in 0..SCALE {
                                let x = left + PAD + (k * 4 + col) * SCALE + dx;
                                put(x, top + PAD + r * SCALE + dy, [255, 255, 255]);
                            }
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene_with(labels: Vec<SceneLabel>) -> Scene {
        Scene { labels, ..Scene::default() }
    }

    #[test]
    fn labels_land_where_their_points_project_and_short_axes_are_left_out() {
        // An orthographic-like identity camera: clip = world.
        let m = Matrix4::identity();
        let label = |at: [f64; 3], kind| SceneLabel { at: Point3::from(at), text: "J4".into(), kind };
        let scene = scene_with(vec![
            label([0.0, 0.0, 0.0], LabelKind::PatternJoint),
            label([0.5, 0.0, 0.0], LabelKind::Axis { from: Point3::new(0.0, 0.0, 0.0) }),
            label([0.01, 0.0, 0.0], LabelKind::Axis { from: Point3::new(0.0, 0.0, 0.0) }),
            label([3.0, 0.0, 0.0], LabelKind::LitJoint),
        ]);
        let placed = place(&scene, &m, 200.0, 100.0);
        assert_eq!(placed.len(), 2, "the short axis and the point off the image are left out");
        assert_eq!(placed[0].at, [100.0, 50.0]);
        assert_eq!(placed[1].at, [150.0, 50.0]);
    }

    #[test]
    fn a_stamp_writes_white_text_on_a_dark_tag() {
        let label = SceneLabel { at: Point3::origin(), text: "q4".into(), kind: LabelKind::PatternJoint };
        let placed = [Placed { label: &label, at: [20.0, 40.0] }];
        let (w, h) = (60, 50);
        let mut rgba = vec![200u8; w * h * 4];
        stamp(&mut rgba, w, h, &placed);
        let count = |c: [u8; 3]| rgba.chunks(4).filter(|p| p[..3] == c).count();
        // "q4": 7 + 9 lit glyph pixels, each SCALE² image pixels.
        assert_eq!(count([255, 255, 255]), 16 * SCALE * SCALE);
        let tag = (7 * SCALE + 2 * PAD) * (5 * SCALE + 2 * PAD);
        assert_eq!(count([20, 20, 20]) + count([255, 255, 255]), tag);
        for c in "abcdefghijklmnopqrstuvwxyz_ABC 1234567890".chars().filter(|c| *c != ' ') {
            assert!(glyph(c).is_some(), "{c}");
        }
    }
}
