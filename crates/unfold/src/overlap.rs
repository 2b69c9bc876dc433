//! The unfolder's own overlap test: separating axes between convex polygons, and a uniform grid
//! that finds the candidates.
//!
//! Two convex pieces (face triangles, trapezoid tabs) overlap when their interiors share more
//! than a sliver: along every edge normal of both polygons their projections overlap by more than
//! `eps` mm. For convex polygons this is exact: interiors are disjoint exactly when some edge line
//! separates them (the separating axis theorem), and the tolerance `eps` (default 1e-7 mm, far
//! below anything a cutter or a printer resolves and far above f64 rounding on page-sized
//! coordinates) makes pieces that merely touch, such as two faces that share an edge, or the
//! last face of a flat fan closing onto the first, count as apart whatever rounding did to them.
//! The intersection of two pieces that pass the test lies in a strip `eps` wide, so its area is at
//! most `eps` times the pieces' diameter.

use glam::DVec2;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// A multiply-rotate hasher for small integer keys (grid cells, sides) (the std SipHash is a tenth of
/// the unfolder's time otherwise). Deterministic: no random seed.
#[derive(Default, Clone, Copy)]
pub struct CellHasher(u64);

impl Hasher for CellHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_i32(&mut self, i: i32) {
        self.write_u64(i as u32 as u64);
    }
    fn write_u32(&mut self, i: u32) {
        self.write_u64(i as u64);
    }
    fn write_usize(&mut self, i: usize) {
        self.write_u64(i as u64);
    }
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

type CellMap = HashMap<(i32, i32), Vec<u32>, BuildHasherDefault<CellHasher>>;

/// A map with [`CellHasher`] (small integer keys, deterministic).
pub type FastMap<K, V> = HashMap<K, V, BuildHasherDefault<CellHasher>>;
/// A set with [`CellHasher`].
pub type FastSet<K> = std::collections::HashSet<K, BuildHasherDefault<CellHasher>>;

/// Whether the interiors of convex polygons `a` and `b` overlap by more than `eps` (see the module
/// docs). Either winding; degenerate edges are skipped.
pub fn convex_overlap(a: &[DVec2], b: &[DVec2], eps: f64) -> bool {
    // Triangles and trapezoid tabs as fixed-size arrays (unrolled loops, the same arithmetic).
    fn fixed<const N: usize, const M: usize>(a: &[DVec2], b: &[DVec2], eps: f64) -> bool {
        let a: &[DVec2; N] = a.try_into().unwrap();
        let b: &[DVec2; M] = b.try_into().unwrap();
        !separated_by_edges_of(a, b, eps) && !separated_by_edges_of(b, a, eps)
    }
    match (a.len(), b.len()) {
        (3, 3) => fixed::<3, 3>(a, b, eps),
        (3, 4) => fixed::<3, 4>(a, b, eps),
        (4, 3) => fixed::<4, 3>(a, b, eps),
        (4, 4) => fixed::<4, 4>(a, b, eps),
        _ => !separated_by_edges_of(a, b, eps) && !separated_by_edges_of(b, a, eps),
    }
}

/// Whether an edge line of `p` separates it from `q` by more than `eps`. Inlined, so the fixed
/// sizes of [`convex_overlap`]'s triangles and tabs unroll its loops.
#[inline(always)]
fn separated_by_edges_of(p: &[DVec2], q: &[DVec2], eps: f64) -> bool {
    for i in 0..p.len() {
        let e = p[(i + 1) % p.len()] - p[i];
        let len2 = e.length_squared();
        if len2 == 0.0 {
            continue;
        }
        // Projections on the unnormalised normal; the tolerance scales with |e|.
        let n = e.perp();
        let (mut plo, mut phi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &v in p {
            let d = n.dot(v);
            plo = plo.min(d);
            phi = phi.max(d);
        }
        let (mut qlo, mut qhi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &v in q {
            let d = n.dot(v);
            qlo = qlo.min(d);
            qhi = qhi.max(d);
        }
        let overlap = phi.min(qhi) - plo.max(qlo);
        if overlap <= 0.0 || overlap * overlap <= eps * eps * len2 {
            return true;
        }
    }
    false
}

/// Whether two boxes overlap by more than `eps` on both axes (a quick rejection before
/// [`convex_overlap`]).
#[inline]
pub fn boxes_overlap(alo: DVec2, ahi: DVec2, blo: DVec2, bhi: DVec2, eps: f64) -> bool {
    ahi.x.min(bhi.x) - alo.x.max(blo.x) > eps && ahi.y.min(bhi.y) - alo.y.max(blo.y) > eps
}

/// Axis-aligned bounds of a polygon.
pub fn bounds(p: &[DVec2]) -> (DVec2, DVec2) {
    p.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(l, h), &v| (l.min(v), h.max(v)),
    )
}

/// A uniform grid of item ids by bounding box.
#[derive(Clone, Debug)]
pub struct Grid {
    cell: f64,
    inv: f64,
    cells: CellMap,
}

/// `floor(x)` as an i32, clamped (the libm call is a tenth of the unfolder's time otherwise).
#[inline]
fn floor_i32(x: f64) -> i32 {
    let x = x.clamp(-1e9, 1e9);
    let i = x as i32;
    if (i as f64) > x { i - 1 } else { i }
}

impl Grid {
    pub fn new(cell: f64) -> Grid {
        let cell = cell.max(1e-9);
        Grid {
            cell,
            inv: 1.0 / cell,
            cells: CellMap::default(),
        }
    }

    #[inline]
    fn range(&self, lo: DVec2, hi: DVec2) -> (i32, i32, i32, i32) {
        let c = |v: f64| floor_i32(v * self.inv);
        (c(lo.x), c(hi.x), c(lo.y), c(hi.y))
    }

    /// The cell size, mm.
    pub fn cell(&self) -> f64 {
        self.cell
    }

    pub fn insert(&mut self, lo: DVec2, hi: DVec2, id: u32) {
        let (x0, x1, y0, y1) = self.range(lo, hi);
        for x in x0..=x1 {
            for y in y0..=y1 {
                self.cells.entry((x, y)).or_default().push(id);
            }
        }
    }

    /// Removes `id`, inserted with the box `lo..hi`.
    pub fn remove(&mut self, lo: DVec2, hi: DVec2, id: u32) {
        let (x0, x1, y0, y1) = self.range(lo, hi);
        for x in x0..=x1 {
            for y in y0..=y1 {
                if let Some(v) = self.cells.get_mut(&(x, y))
                    && let Some(k) = v.iter().position(|&i| i == id)
                {
                    v.swap_remove(k);
                }
            }
        }
    }

    /// Ids whose boxes may meet the box `lo..hi`, each once (in increasing order when the box
    /// spans several cells, in insertion order when one).
    pub fn query(&self, lo: DVec2, hi: DVec2, out: &mut Vec<u32>) {
        out.clear();
        let (x0, x1, y0, y1) = self.range(lo, hi);
        for x in x0..=x1 {
            for y in y0..=y1 {
                if let Some(v) = self.cells.get(&(x, y)) {
                    out.extend_from_slice(v);
                }
            }
        }
        if x0 != x1 || y0 != y1 {
            out.sort_unstable();
            out.dedup();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(v: &[(f64, f64)]) -> Vec<DVec2> {
        v.iter().map(|&(x, y)| DVec2::new(x, y)).collect()
    }

    #[test]
    fn shared_edges_and_corners_are_not_overlaps() {
        let a = p(&[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]);
        let b = p(&[(1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
        let c = p(&[(1.0, 0.0), (2.0, 0.0), (2.0, -1.0)]);
        assert!(!convex_overlap(&a, &b, 1e-7));
        assert!(!convex_overlap(&a, &c, 1e-7));
    }

    #[test]
    fn crossings_and_containment_are_overlaps() {
        let a = p(&[(0.0, 0.0), (4.0, 0.0), (0.0, 4.0)]);
        let inside = p(&[(0.5, 0.5), (1.0, 0.5), (0.5, 1.0)]);
        let star = p(&[(1.0, -1.0), (2.0, 3.0), (-1.0, 1.0)]);
        let tab = p(&[(3.9, -1.0), (5.0, -1.0), (5.0, 1.0), (3.9, 1.0)]);
        assert!(convex_overlap(&a, &inside, 1e-7));
        assert!(convex_overlap(&inside, &a, 1e-7));
        assert!(convex_overlap(&a, &star, 1e-7));
        assert!(!convex_overlap(&a, &tab, 0.2));
        assert!(convex_overlap(&a, &tab, 1e-7));
    }

    #[test]
    fn touching_with_rounding_noise_is_apart() {
        let a = p(&[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]);
        let b = p(&[(1.0, 1e-13), (1.0, 1.0), (-1e-13, 1.0)]);
        assert!(!convex_overlap(&a, &b, 1e-7));
    }

    #[test]
    fn grid_finds_neighbours_once() {
        let mut g = Grid::new(1.0);
        g.insert(DVec2::new(0.0, 0.0), DVec2::new(2.5, 0.5), 7);
        g.insert(DVec2::new(10.0, 10.0), DVec2::new(11.0, 11.0), 8);
        let mut out = Vec::new();
        g.query(DVec2::new(1.5, 0.0), DVec2::new(3.0, 3.0), &mut out);
        assert_eq!(out, vec![7]);
    }
}
