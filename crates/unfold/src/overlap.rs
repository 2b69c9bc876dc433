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
        // A product's low bits depend only on the factors' low bits: the high half folded in,
        // so keys that differ only in high bits (packed fields) still spread over the buckets.
        self.0 ^ (self.0 >> 32)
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

/// A uniform grid of item ids by bounding box, over the cells of a rectangle that grows as
/// items arrive (the items of one island or one page: a bounded area).
///
/// Each cell holds a list of entries in insertion order (a removal moves the cell's last entry
/// into the freed place, as `Vec::swap_remove`), linked through one pool, so inserting allocates
/// nothing once the pool and the rectangle are large enough. Every entry also records the item's
/// lowest cell: a query reports an item only in the first of its cells that the query covers,
/// so each item comes once without sorting or marks.
#[derive(Clone, Debug)]
pub struct Grid {
    cell: f64,
    inv: f64,
    /// The rectangle of cells held: columns `x0..x0 + w`, rows `y0..y0 + h`.
    x0: i32,
    y0: i32,
    w: i32,
    h: i32,
    /// Per cell (row by row), its first and last entry, [`NIL`] when empty.
    first: Vec<u32>,
    last: Vec<u32>,
    entries: Vec<Entry>,
    /// The first free entry of the pool (linked through `next`), or [`NIL`].
    free: u32,
}

/// An id in one cell: the item's lowest cell (`x`, `y`) and the cell's next entry.
#[derive(Clone, Copy, Debug)]
struct Entry {
    id: u32,
    x: i32,
    y: i32,
    next: u32,
}

const NIL: u32 = u32::MAX;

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
            x0: 0,
            y0: 0,
            w: 0,
            h: 0,
            first: Vec::new(),
            last: Vec::new(),
            entries: Vec::new(),
            free: NIL,
        }
    }

    /// A grid for about `items` items (each in a cell or two) within the box `lo..hi` (items
    /// outside it are welcome too): room made at once.
    pub fn with_room(cell: f64, items: usize, lo: DVec2, hi: DVec2) -> Grid {
        let mut g = Grid::new(cell);
        g.entries.reserve(2 * items);
        if lo.x <= hi.x && lo.y <= hi.y {
            let (x0, x1, y0, y1) = g.range(lo, hi);
            g.cover(x0, x1, y0, y1);
        }
        g
    }

    /// The cells a box covers: (x0, x1, y0, y1), inclusive.
    #[inline]
    fn range(&self, lo: DVec2, hi: DVec2) -> (i32, i32, i32, i32) {
        let c = |v: f64| floor_i32(v * self.inv);
        (c(lo.x), c(hi.x), c(lo.y), c(hi.y))
    }

    /// The cell size, mm.
    pub fn cell(&self) -> f64 {
        self.cell
    }

    #[inline]
    fn index(&self, x: i32, y: i32) -> usize {
        ((y - self.y0) as usize) * (self.w as usize) + (x - self.x0) as usize
    }

    /// Grows the rectangle to hold cells `x0..=x1` by `y0..=y1`, by at least half its size on
    /// each side that grows (so a growing island costs amortized constant time per cell).
    fn cover(&mut self, x0: i32, x1: i32, y0: i32, y1: i32) {
        let (ox1, oy1) = (self.x0 + self.w - 1, self.y0 + self.h - 1);
        if self.w > 0 && x0 >= self.x0 && x1 <= ox1 && y0 >= self.y0 && y1 <= oy1 {
            return;
        }
        let (mut nx0, mut nx1, mut ny0, mut ny1) = (x0, x1, y0, y1);
        if self.w > 0 {
            let (gx, gy) = (self.w / 2 + 1, self.h / 2 + 1);
            nx0 = if x0 < self.x0 {
                x0.min(self.x0 - gx)
            } else {
                self.x0
            };
            nx1 = if x1 > ox1 { x1.max(ox1 + gx) } else { ox1 };
            ny0 = if y0 < self.y0 {
                y0.min(self.y0 - gy)
            } else {
                self.y0
            };
            ny1 = if y1 > oy1 { y1.max(oy1 + gy) } else { oy1 };
        }
        let (nw, nh) = (nx1 - nx0 + 1, ny1 - ny0 + 1);
        let cells = nw as usize * nh as usize;
        let mut first = vec![NIL; cells];
        let mut last = vec![NIL; cells];
        for y in 0..self.h {
            let from = (y * self.w) as usize;
            let to = ((y + self.y0 - ny0) * nw + (self.x0 - nx0)) as usize;
            let n = self.w as usize;
            first[to..to + n].copy_from_slice(&self.first[from..from + n]);
            last[to..to + n].copy_from_slice(&self.last[from..from + n]);
        }
        (self.x0, self.y0, self.w, self.h) = (nx0, ny0, nw, nh);
        self.first = first;
        self.last = last;
    }

    pub fn insert(&mut self, lo: DVec2, hi: DVec2, id: u32) {
        let (x0, x1, y0, y1) = self.range(lo, hi);
        self.cover(x0, x1, y0, y1);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let e = Entry {
                    id,
                    x: x0,
                    y: y0,
                    next: NIL,
                };
                let k = if self.free != NIL {
                    let k = self.free;
                    self.free = self.entries[k as usize].next;
                    self.entries[k as usize] = e;
                    k
                } else {
                    self.entries.push(e);
                    (self.entries.len() - 1) as u32
                };
                let c = self.index(x, y);
                match self.last[c] {
                    NIL => self.first[c] = k,
                    l => self.entries[l as usize].next = k,
                }
                self.last[c] = k;
            }
        }
    }

    /// Removes `id`, inserted with the box `lo..hi` (in each cell, the first entry with that
    /// id takes the cell's last entry, as `Vec::swap_remove`).
    pub fn remove(&mut self, lo: DVec2, hi: DVec2, id: u32) {
        let (x0, x1, y0, y1) = self.clip(self.range(lo, hi));
        for y in y0..=y1 {
            for x in x0..=x1 {
                let c = self.index(x, y);
                let mut k = self.first[c];
                while k != NIL && self.entries[k as usize].id != id {
                    k = self.entries[k as usize].next;
                }
                if k == NIL {
                    continue;
                }
                // The last entry and the one before it.
                let (mut prev, mut end) = (NIL, self.first[c]);
                while self.entries[end as usize].next != NIL {
                    prev = end;
                    end = self.entries[end as usize].next;
                }
                if end != k {
                    let moved = self.entries[end as usize];
                    let e = &mut self.entries[k as usize];
                    (e.id, e.x, e.y) = (moved.id, moved.x, moved.y);
                }
                match prev {
                    NIL => self.first[c] = NIL,
                    p => self.entries[p as usize].next = NIL,
                }
                self.last[c] = prev;
                self.entries[end as usize].next = self.free;
                self.free = end;
            }
        }
    }

    /// A cell range cut to the rectangle held (empty, `x0 > x1`, when apart from it).
    #[inline]
    fn clip(&self, (x0, x1, y0, y1): (i32, i32, i32, i32)) -> (i32, i32, i32, i32) {
        (
            x0.max(self.x0),
            x1.min(self.x0 + self.w - 1),
            y0.max(self.y0),
            y1.min(self.y0 + self.h - 1),
        )
    }

    /// Calls `f` with every id whose box may meet the box `lo..hi`, each once, in no particular
    /// order, until `f` returns true; returns whether it did.
    #[inline]
    pub fn any(&self, lo: DVec2, hi: DVec2, mut f: impl FnMut(u32) -> bool) -> bool {
        let (qx0, qx1, qy0, qy1) = self.range(lo, hi);
        let (x0, x1, y0, y1) = self.clip((qx0, qx1, qy0, qy1));
        for y in y0..=y1 {
            for x in x0..=x1 {
                let mut k = self.first[self.index(x, y)];
                while k != NIL {
                    let e = &self.entries[k as usize];
                    // Reported in the first cell of the item the query covers.
                    if e.x.max(qx0) == x && e.y.max(qy0) == y && f(e.id) {
                        return true;
                    }
                    k = e.next;
                }
            }
        }
        false
    }

    /// Ids whose boxes may meet the box `lo..hi`, each once (in increasing order when the box
    /// spans several cells, in insertion order when one).
    pub fn query(&self, lo: DVec2, hi: DVec2, out: &mut Vec<u32>) {
        out.clear();
        self.any(lo, hi, |id| {
            out.push(id);
            false
        });
        // `any` reports each id once; a box over several cells wants them in order.
        let (x0, x1, y0, y1) = self.range(lo, hi);
        if x0 != x1 || y0 != y1 {
            out.sort_unstable();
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

    /// The grid answers as a map of cells to id lists would (the form it replaced, whose
    /// answer order the unfolder's choices depend on), through inserts and removals that grow
    /// its rectangle every way.
    #[test]
    fn grid_answers_as_a_map_of_cell_lists() {
        let mut grid = Grid::new(2.0);
        let mut model: HashMap<(i32, i32), Vec<u32>> = HashMap::new();
        let mut boxes: Vec<(DVec2, DVec2)> = Vec::new();
        let mut live: Vec<u32> = Vec::new();
        let mut seed = 12345u64;
        let mut rnd = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) as f64 / (1u64 << 31) as f64
        };
        let cells = |lo: DVec2, hi: DVec2| {
            let c = |v: f64| (v / 2.0).floor() as i32;
            (c(lo.x), c(hi.x), c(lo.y), c(hi.y))
        };
        for step in 0..3000 {
            let spread = 10.0 + step as f64 / 20.0;
            let lo = DVec2::new(rnd() * spread - spread / 2.0, rnd() * spread - spread / 3.0);
            let hi = lo + DVec2::new(rnd() * 5.0, rnd() * 5.0);
            if rnd() < 0.3 && !live.is_empty() {
                let id = live.swap_remove((rnd() * live.len() as f64) as usize);
                let (blo, bhi) = boxes[id as usize];
                grid.remove(blo, bhi, id);
                let (x0, x1, y0, y1) = cells(blo, bhi);
                for x in x0..=x1 {
                    for y in y0..=y1 {
                        let v = model.get_mut(&(x, y)).unwrap();
                        let k = v.iter().position(|&i| i == id).unwrap();
                        v.swap_remove(k);
                    }
                }
            } else {
                let id = boxes.len() as u32;
                boxes.push((lo, hi));
                live.push(id);
                grid.insert(lo, hi, id);
                let (x0, x1, y0, y1) = cells(lo, hi);
                for x in x0..=x1 {
                    for y in y0..=y1 {
                        model.entry((x, y)).or_default().push(id);
                    }
                }
            }
            let (qlo, qhi) = (lo - DVec2::splat(rnd() * 3.0), hi);
            let (x0, x1, y0, y1) = cells(qlo, qhi);
            let mut want = Vec::new();
            for x in x0..=x1 {
                for y in y0..=y1 {
                    want.extend(model.get(&(x, y)).into_iter().flatten());
                }
            }
            if x0 != x1 || y0 != y1 {
                want.sort_unstable();
                want.dedup();
            }
            let mut got = Vec::new();
            grid.query(qlo, qhi, &mut got);
            assert_eq!(got, want, "step {step}");
            let mut seen = Vec::new();
            assert!(!grid.any(qlo, qhi, |id| {
                seen.push(id);
                false
            }));
            seen.sort_unstable();
            let mut sorted = want.clone();
            sorted.sort_unstable();
            assert_eq!(seen, sorted, "each id once, step {step}");
        }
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
