//! [`detect_patterns`]: the tests of [`super::patterns`] for a chain of at most [`MAX_AXES`]
//! revolute axes, with every set of axes a bit mask (bit `k` for the `k`-th revolute axis) and
//! every pairwise test (parallel, collinear) taken once, so no allocation unless a pattern is
//! found. Longer chains take [`detect_patterns_reference`]; the two give the same patterns for
//! the same axes (the same tests in the same order, except that the four-axes test skips the
//! axes that provably cannot be in one set: `tests` holds them to it, boundary cases and
//! extreme tolerances included).

use std::collections::BTreeSet;

use nalgebra::Vector3;

use super::chain::JointKind;
use super::forward::JointAxis;
use super::lines::{collinear, common_point, lines_within, near_line, parallel, parallel_and_may_meet, within};
use super::patterns::{PatternKind, SingularityPattern, detect_patterns_reference};

/// The most revolute axes the bit masks hold.
pub const MAX_AXES: usize = 64;

/// The axes `k` of a mask, ascending.
fn members(mut mask: u64) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (mask != 0).then(|| {
            let k = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            k
        })
    })
}

/// Whether `mask` holds `k`.
#[inline]
fn has(mask: u64, k: usize) -> bool {
    (mask >> k) & 1 == 1
}

/// The bits above `k`.
#[inline]
fn above(k: usize) -> u64 {
    u64::MAX.checked_shl(k as u32 + 1).unwrap_or(0)
}

/// Whether `mask` holds both `a` and `b`.
#[inline]
fn holds_both(mask: u64, a: usize, b: usize) -> bool {
    let both = (1u64 << a) | (1u64 << b);
    mask & both == both
}

/// A list of masks, the first [`MaskList::INLINE`] on the stack (a chain meets a few: the
/// sets found, the sets refined), the rest in a vector allocated only if they come.
struct MaskList {
    inline: [u64; MaskList::INLINE],
    len: usize,
    spill: Vec<u64>,
}

impl MaskList {
    const INLINE: usize = 16;

    fn new() -> MaskList {
        MaskList { inline: [0; MaskList::INLINE], len: 0, spill: Vec::new() }
    }

    fn push(&mut self, mask: u64) {
        if self.len < MaskList::INLINE {
            self.inline[self.len] = mask;
            self.len += 1;
        } else {
            self.spill.push(mask);
        }
    }

    fn iter(&self) -> impl Iterator<Item = u64> + '_ {
        self.inline[..self.len].iter().chain(&self.spill).copied()
    }

    fn contains(&self, mask: u64) -> bool {
        self.iter().any(|m| m == mask)
    }

    /// Whether a mask of the list holds both `a` and `b`.
    fn any_holds_both(&self, a: usize, b: usize) -> bool {
        self.iter().any(|m| holds_both(m, a, b))
    }
}

/// Detects the seed note's patterns among the revolute axes (prismatic axes take no part).
///
/// Each pattern is reported once with all joints that satisfy it (maximal sets). A parallel
/// triple that contains a collinear pair is left to the collinear pattern that explains it.
/// The result is [`detect_patterns_reference`]'s for any axes.
pub fn detect_patterns(axes: &[JointAxis], tol: f64) -> Vec<SingularityPattern> {
    let mut revolute = [0usize; MAX_AXES];
    let mut n = 0;
    for (i, axis) in axes.iter().enumerate() {
        if axis.kind == JointKind::Revolute {
            if n == MAX_AXES {
                return detect_patterns_reference(axes, tol);
            }
            revolute[n] = i;
            n += 1;
        }
    }
    let mut masks = Masks::new(axes, &revolute[..n], tol);
    masks.detect()
}

/// The revolute axes and their pairwise tests.
struct Masks<'a> {
    /// The chain's axes, revolute and prismatic.
    axes: &'a [JointAxis],
    /// Joint index of each revolute axis: revolute axis `k` is `axes[joints[k]]`.
    joints: &'a [usize],
    tol: f64,
    /// `parallel_to[a]` bit `b`: `parallel(a, b)` (symmetric: `|a × b|` is `|b × a|` exactly).
    parallel_to: [u64; MAX_AXES],
    /// `collinear_with[a]` bit `b`: `collinear(a, b)` (not symmetric: `b`'s point from `a`'s line).
    collinear_with: [u64; MAX_AXES],
    /// `meets[a]` bit `b` (`b ≠ a`): the lines may meet ([`parallel_and_may_meet`]), symmetric.
    meets: [u64; MAX_AXES],
    found: BTreeSet<SingularityPattern>,
}

impl<'a> Masks<'a> {
    /// The pairwise masks, filled in place (the arrays are 1.5 kB).
    fn new(axes: &'a [JointAxis], joints: &'a [usize], tol: f64) -> Masks<'a> {
        let n = joints.len();
        let mut masks = Masks {
            axes,
            joints,
            tol,
            parallel_to: [0; MAX_AXES],
            collinear_with: [0; MAX_AXES],
            meets: [0; MAX_AXES],
            found: BTreeSet::new(),
        };
        for a in 0..n {
            let line_a = masks.line(a);
            if parallel(line_a, line_a, tol) {
                masks.parallel_to[a] |= 1 << a;
            }
            for b in a + 1..n {
                let (is_parallel, may_meet) = parallel_and_may_meet(line_a, masks.line(b), tol);
                if is_parallel {
                    masks.parallel_to[a] |= 1 << b;
                    masks.parallel_to[b] |= 1 << a;
                }
                if may_meet {
                    masks.meets[a] |= 1 << b;
                    masks.meets[b] |= 1 << a;
                }
            }
        }
        for a in 0..n {
            let line_a = masks.line(a);
            for b in members(masks.parallel_to[a]) {
                // `collinear` is `parallel` and then the point's distance.
                if near_line(&masks.line(b).point, line_a, tol) {
                    masks.collinear_with[a] |= 1 << b;
                }
            }
            debug_assert!((0..n).all(|b| (has(masks.collinear_with[a], b)) == collinear(line_a, masks.line(b), tol)));
        }
        masks
    }

    /// Revolute axis `k`.
    #[inline]
    fn line(&self, k: usize) -> &'a JointAxis {
        &self.axes[self.joints[k]]
    }

    fn add(&mut self, kind: PatternKind, mask: u64) {
        let joints = members(mask).map(|k| self.joints[k]).collect();
        self.found.insert(SingularityPattern { kind, joints });
    }

    fn detect(&mut self) -> Vec<SingularityPattern> {
        self.collinear();
        self.parallel();
        self.intersecting();
        std::mem::take(&mut self.found).into_iter().collect()
    }

    /// Collinear axes: each maximal set once (a pair already inside a set found adds nothing).
    fn collinear(&mut self) {
        let n = self.joints.len();
        let mut sets = MaskList::new();
        for a in 0..n {
            for b in a + 1..n {
                if sets.any_holds_both(a, b) {
                    continue;
                }
                if has(self.collinear_with[a], b) {
                    let set = self.collinear_with[a];
                    sets.push(set);
                    self.add(PatternKind::CollinearRevolute, set);
                }
            }
        }
    }

    /// Parallel classes (each axis joins the first class whose first axis it is parallel to):
    /// four or more are a pattern, and three or more in one plane are.
    fn parallel(&mut self) {
        let n = self.joints.len();
        let mut unassigned = u64::MAX.checked_shr((MAX_AXES - n) as u32).unwrap_or(0);
        while unassigned != 0 {
            // Every axis before `first` is in a class already, whose first axis is not parallel
            // to `first`: so `first` starts a class, and the axes left that are parallel to it
            // join it (a non-finite axis, parallel to none, is a class alone).
            let first = unassigned.trailing_zeros() as usize;
            let class = (self.parallel_to[first] & unassigned) | 1 << first;
            unassigned &= !class;
            if class.count_ones() >= 4 {
                self.add(PatternKind::FourParallel, class);
            }
            // Two axes are never three in a plane.
            if class.count_ones() >= 3 {
                self.coplanar(first, class);
            }
        }
    }

    /// The parallel coplanar sets of one class: points projected onto the plane normal to the
    /// common direction lie on one straight line; each pair of distinct projections spans one
    /// such line, and a pair inside a set found already spans that set's line again.
    fn coplanar(&mut self, first: usize, class: u64) {
        let d = self.line(first).direction;
        let mut flat = [Vector3::zeros(); MAX_AXES];
        for k in members(class) {
            let p = self.line(k).point;
            flat[k] = p - d * d.dot(&p);
        }
        let mut sets = MaskList::new();
        for a in members(class) {
            for b in members(class & above(a)) {
                let e = flat[b] - flat[a];
                if within(&e, self.tol) || sets.any_holds_both(a, b) {
                    continue; // a collinear pair, or a line already found
                }
                let e = e.normalize();
                let mut in_plane = 0u64;
                for k in members(class) {
                    if within(&(flat[k] - flat[a]).cross(&e), self.tol) {
                        in_plane |= 1 << k;
                    }
                }
                // A third axis in that plane, apart from both (a collinear pair is not three).
                let third = members(in_plane)
                    .any(|c| !within(&(flat[c] - flat[a]), self.tol) && !within(&(flat[c] - flat[b]), self.tol));
                if third {
                    self.add(PatternKind::ParallelCoplanar, in_plane);
                    sets.push(in_plane);
                }
            }
        }
    }

    /// The axes within `tol` of `x`.
    fn near(&self, x: &Vector3<f64>) -> u64 {
        let mut near = 0u64;
        for k in 0..self.joints.len() {
            if near_line(x, self.line(k), self.tol) {
                near |= 1 << k;
            }
        }
        near
    }

    /// The common point of the lines of `mask`.
    fn common_point_of(&self, mask: u64) -> Option<Vector3<f64>> {
        let mut lines = [&JointAxis::PLACEHOLDER; MAX_AXES];
        let mut count = 0;
        for k in members(mask) {
            lines[count] = self.line(k);
            count += 1;
        }
        common_point(&lines[..count], self.tol)
    }

    /// Four axes through one point, as [`detect_patterns_reference`] finds them: identical
    /// lines taken once, every point where two distinct lines cross a candidate, its set all
    /// the axes through it (refined to their least-squares common point).
    ///
    /// The axes through any point pairwise may meet ([`parallel_and_may_meet`]), so a set of
    /// four needs four axes that each may meet three others, and a pair adds nothing unless a
    /// third axis may meet both (two axes through their common point alone are neither a set
    /// nor refined): the pairs and chains that fail this skip the test (most arms: no point
    /// has three axes).
    fn intersecting(&mut self) {
        let n = self.joints.len();
        if self.meets[..n].iter().filter(|m| m.count_ones() >= 3).count() < 4 {
            return;
        }
        let mut same_as = [0usize; MAX_AXES];
        let mut distinct = 0u64;
        for k in 0..n {
            same_as[k] = (0..k).find(|&r| same_as[r] == r && has(self.collinear_with[r], k)).unwrap_or(k);
            if same_as[k] == k {
                distinct |= 1 << k;
            }
        }
        let mut sets = MaskList::new();
        let mut refined = MaskList::new();
        for r in members(distinct) {
            let copies = (0..n).filter(|&k| same_as[k] == r).fold(0u64, |mask, k| mask | 1 << k);
            if copies.count_ones() < 4 {
                continue;
            }
            if let Some(x) = self.common_point_of(copies) {
                self.through_point(x, &mut sets, &mut refined);
            }
        }
        for a in members(distinct) {
            for b in members(distinct & above(a)) {
                if has(self.parallel_to[a], b)
                    || self.meets[a] & self.meets[b] == 0
                    || !lines_within(self.line(a), self.line(b), 2.0 * self.tol)
                    || sets.any_holds_both(a, b)
                {
                    continue;
                }
                if let Some(x) = common_point(&[self.line(a), self.line(b)], self.tol) {
                    self.through_point(x, &mut sets, &mut refined);
                }
            }
        }
    }

    /// The axes through a candidate point; four or more are a pattern. A set of more than two
    /// is refined to its common point once (the refinement depends on the set alone).
    fn through_point(&mut self, x: Vector3<f64>, sets: &mut MaskList, refined: &mut MaskList) {
        let mut through = self.near(&x);
        // Two lines only: their common point is `x` itself (the same computation), no refinement.
        if through.count_ones() > 2 {
            if refined.contains(through) {
                return;
            }
            refined.push(through);
            if let Some(point) = self.common_point_of(through) {
                through = self.near(&point);
            }
        }
        if through.count_ones() >= 4 {
            self.add(PatternKind::FourIntersecting, through);
            sets.push(through);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::sampling::Xorshift64;

    const TOL: f64 = 1e-9;

    /// Axes drawn from a few directions and points, so that parallel, collinear, coplanar and
    /// intersecting sets are common, with offsets of about the tolerance (either side of it)
    /// and now and then a prismatic axis.
    fn random_axes(rng: &mut Xorshift64, n: usize) -> Vec<JointAxis> {
        let unit = |rng: &mut Xorshift64| {
            Vector3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)).normalize()
        };
        let directions: Vec<Vector3<f64>> = (0..3).map(|_| unit(rng)).collect();
        let points: Vec<Vector3<f64>> = (0..3)
            .map(|_| Vector3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)))
            .collect();
        let offsets = [0.0, 0.0, 0.0, 0.3 * TOL, 0.9 * TOL, 1.1 * TOL, 1.9 * TOL, 2.1 * TOL, 1e-3, 0.4];
        (0..n)
            .map(|_| {
                let pick = |rng: &mut Xorshift64, len: usize| (rng.next_u64() % len as u64) as usize;
                let turn = offsets[pick(rng, offsets.len())];
                let direction = (directions[pick(rng, 3)] + unit(rng) * turn).normalize();
                let along = rng.uniform(-2.0, 2.0);
                let shift = offsets[pick(rng, offsets.len())];
                let point = points[pick(rng, 3)] + direction * along + unit(rng) * shift;
                let kind = if pick(rng, 10) == 0 { JointKind::Prismatic } else { JointKind::Revolute };
                JointAxis { kind, direction, point }
            })
            .collect()
    }

    #[test]
    fn masks_equal_the_reference_on_random_degenerate_axes() {
        let mut rng = Xorshift64::seeded(13);
        let mut kinds = BTreeSet::new();
        for case in 0..3000 {
            let n = [0, 1, 2, 4, 6, 7, 8, 12, 20][case % 9];
            let axes = random_axes(&mut rng, n);
            let reference = detect_patterns_reference(&axes, TOL);
            assert_eq!(detect_patterns(&axes, TOL), reference, "case {case}: {axes:?}");
            kinds.extend(reference.iter().map(|p| p.kind));
        }
        // The draws met every pattern, so the equality covered each.
        assert_eq!(kinds.len(), 4, "{kinds:?}");
    }

    #[test]
    fn masks_hold_64_axes_and_longer_chains_take_the_reference() {
        let mut rng = Xorshift64::seeded(64);
        for n in [63, 64, 65, 70] {
            let mut axes = random_axes(&mut rng, n);
            for axis in &mut axes {
                axis.kind = JointKind::Revolute;
            }
            let reference = detect_patterns_reference(&axes, TOL);
            assert!(!reference.is_empty());
            assert_eq!(detect_patterns(&axes, TOL), reference, "{n} axes");
            // The last axis takes part where it is one of a pattern (bit 63 for 64 axes).
            let last = axes.len() - 1;
            if n == 64 {
                axes[last] = axes[0];
                let found = detect_patterns(&axes, TOL);
                assert!(found.iter().any(|p| p.kind == PatternKind::CollinearRevolute && p.joints.contains(&last)));
                assert_eq!(found, detect_patterns_reference(&axes, TOL));
            }
        }
    }

    /// Four axes through the origin whose distances from it underflow when squared (so
    /// `near_line` passes them at a tolerance of 1e-170), or whose offsets overflow at a
    /// tolerance whose square does: the four-axes test must still be taken.
    #[test]
    fn extreme_tolerances_equal_the_reference() {
        let axis = |direction: Vector3<f64>, point: Vector3<f64>| JointAxis {
            kind: JointKind::Revolute,
            direction: direction.normalize(),
            point,
        };
        let d = Vector3::new(1.0, 1.0, 1.0);
        for (tol, offset) in [(1e-170, 1e-162), (1e155, 1e308)] {
            let axes = [
                axis(Vector3::x(), Vector3::new(0.0, 0.0, offset)),
                axis(Vector3::y(), Vector3::new(0.0, 0.0, -offset)),
                axis(Vector3::z(), Vector3::zeros()),
                axis(d, Vector3::zeros()),
            ];
            let reference = detect_patterns_reference(&axes, tol);
            assert_eq!(detect_patterns(&axes, tol), reference, "tol {tol:e}");
            if tol < 1.0 {
                assert!(reference.iter().any(|p| p.kind == PatternKind::FourIntersecting), "{reference:?}");
            }
        }
    }

    #[test]
    fn mask_lists_spill_past_the_stack() {
        let mut list = MaskList::new();
        for k in 0..40 {
            list.push(0b11 << k);
        }
        assert_eq!(list.iter().count(), 40);
        assert!(list.contains(0b11 << 39) && !list.contains(0b111));
        assert!(list.any_holds_both(39, 40) && list.any_holds_both(2, 3) && !list.any_holds_both(2, 4));
    }

    #[test]
    fn non_finite_axes_equal_the_reference() {
        let mut rng = Xorshift64::seeded(7);
        for case in 0..200 {
            let mut axes = random_axes(&mut rng, 6);
            let bad = [f64::NAN, f64::INFINITY, -f64::INFINITY, 1e300][case % 4];
            let k = case % 6;
            if case % 2 == 0 {
                axes[k].point[case % 3] = bad;
            } else {
                axes[k].direction[case % 3] = bad;
            }
            assert_eq!(detect_patterns(&axes, TOL), detect_patterns_reference(&axes, TOL), "case {case}");
        }
    }
}
