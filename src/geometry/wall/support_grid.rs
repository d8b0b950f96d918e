//! The smooth wall's candidate vertices by cell: a uniform grid over space whose every cell
//! lists, ascending, the vertices whose support box, grown by the list margin, overlaps the
//! cell, less those the caller's bound excludes from the whole cell. A point's cell then holds
//! every vertex whose support comes within the margin of it, so that rebuilding a vertex list
//! is one binary search and one pass over a short, already sorted slice.

use crate::math::{Real, Vec3};

/// Most cells per axis (keys pack three 21-bit indices).
const MAX_CELLS: i64 = 1 << 21;

/// Most (cell, vertex) entries per box on average before the cell edge is doubled \[-\].
const MAX_PER_BOX: usize = 64;

/// Most box–cell overlaps per box on average that the build tests with the caller's bound
/// before the cell edge is doubled \[-\].
const MAX_TESTS_PER_BOX: usize = 8 * MAX_PER_BOX;

/// The grid: occupied cells only, in a sorted key list (no hashing: lookups are a binary
/// search, and the layout does not depend on any seed).
#[derive(Clone, Debug, Default)]
pub(crate) struct SupportGrid {
    /// Corner of cell (0, 0, 0) \[m\].
    origin: Vec3,
    /// 1 / cell edge \[1/m\] (0: no cells).
    inv: Real,
    /// Occupied cells' keys, ascending.
    keys: Vec<u64>,
    /// `items[start[c] as usize..start[c + 1] as usize]`: the vertices of cell `keys[c]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

/// The key of cell (i, j, k) (each in 0..[`MAX_CELLS`]).
#[inline(always)]
fn key(i: i64, j: i64, k: i64) -> u64 {
    ((i as u64) << 42) | ((j as u64) << 21) | k as u64
}

impl SupportGrid {
    /// The grid of the boxes `boxes` (lower and upper corners \[m\], one per vertex, in
    /// vertex order) grown by `grow` \[m\] on every side, with cells of edge `cell` \[m\] or
    /// larger (doubled until the grid fits its keys, at most [`MAX_TESTS_PER_BOX`] box–cell
    /// overlaps and [`MAX_PER_BOX`] entries per box on average). A cell lists box `v` only
    /// if `keep(v, c, r)`, which must be true whenever some point within `r` \[m\] of `c`
    /// (the cell's centre, and its half-diagonal plus `grow`) needs `v` in its list.
    pub(crate) fn build(
        boxes: &[(Vec3, Vec3)],
        grow: Real,
        cell: Real,
        keep: impl Fn(usize, &Vec3, Real) -> bool,
    ) -> Self {
        if boxes.is_empty() || !cell.is_finite() || cell <= 0.0 {
            return Self::default();
        }
        // Grown a little more than `grow`, so that rounding in the cell indices never drops
        // a vertex whose box the point is within `grow` of (extra vertices are filtered out
        // by the caller's exact test).
        let grow = grow.max(0.0) * (1.0 + 1e-9) + 1e-15;
        let lo = boxes
            .iter()
            .fold(Vec3::repeat(Real::INFINITY), |a, b| a.inf(&b.0))
            .add_scalar(-grow);
        let hi = boxes
            .iter()
            .fold(Vec3::repeat(Real::NEG_INFINITY), |a, b| a.sup(&b.1))
            .add_scalar(grow);
        if !crate::math::is_finite(&lo) || !crate::math::is_finite(&hi) {
            return Self::default();
        }
        let mut edge = cell;
        loop {
            let inv = 1.0 / edge;
            let index = |x: Real, o: Real| ((x - o) * inv).floor() as i64;
            let span = |a: &Vec3, b: &Vec3, d: usize| {
                (index(a[d] - grow, lo[d]), index(b[d] + grow, lo[d]))
            };
            let fits = (0..3).all(|d| index(hi[d], lo[d]) < MAX_CELLS - 1);
            let entries: usize = boxes
                .iter()
                .map(|(a, b)| {
                    (0..3)
                        .map(|d| {
                            let (i0, i1) = span(a, b, d);
                            (i1 - i0 + 1).max(0) as usize
                        })
                        .product::<usize>()
                })
                .sum();
            if !fits || entries > MAX_TESTS_PER_BOX * boxes.len() {
                edge *= 2.0;
                continue;
            }
            let mut pairs: Vec<(u64, u32)> = Vec::with_capacity(entries);
            let reach = (0.5 * 3.0_f64.sqrt() * edge + grow) * (1.0 + 1e-9);
            let centre = |i: i64, d: usize| lo[d] + (i as Real + 0.5) * edge;
            for (v, (a, b)) in boxes.iter().enumerate() {
                let (x, y, z) = (span(a, b, 0), span(a, b, 1), span(a, b, 2));
                for i in x.0..=x.1 {
                    for j in y.0..=y.1 {
                        for k in z.0..=z.1 {
                            let c = Vec3::new(centre(i, 0), centre(j, 1), centre(k, 2));
                            if keep(v, &c, reach) {
                                pairs.push((key(i, j, k), v as u32));
                            }
                        }
                    }
                }
            }
            if pairs.len() > MAX_PER_BOX * boxes.len() {
                edge *= 2.0;
                continue;
            }
            pairs.sort_unstable();
            let mut out = Self {
                origin: lo,
                inv,
                keys: Vec::new(),
                start: Vec::new(),
                items: Vec::with_capacity(pairs.len()),
            };
            for (k, v) in pairs {
                if out.keys.last() != Some(&k) {
                    out.keys.push(k);
                    out.start.push(out.items.len() as u32);
                }
                out.items.push(v);
            }
            out.start.push(out.items.len() as u32);
            return out;
        }
    }

    /// The vertices of the cell holding `p`, ascending (empty outside every box).
    #[inline]
    pub(crate) fn cell_of(&self, p: &Vec3) -> &[u32] {
        let q = (p - self.origin) * self.inv;
        let (i, j, k) = (q.x.floor(), q.y.floor(), q.z.floor());
        let top = (MAX_CELLS - 1) as Real;
        // NaN fails every comparison: no cell.
        if !(i >= 0.0 && j >= 0.0 && k >= 0.0 && i <= top && j <= top && k <= top) {
            return &[];
        }
        match self.keys.binary_search(&key(i as i64, j as i64, k as i64)) {
            Ok(c) => &self.items[self.start[c] as usize..self.start[c + 1] as usize],
            Err(_) => &[],
        }
    }

    /// The number of (cell, vertex) entries.
    #[cfg(test)]
    pub(crate) fn entries(&self) -> usize {
        self.items.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every cell holds exactly the boxes within `grow` of each of its points (checked by
    /// brute force at random points), in ascending order.
    #[test]
    fn a_cell_holds_every_box_within_the_growth_of_its_points() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let boxes: Vec<(Vec3, Vec3)> = (0..300)
            .map(|_| {
                let c = Vec3::from_fn(|_, _| rng.random_range(-1.0..1.0));
                let e = Vec3::from_fn(|_, _| rng.random_range(0.0..0.2));
                (c - e, c + e)
            })
            .collect();
        let grow = 0.05;
        let grid = SupportGrid::build(&boxes, grow, 0.1, |_, _, _| true);
        assert!(grid.entries() <= MAX_PER_BOX * boxes.len());
        for _ in 0..20_000 {
            let p = Vec3::from_fn(|_, _| rng.random_range(-1.4..1.4));
            let cell = grid.cell_of(&p);
            assert!(cell.windows(2).all(|w| w[0] < w[1]));
            for (v, (a, b)) in boxes.iter().enumerate() {
                let within = (0..3).all(|d| p[d] >= a[d] - grow && p[d] <= b[d] + grow);
                if within {
                    assert!(cell.contains(&(v as u32)), "{p:?}: box {v} missing");
                }
            }
        }
        assert!(grid.cell_of(&Vec3::repeat(Real::NAN)).is_empty());
        assert!(grid.cell_of(&Vec3::repeat(10.0)).is_empty());
        assert!(
            SupportGrid::build(&[], grow, 0.1, |_, _, _| true)
                .cell_of(&Vec3::zeros())
                .is_empty()
        );
    }
}
