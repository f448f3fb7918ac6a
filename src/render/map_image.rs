//! A manipulability map as a picture (CPU only): the cells in [`ColourScale`] colours with
//! `y` up, the singular curves in white, the pose's dashed crosshair, and a colour bar with its end
//! values. The CLI writes it as a PNG; the app draws the same cells as a texture.

use super::RenderedImage;
use super::colormap::ColourScale;
use crate::kinematics::joint_map::JointMap;

const MARGIN: usize = 12;
const BAR_WIDTH: usize = 18;
const LABEL_GAP: usize = 6;
const GLYPH_SCALE: usize = 2;
/// The crosshair's dash length (pixels).
const DASH: usize = 8;

/// Where the sample value `v` of `n` samples over `[lo, hi]` sits across the picture, 0 to 1:
/// at the centre of its cell, `(i + 0.5) / n` (the PNG and the app's map window both draw so).
pub fn cell_centre(v: f64, (lo, hi): (f64, f64), n: usize) -> f64 {
    let n = n as f64;
    ((v - lo) / (hi - lo) * (n - 1.0) + 0.5) / n
}

/// The inverse of [`cell_centre`]: the value under the fraction `f` of the picture, within
/// `[lo, hi]`.
pub fn value_at(f: f64, (lo, hi): (f64, f64), n: usize) -> f64 {
    let n = n as f64;
    lo + ((f * n - 0.5) / (n - 1.0)).clamp(0.0, 1.0) * (hi - lo)
}

/// A number as the bar shows it: 3 significant digits.
fn label(value: f64) -> String {
    if value.is_infinite() {
        return if value > 0.0 { "inf".to_owned() } else { "-inf".to_owned() };
    }
    if value != 0.0 && (value.abs() < 1e-2 || value.abs() >= 1e4) {
        format!("{value:.2e}")
    } else {
        format!("{value:.3}")
    }
}

struct Canvas {
    width: usize,
    height: usize,
    rgba: Vec<u8>,
}

impl Canvas {
    fn put(&mut self, x: i64, y: i64, colour: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            let i = (y as usize * self.width + x as usize) * 4;
            self.rgba[i..i + 4].copy_from_slice(&[colour[0], colour[1], colour[2], 255]);
        }
    }

    fn rect(&mut self, x: usize, y: usize, w: usize, h: usize, colour: [u8; 3]) {
        for yy in y..y + h {
            for xx in x..x + w {
                self.put(xx as i64, yy as i64, colour);
            }
        }
    }

    /// A line of `thickness` pixels from `a` to `b` (pixel coordinates).
    fn line(&mut self, a: [f64; 2], b: [f64; 2], thickness: i64, colour: [u8; 3]) {
        let steps = ((b[0] - a[0]).abs().max((b[1] - a[1]).abs()).ceil() as usize).max(1);
        for s in 0..=steps {
            let t = s as f64 / steps as f64;
            let (x, y) = (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t);
            for dy in 0..thickness {
                for dx in 0..thickness {
                    self.put(x.floor() as i64 + dx - thickness / 2, y.floor() as i64 + dy - thickness / 2, colour);
                }
            }
        }
    }

    /// A one-pixel line from `a` to `b` in dashes of [`DASH`] pixels with gaps of half that.
    fn dashed_line(&mut self, a: [f64; 2], b: [f64; 2], colour: [u8; 3]) {
        let steps = ((b[0] - a[0]).abs().max((b[1] - a[1]).abs()).ceil() as usize).max(1);
        for s in (0..=steps).filter(|s| s % (DASH + DASH / 2) < DASH) {
            let t = s as f64 / steps as f64;
            self.put((a[0] + (b[0] - a[0]) * t).floor() as i64, (a[1] + (b[1] - a[1]) * t).floor() as i64, colour);
        }
    }

    fn text(&mut self, x: usize, y: usize, text: &str, colour: [u8; 3]) {
        for (k, c) in text.chars().enumerate() {
            let Some(rows) = super::labels::glyph(c) else { continue };
            for (r, bits) in rows.iter().enumerate() {
                for col in 0..3 {
                    if bits & (4 >> col) != 0 {
                        let px = x + (k * 4 + col) * GLYPH_SCALE;
                        self.rect(px, y + r * GLYPH_SCALE, GLYPH_SCALE, GLYPH_SCALE, colour);
                    }
                }
            }
        }
    }
}

/// Draws `map` with `pixels_per_cell` pixels per cell (at least 1), and a crosshair at the
/// joint values `crosshair` if given.
pub fn map_image(map: &JointMap, pixels_per_cell: usize, crosshair: Option<[f64; 2]>) -> RenderedImage {
    let scale = ColourScale::spanning(map.spec.measure, &map.values);
    let (w, h) = (map.spec.width, map.spec.height);
    let s = pixels_per_cell.max(1);
    let (map_w, map_h) = (w * s, h * s);
    let labels = [label(scale.bright), label(scale.dark)];
    let label_width = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0) * 4 * GLYPH_SCALE;
    let width = MARGIN + map_w + MARGIN + BAR_WIDTH + LABEL_GAP + label_width + MARGIN;
    let height = MARGIN + map_h + MARGIN;
    let mut canvas = Canvas { width, height, rgba: vec![255; width * height * 4] };
    canvas.rect(0, 0, width, height, [24, 24, 28]);
    for iy in 0..h {
        for ix in 0..w {
            let colour = scale.colour(map.values[iy * w + ix]);
            // y up: the first row of values is the bottom of the picture.
            canvas.rect(MARGIN + ix * s, MARGIN + (h - 1 - iy) * s, s, s, colour);
        }
    }
    let (x0, x1) = (map.xs[0], map.xs[w - 1]);
    let (y0, y1) = (map.ys[0], map.ys[h - 1]);
    // Cell centres sit at the sample values; y up.
    let to_pixel = |p: [f64; 2]| {
        [
            MARGIN as f64 + cell_centre(p[0], (x0, x1), w) * map_w as f64,
            MARGIN as f64 + (1.0 - cell_centre(p[1], (y0, y1), h)) * map_h as f64,
        ]
    };
    let thickness = if s >= 2 { 2 } else { 1 };
    for curve in &map.singular_curves {
        for pair in curve.windows(2) {
            canvas.line(to_pixel(pair[0]), to_pixel(pair[1]), thickness, [255, 255, 255]);
        }
    }
    // The crosshair only where the pose lies on the map (a range may leave it out).
    let on_map = |c: &[f64; 2]| c[0] >= x0 && c[0] <= x1 && c[1] >= y0 && c[1] <= y1;
    if let Some(c) = crosshair.filter(on_map) {
        let p = to_pixel(c);
        let (left, right) = (MARGIN as f64, (MARGIN + map_w) as f64);
        let (top, bottom) = (MARGIN as f64, (MARGIN + map_h) as f64);
        // Dashed, so that it is told from the (solid) curves by its pattern as well as its hue.
        canvas.dashed_line([left, p[1]], [right - 1.0, p[1]], [255, 80, 80]);
        canvas.dashed_line([p[0], top], [p[0], bottom - 1.0], [255, 80, 80]);
    }
    // The colour bar: bright at the top.
    let bar_x = MARGIN + map_w + MARGIN;
    for row in 0..map_h {
        let t = 1.0 - row as f64 / (map_h - 1).max(1) as f64;
        canvas.rect(bar_x, MARGIN + row, BAR_WIDTH, 1, super::colormap::viridis(t));
    }
    let text_x = bar_x + BAR_WIDTH + LABEL_GAP;
    canvas.text(text_x, MARGIN, &labels[0], [230, 230, 230]);
    canvas.text(text_x, MARGIN + map_h - 5 * GLYPH_SCALE, &labels[1], [230, 230, 230]);
    RenderedImage { width: width as u32, height: height as u32, rgba: canvas.rgba, missing_meshes: Vec::new() }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::dexterity::Measure;
    use crate::kinematics::joint_map::MapSpec;
    use crate::robots::builtin;

    #[test]
    fn the_picture_has_the_map_the_curves_and_the_bar() {
        let Ok(arm) = builtin::planar2r(1.0, 1.0) else { panic!() };
        let spec = MapSpec {
            rows: crate::kinematics::RowSet::Linear,
            x_range: Some((-3.0, 3.0)),
            y_range: Some((-3.0, 3.0)),
            ..MapSpec::new(0, 1, 31, Measure::Manipulability)
        };
        let Ok(map) = arm.joint_map(&[0.0, 0.0], &spec) else { panic!() };
        let image = map_image(&map, 4, Some([0.0, 0.0]));
        assert_eq!(image.width as usize, MARGIN + 124 + MARGIN + BAR_WIDTH + LABEL_GAP + 5 * 8 + MARGIN);
        let pixel = |x: usize, y: usize| {
            let i = (y * image.width as usize + x) * 4;
            [image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]]
        };
        // q2 = ±3 is nearly singular (dark), q2 = ±π/2 is the most dexterous (bright).
        let row_of = |q2: f64| MARGIN + ((3.0 - q2) / 6.0 * 120.0) as usize + 2;
        let scale = ColourScale::spanning(Measure::Manipulability, &map.values);
        assert_eq!(pixel(MARGIN + 10, row_of(-2.99)), scale.colour(map.values[2]));
        let bright = pixel(MARGIN + 10, row_of(std::f64::consts::FRAC_PI_2));
        assert!(bright[0] > 200 && bright[1] > 200, "{bright:?}");
        // The crosshair at q = (0, 0) is red, in the middle column.
        assert_eq!(pixel(MARGIN + 62, MARGIN + 5), [255, 80, 80]);
        // Dashed: a gap after each DASH pixels.
        assert_ne!(pixel(MARGIN + 62, MARGIN + DASH + 1), [255, 80, 80]);
        // The bar's top is viridis' yellow.
        assert_eq!(pixel(MARGIN + 124 + MARGIN + 5, MARGIN), [0xfd, 0xe7, 0x25]);
        assert_eq!(label(0.0), "0.000");
        assert_eq!(label(1.5e-5), "1.50e-5");
        assert_eq!(label(f64::INFINITY), "inf");
        // Sample i sits at (i + 0.5) / n, and the inverse gives it back.
        assert_eq!(cell_centre(-3.0, (-3.0, 3.0), 31), 0.5 / 31.0);
        assert!((cell_centre(3.0, (-3.0, 3.0), 31) - 30.5 / 31.0).abs() < 1e-15);
        assert!((value_at(cell_centre(1.2, (-3.0, 3.0), 31), (-3.0, 3.0), 31) - 1.2).abs() < 1e-14);
        assert_eq!(value_at(0.0, (-3.0, 3.0), 31), -3.0);
    }
}
