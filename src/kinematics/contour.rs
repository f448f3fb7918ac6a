//! Zero-level curves of a function sampled on a grid (marching squares). Each crossing can be
//! refined on its grid edge by the Illinois method on the function itself, so the points lie
//! on the curve to the function's accuracy, not only to the grid spacing.

/// The grid: `values[iy * xs.len() + ix]` is the function at `(xs[ix], ys[iy])`.
#[derive(Debug, Clone, Copy)]
pub struct Grid<'a> {
    /// The x coordinates, increasing.
    pub xs: &'a [f64],
    /// The y coordinates, increasing.
    pub ys: &'a [f64],
    /// The samples, rows over y.
    pub values: &'a [f64],
}

impl Grid<'_> {
    /// `(nx, ny)`, the samples along x and y, where the grid has at least 2 × 2 of them and
    /// `values` holds them all; `None` otherwise (nothing to trace).
    fn size(&self) -> Option<(usize, usize)> {
        let (nx, ny) = (self.xs.len(), self.ys.len());
        (nx >= 2 && ny >= 2 && self.values.len() == nx * ny).then_some((nx, ny))
    }
}

/// An edge of the grid: horizontal from node `(ix, iy)` to `(ix + 1, iy)`, or vertical from
/// `(ix, iy)` to `(ix, iy + 1)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Edge {
    Horizontal(usize, usize),
    Vertical(usize, usize),
}

/// A sign change of the sampled function on one grid edge: `f0` at `from`, `f1` at `to`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeRoot {
    /// One end of the edge.
    pub from: [f64; 2],
    /// The other end.
    pub to: [f64; 2],
    /// The function at `from`.
    pub f0: f64,
    /// The function at `to` (of the other sign).
    pub f1: f64,
}

impl EdgeRoot {
    /// The point where the straight line between the samples crosses zero.
    pub fn interpolated(&self) -> [f64; 2] {
        self.at(self.f0 / (self.f0 - self.f1))
    }

    /// The root of `f` on the edge, to the last digits (Illinois).
    pub fn refined(&self, mut f: impl FnMut(f64, f64) -> f64) -> [f64; 2] {
        self.at(illinois(
            |t| {
                let p = self.at(t);
                f(p[0], p[1])
            },
            self.f0,
            self.f1,
        ))
    }

    fn at(&self, t: f64) -> [f64; 2] {
        [self.from[0] + t * (self.to[0] - self.from[0]), self.from[1] + t * (self.to[1] - self.from[1])]
    }
}

/// Keeps the interpolated crossings (no refinement).
pub fn interpolate(roots: &[EdgeRoot]) -> Vec<[f64; 2]> {
    roots.iter().map(EdgeRoot::interpolated).collect()
}

/// The polylines `[[x, y], …]` where the sampled function changes sign. An edge counts as a
/// crossing only where the signs differ and one end is larger than `threshold` in magnitude
/// (so numerical noise in a region where the function vanishes identically draws nothing).
/// `locate` turns the crossings into points, in order (all at once, so it may share the work
/// out; [`interpolate`] keeps the straight-line estimate, [`EdgeRoot::refined`] finds the
/// root). Saddle cells are split by the sign of the cell's mean. The same as [`crossings`],
/// then [`Crossings::contours`] with the located points (which a caller may locate a few at a
/// time in between).
pub fn zero_contours(
    grid: Grid<'_>,
    threshold: f64,
    locate: &mut dyn FnMut(&[EdgeRoot]) -> Vec<[f64; 2]>,
) -> Vec<Vec<[f64; 2]>> {
    let found = crossings(grid, threshold);
    let located = locate(&found.roots);
    found.contours(grid, &located)
}

/// The sign changes of a sampled function on its grid's edges ([`crossings`]), in the order
/// [`Crossings::contours`] takes their points.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Crossings {
    /// The edge of each root.
    edges: Vec<Edge>,
    /// The sign changes, edge by edge.
    pub roots: Vec<EdgeRoot>,
}

/// The grid edges where the sampled function changes sign and one end is larger than
/// `threshold` in magnitude (see [`zero_contours`]); none where the grid is not
/// `xs.len() × ys.len()` samples of at least 2 × 2.
pub fn crossings(grid: Grid<'_>, threshold: f64) -> Crossings {
    let Some((nx, ny)) = grid.size() else {
        return Crossings::default();
    };
    let at = |ix: usize, iy: usize| grid.values[iy * nx + ix];
    let root = |edge: Edge| -> Option<EdgeRoot> {
        let (a, b) = match edge {
            Edge::Horizontal(ix, iy) => ((ix, iy), (ix + 1, iy)),
            Edge::Vertical(ix, iy) => ((ix, iy), (ix, iy + 1)),
        };
        let (f0, f1) = (at(a.0, a.1), at(b.0, b.1));
        let crosses =
            f0.is_finite() && f1.is_finite() && (f0 >= 0.0) != (f1 >= 0.0) && f0.abs().max(f1.abs()) > threshold;
        crosses.then(|| EdgeRoot { from: [grid.xs[a.0], grid.ys[a.1]], to: [grid.xs[b.0], grid.ys[b.1]], f0, f1 })
    };
    let mut found = Crossings::default();
    for iy in 0..ny {
        for ix in 0..nx {
            let candidates =
                [(ix + 1 < nx).then_some(Edge::Horizontal(ix, iy)), (iy + 1 < ny).then_some(Edge::Vertical(ix, iy))];
            for edge in candidates.into_iter().flatten() {
                if let Some(r) = root(edge) {
                    found.edges.push(edge);
                    found.roots.push(r);
                }
            }
        }
    }
    found
}

impl Crossings {
    /// The polylines through `located`, the point found for each of [`Crossings::roots`] in
    /// order, on `grid` (the one they were found on). A root without a point (`located` too
    /// short) is left out with the segments through it.
    pub fn contours(&self, grid: Grid<'_>, located: &[[f64; 2]]) -> Vec<Vec<[f64; 2]>> {
        let Some((nx, ny)) = grid.size() else {
            return Vec::new();
        };
        let at = |ix: usize, iy: usize| grid.values[iy * nx + ix];
        // (The root on each crossed edge, by the edge's index: a lookup per edge of every cell
        // without hashing, in 4 bytes per edge, 32 MB for the largest map's 2 × 2048² edges.
        // Only roots with a point; a grid of over 4 × 10⁹ crossings is not one a map makes.)
        let index = |edge: Edge| match edge {
            Edge::Horizontal(ix, iy) => 2 * (iy * nx + ix),
            Edge::Vertical(ix, iy) => 2 * (iy * nx + ix) + 1,
        };
        const NO_ROOT: u32 = u32::MAX;
        let mut root_at = vec![NO_ROOT; 2 * nx * ny];
        for (root, edge) in self.edges.iter().enumerate().take(located.len()) {
            if let Ok(root) = u32::try_from(root) {
                root_at[index(*edge)] = root;
            }
        }
        // Segments between edges, cell by cell.
        let mut segments: Vec<(u32, u32)> = Vec::new();
        for iy in 0..ny - 1 {
            for ix in 0..nx - 1 {
                let bottom = root_at[index(Edge::Horizontal(ix, iy))];
                let top = root_at[index(Edge::Horizontal(ix, iy + 1))];
                let left = root_at[index(Edge::Vertical(ix, iy))];
                let right = root_at[index(Edge::Vertical(ix + 1, iy))];
                let mut crossed = [bottom; 4];
                let mut count = 0;
                for root in [bottom, right, top, left] {
                    if root != NO_ROOT {
                        crossed[count] = root;
                        count += 1;
                    }
                }
                match count {
                    2 => segments.push((crossed[0], crossed[1])),
                    4 => {
                        let mean = (at(ix, iy) + at(ix + 1, iy) + at(ix + 1, iy + 1) + at(ix, iy + 1)) / 4.0;
                        if (mean >= 0.0) == (at(ix, iy) >= 0.0) {
                            // The bottom-left and top-right corners are joined through the centre.
                            segments.push((bottom, right));
                            segments.push((left, top));
                        } else {
                            segments.push((bottom, left));
                            segments.push((right, top));
                        }
                    }
                    _ => {}
                }
            }
        }
        chain_segments(&segments, located)
    }
}

/// Joins segments that share an edge (each end a root's index into `points`) into polylines:
/// open ones from their free ends first, then closed loops (whose first point is repeated at
/// the end). An edge is in at most two segments: one in each cell beside it.
fn chain_segments(segments: &[(u32, u32)], points: &[[f64; 2]]) -> Vec<Vec<[f64; 2]>> {
    const NONE: usize = usize::MAX;
    let mut by_root = vec![[NONE; 2]; points.len()];
    for (i, (a, b)) in segments.iter().enumerate() {
        for root in [*a, *b] {
            let slot = &mut by_root[root as usize];
            if slot[0] == NONE {
                slot[0] = i;
            } else {
                slot[1] = i;
            }
        }
    }
    let point = |root: u32| points[root as usize];
    let mut used = vec![false; segments.len()];
    let mut lines = Vec::new();
    let walk = |start_segment: usize, start: u32, used: &mut Vec<bool>| {
        let mut line = vec![point(start)];
        let (mut segment, mut root) = (start_segment, start);
        loop {
            used[segment] = true;
            let (a, b) = segments[segment];
            root = if a == root { b } else { a };
            line.push(point(root));
            match by_root[root as usize].iter().find(|&&s| s != NONE && !used[s]) {
                Some(&next) => segment = next,
                None => break,
            }
        }
        line
    };
    let ends = |root: u32| by_root[root as usize][1] == NONE;
    let starts: Vec<(usize, u32)> =
        segments.iter().enumerate().flat_map(|(i, (a, b))| [(i, *a), (i, *b)]).filter(|(_, r)| ends(*r)).collect();
    for (segment, root) in starts {
        if !used[segment] {
            lines.push(walk(segment, root, &mut used));
        }
    }
    for segment in 0..segments.len() {
        if !used[segment] {
            lines.push(walk(segment, segments[segment].0, &mut used));
        }
    }
    lines
}

/// The root in `[0, 1]` of `f` with `f(0) = f0`, `f(1) = f1` of opposite signs, by the Illinois
/// variant of regula falsi (superlinear, and it never leaves the bracket).
pub fn illinois(mut f: impl FnMut(f64) -> f64, f0: f64, f1: f64) -> f64 {
    let (mut a, mut fa, mut b, mut fb) = (0.0, f0, 1.0, f1);
    let mut side = 0;
    let mut last = f64::NAN;
    for _ in 0..60 {
        let t = (a * fb - b * fa) / (fb - fa);
        if !t.is_finite() || b - a <= 4.0 * f64::EPSILON {
            break;
        }
        // Converged: the estimate no longer moves (t is in [0, 1]).
        if (t - last).abs() <= 2.0 * f64::EPSILON {
            return t;
        }
        last = t;
        let ft = f(t);
        if !ft.is_finite() {
            break;
        }
        if ft == 0.0 {
            return t;
        }
        if (ft > 0.0) == (fb > 0.0) {
            (b, fb) = (t, ft);
            if side == -1 {
                fa /= 2.0;
            }
            side = -1;
        } else {
            (a, fa) = (t, ft);
            if side == 1 {
                fb /= 2.0;
            }
            side = 1;
        }
        if (fa - fb).abs() <= f64::MIN_POSITIVE {
            break;
        }
    }
    (a * fb - b * fa) / (fb - fa)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(f: impl Fn(f64, f64) -> f64, n: usize, lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
        let xs: Vec<f64> = (0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64).collect();
        let values = xs.iter().flat_map(|&y| xs.iter().map(move |&x| (x, y))).map(|(x, y)| f(x, y)).collect();
        (xs, values)
    }

    #[test]
    fn a_circle_is_one_closed_loop_on_the_circle() {
        let f = |x: f64, y: f64| x * x + y * y - 1.0;
        let (xs, values) = sample(f, 41, -2.0, 2.0);
        let grid = Grid { xs: &xs, ys: &xs, values: &values };
        let mut exact = |roots: &[EdgeRoot]| roots.iter().map(|r| r.refined(f)).collect();
        let lines = zero_contours(grid, 0.0, &mut exact);
        assert_eq!(lines.len(), 1);
        let line = &lines[0];
        assert_eq!(line.first(), line.last(), "closed");
        assert!(line.len() > 40);
        for p in line {
            assert!((p[0].hypot(p[1]) - 1.0).abs() < 1e-14, "{p:?}");
        }
        // Without refinement the points are only near the circle.
        let rough = zero_contours(grid, 0.0, &mut interpolate);
        let worst = rough[0].iter().map(|p| (p[0].hypot(p[1]) - 1.0).abs()).fold(0.0, f64::max);
        assert!(worst > 1e-4 && worst < 1e-2, "{worst}");
    }

    #[test]
    fn crossing_lines_and_a_flat_region() {
        // sin x · sin y vanishes on x = 0 and y = 0: saddles where they cross.
        let f = |x: f64, y: f64| x.sin() * y.sin();
        let (xs, values) = sample(f, 30, -1.0, 1.3);
        let grid = Grid { xs: &xs, ys: &xs, values: &values };
        let mut exact = |roots: &[EdgeRoot]| roots.iter().map(|r| r.refined(f)).collect();
        let lines = zero_contours(grid, 0.0, &mut exact);
        let points: Vec<&[f64; 2]> = lines.iter().flatten().collect();
        assert!(points.iter().all(|p| p[0].abs() < 1e-15 || p[1].abs() < 1e-15));
        assert!(points.iter().any(|p| p[0].abs() < 1e-15 && p[1] > 1.2));
        assert!(points.iter().any(|p| p[1].abs() < 1e-15 && p[0] < -0.9));
        // A function that is zero up to noise draws nothing above the threshold.
        let noise: Vec<f64> = (0..900).map(|i| if i % 2 == 0 { 1e-17 } else { -1e-17 }).collect();
        let flat = Grid { xs: &xs, ys: &xs, values: &noise };
        assert!(zero_contours(flat, 1e-12, &mut interpolate).is_empty());
        assert!(!zero_contours(flat, 0.0, &mut interpolate).is_empty());
    }

    #[test]
    fn illinois_finds_roots_to_the_last_digit() {
        let t = illinois(|t| t * t - 0.5, -0.5, 0.5);
        assert!((t - 0.5f64.sqrt()).abs() < 1e-15);
        let t = illinois(|t| (3.0 * t).cos(), 1.0, (3.0f64).cos());
        assert!((t - std::f64::consts::PI / 6.0).abs() < 1e-15);
    }
}
