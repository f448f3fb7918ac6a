//! The colour scale of the manipulability maps and the workspace cloud: viridis (van der Walt
//! and Smith, matplotlib, CC0), perceptually uniform and readable in grey and by people with
//! the common colour-vision deficiencies. Dark purple is the least dexterous end, yellow the
//! most, for every measure (the condition number's scale is reversed and logarithmic).
//!
//! Nine of viridis' published sRGB values, at `t = 0, 1/8, …, 1`, interpolated linearly.

use crate::kinematics::dexterity::Measure;

const VIRIDIS: [[u8; 3]; 9] = [
    [0x44, 0x01, 0x54],
    [0x47, 0x2d, 0x7b],
    [0x3b, 0x52, 0x8b],
    [0x2c, 0x72, 0x8e],
    [0x21, 0x91, 0x8c],
    [0x28, 0xae, 0x80],
    [0x5e, 0xc9, 0x62],
    [0xad, 0xdc, 0x30],
    [0xfd, 0xe7, 0x25],
];

/// Viridis at `t` in `[0, 1]` (clamped), sRGB.
pub fn viridis(t: f64) -> [u8; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) } * 8.0;
    let i = (t.floor() as usize).min(7);
    let f = t - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    std::array::from_fn(|c| (f64::from(a[c]) + (f64::from(b[c]) - f64::from(a[c])) * f).round() as u8)
}

/// How values of one measure map to `[0, 1]` (0: least dexterous, dark).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColourScale {
    /// The measure.
    pub measure: Measure,
    /// The value drawn darkest.
    pub dark: f64,
    /// The value drawn brightest.
    pub bright: f64,
}

impl ColourScale {
    /// The scale that spans `values` (non-finite ones ignored): `[0, max]` for manipulability
    /// and σ_min (zero is singular), `[min, max]` for log-manipulability, and for the condition
    /// number `[max, 1]` on a log scale (one is isotropic).
    pub fn spanning(measure: Measure, values: &[f64]) -> Self {
        let finite = values.iter().copied().filter(|v| v.is_finite());
        let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
        let (lo, hi) = if lo <= hi { (lo, hi) } else { (0.0, 1.0) };
        let (dark, bright) = match measure {
            Measure::Manipulability | Measure::SigmaMin => (0.0, hi.max(f64::MIN_POSITIVE)),
            Measure::LogManipulability => (lo, if hi > lo { hi } else { lo + 1.0 }),
            Measure::Condition => (hi.max(10.0), 1.0),
        };
        Self { measure, dark, bright }
    }

    /// The position of `value` on the scale, `0` (dark) to `1` (bright); NaN for NaN.
    pub fn position(&self, value: f64) -> f64 {
        if value.is_nan() {
            return f64::NAN;
        }
        let t = match self.measure {
            Measure::Condition => {
                if value.is_infinite() {
                    0.0
                } else {
                    (self.dark.log10() - value.max(1.0).log10()) / (self.dark.log10() - self.bright.log10())
                }
            }
            _ if value == f64::NEG_INFINITY => 0.0,
            _ => (value - self.dark) / (self.bright - self.dark),
        };
        t.clamp(0.0, 1.0)
    }

    /// The colour of `value` (sRGB); NaN (not computed yet) is mid grey.
    pub fn colour(&self, value: f64) -> [u8; 3] {
        let t = self.position(value);
        if t.is_nan() { [128, 128, 128] } else { viridis(t) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_runs_from_purple_to_yellow_with_rising_lightness() {
        assert_eq!(viridis(0.0), [0x44, 0x01, 0x54]);
        assert_eq!(viridis(1.0), [0xfd, 0xe7, 0x25]);
        assert_eq!(viridis(0.5), [0x21, 0x91, 0x8c]);
        assert_eq!(viridis(-1.0), viridis(0.0));
        // Relative luminance rises monotonically (a perceptual scale's first property).
        let luminance = |c: [u8; 3]| 0.2126 * f64::from(c[0]) + 0.7152 * f64::from(c[1]) + 0.0722 * f64::from(c[2]);
        let steps: Vec<f64> = (0..=100).map(|i| luminance(viridis(f64::from(i) / 100.0))).collect();
        assert!(steps.windows(2).all(|w| w[1] >= w[0]), "{steps:?}");
    }

    #[test]
    fn scales_put_singular_poses_at_the_dark_end() {
        let w = ColourScale::spanning(Measure::Manipulability, &[0.0, 0.02, 0.08, f64::NAN]);
        assert_eq!((w.dark, w.bright), (0.0, 0.08));
        assert_eq!(w.position(0.0), 0.0);
        assert_eq!(w.position(0.04), 0.5);
        assert!(w.position(f64::NAN).is_nan());
        assert_eq!(w.colour(f64::NAN), [128, 128, 128]);
        let k = ColourScale::spanning(Measure::Condition, &[1.0, 10.0, 1000.0, f64::INFINITY]);
        assert_eq!((k.dark, k.bright), (1000.0, 1.0));
        assert_eq!(k.position(f64::INFINITY), 0.0);
        assert_eq!(k.position(1.0), 1.0);
        assert!((k.position(10.0) - 2.0 / 3.0).abs() < 1e-15);
        let log = ColourScale::spanning(Measure::LogManipulability, &[-3.0, -1.0, f64::NEG_INFINITY]);
        assert_eq!(log.position(f64::NEG_INFINITY), 0.0);
        assert_eq!(log.position(-2.0), 0.5);
    }
}
