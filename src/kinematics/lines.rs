//! Lines in space, as joint axes are: whether two are parallel, collinear or within a
//! distance of each other, and the least-squares common point of several (the centre of a
//! wrist, the point four axes pass through).
//!
//! The tolerance is always an argument: it bounds `|a × b|` for unit directions and distances
//! in metres.

use nalgebra::{Matrix3, Vector3};

use super::forward::JointAxis;
use super::symmetric3::jacobi_eigen3;

/// `|v| ≤ tol`, without the square root.
#[inline]
pub(super) fn within(v: &Vector3<f64>, tol: f64) -> bool {
    v.norm_squared() <= tol * tol
}

pub(super) fn parallel(a: &JointAxis, b: &JointAxis, tol: f64) -> bool {
    within(&a.direction.cross(&b.direction), tol)
}

/// Whether `point` lies within `tol` of the line.
pub(super) fn near_line(point: &Vector3<f64>, line: &JointAxis, tol: f64) -> bool {
    within(&(point - line.point).cross(&line.direction), tol)
}

pub(super) fn collinear(a: &JointAxis, b: &JointAxis, tol: f64) -> bool {
    parallel(a, b, tol) && near_line(&b.point, a, tol)
}

/// Whether two lines come within `limit` of each other: the distance of either's point from
/// the other (what it is for parallel lines, and what keeps nearly parallel ones, whose common
/// normal is rounding noise, from reading farther apart than they are), or along the common
/// normal `n = a × b`, `|(p_b − p_a) · n| ≤ limit |n|`.
pub(super) fn lines_within(a: &JointAxis, b: &JointAxis, limit: f64) -> bool {
    if near_line(&b.point, a, limit) || near_line(&a.point, b, limit) {
        return true;
    }
    let normal = a.direction.cross(&b.direction);
    let along = (b.point - a.point).dot(&normal);
    normal != Vector3::zeros() && along * along <= limit * limit * normal.norm_squared()
}

/// `|a × b|²` below which [`parallel_and_may_meet`] does not try to tell two lines apart: an
/// angle of about 1e-3 rad.
const NEARLY_PARALLEL: f64 = 1e-6;

/// [`parallel`]`(a, b, tol)` and whether the two lines *may meet*: both pass within `tol` of
/// one point as [`near_line`] computes it. The second is `false` only where no point can be
/// (rounding included), so a test that needs such a point can skip the pair. It is `true`
/// (the lines are not told apart) for parallel and nearly parallel lines
/// (`|a × b|² < 1e-6`), for directions not of unit length to 1e-12, for a tolerance outside
/// `[1e-150, 1e150]` (where squares underflow or overflow) and wherever a value is not
/// finite.
///
/// Why `false` is safe, for unit directions at an angle `θ` with `sin θ ≥ 1e-3`, offset
/// `Δ = p_b − p_a`: where `near_line(x, ·, tol)` holds for both, each true distance `r` is at
/// most `tol (1 + 2ε) + 6ε |x − p|`, and `x` lies within `2r / sin θ + r` of each line's
/// closest point, which lies within `|Δ| / sin θ` of its `p`: the lines are at most
/// `2 tol + 3·10⁻¹² |Δ| + 6·10⁻¹² tol` apart. The computed common-normal distance
/// `|Δ · (a × b)| / |a × b|` is the true one to `5.4·10⁻¹² |Δ|` (the cross and dot products
/// off by `24ε |Δ|`, divided by at least 1e-3). The limit below is
/// `2 tol (1 + 10⁻⁹) + 10⁻¹⁰ (|Δ|₁ + tol)`, over ten times those errors.
#[inline]
pub(super) fn parallel_and_may_meet(a: &JointAxis, b: &JointAxis, tol: f64) -> (bool, bool) {
    // One cross product for both (`parallel` is `within` of the same one).
    let normal = a.direction.cross(&b.direction);
    (within(&normal, tol), normal_may_meet(a, b, &normal, tol))
}

/// The tolerances [`parallel_and_may_meet`] tells lines apart at: their squares and those of
/// the distances it compares are normal numbers.
const TELLING_TOLERANCES: std::ops::RangeInclusive<f64> = 1e-150..=1e150;

/// Whether the lines may meet ([`parallel_and_may_meet`]), given `normal = a × b`.
#[inline]
fn normal_may_meet(a: &JointAxis, b: &JointAxis, normal: &Vector3<f64>, tol: f64) -> bool {
    let squared = normal.norm_squared();
    let unit = |d: &Vector3<f64>| (d.norm_squared() - 1.0).abs() <= 1e-12;
    // A NaN fails every comparison here, so it leaves the lines not told apart.
    let told_apart =
        squared >= NEARLY_PARALLEL && TELLING_TOLERANCES.contains(&tol) && unit(&a.direction) && unit(&b.direction);
    if !told_apart {
        return true;
    }
    let offset = b.point - a.point;
    let along = offset.dot(normal);
    let limit = 2.0 * tol * (1.0 + 1e-9) + 1e-10 * (offset.abs().sum() + tol);
    // Told apart only by a comparison that holds (false for a NaN).
    let apart = along * along > limit * limit * squared;
    !apart
}

/// The least-squares common point of some lines, if every line passes within `tol` of it:
/// the minimum-norm solution of `Σ (I − d dᵀ) x = Σ (I − d dᵀ) p`, eigenvalues at most `tol`
/// counted as zero (parallel lines leave their direction free).
///
/// For two lines the eigenvectors are known in closed form (`pair_eigen`), which is most of the
/// calls (every crossing pair of the four-axes test). For three or more, a point within `tol`
/// of every line needs every pair of them within `2 tol` of each other, which most sets fail
/// at once (a wrist that is not spherical). Otherwise, where `det A` shows every eigenvalue
/// above the tolerance, the minimum-norm solution is `A⁻¹ b` itself, taken by the adjugate.
/// The rest (lines so close to parallel that a direction is free) take
/// [`jacobi_eigen3`].
pub(super) fn common_point(lines: &[&JointAxis], tol: f64) -> Option<Vector3<f64>> {
    let mut b = Vector3::zeros();
    for line in lines {
        b += line.point - line.direction * line.direction.dot(&line.point);
    }
    let x = match lines {
        [first, second] => minimum_norm(pair_eigen(&first.direction, &second.direction)?, &b, tol),
        _ => {
            for (i, first) in lines.iter().enumerate() {
                if lines[i + 1..].iter().any(|second| !lines_within(first, second, 2.0 * tol)) {
                    return None;
                }
            }
            let mut a = Matrix3::zeros();
            for line in lines {
                a += Matrix3::identity() - line.direction * line.direction.transpose();
            }
            match solve_well_determined(&a, &b, lines.len(), tol) {
                Some(x) => x,
                None => minimum_norm(jacobi_eigen3(&a)?, &b, tol),
            }
        }
    };
    lines.iter().all(|line| near_line(&x, line, tol)).then_some(x)
}

/// The minimum-norm solution of `A x = b` from `A`'s eigen-decomposition, eigenvalues at most
/// `tol` counted as zero.
fn minimum_norm((values, vectors): (Vector3<f64>, Matrix3<f64>), b: &Vector3<f64>, tol: f64) -> Vector3<f64> {
    let mut x = Vector3::zeros();
    for i in 0..3 {
        if values[i] > tol {
            let v = vectors.column(i);
            x += v * (v.dot(b) / values[i]);
        }
    }
    x
}

/// `A⁻¹ b` for the normal matrix `A = Σ (I − d dᵀ)` of `count` lines of unit directions, where
/// its determinant proves every eigenvalue above `tol`: the eigenvalues lie in `[0, count]`
/// and sum to `2 count` (the trace), so the two larger multiply to at most `count²` and the
/// smallest is at least `det A / count²`. `None` where that bound does not clear twice `tol`.
fn solve_well_determined(a: &Matrix3<f64>, b: &Vector3<f64>, count: usize, tol: f64) -> Option<Vector3<f64>> {
    let cofactor = |r: usize, c: usize| {
        let (r0, r1) = ((r + 1) % 3, (r + 2) % 3);
        let (c0, c1) = ((c + 1) % 3, (c + 2) % 3);
        a[(r0, c0)] * a[(r1, c1)] - a[(r0, c1)] * a[(r1, c0)]
    };
    let cofactors = Matrix3::from_fn(cofactor);
    let det = a[(0, 0)] * cofactors[(0, 0)] + a[(0, 1)] * cofactors[(0, 1)] + a[(0, 2)] * cofactors[(0, 2)];
    let count2 = (count * count) as f64;
    if !(det.is_finite() && det > 2.0 * tol * count2) {
        return None;
    }
    // A is symmetric, so its adjugate is the cofactor matrix (transposed or not).
    Some(cofactors.transpose() * b / det)
}

/// The eigen-decomposition of `2 I − d₁d₁ᵀ − d₂d₂ᵀ` (two lines' normal equations) for unit
/// `d₁`, `d₂`: with `d₂` turned so that `c = d₁·d₂ ≥ 0` (a line has no orientation), the
/// eigenvalue `1 − c = |d₁ − d₂|²/2` along `d₁ + d₂`, and `2` and `1 + c` on the plane normal
/// to it (along `n = d₁ × d₂` and `n × (d₁ + d₂)`; any basis of that plane when `n` vanishes,
/// where both values are 2). A non-finite direction gives `None`.
fn pair_eigen(d1: &Vector3<f64>, d2: &Vector3<f64>) -> Option<(Vector3<f64>, Matrix3<f64>)> {
    if !(d1.iter().chain(d2.iter()).all(|x| x.is_finite())) {
        return None;
    }
    let d2 = if d1.dot(d2) < 0.0 { -d2 } else { *d2 };
    let small = 0.5 * (d1 - d2).norm_squared();
    let along = (d1 + d2).normalize();
    let normal = d1.cross(&d2);
    let length = normal.norm();
    let normal = if length > 0.0 {
        normal / length
    } else {
        // Any unit vector normal to `along`: cross it with the axis it is farthest from.
        let k = along.iamin();
        along.cross(&Vector3::ith(k, 1.0)).normalize()
    };
    let third = normal.cross(&along);
    Some((Vector3::new(small, 2.0, 2.0 - small), Matrix3::from_columns(&[along, normal, third])))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::chain::JointKind;

    /// The closed form diagonalises two lines' normal matrix, as Jacobi does, for crossing,
    /// nearly parallel, opposite and identical directions.
    #[test]
    fn pair_eigen_diagonalises_the_normal_matrix() {
        let directions = [
            (Vector3::new(1.0, 0.2, -0.3), Vector3::new(-0.4, 1.0, 0.5)),
            (Vector3::new(0.0, 0.0, 1.0), Vector3::new(1e-7, 0.0, 1.0)),
            (Vector3::new(0.3, -0.2, 0.9), Vector3::new(-0.3, 0.2, -0.9)),
            (Vector3::new(0.3, -0.2, 0.9), Vector3::new(0.3, -0.2, 0.9)),
            (Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0)),
        ];
        for (d1, d2) in directions {
            let (d1, d2) = (d1.normalize(), d2.normalize());
            let m = Matrix3::identity() * 2.0 - d1 * d1.transpose() - d2 * d2.transpose();
            let (values, vectors) = pair_eigen(&d1, &d2).unwrap();
            let rebuilt = vectors * Matrix3::from_diagonal(&values) * vectors.transpose();
            assert!((rebuilt - m).abs().max() < 1e-15, "{d1} {d2}: {rebuilt} vs {m}");
            assert!((vectors.transpose() * vectors - Matrix3::identity()).abs().max() < 1e-15);
            let (jacobi, _) = jacobi_eigen3(&m).unwrap();
            let (mut a, mut b) = (values.as_slice().to_vec(), jacobi.as_slice().to_vec());
            a.sort_by(f64::total_cmp);
            b.sort_by(f64::total_cmp);
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() < 1e-15, "{a:?} vs {b:?}");
            }
        }
        assert!(pair_eigen(&Vector3::new(f64::NAN, 0.0, 1.0), &Vector3::z()).is_none());
    }

    /// Two lines that pass within the tolerance of one point (their computed common point, or
    /// the point they were drawn through) always may meet (`parallel_and_may_meet`), whatever
    /// their angle (either side of the nearly parallel limit), how far their points lie from
    /// it, and the tolerance; crossing lines a few tolerances apart do not.
    #[test]
    fn may_meet_holds_for_every_pair_through_one_point() {
        let mut rng = crate::kinematics::sampling::Xorshift64::seeded(29);
        let unit = |rng: &mut crate::kinematics::sampling::Xorshift64| {
            Vector3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)).normalize()
        };
        let mut meeting = 0;
        for case in 0..20_000 {
            let tol = [1e-9, 1e-6, 1e-12][case % 3];
            let scale = [1.0, 100.0, 1e4][(case / 3) % 3];
            let centre = unit(&mut rng) * scale * rng.uniform(0.0, 1.0);
            let angle = 10f64.powf(rng.uniform(-5.0, 0.2));
            let d1 = unit(&mut rng);
            let d2 =
                nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(d1.cross(&unit(&mut rng))), angle)
                    * d1;
            let line = |rng: &mut crate::kinematics::sampling::Xorshift64, d: Vector3<f64>| {
                let miss = [0.0, 0.5, 0.99, 1.01][(rng.next_u64() % 4) as usize] * tol;
                let along = [0.0, 1.0, 1e3][(rng.next_u64() % 3) as usize] * rng.uniform(-1.0, 1.0);
                let normal = d.cross(&unit(rng)).normalize();
                JointAxis { kind: JointKind::Revolute, direction: d, point: centre + d * along + normal * miss }
            };
            let (a, b) = (line(&mut rng, d1), line(&mut rng, d2));
            let through_centre = near_line(&centre, &a, tol) && near_line(&centre, &b, tol);
            let through_common = common_point(&[&a, &b], tol).is_some();
            if through_centre || through_common {
                meeting += 1;
                assert!(parallel_and_may_meet(&a, &b, tol).1, "case {case}: {a:?} {b:?} at {angle:e} rad, tol {tol:e}");
            }
        }
        assert!(meeting > 10_000, "only {meeting} meeting pairs");
        let crossing = |gap: f64| {
            let a =
                JointAxis { kind: JointKind::Revolute, direction: Vector3::x(), point: Vector3::new(0.3, 0.0, 0.0) };
            let b =
                JointAxis { kind: JointKind::Revolute, direction: Vector3::y(), point: Vector3::new(0.0, 0.7, gap) };
            parallel_and_may_meet(&a, &b, 1e-9).1
        };
        assert!(crossing(2e-9) && crossing(-2e-9) && !crossing(3e-9) && !crossing(1e-3));
        // Not told apart: a NaN, a direction not of unit length, a tolerance whose square is not
        // a normal number.
        let nan =
            JointAxis { kind: JointKind::Revolute, direction: Vector3::x(), point: Vector3::new(f64::NAN, 0.0, 0.0) };
        let far = JointAxis { kind: JointKind::Revolute, direction: Vector3::z(), point: Vector3::new(0.0, 1.0, 0.0) };
        assert!(parallel_and_may_meet(&nan, &far, 1e-9).1);
        let unit = JointAxis { point: Vector3::zeros(), ..nan };
        let short = JointAxis { direction: Vector3::x() * 0.5, ..unit };
        assert!(!parallel_and_may_meet(&unit, &far, 1e-9).1 && parallel_and_may_meet(&short, &far, 1e-9).1);
        assert!(parallel_and_may_meet(&unit, &far, 1e-170).1 && parallel_and_may_meet(&far, &unit, 1e151).1);
    }

    #[test]
    fn common_point_of_lines_through_a_point_and_of_parallel_lines() {
        let centre = Vector3::new(0.3, -0.2, 0.7);
        let axis = |d: Vector3<f64>, offset: f64| JointAxis {
            kind: JointKind::Revolute,
            direction: d.normalize(),
            point: centre + d.normalize() * offset,
        };
        let lines =
            [axis(Vector3::x(), 1.0), axis(Vector3::new(0.0, 1.0, 1.0), -0.4), axis(Vector3::new(1.0, 2.0, -1.0), 2.0)];
        let x = common_point(&[&lines[0], &lines[1], &lines[2]], 1e-9).unwrap();
        assert!((x - centre).norm() < 1e-14, "{x}");
        // Two parallel lines 0.1 apart share no point; the same line twice shares all of it
        // (the minimum-norm point: the one nearest the origin).
        let apart = JointAxis { point: lines[0].point + Vector3::y() * 0.1, ..lines[0] };
        assert!(common_point(&[&lines[0], &apart], 1e-9).is_none());
        let x = common_point(&[&lines[0], &lines[0]], 1e-9).unwrap();
        assert!(x.x.abs() < 1e-15 && (x - Vector3::new(0.0, centre.y, centre.z)).norm() < 1e-15, "{x}");
    }
}
