//! Islands: a spanning forest over the dual graph, grown greedily with every join checked.
//!
//! Every face starts as its own island, placed by [`crate::flatten::place_face`]. Glued edges are
//! tried one at a time; an edge joins the islands of its two faces (the edge becomes a fold) only
//! when
//! - both faces belong to the same saliency cluster, so each island is cut from one paper stock;
//! - the two islands are different (a second edge between the same island would close a cycle);
//! - the joined island does not overlap itself ([`crate::overlap::convex_overlap`] between every
//!   face of the smaller island, moved into place, and the faces of the larger one near it); and
//! - when a page size is given, the joined island's convex hull still fits it; and
//! - the join does not close the fan of faces around an interior vertex so nearly that the one
//!   edge left cut there becomes a slit too narrow for a glue tab: the gap left is the vertex's
//!   angle deficit `2 pi - sum of its face angles`, and it must be at least `min_slit_deg`
//!   (default 20 degrees), or so small (under `close_mm` across the slit's far end, default 0.1
//!   mm, about one sheet's thickness) that [`close_seams`] will join the paper across it; more
//!   generally, no glued edge whose two faces the join brings into one island may end up with its
//!   two copies closer than the room a tab needs (`tab_fraction` of `min(tab_mm, length / 2)`)
//!   while meeting at less than `min_slit_deg`, unless they close.
//!
//! Such slits would need sliver tabs (Blender's add-on draws them, or lets tabs overlap faces).
//! Refusing them means a vertex with a small, nonzero angle deficit (most vertices of a smooth
//! mesh) may take at most `faces - 2` folds: its fan is split into at least two wedges, so
//! islands grow as branching strips. Such budgets run out in Kruskal's plain order (lowest
//! [`crate::weights::edge_weight`] first, as Blender's add-on): faces whose every edge has a
//! spent vertex are stranded as islands of one or two faces. So the order adapts (a "most
//! constrained first" rule): an island left with at most `urgent_options` edges it could still
//! join by (live edges: untried, to another island of its cluster, not blocked by a spent fan)
//! has those edges tried next, fewest options first, then lowest weight; otherwise edges go in
//! weight order. An island's options are counted as edges are tried and fans run out, and its
//! edges are queued when the count drops to the limit. On the shared meshes this halves the
//! islands of plain Kruskal before [`crate::merge`] joins more.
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
    /// The narrowest slit a join may leave at a vertex, degrees. Default 20.
    pub min_slit_deg: f64,
    /// Room a tab needs: two copies of a cut edge in one island may not come closer than this
    /// fraction of `min(tab_mm, length / 2)` unless they meet at an angle of at least
    /// `min_slit_deg` or close. 0 (no tabs) turns the slit checks off. Defaults 5 mm and 0.4.
    pub tab_mm: f64,
    pub tab_fraction: f64,
    /// Cut edges whose two copies in one island lie within this distance are closed, mm.
    /// Default 0.1.
    pub close_mm: f64,
    /// Islands left with at most this many edges they could still join by are joined first,
    /// fewest first (0: plain Kruskal order). Default 4.
    pub urgent_options: usize,
    /// Restarts: a deterministic noise in `[0, jitter)` added to every edge weight, from
    /// `seed`. Default 0.
    pub jitter: f64,
    pub seed: u64,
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
            urgent_options: 4,
            jitter: 0.0,
            seed: 0,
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

    /// [`Net::reindex`] for a net that was indexed before only `changed` islands changed
    /// their face lists: their faces are indexed again, and closed seams on their faces that no
    /// longer lie in one island are reopened (the rest of the net is as it was).
    pub fn reindex_islands(&mut self, changed: &[usize]) {
        for &i in changed {
            for (k, &f) in self.islands[i].faces.iter().enumerate() {
                self.face_island[f as usize] = i as u32;
                self.face_slot[f as usize] = k as u32;
            }
        }
        for &i in changed {
            for &f in &self.islands[i].faces {
                for h in 3 * f as usize..3 * f as usize + 3 {
                    if self.closed[h] {
                        let p = self.partner_of_closed[h];
                        if self.face_island[h / 3] != self.face_island[(p / 3) as usize] {
                            self.closed[h] = false;
                        }
                    }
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
    /// The faces by box, once there are [`GRID_FROM`] of them (a scan of `boxes` is quicker
    /// for fewer).
    grid: Option<Grid>,
    /// Bounding box, and the convex hull when known (it is only needed once the box is larger
    /// than the page).
    lo: DVec2,
    hi: DVec2,
    hull: Option<Vec<DVec2>>,
}

/// Islands of at least this many faces find their faces near a box through a grid.
const GRID_FROM: usize = 16;

impl Work {
    /// Whether `f` holds for a face whose box may meet `lo..hi` (each face asked at most once).
    fn any_near(&self, lo: DVec2, hi: DVec2, f: impl FnMut(u32) -> bool) -> bool {
        match &self.grid {
            Some(g) => g.any(lo, hi, f),
            None => (0..self.faces.len() as u32).any(f),
        }
    }

    /// Adds a face (its id is the next slot) to the lists and the grid, which is built once the
    /// island is large enough.
    fn push(&mut self, face: u32, t: [DVec2; 3], cell: f64) {
        let (lo, hi) = bounds(&t);
        self.faces.push(face);
        self.corners.push(t);
        self.boxes.push((lo, hi));
        match &mut self.grid {
            Some(g) => g.insert(lo, hi, (self.faces.len() - 1) as u32),
            None if self.faces.len() >= GRID_FROM => {
                let mut g = Grid::with_room(cell, 2 * self.boxes.len(), self.lo, self.hi);
                for (k, &(lo, hi)) in self.boxes.iter().enumerate() {
                    g.insert(lo, hi, k as u32);
                }
                self.grid = Some(g);
            }
            None => {}
        }
    }

    fn hull(&mut self) -> &[DVec2] {
        if self.hull.is_none() {
            let pts: Vec<DVec2> = self.corners.iter().flatten().copied().collect();
            self.hull = Some(convex_hull(&pts));
        }
        self.hull.as_deref().unwrap()
    }
}

fn moved(r: &Rigid, t: &[DVec2; 3]) -> [DVec2; 3] {
    t.map(|p| r.apply(p))
}

/// A heap entry: fewest options first, then lowest weight, then lowest half-edge.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Urgent {
    options: u32,
    weight: f64,
    h: u32,
}

impl Eq for Urgent {}

impl Ord for Urgent {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        // Reversed: BinaryHeap pops the greatest.
        o.options
            .cmp(&self.options)
            .then(o.weight.total_cmp(&self.weight))
            .then(o.h.cmp(&self.h))
    }
}

impl PartialOrd for Urgent {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}

/// A deterministic number in [0, 1) from a seed and a half-edge (SplitMix64).
fn noise(seed: u64, h: u32) -> f64 {
    let mut z = seed
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add(h as u64)
        .wrapping_add(0x632B_E59B_D9B4_E019);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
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
    let mut weight = vec![0.0f64; 3 * n];
    for &h in &glued {
        weight[h as usize] = edge_weight(
            gluing.fold_angle[h as usize],
            gluing.length[h as usize],
            mean,
            &options.weights,
        ) + options.jitter * noise(options.seed, h);
    }
    let mut order: Vec<u32> = glued.clone();
    order.sort_by(|&a, &b| {
        weight[a as usize]
            .total_cmp(&weight[b as usize])
            .then(a.cmp(&b))
    });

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
    let ends = |h: u32| {
        let f = faces[(h / 3) as usize];
        (
            f[(h % 3) as usize] as usize,
            f[((h % 3 + 1) % 3) as usize] as usize,
        )
    };
    let mut vertex_edges: Vec<Vec<u32>> = vec![Vec::new(); nv];
    for &h in &glued {
        let (a, b) = ends(h);
        fan_glued[a] += 1;
        fan_glued[b] += 1;
        let l = gluing.length[h as usize];
        longest[a] = longest[a].max(l);
        longest[b] = longest[b].max(l);
        vertex_edges[a].push(h);
        vertex_edges[b].push(h);
    }
    let mut fan_folds = vec![0u32; nv];
    let min_slit = options.min_slit_deg.to_radians();
    // Whether one more fold at v keeps an open slit wide enough (or closable).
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
            let (lo, hi) = bounds(&t);
            Some(Work {
                faces: vec![f as u32],
                corners: vec![t],
                boxes: vec![(lo, hi)],
                grid: None,
                lo,
                hi,
                hull: None,
            })
        })
        .collect();
    let mut island_of: Vec<u32> = (0..n as u32).collect();
    let mut slot: Vec<u32> = vec![0; n];
    let mut fold = vec![false; 3 * n];
    let mut stats = JoinStats::default();

    // Live edges: glued, not yet tried, between two islands of one cluster, not blocked by a
    // slit; `options_of[i]` counts island i's live edges.
    let mut live = vec![false; 3 * n];
    let mut options_of = vec![0u32; n];
    for &h in &glued {
        let g = (gluing.partner[h as usize] / 3) as usize;
        let f = (h / 3) as usize;
        if face_cluster[f] != face_cluster[g] {
            stats.cluster += 1;
            continue;
        }
        live[h as usize] = true;
        options_of[f] += 1;
        options_of[g] += 1;
    }
    let urgent_limit = options.urgent_options as u32;
    let mut heap: std::collections::BinaryHeap<Urgent> = Default::default();
    // The option count each edge was last queued with (0: never).
    let mut queued = vec![0u32; 3 * n];
    let mut touched: Vec<usize> = Vec::new();
    let mut next = 0usize;

    loop {
        // Islands left with few options have their edges tried first.
        for isl in touched.drain(..) {
            let c = options_of[isl];
            if c == 0 || c > urgent_limit {
                continue;
            }
            let Some(w) = work[isl].as_ref() else {
                continue;
            };
            for &face in &w.faces {
                for i in 0..3u32 {
                    let s = 3 * face + i;
                    let q = gluing.partner[s as usize];
                    if q == NONE {
                        continue;
                    }
                    let e = s.min(q);
                    // An edge already waiting with this count needs no second entry (a popped
                    // edge is no longer live, so a live edge's last entry still waits).
                    if live[e as usize] && queued[e as usize] != c {
                        queued[e as usize] = c;
                        heap.push(Urgent {
                            options: c,
                            weight: weight[e as usize],
                            h: e,
                        });
                    }
                }
            }
        }
        let h = if let Some(u) = heap.pop() {
            u.h
        } else if next < order.len() {
            next += 1;
            order[next - 1]
        } else {
            break;
        };
        if !live[h as usize] {
            continue;
        }
        live[h as usize] = false;
        let p = gluing.partner[h as usize];
        let (f, g) = ((h / 3) as usize, (p / 3) as usize);
        let (ia, ib) = (island_of[f] as usize, island_of[g] as usize);
        options_of[ia] -= 1;
        options_of[ib] -= 1;
        let (va, vb) = ends(h);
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
        let mut ok = true;
        // The joined box (the moved box's corners), or the joined hull when the box is too big.
        let (s_lo, s_hi) = {
            let ws = work[small].as_ref().unwrap();
            let (a, b) = (ws.lo, ws.hi);
            bounds(&[a, DVec2::new(b.x, a.y), b, DVec2::new(a.x, b.y)].map(|q| r.apply(q)))
        };
        let (j_lo, j_hi) = {
            let wb = work[big].as_ref().unwrap();
            (wb.lo.min(s_lo), wb.hi.max(s_hi))
        };
        let mut j_hull = None;
        if let Some((w, hgt)) = options.max_size_mm {
            let d = j_hi - j_lo;
            // Once a box is larger than the page it stays so: such islands keep their hull.
            if !((d.x <= w && d.y <= hgt) || (d.x <= hgt && d.y <= w)) {
                let mut pts = work[big].as_mut().unwrap().hull().to_vec();
                pts.extend(
                    work[small]
                        .as_mut()
                        .unwrap()
                        .hull()
                        .iter()
                        .map(|&q| r.apply(q)),
                );
                let h = convex_hull(&pts);
                if hull_fits(&h, w, hgt) {
                    j_hull = Some(h);
                } else {
                    ok = false;
                    stats.size += 1;
                }
            }
        }
        let (wb, ws) = (work[big].as_ref().unwrap(), work[small].as_ref().unwrap());
        if ok {
            'outer: for t in &ws.corners {
                let t = moved(&r, t);
                let (lo, hi) = bounds(&t);
                let hit = wb.any_near(lo, hi, |c| {
                    let (clo, chi) = wb.boxes[c as usize];
                    boxes_overlap(lo, hi, clo, chi, options.eps_mm)
                        && convex_overlap(&t, &wb.corners[c as usize], options.eps_mm)
                });
                if hit {
                    ok = false;
                    stats.overlap += 1;
                    break 'outer;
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
            touched.extend([ia, ib]);
            continue;
        }
        // Join: the live edges between the two islands become inner edges.
        let ws = work[small].take().unwrap();
        let mut inner = 0;
        for &face in &ws.faces {
            for i in 0..3u32 {
                let s = 3 * face + i;
                let q = gluing.partner[s as usize];
                if q != NONE && island_of[(q / 3) as usize] as usize == big {
                    let e = s.min(q);
                    if live[e as usize] {
                        live[e as usize] = false;
                        inner += 1;
                    }
                }
            }
        }
        options_of[big] = options_of[big] + options_of[small] - 2 * inner;
        options_of[small] = 0;
        let wb = work[big].as_mut().unwrap();
        wb.lo = j_lo;
        wb.hi = j_hi;
        wb.hull = j_hull;
        for (&face, t) in ws.faces.iter().zip(&ws.corners) {
            island_of[face as usize] = big as u32;
            slot[face as usize] = wb.faces.len() as u32;
            wb.push(face, moved(&r, t), cell);
        }
        fold[h as usize] = true;
        fold[p as usize] = true;
        stats.joined += 1;
        touched.push(big);
        // A fan that may take no more folds blocks its other edges.
        for v in [va, vb] {
            fan_folds[v] += 1;
            if slit_ok(v, fan_folds[v]) {
                continue;
            }
            for &e in &vertex_edges[v] {
                if live[e as usize] {
                    live[e as usize] = false;
                    stats.slit += 1;
                    let (x, y) = (
                        island_of[(e / 3) as usize] as usize,
                        island_of[(gluing.partner[e as usize] / 3) as usize] as usize,
                    );
                    options_of[x] -= 1;
                    options_of[y] -= 1;
                    touched.extend([x, y]);
                }
            }
        }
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
