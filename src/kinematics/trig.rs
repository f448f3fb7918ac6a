//! `sin` and `cos` of a joint angle together, inlined: the Jacobians and forward kinematics
//! take one per joint, and the C library's `sincos` (a call that cannot be inlined or
//! overlapped) was a third of a UR5 Jacobian's time.
//!
//! fdlibm's method (Sun Microsystems, 1993; also the C libraries' before 2010s rewrites): the
//! angle is reduced by multiples of π/2 with π/2 split in three parts (Cody–Waite), and the
//! remainder `r ∈ [−π/4, π/4]` goes through fdlibm's minimax polynomials of `__kernel_sin` and
//! `__kernel_cos`. Results are within 1 ulp of the exact values (the tests compare with the C
//! library's to 1 ulp over millions of angles). Angles beyond ±2²⁰·π/2 (no joint turns that
//! far) and non-finite ones take `f64::sin_cos`.

// The constants keep fdlibm's published digits (more than a double holds), so they can be
// checked against its source letter by letter.
#![allow(clippy::excessive_precision)]

/// Beyond this the three-part reduction loses bits: the C library's path.
const REDUCTION_LIMIT: f64 = 1_647_099.0; // 2²⁰ · π/2

/// `1.5 · 2⁵²`: `(y + TO_INTEGER) − TO_INTEGER` is `y` rounded to an integer for `|y| < 2⁵¹`.
const TO_INTEGER: f64 = 1.5 / f64::EPSILON;

/// π/2 in three parts of 33 bits each, so `n · PIO2_k` is exact for `n < 2²⁰`.
const PIO2_1: f64 = 1.570_796_326_734_125_614_17e+00;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
const PIO2_3T: f64 = 8.478_427_660_368_899_569_97e-32;

const S1: f64 = -1.666_666_666_666_663_243_48e-01;
const S2: f64 = 8.333_333_333_322_489_461_24e-03;
const S3: f64 = -1.984_126_982_985_794_931_34e-04;
const S4: f64 = 2.755_731_370_707_006_767_89e-06;
const S5: f64 = -2.505_076_025_340_686_341_95e-08;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-02;
const C2: f64 = -1.388_888_888_887_410_957_49e-03;
const C3: f64 = 2.480_158_728_947_672_941_78e-05;
const C4: f64 = -2.755_731_435_139_066_330_35e-07;
const C5: f64 = 2.087_572_321_298_174_827_90e-09;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// `(sin x, cos x)`.
///
/// ```
/// use jaclab::kinematics::trig::sin_cos;
/// let (s, c) = sin_cos(0.5);
/// assert!((s - 0.5f64.sin()).abs() <= f64::EPSILON * 0.5 && (c - 0.5f64.cos()).abs() <= f64::EPSILON);
/// assert_eq!(sin_cos(0.0), (0.0, 1.0));
/// ```
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= REDUCTION_LIMIT {
        return x.sin_cos();
    }
    if x.abs() <= std::f64::consts::FRAC_PI_4 {
        return (kernel_sin(x, 0.0), kernel_cos(x, 0.0));
    }
    // The nearest integer to x · 2/π by adding and taking away 1.5 · 2⁵² (the sum's rounding
    // drops the fraction; ties go to even, which reduces as well): `round` is a call to the C
    // library on baseline x86-64 (no SSE4.1), and it was a fiftieth of a Jacobian's time.
    let n = (x * std::f64::consts::FRAC_2_PI + TO_INTEGER) - TO_INTEGER;
    // x − n π/2 as r + tail: fdlibm's rem_pio2 for medium arguments, its third round always
    // taken (each product is exact, each first subtraction too).
    let r1 = x - n * PIO2_1;
    let w2 = n * PIO2_2;
    let r2 = r1 - w2;
    let w3 = n * PIO2_3;
    let r3 = r2 - w3;
    let w = n * PIO2_3T - ((r2 - r3) - w3);
    let r = r3 - w;
    let tail = (r3 - r) - w;
    let (s, c) = (kernel_sin(r, tail), kernel_cos(r, tail));
    match (n as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// sin(x + y) for |x| ≤ π/4, |y| ≪ ulp(x) (fdlibm `__kernel_sin`).
#[inline]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let v = z * x;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// cos(x + y) for |x| ≤ π/4 (fdlibm `__kernel_cos`).
#[inline]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        let scale = a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
        (a - b).abs() / (scale * f64::EPSILON)
    }

    #[test]
    fn within_one_ulp_of_the_c_library() {
        let mut state = 12345u64;
        let mut worst = (0.0f64, 0.0f64);
        for i in 0..2_000_000 {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            // Joint angles (±4π), then wider turns, then tiny ones.
            let x = match i % 4 {
                0 | 1 => (u - 0.5) * 8.0 * std::f64::consts::PI,
                2 => (u - 0.5) * 2e5,
                _ => (u - 0.5) * 1e-3,
            };
            let (s, c) = sin_cos(x);
            let (es, ec) = x.sin_cos();
            // Near a zero of sin or cos, compare absolutely (relative ulps blow up there).
            let ds = if es.abs() < 1e-3 { (s - es).abs() / f64::EPSILON } else { ulps(s, es) };
            let dc = if ec.abs() < 1e-3 { (c - ec).abs() / f64::EPSILON } else { ulps(c, ec) };
            worst = (worst.0.max(ds), worst.1.max(dc));
            assert!(ds <= 1.0 && dc <= 1.0, "x = {x:e}: sin {s:e} vs {es:e}, cos {c:e} vs {ec:e}");
        }
        assert!(worst.0 > 0.0 || worst.1 > 0.0, "compared at all: {worst:?}");
    }

    #[test]
    fn ties_of_the_reduction_round_either_way_within_one_ulp() {
        // Angles whose x · 2/π is exactly k + ½: the add-and-take-away rounding goes to the even
        // k (`f64::round` would go away from zero), so r lands at ±π/4, still within the
        // kernels' range.
        let mut ties = 0;
        for k in 1..2000i32 {
            let half = f64::from(k) + 0.5;
            let near = (half / std::f64::consts::FRAC_2_PI).to_bits();
            for bits in near - 3..=near + 3 {
                let x = f64::from_bits(bits);
                if x * std::f64::consts::FRAC_2_PI != half {
                    continue;
                }
                ties += 1;
                for x in [x, -x] {
                    let ((s, c), (es, ec)) = (sin_cos(x), x.sin_cos());
                    assert!(ulps(s, es) <= 1.0 && ulps(c, ec) <= 1.0, "x = {x:e}: {s:e} {es:e}, {c:e} {ec:e}");
                }
            }
        }
        assert!(ties > 100, "found {ties} ties");
    }

    #[test]
    fn exact_where_the_values_are_exact_and_the_c_library_beyond() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin_cos(-0.0).0.to_bits(), (-0.0f64).to_bits());
        for x in [std::f64::consts::FRAC_PI_2, std::f64::consts::PI, -std::f64::consts::FRAC_PI_2, 1e-300] {
            let (s, c) = sin_cos(x);
            let (es, ec) = x.sin_cos();
            assert!((s - es).abs() <= f64::EPSILON * es.abs().max(1e-16) && (c - ec).abs() <= 1e-16, "{x}");
        }
        for x in [1e7, -3e9, f64::INFINITY, f64::NAN] {
            let (s, c) = sin_cos(x);
            let (es, ec) = x.sin_cos();
            assert!(s.to_bits() == es.to_bits() && c.to_bits() == ec.to_bits() || (s.is_nan() && es.is_nan()));
        }
    }
}
