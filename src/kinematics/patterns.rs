//! The seed note's geometric singularity patterns among joint axes (collinear revolute axes,
//! parallel coplanar axes, four axes through one point, four parallel axes), and the geometry
//! they take: distances between lines, the least-squares common point of lines.
//!
//! The tolerance is always an argument: it bounds `|a × b|` for unit axis directions and
//! distances between axes in metres.

use std::collections::BTreeSet;

use nalgebra::{Matrix3, Vector3};

use super::chain::JointKind;
use super::forward::JointAxis;
use super::symmetric3::jacobi_eigen3;

/// The note's singularity patterns (plus four parallel axes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PatternKind {
    /// Two (or more) revolute axes on one line.
    CollinearRevolute,
    /// Three (or more) parallel revolute axes in one plane.
    ParallelCoplanar,
    /// Four (or more) revolute axes through one point.
    FourIntersecting,
    /// Four (or more) parallel revolute axes.
    FourParallel,
}

impl PatternKind {
    /// `collinear-revolute`, `parallel-coplanar`, `four-intersecting`, `four-parallel`.
    pub fn name(self) -> &'static str {
        match self {
            PatternKind::CollinearRevolute => "collinear-revolute",
            PatternKind::ParallelCoplanar => "parallel-coplanar",
            PatternKind::FourIntersecting => "four-intersecting",
            PatternKind::FourParallel => "four-parallel",
        }
    }
}

/// A detected pattern and the (physical, zero-based) joints taking part.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SingularityPattern {
    /// Which pattern.
    pub kind: PatternKind,
    /// Indices into [`Chain::joints`], ascending.
    pub joints: Vec<usize>,
}

/// `|v| ≤ tol`, without the square root.
#[inline]
fn within(v: &Vector3<f64>, tol: f64) -> bool {
    v.norm_squared() <= tol * tol
}

fn parallel(a: &JointAxis, b: &JointAxis, tol: f64) -> bool {
    within(&a.direction.cross(&b.direction), tol)
}

/// Whether `point` lies within `tol` of the line.
fn near_line(point: &Vector3<f64>, line: &JointAxis, tol: f64) -> bool {
    within(&(point - line.point).cross(&line.direction), tol)
}

fn collinear(a: &JointAxis, b: &JointAxis, tol: f64) -> bool {
    parallel(a, b, tol) && near_line(&b.point, a, tol)
}

/// Whether two lines come within `limit` of each other: the distance of either's point from
/// the other (what it is for parallel lines, and what keeps nearly parallel ones, whose common
/// normal is rounding noise, from reading farther apart than they are), or along the common
/// normal `n = a × b`, `|(p_b − p_a) · n| ≤ limit |n|`.
fn lines_within(a: &JointAxis, b: &JointAxis, limit: f64) -> bool {
    if near_line(&b.point, a, limit) || near_line(&a.point, b, limit) {
        return true;
    }
    let normal = a.direction.cross(&b.direction);
    let along = (b.point - a.point).dot(&normal);
    normal != Vector3::zeros() && along * along <= limit * limit * normal.norm_squared()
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

/// Detects the seed note's patterns among the revolute axes (prismatic axes take no part).
///
/// Each pattern is reported once with all joints that satisfy it (maximal sets). A parallel
/// triple that contains a collinear pair is left to the collinear pattern that explains it.
pub fn detect_patterns(axes: &[JointAxis], tol: f64) -> Vec<SingularityPattern> {
    let revolute: Vec<usize> = (0..axes.len()).filter(|&i| axes[i].kind == JointKind::Revolute).collect();
    let mut found: BTreeSet<SingularityPattern> = BTreeSet::new();
    let add = |found: &mut BTreeSet<SingularityPattern>, kind, mut joints: Vec<usize>| {
        joints.sort_unstable();
        found.insert(SingularityPattern { kind, joints });
    };

    // Collinear axes: each maximal set once (a pair already inside a set found adds nothing).
    let mut collinear_sets: Vec<Vec<usize>> = Vec::new();
    for (ai, &i) in revolute.iter().enumerate() {
        for &j in &revolute[ai + 1..] {
            if collinear_sets.iter().any(|set| set.contains(&i) && set.contains(&j)) {
                continue;
            }
            if collinear(&axes[i], &axes[j], tol) {
                let set: Vec<usize> =
                    revolute.iter().copied().filter(|&k| collinear(&axes[i], &axes[k], tol)).collect();
                collinear_sets.push(set.clone());
                add(&mut found, PatternKind::CollinearRevolute, set);
            }
        }
    }

    // Parallel classes.
    let mut classes: Vec<Vec<usize>> = Vec::new();
    for &i in &revolute {
        match classes.iter_mut().find(|c| parallel(&axes[c[0]], &axes[i], tol)) {
            Some(class) => class.push(i),
            None => classes.push(vec![i]),
        }
    }
    for class in &classes {
        if class.len() >= 4 {
            add(&mut found, PatternKind::FourParallel, class.clone());
        }
        let d = axes[class[0]].direction;
        // Points projected onto the plane normal to the common direction: coplanar parallel
        // lines project onto one straight line. Each pair of distinct projections spans one
        // such line; a pair inside a set already found spans that set's line again and is
        // skipped (a class of 200 coplanar axes is one set, found once, not 200⁴ tests).
        let flat = |k: usize| {
            let p = axes[k].point;
            p - d * d.dot(&p)
        };
        let mut coplanar_sets: Vec<Vec<bool>> = Vec::new();
        for (x, &a) in class.iter().enumerate() {
            for (y, &b) in class.iter().enumerate().skip(x + 1) {
                let e = flat(b) - flat(a);
                if within(&e, tol) || coplanar_sets.iter().any(|set| set[x] && set[y]) {
                    continue; // a collinear pair, or a line already found
                }
                let e = e.normalize();
                let in_plane: Vec<bool> = class.iter().map(|&k| within(&(flat(k) - flat(a)).cross(&e), tol)).collect();
                // A third axis in that plane, apart from both (a collinear pair is not three).
                let third = class.iter().zip(&in_plane).any(|(&c, &inside)| {
                    inside && !within(&(flat(c) - flat(a)), tol) && !within(&(flat(c) - flat(b)), tol)
                });
                if third {
                    let set = class.iter().zip(&in_plane).filter(|(_, inside)| **inside).map(|(&k, _)| k).collect();
                    add(&mut found, PatternKind::ParallelCoplanar, set);
                    coplanar_sets.push(in_plane);
                }
            }
        }
    }

    // Four axes through one point. Identical lines (collinear axes) are taken once, with their
    // count; every point where two distinct lines cross is a candidate, and its set is all the
    // axes through it (the point refined to their least-squares common point); a pair inside a
    // set found already crosses at that set's point and is skipped. A line held by four or
    // more axes is a set by itself. Quadratic in the distinct lines, where trying every
    // quadruple was quartic in the axes (a 200-joint chain: seconds).
    let n = revolute.len();
    let line = |k: usize| &axes[revolute[k]];
    let mut same_as: Vec<usize> = (0..n).collect();
    for k in 0..n {
        if let Some(r) = (0..k).find(|&r| same_as[r] == r && collinear(line(r), line(k), tol)) {
            same_as[k] = r;
        }
    }
    let distinct: Vec<usize> = (0..n).filter(|&k| same_as[k] == k).collect();
    let mut sets: Vec<Vec<bool>> = Vec::new();
    // The sets of more than two lines already refined: the refinement depends on the set alone,
    // so a set met again (three axes through a shoulder: one for each of their three pairs)
    // would give the same point and the same result.
    let mut refined: Vec<Vec<bool>> = Vec::new();
    let mut through_point = |x: Vector3<f64>, sets: &mut Vec<Vec<bool>>, found: &mut BTreeSet<SingularityPattern>| {
        let near = |x: &Vector3<f64>| -> Vec<bool> { (0..n).map(|k| near_line(x, line(k), tol)).collect() };
        let mut through = near(&x);
        // Two lines only: their common point is `x` itself (the same computation), no refinement.
        if through.iter().filter(|t| **t).count() > 2 {
            if refined.contains(&through) {
                return;
            }
            refined.push(through.clone());
            let members: Vec<&JointAxis> = (0..n).filter(|&k| through[k]).map(line).collect();
            if let Some(refined) = common_point(&members, tol) {
                through = near(&refined);
            }
        }
        if through.iter().filter(|t| **t).count() >= 4 {
            add(found, PatternKind::FourIntersecting, (0..n).filter(|&k| through[k]).map(|k| revolute[k]).collect());
            sets.push(through);
        }
    };
    for &r in &distinct {
        if (0..n).filter(|&k| same_as[k] == r).count() < 4 {
            continue;
        }
        let copies: Vec<&JointAxis> = (0..n).filter(|&k| same_as[k] == r).map(line).collect();
        if let Some(x) = common_point(&copies, tol) {
            through_point(x, &mut sets, &mut found);
        }
    }
    for (i, &a) in distinct.iter().enumerate() {
        for &b in &distinct[i + 1..] {
            if parallel(line(a), line(b), tol)
                || !lines_within(line(a), line(b), 2.0 * tol)
                || sets.iter().any(|set| set[a] && set[b])
            {
                continue;
            }
            if let Some(x) = common_point(&[line(a), line(b)], tol) {
                through_point(x, &mut sets, &mut found);
            }
        }
    }
    found.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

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
