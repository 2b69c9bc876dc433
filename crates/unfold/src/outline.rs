//! Island outlines: the boundary of an island as linked sides, and its cut lines as closed
//! loops, tabs included, in the order a knife or a cutting plotter follows them.
//!
//! The sides of an island's faces that are not folds form its boundary; corners joined through
//! folds are one plane vertex. Loops follow the boundary with the island on the left; where an
//! island touches itself at a vertex (two boundary wedges), the loop takes the side that turns
//! least clockwise from the way it came, so loops never cross. A side with a tab is replaced by
//! the tab's three outer sides.

use crate::gluing::Gluing;
use crate::islands::Net;
use crate::overlap::FastMap as HashMap;
use glam::DVec2;
use mesh::topology::UnionFind;

/// The boundary of one island: its sides (half-edges) and, for each, the next side along the
/// boundary (island on the left), when the boundary closes there.
#[derive(Clone, Debug, Default)]
pub struct Boundary {
    pub sides: Vec<u32>,
    pub next: HashMap<u32, u32>,
    pub prev: HashMap<u32, u32>,
}

/// Links the boundary sides of island `island`; see the module docs.
pub fn boundary(net: &Net, gluing: &Gluing, island: usize) -> Boundary {
    let isl = &net.islands[island];
    let n = isl.faces.len();
    let mut uf = UnionFind::new(3 * n);
    let mut sides = Vec::new();
    for (k, &f) in isl.faces.iter().enumerate() {
        for i in 0..3u32 {
            let h = 3 * f + i;
            if net.fold[h as usize] || net.closed[h as usize] {
                let p = gluing.partner[h as usize];
                let (g, j) = (p / 3, p % 3);
                let kg = net.face_slot[g as usize];
                uf.union(3 * k as u32 + i, 3 * kg + (j + 1) % 3);
                uf.union(3 * k as u32 + (i + 1) % 3, 3 * kg + j);
            } else {
                sides.push((k as u32, i, h));
            }
        }
    }
    let ends: Vec<(u32, u32)> = sides
        .iter()
        .map(|&(k, i, _)| (uf.find(3 * k + i), uf.find(3 * k + (i + 1) % 3)))
        .collect();
    let mut from: HashMap<u32, Vec<usize>> = HashMap::default();
    for (s, &(a, _)) in ends.iter().enumerate() {
        from.entry(a).or_default().push(s);
    }
    let point = |s: usize| {
        let (k, i, _) = sides[s];
        let t = &isl.corners[k as usize];
        (t[i as usize], t[((i + 1) % 3) as usize])
    };
    let mut out = Boundary {
        sides: sides.iter().map(|s| s.2).collect(),
        ..Boundary::default()
    };
    for s in 0..sides.len() {
        let (a, b) = point(s);
        let back = a - b;
        let mut best: Option<(f64, usize)> = None;
        for &c in from.get(&ends[s].1).map(Vec::as_slice).unwrap_or(&[]) {
            let (ca, cb) = point(c);
            let mut cw = back.to_angle() - (cb - ca).to_angle();
            while cw <= 1e-12 {
                cw += std::f64::consts::TAU;
            }
            while cw > std::f64::consts::TAU {
                cw -= std::f64::consts::TAU;
            }
            if best.is_none_or(|(b, bc)| cw < b || (cw == b && c < bc)) {
                best = Some((cw, c));
            }
        }
        if let Some((_, c)) = best {
            out.next.insert(sides[s].2, sides[c].2);
            out.prev.insert(sides[c].2, sides[s].2);
        }
    }
    out
}

/// The cut loops of island `island`; `tab_of` gives the tab polygon on a side, if any.
pub fn cut_loops(
    net: &Net,
    gluing: &Gluing,
    island: usize,
    tab_of: &HashMap<u32, [DVec2; 4]>,
) -> Vec<Vec<DVec2>> {
    let b = boundary(net, gluing, island);
    let mut used: HashMap<u32, bool> = b.sides.iter().map(|&s| (s, false)).collect();
    let mut loops = Vec::new();
    for &start in &b.sides {
        if used[&start] {
            continue;
        }
        let mut pts = Vec::new();
        let mut s = start;
        loop {
            used.insert(s, true);
            let (a, _) = net.side(s);
            pts.push(a);
            if let Some(t) = tab_of.get(&s) {
                pts.push(t[3]);
                pts.push(t[2]);
            }
            match b.next.get(&s) {
                Some(&n) if !used[&n] => s = n,
                _ => break,
            }
        }
        loops.push(pts);
    }
    loops
}
