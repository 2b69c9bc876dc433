//! Islands: a spanning forest over the dual graph, grown greedily (Kruskal's order) with every
//! join checked.
//!
//! Every face starts as its own island, placed by [`crate::flatten::place_face`]. Glued edges are
//! taken in increasing [`crate::weights::edge_weight`]; an edge joins the islands of its two faces
//! (the edge becomes a fold) only when
//! - both faces belong to the same saliency cluster, so each island is cut from one paper stock;
//! - the two islands are different (a second edge between the same island would close a cycle);
//! - the joined island does not overlap itself ([`crate::overlap::convex_overlap`] between every
//!   face of the smaller island, moved into place, and the faces of the larger one near it); and
//! - when a page size is given, the joined island's convex hull still fits it; and
//! - the join does not close the fan of faces around an interior vertex so nearly that the one
//!   edge left cut there becomes a slit too narrow for a glue tab: the gap left is the vertex's
//!   angle deficit `2 pi - sum of its face angles`, and it must be at least `min_slit_deg`
//!   (default 25 degrees), or so small (under `close_mm` across the slit's far end, default 0.1
//!   mm, about one sheet's thickness) that [`close_seams`] will join the paper across it; more
//!   generally, no glued edge whose two faces the join brings into one island may end up with its
//!   two copies closer than the room a tab needs (`tab_fraction` of `min(tab_mm, length / 2)`)
//!   while meeting at less than `min_slit_deg`, unless they close.
//!
//! Such slits would need sliver tabs (Blender's add-on draws them, or lets tabs overlap faces);
//! refusing them costs islands instead: about twice Blender's count on smooth meshes (see
//! `bench/results/papercraft-peers.md`).
//!
//! Refused edges are cuts. The smaller island always moves into the larger one's frame, so each
//! face moves O(log n) times and the whole forest costs O(n log n) motions plus the grid look-ups.

use crate::flatten::{join_motion, place_face};
use crate::geom::{Rigid, convex_hull, hull_fits};
use crate::gluing::{Gluing, NONE};
use crate::overlap::{Grid, bounds, boxes_overlap, convex_overlap};
use crate::weights::{WeightOptions, edge_weight};
use glam::{DVec2, DVec3};

/// Settings for [`grow_islands`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IslandOptions {
    pub weights: WeightOptions,
    /// Overlap tolerance, mm (see [`crate::overlap`]). Default 1e-7.
    pub eps_mm: f64,
    /// When set, no island grows beyond a hull that fits this (width, height) in mm.
    pub max_size_mm: Option<(f64, f64)>,
    /// The narrowest slit a join may leave at a vertex, degrees. Default 25.
    pub min_slit_deg: f64,
    /// Room a tab needs: two copies of a cut edge in one island may not come closer than this
    /// fraction of `min(tab_mm, length / 2)` unless they meet at an angle of at least
    /// `min_slit_deg` or close. 0 (no tabs) turns the slit checks off. Defaults 5 mm and 0.4.
    pub tab_mm: f64,
    pub tab_fraction: f64,
    /// Cut edges whose two copies in one island lie within this distance are closed, mm.
    /// Default 0.1.
    pub close_mm: f64,
}

impl Default for IslandOptions {
    fn default() -> Self {
        IslandOptions {
            weights: WeightOptions::default(),
            eps_mm: 1e-7,
            max_size_mm: None,
            min_slit_deg: 20.0,
            close_mm: 0.1,
            tab_mm: 5.0,
            tab_fraction: 0.4,
        }
    }
}

/// One connected piece of a net, in its own plane frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Island {
    /// Its faces; `corners[k]` is face `faces[k]`'s triangle in the island frame, corner i at
    /// the face's vertex i (counter-clockwise).
    pub faces: Vec<u32>,
    pub corners: Vec<[DVec2; 3]>,
    /// Its cluster (every face of an island has the same one).
    pub cluster: u32,
}

/// A whole net: islands and which glued sides are folds.
#[derive(Clone, Debug)]
pub struct Net {
    pub islands: Vec<Island>,
    /// For each half-edge: whether it is a fold inside its island (its partner is too). Folds form
    /// a spanning tree of each island.
    pub fold: Vec<bool>,
    /// For each half-edge: a closed seam, a glued edge outside the tree whose two copies meet
    /// in the plane (see [`close_seams`]): drawn as a fold, never cut.
    pub closed: Vec<bool>,
    /// For each face, its island and its index in that island's lists.
    pub face_island: Vec<u32>,
    pub face_slot: Vec<u32>,
    /// The partner of each closed half-edge (a copy of the gluing's, for [`Net::reindex`]).
    partner_of_closed: Vec<u32>,
    pub stats: JoinStats,
}

/// How the spanning forest was grown: joins made, and joins refused by each rule.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct JoinStats {
    pub joined: usize,
    pub cluster: usize,
    pub size: usize,
    pub overlap: usize,
    pub slit: usize,
    /// Seams closed by [`close_seams`].
    pub closed: usize,
}

impl Net {
    /// Rebuilds `face_island` and `face_slot` from the island lists, and reopens closed seams
    /// whose faces are no longer in one island.
    pub fn reindex(&mut self) {
        for (i, isl) in self.islands.iter().enumerate() {
            for (k, &f) in isl.faces.iter().enumerate() {
                self.face_island[f as usize] = i as u32;
                self.face_slot[f as usize] = k as u32;
            }
        }
        for h in 0..self.closed.len() {
            if self.closed[h] {
                let p = self.partner_of_closed[h];
                if self.face_island[h / 3] != self.face_island[(p / 3) as usize] {
                    self.closed[h] = false;
                }
            }
        }
    }

    /// The plane position of half-edge `h`'s two ends in its island's frame.
    pub fn side(&self, h: u32) -> (DVec2, DVec2) {
        let f = (h / 3) as usize;
        let i = (h % 3) as usize;
        let c = &self.islands[self.face_island[f] as usize].corners[self.face_slot[f] as usize];
        (c[i], c[(i + 1) % 3])
    }

    /// Glued sides that are not folds, once per pair (the lower half-edge first).
    pub fn cut_pairs(&self, gluing: &Gluing) -> Vec<(u32, u32)> {
        (0..self.fold.len() as u32)
            .filter_map(|h| {
                let p = gluing.partner[h as usize];
                (p != NONE && h < p && !self.fold[h as usize] && !self.closed[h as usize])
                    .then_some((h, p))
            })
            .collect()
    }
}

struct Work {
    faces: Vec<u32>,
    corners: Vec<[DVec2; 3]>,
    boxes: Vec<(DVec2, DVec2)>,
    grid: Grid,
    hull: Vec<DVec2>,
}

fn moved(r: &Rigid, t: &[DVec2; 3]) -> [DVec2; 3] {
    t.map(|p| r.apply(p))
}

/// Grows the islands; see the module docs. `pos` are the (scaled) vertex positions in mm and
/// `face_cluster` the cluster of every face.
pub fn grow_islands(
    faces: &[[u32; 3]],
    pos: &[DVec3],
    gluing: &Gluing,
    face_cluster: &[u32],
    options: &IslandOptions,
) -> Net {
    let n = faces.len();
    let glued: Vec<u32> = (0..3 * n as u32)
        .filter(|&h| gluing.partner[h as usize] != NONE && h < gluing.partner[h as usize])
        .collect();
    let mean = if glued.is_empty() {
        1.0
    } else {
        glued
            .iter()
            .map(|&h| gluing.length[h as usize])
            .sum::<f64>()
            / glued.len() as f64
    };
    let mut order: Vec<(f64, u32)> = glued
        .iter()
        .map(|&h| {
            (
                edge_weight(
                    gluing.fold_angle[h as usize],
                    gluing.length[h as usize],
                    mean,
                    &options.weights,
                ),
                h,
            )
        })
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));

    // Vertex fans: face count, glued edges around, angle sum, longest edge, folds so far.
    let nv = pos.len();
    let mut fan_faces = vec![0u32; nv];
    let mut fan_glued = vec![0u32; nv];
    let mut angle_sum = vec![0.0f64; nv];
    let mut longest = vec![0.0f64; nv];
    for f in faces {
        for i in 0..3 {
            let (v, a, b) = (
                f[i] as usize,
                f[(i + 1) % 3] as usize,
                f[(i + 2) % 3] as usize,
            );
            fan_faces[v] += 1;
            angle_sum[v] += (pos[a] - pos[v]).angle_between(pos[b] - pos[v]);
        }
    }
    for &h in &glued {
        let f = faces[(h / 3) as usize];
        let (a, b) = (
            f[(h % 3) as usize] as usize,
            f[((h % 3 + 1) % 3) as usize] as usize,
        );
        fan_glued[a] += 1;
        fan_glued[b] += 1;
        let l = gluing.length[h as usize];
        longest[a] = longest[a].max(l);
        longest[b] = longest[b].max(l);
    }
    let mut fan_folds = vec![0u32; nv];
    let min_slit = options.min_slit_deg.to_radians();
    let slit_ok = |v: usize, folds: u32| -> bool {
        if fan_glued[v] != fan_faces[v] || folds + 1 != fan_faces[v] - 1 {
            return true;
        }
        let gap = std::f64::consts::TAU - angle_sum[v];
        options.tab_mm <= 0.0
            || gap >= min_slit
            || (gap >= 0.0 && gap * longest[v] <= options.close_mm)
    };
    let cell = (1.5 * mean).max(1e-6);
    let mut work: Vec<Option<Work>> = (0..n)
        .map(|f| {
            let [a, b, c] = faces[f].map(|v| pos[v as usize]);
            let t = place_face(a, b, c);
            let mut grid = Grid::new(cell);
            let (lo, hi) = bounds(&t);
            grid.insert(lo, hi, 0);
            Some(Work {
                faces: vec![f as u32],
                corners: vec![t],
                boxes: vec![(lo, hi)],
                grid,
                hull: convex_hull(&t),
            })
        })
        .collect();
    let mut island_of: Vec<u32> = (0..n as u32).collect();
    let mut slot: Vec<u32> = vec![0; n];
    let mut fold = vec![false; 3 * n];
    let mut candidates = Vec::new();
    let mut stats = JoinStats::default();

    for &(_, h) in &order {
        let p = gluing.partner[h as usize];
        let (f, g) = ((h / 3) as usize, (p / 3) as usize);
        if face_cluster[f] != face_cluster[g] {
            stats.cluster += 1;
            continue;
        }
        let (ia, ib) = (island_of[f] as usize, island_of[g] as usize);
        if ia == ib {
            continue;
        }
        let fv = faces[f];
        let (va, vb) = (
            fv[(h % 3) as usize] as usize,
            fv[((h % 3 + 1) % 3) as usize] as usize,
        );
        if !slit_ok(va, fan_folds[va]) || !slit_ok(vb, fan_folds[vb]) {
            stats.slit += 1;
            continue;
        }
        // The larger island stays; the smaller one moves.
        let (big, small, hb, hs) =
            if work[ia].as_ref().unwrap().faces.len() >= work[ib].as_ref().unwrap().faces.len() {
                (ia, ib, h, p)
            } else {
                (ib, ia, p, h)
            };
        let side = |isl: usize, e: u32| {
            let w = work[isl].as_ref().unwrap();
            let t = &w.corners[slot[(e / 3) as usize] as usize];
            let i = (e % 3) as usize;
            (t[i], t[(i + 1) % 3])
        };
        let (p0, p1) = side(big, hb);
        let (q0, q1) = side(small, hs);
        let r = join_motion(p0, p1, q0, q1);
        let (wb, ws) = (work[big].as_ref().unwrap(), work[small].as_ref().unwrap());
        let mut ok = true;
        if let Some((w, hgt)) = options.max_size_mm {
            let mut pts = wb.hull.clone();
            pts.extend(ws.hull.iter().map(|&q| r.apply(q)));
            if !hull_fits(&convex_hull(&pts), w, hgt) {
                ok = false;
                stats.size += 1;
            }
        }
        if ok {
            'outer: for t in &ws.corners {
                let t = moved(&r, t);
                let (lo, hi) = bounds(&t);
                wb.grid.query(lo, hi, &mut candidates);
                for &c in &candidates {
                    let (clo, chi) = wb.boxes[c as usize];
                    if boxes_overlap(lo, hi, clo, chi, options.eps_mm)
                        && convex_overlap(&t, &wb.corners[c as usize], options.eps_mm)
                    {
                        ok = false;
                        stats.overlap += 1;
                        break 'outer;
                    }
                }
            }
        }
        if ok && options.tab_mm > 0.0 {
            // Every glued pair between the two islands becomes a pair of copies in one island.
            'pairs: for (k, &face) in ws.faces.iter().enumerate() {
                for i in 0..3u32 {
                    let s = 3 * face + i;
                    let q = gluing.partner[s as usize];
                    if q == NONE || s == hs || island_of[(q / 3) as usize] as usize != big {
                        continue;
                    }
                    let t = &ws.corners[k];
                    let (q0, q1) = (r.apply(t[i as usize]), r.apply(t[((i + 1) % 3) as usize]));
                    let u = &wb.corners[slot[(q / 3) as usize] as usize];
                    let j = (q % 3) as usize;
                    let (p0, p1) = (u[j], u[(j + 1) % 3]);
                    let (d0, d1) = (q0.distance(p1), q1.distance(p0));
                    if d0 <= options.close_mm && d1 <= options.close_mm {
                        continue; // will be closed
                    }
                    let room =
                        options.tab_fraction * options.tab_mm.min(0.5 * gluing.length[s as usize]);
                    let angle = (q1 - q0).angle_to(p0 - p1).abs();
                    if d0.min(d1) < room && angle < min_slit {
                        ok = false;
                        stats.slit += 1;
                        break 'pairs;
                    }
                }
            }
        }
        if !ok {
            continue;
        }
        let ws = work[small].take().unwrap();
        let wb = work[big].as_mut().unwrap();
        let mut pts = std::mem::take(&mut wb.hull);
        pts.extend(ws.hull.iter().map(|&q| r.apply(q)));
        wb.hull = convex_hull(&pts);
        for (k, (&face, t)) in ws.faces.iter().zip(&ws.corners).enumerate() {
            let _ = k;
            let t = moved(&r, t);
            let id = wb.faces.len() as u32;
            let (lo, hi) = bounds(&t);
            wb.grid.insert(lo, hi, id);
            island_of[face as usize] = big as u32;
            slot[face as usize] = id;
            wb.faces.push(face);
            wb.corners.push(t);
            wb.boxes.push((lo, hi));
        }
        fold[h as usize] = true;
        fold[p as usize] = true;
        stats.joined += 1;
        fan_folds[va] += 1;
        fan_folds[vb] += 1;
    }

    let islands: Vec<Island> = work
        .into_iter()
        .flatten()
        .map(|w| Island {
            cluster: face_cluster[w.faces[0] as usize],
            faces: w.faces,
            corners: w.corners,
        })
        .collect();
    let mut net = Net {
        islands,
        fold,
        closed: vec![false; 3 * n],
        face_island: vec![0; n],
        face_slot: vec![0; n],
        partner_of_closed: gluing.partner.clone(),
        stats,
    };
    net.reindex();
    net.stats.closed = close_seams(&mut net, gluing, options.close_mm);
    net
}

/// Closes every cut edge whose two faces lie in one island with the two plane copies of the
/// edge within `close_mm` of each other (both ends): the paper is continuous there (a flat or
/// nearly flat vertex inside an island), so cutting it would leave a slit with no room for a tab.
/// Returns how many were closed.
pub fn close_seams(net: &mut Net, gluing: &Gluing, close_mm: f64) -> usize {
    let mut count = 0;
    for (h, p) in net.cut_pairs(gluing) {
        if net.face_island[(h / 3) as usize] != net.face_island[(p / 3) as usize] {
            continue;
        }
        let (a, b) = net.side(h);
        let (c, d) = net.side(p);
        if a.distance(d) <= close_mm && b.distance(c) <= close_mm {
            net.closed[h as usize] = true;
            net.closed[p as usize] = true;
            count += 1;
        }
    }
    count
}
