//! The seed note's geometric singularity patterns among joint axes (collinear revolute axes,
//! parallel coplanar axes, four axes through one point, four parallel axes): their types, and
//! [`detect_patterns_reference`], the tests on vectors of any length.
//! [`detect_patterns`](super::pattern_masks::detect_patterns) takes them on bit masks where a
//! chain has at most 64 revolute axes.
//!
//! The tolerance is always an argument: it bounds `|a × b|` for unit axis directions and
//! distances between axes in metres (`kinematics/lines.rs`).

use std::collections::BTreeSet;

use nalgebra::Vector3;

use super::chain::JointKind;
use super::forward::JointAxis;
use super::lines::{collinear, common_point, lines_within, near_line, parallel, within};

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
    /// Indices into [`crate::kinematics::Chain::joints`], ascending.
    pub joints: Vec<usize>,
}

/// Detects the seed note's patterns among the revolute axes (prismatic axes take no part), for
/// any number of axes: the reference that
/// [`detect_patterns`](super::pattern_masks::detect_patterns) equals.
///
/// Each pattern is reported once with all joints that satisfy it (maximal sets). A parallel
/// triple that contains a collinear pair is left to the collinear pattern that explains it.
pub fn detect_patterns_reference(axes: &[JointAxis], tol: f64) -> Vec<SingularityPattern> {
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
