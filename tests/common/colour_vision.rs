//! Colour-vision simulation for the snapshot checks: Machado, Oliveira and Fernandes (2009),
//! "A physiologically-based model for simulation of color vision deficiency", severity 1.0
//! matrices, applied in linear RGB; distances as CIE76 ΔE in CIELAB (D65).

/// Who looks at the picture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Vision {
    Normal,
    Protanopia,
    Deuteranopia,
    Tritanopia,
}

impl Vision {
    pub const ALL: [Vision; 4] = [Vision::Normal, Vision::Protanopia, Vision::Deuteranopia, Vision::Tritanopia];

    fn matrix(self) -> [[f64; 3]; 3] {
        match self {
            Vision::Normal => [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            Vision::Protanopia => {
                [[0.152286, 1.052583, -0.204868], [0.114503, 0.786281, 0.099216], [-0.003882, -0.048116, 1.051998]]
            }
            Vision::Deuteranopia => {
                [[0.367322, 0.860646, -0.227968], [0.280085, 0.672501, 0.047413], [-0.011820, 0.042940, 0.968881]]
            }
            Vision::Tritanopia => {
                [[1.255528, -0.076749, -0.178779], [-0.078411, 0.930809, 0.147602], [0.004733, 0.691367, 0.303900]]
            }
        }
    }
}

fn to_linear(v: u8) -> f64 {
    let v = f64::from(v) / 255.0;
    if v <= 0.04045 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) }
}

/// CIELAB of an sRGB pixel as `vision` sees it.
pub fn lab(rgb: [u8; 3], vision: Vision) -> [f64; 3] {
    let lin = rgb.map(to_linear);
    let m = vision.matrix();
    let s: Vec<f64> = (0..3).map(|r| (0..3).map(|c| m[r][c] * lin[c]).sum::<f64>().clamp(0.0, 1.0)).collect();
    let x = 0.4124 * s[0] + 0.3576 * s[1] + 0.1805 * s[2];
    let y = 0.2126 * s[0] + 0.7152 * s[1] + 0.0722 * s[2];
    let z = 0.0193 * s[0] + 0.1192 * s[1] + 0.9505 * s[2];
    let f = |t: f64| if t > 0.008856 { t.cbrt() } else { 7.787 * t + 16.0 / 116.0 };
    let (fx, fy, fz) = (f(x / 0.95047), f(y), f(z / 1.08883));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// CIE76 colour difference.
pub fn delta_e(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The pixel `i` of an RGBA image.
pub fn pixel(rgba: &[u8], i: usize) -> [u8; 3] {
    [rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2]]
}

/// The pixels where two images of the same size differ (any channel by more than 8).
pub fn differing(a: &[u8], b: &[u8]) -> Vec<usize> {
    (0..a.len() / 4).filter(|&i| pixel(a, i).iter().zip(pixel(b, i)).any(|(x, y)| x.abs_diff(y) > 8)).collect()
}

/// The mean CIELAB of `pixels` of `rgba` as `vision` sees them.
pub fn mean_lab(rgba: &[u8], pixels: &[usize], vision: Vision) -> [f64; 3] {
    let mut sum = [0.0; 3];
    for &i in pixels {
        let l = lab(pixel(rgba, i), vision);
        for k in 0..3 {
            sum[k] += l[k];
        }
    }
    sum.map(|s| s / pixels.len().max(1) as f64)
}
