//! Merging islands once every cut edge has its tab: islands, or branches of islands, are glued
//! onto a neighbour along a cut edge between them whenever the result passes the exact checks, so
//! the net keeps every law and ends with fewer islands.
//!
//! The spanning forest of [`crate::islands`] refuses joins by rules of thumb about the room tabs
//! will need (the slit rules), and [`crate::split`] cuts islands whose tabs found no room. Here a
//! join is judged on the real drawing instead. A *move* takes a part of an island (the whole
//! island, or the branch on one side of one of its folds, which is then cut) and glues it rigidly
//! onto another island along a cut edge between them (the only motion allowed: the one that lays
//! one copy of the edge on the other, reversed; nothing is mirrored). It is kept only when
//! - no face of the moved part overlaps a face of the island it joins
//!   ([`crate::overlap::convex_overlap`]);
//! - every tab still has room: the tab on the glued edge goes (it is a fold now), tabs of edges
//!   whose two copies now meet within `close_mm` go (closed seams, as
//!   [`crate::islands::close_seams`]), and every tab that now covers a face or another tab, and
//!   the new cut edge of a branch move (and any closed seam it reopens), gets a tab placed again,
//!   on either side of its edge (the side in another island included), with the shapes of
//!   [`crate::tabs::shapes`] down to the lowest allowed height; if one finds no room the move is
//!   refused;
//! - every island involved still fits the printable area with its tabs.
//!
//! Whole islands are joined first, smallest island first (small islands are the fiddly ones to
//! build), in passes until one joins nothing. Then each island of at most `dissolve_faces` faces,
//! smallest first, is dissolved: its branches, smallest first, move onto neighbouring islands
//! one at a time until the rest joins whole (one island fewer) or nothing moves (the same count).
//! A move never adds an island. In [`TabMode::Both`] nothing is merged.

use crate::flatten::join_motion;
use crate::geom::{Rigid, convex_hull, fitting_box};
use crate::gluing::{Gluing, NONE};
use crate::islands::{Island, Net};
use crate::overlap::{FastSet, Grid, bounds, boxes_overlap, convex_overlap};
use crate::tabs::{Tab, TabMode, TabOptions, shapes};
use glam::DVec2;
use rayon::prelude::*;

/// Settings for [`merge_islands`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MergeOptions {
    /// Overlap tolerance, mm.
    pub eps_mm: f64,
    /// Cut edges whose two copies meet within this distance are closed, mm.
    pub close_mm: f64,
    /// The printable area (width, height), mm.
    pub page_mm: (f64, f64),
    pub tabs: TabOptions,
    /// Passes of whole-island joins at most.
    pub max_passes: usize,
    /// Islands of at most this many faces are dissolved branch by branch (0: none).
    pub dissolve_faces: usize,
    /// The largest branch moved at once, faces.
    pub branch_faces: usize,
    /// Rounds of dissolving (each over all small islands, smallest first).
    pub dissolve_rounds: usize,
}

/// What [`merge_islands`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct MergeStats {
    /// Whole islands joined onto another.
    pub merged: usize,
    /// Branches moved from one island onto another.
    pub branches_moved: usize,
    /// Tabs placed again because a move covered them or cut a new edge.
    pub tabs_placed: usize,
    /// Seams closed by moves.
    pub closed: usize,
    /// Moves refused because faces would overlap, a tab found no room, or a page was too small.
    pub refused_faces: usize,
    pub refused_tabs: usize,
    pub refused_page: usize,
}

struct Isl {
    faces: Vec<u32>,
    corners: Vec<[DVec2; 3]>,
    /// Each face's bounds (by slot, as `corners`).
    boxes: Vec<(DVec2, DVec2)>,
    face_grid: Grid,
    /// Sides carrying a tab in this island (ids in `tab_grid`).
    tabs: Vec<u32>,
    tab_grid: Grid,
    /// Bounding box of faces and tabs (never smaller than the truth: removed tabs and faces may
    /// stay in it), and their convex hull when known.
    lo: DVec2,
    hi: DVec2,
    hull: Option<Vec<DVec2>>,
    cluster: u32,
}

/// Which faces of an island a check looks at: all, or those in (or out of) the moving part.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Sel {
    All(usize),
    Part(usize, bool),
}

impl Sel {
    fn island(self) -> usize {
        match self {
            Sel::All(i) | Sel::Part(i, _) => i,
        }
    }
}

/// Where a side lies during a move: the joined island (target plus moved part, in the target's
/// frame), the rest of the island the part leaves, or another island.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Loc {
    Joined,
    Rest,
    Other(usize),
}

/// A move: (glued side, cut fold side or NONE, part size, target island).
type MoveKey = (u32, u32, u32, u32);

struct State<'a> {
    gluing: &'a Gluing,
    o: &'a MergeOptions,
    isl: Vec<Option<Isl>>,
    island_of: Vec<u32>,
    slot: Vec<u32>,
    /// Tab polygon and height by side, in its island's frame.
    tab: Vec<Option<([DVec2; 4], f64)>>,
    fold: Vec<bool>,
    closed: Vec<bool>,
    /// Faces of the moving part (set during a move).
    in_part: Vec<bool>,
    /// How often each island lost faces (its face list was rebuilt).
    shrunk: Vec<u32>,
    /// Visit marks for [`State::branch`].
    seen: Vec<u32>,
    /// Each face's index in the island being dissolved, as it was when that began.
    local: Vec<u32>,
    stamp: u32,
    /// Moves refused for overlapping faces: (glued side, cut fold or NONE, part size, target).
    /// The same part moved onto the same island (which only grows) overlaps again. Only whole
    /// moves come here: branch moves (of [`State::dissolve`]) have their faces checked before
    /// [`State::try_move`], which then checks no faces, so no branch key is ever in it.
    face_fail: FastSet<MoveKey>,
    /// Moves refused for want of room for a tab, with the target's size then: not tried again
    /// until the target changed (a heuristic: other islands may have changed too).
    tab_fail: FastSet<(MoveKey, u32)>,
    cand: Vec<u32>,
}

/// A move under test: `part` of island `from` (all of it when `cut` is None) onto island `to`,
/// by motion `r` (from's frame to to's), `inv` its inverse.
struct Move {
    from: usize,
    to: usize,
    whole: bool,
    r: Rigid,
    inv: Rigid,
}

fn moved<const N: usize>(r: &Rigid, p: &[DVec2; N]) -> [DVec2; N] {
    p.map(|q| r.apply(q))
}

fn fits(points: &[DVec2], page: (f64, f64)) -> bool {
    fitting_box(points, &[], page.0, page.1).is_some()
}

/// Whether a box fits the page, turned by a quarter or not.
fn box_fits(lo: DVec2, hi: DVec2, page: (f64, f64)) -> bool {
    let d = hi - lo;
    (d.x <= page.0 && d.y <= page.1) || (d.x <= page.1 && d.y <= page.0)
}

/// Bounds of a set of points, grown from `(lo, hi)`.
fn grow_box(lo: DVec2, hi: DVec2, pts: &[DVec2]) -> (DVec2, DVec2) {
    pts.iter().fold((lo, hi), |(l, h), &p| (l.min(p), h.max(p)))
}

impl State<'_> {
    /// The convex hull of island `i`'s faces and tabs (computed when unknown).
    fn hull_of(&mut self, i: usize) -> Vec<DVec2> {
        let w = self.isl[i].as_ref().unwrap();
        if let Some(h) = &w.hull {
            return h.clone();
        }
        let mut pts: Vec<DVec2> = w.corners.iter().flatten().copied().collect();
        for &s in &w.tabs {
            pts.extend_from_slice(&self.tab[s as usize].unwrap().0);
        }
        let h = convex_hull(&pts);
        self.isl[i].as_mut().unwrap().hull = Some(h.clone());
        h
    }

    fn len(&self, i: usize) -> usize {
        self.isl[i].as_ref().map_or(0, |x| x.faces.len())
    }

    fn side_of(&self, h: u32) -> (DVec2, DVec2) {
        let f = (h / 3) as usize;
        let i = (h % 3) as usize;
        let c = &self.isl[self.island_of[f] as usize]
            .as_ref()
            .unwrap()
            .corners[self.slot[f] as usize];
        (c[i], c[(i + 1) % 3])
    }

    fn takes(&self, sel: Sel, face: u32) -> bool {
        match sel {
            Sel::All(_) => true,
            Sel::Part(_, want) => self.in_part[face as usize] == want,
        }
    }

    /// Whether polygon `poly` (in the island's frame) overlaps a selected face.
    fn hits_face(&mut self, sel: Sel, poly: &[DVec2]) -> bool {
        let eps = self.o.eps_mm;
        let w = self.isl[sel.island()].as_ref().unwrap();
        let (lo, hi) = bounds(poly);
        // The island's box holds every face box: past it, no face box passes the test below.
        if !boxes_overlap(lo, hi, w.lo, w.hi, eps) {
            return false;
        }
        w.face_grid.any(lo, hi, |c| {
            if !match sel {
                Sel::All(_) => true,
                Sel::Part(_, want) => self.in_part[w.faces[c as usize] as usize] == want,
            } {
                return false;
            }
            let t = &w.corners[c as usize];
            let (tlo, thi) = w.boxes[c as usize];
            boxes_overlap(lo, hi, tlo, thi, eps) && convex_overlap(poly, t, eps)
        })
    }

    /// Whether `poly` (in the island's frame) overlaps a selected tab not in `skip`.
    fn hits_tab(&self, sel: Sel, poly: &[DVec2], skip: &[u32]) -> bool {
        let eps = self.o.eps_mm;
        let w = self.isl[sel.island()].as_ref().unwrap();
        let (lo, hi) = bounds(poly);
        // Clear of the island's box (which holds every tab), `poly` is apart from every tab.
        if hi.x < w.lo.x || hi.y < w.lo.y || lo.x > w.hi.x || lo.y > w.hi.y {
            return false;
        }
        w.tab_grid.any(lo, hi, |s| {
            !skip.contains(&s)
                && self.takes(sel, s / 3)
                && self.tab[s as usize].is_some_and(|(t, _)| convex_overlap(poly, &t, eps))
        })
    }

    /// Selected tabs (sides) that `poly` (in the island's frame) overlaps, skipping `skip`, in
    /// the grid's order (the order conflicts are placed again in).
    fn hit_tabs(&mut self, sel: Sel, poly: &[DVec2], skip: &[u32], out: &mut Vec<u32>) {
        let eps = self.o.eps_mm;
        let w = self.isl[sel.island()].as_ref().unwrap();
        let (lo, hi) = bounds(poly);
        // Clear of the island's box (which holds every tab), `poly` is apart from every tab.
        if hi.x < w.lo.x || hi.y < w.lo.y || lo.x > w.hi.x || lo.y > w.hi.y {
            return;
        }
        w.tab_grid.query(lo, hi, &mut self.cand);
        for &s in &self.cand {
            if skip.contains(&s) || !self.takes(sel, s / 3) {
                continue;
            }
            if let Some((t, _)) = &self.tab[s as usize]
                && convex_overlap(poly, t, eps)
            {
                out.push(s);
            }
        }
    }

    /// The free angle outside the selected faces at point `at`, turning from direction `from`
    /// clockwise (`cw`) or counter-clockwise to the nearest face side there, degrees (at most
    /// 180).
    fn free_angle(&mut self, sel: Sel, at: DVec2, from: DVec2, cw: bool) -> f64 {
        let w = self.isl[sel.island()].as_ref().unwrap();
        let in_part = &self.in_part;
        crate::tabs::free_angle(&w.corners, &w.face_grid, at, from, cw, |c| match sel {
            Sel::All(_) => true,
            Sel::Part(_, want) => in_part[w.faces[c as usize] as usize] == want,
        })
    }

    /// The narrowest free angle (degrees) at one end of a side of length `l` that still takes
    /// the lowest allowed tab (leaning one degree inside it, 60 degrees at the other end, or 90
    /// on a side too short for 60).
    fn narrowest(&self, l: f64) -> f64 {
        let t = &self.o.tabs;
        let h = crate::tabs::heights(l, t).1;
        if h <= 0.0 {
            return 0.0;
        }
        // The other end at 60 degrees, or at 90 where a short side needs steep ends.
        let cot60 = 1.0 / 60f64.to_radians().tan();
        let other = if l - 2.0 * h * cot60 >= 0.1 * l {
            cot60
        } else {
            0.0
        };
        let cot = (0.9 * l / h - other).max(1e-9);
        (1.0 / cot).atan().to_degrees() + 1.0 - 1e-6
    }

    fn mover(&self, m: &Move) -> Sel {
        if m.whole {
            Sel::All(m.from)
        } else {
            Sel::Part(m.from, true)
        }
    }

    fn locate(&self, m: &Move, s: u32) -> Loc {
        let i = self.island_of[(s / 3) as usize] as usize;
        if i == m.to || (i == m.from && (m.whole || self.in_part[(s / 3) as usize])) {
            Loc::Joined
        } else if i == m.from {
            Loc::Rest
        } else {
            Loc::Other(i)
        }
    }

    /// Side `s` in the frame of its location.
    fn side_at(&self, m: &Move, s: u32) -> (DVec2, DVec2) {
        let (a, b) = self.side_of(s);
        if self.island_of[(s / 3) as usize] as usize == m.from && self.locate(m, s) == Loc::Joined {
            (m.r.apply(a), m.r.apply(b))
        } else {
            (a, b)
        }
    }

    /// The faces and tabs (not in `skip`) that any of the tab shapes `list` at `loc` could meet,
    /// gathered once for [`State::clear_near`] (each shape gets the answer a query of its own
    /// would give: what a shape overlaps shares a grid cell with it, so it is in the union's cells).
    fn near(&mut self, m: &Move, loc: Loc, list: &[([DVec2; 4], f64)], skip: &[u32]) -> Near {
        let mut near = Near::with_capacity(16);
        let union = |polys: &mut dyn Iterator<Item = [DVec2; 4]>| {
            polys.fold(
                (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
                |(l, h), p| {
                    let (a, b) = bounds(&p);
                    (l.min(a), h.max(b))
                },
            )
        };
        let (lo, hi) = union(&mut list.iter().map(|x| x.0));
        let (sel, back) = match loc {
            Loc::Joined => (Sel::All(m.to), Some(self.mover(m))),
            Loc::Rest => (Sel::Part(m.from, false), None),
            Loc::Other(i) => (Sel::All(i), None),
        };
        self.gather(sel, lo, hi, skip, &mut near.faces, &mut near.tabs);
        if let Some(b) = back {
            let (blo, bhi) = union(&mut list.iter().map(|x| moved(&m.inv, &x.0)));
            near.back_faces.reserve(16);
            near.back_tabs.reserve(16);
            self.gather(b, blo, bhi, skip, &mut near.back_faces, &mut near.back_tabs);
            near.back = true;
        }
        near
    }

    fn gather(
        &mut self,
        sel: Sel,
        lo: DVec2,
        hi: DVec2,
        skip: &[u32],
        faces: &mut Vec<([DVec2; 3], DVec2, DVec2)>,
        tabs: &mut Vec<([DVec2; 4], DVec2, DVec2)>,
    ) {
        let w = self.isl[sel.island()].as_ref().unwrap();
        w.face_grid.any(lo, hi, |c| {
            if self.takes(sel, w.faces[c as usize]) {
                let (tlo, thi) = w.boxes[c as usize];
                faces.push((w.corners[c as usize], tlo, thi));
            }
            false
        });
        w.tab_grid.any(lo, hi, |t| {
            if !skip.contains(&t)
                && self.takes(sel, t / 3)
                && let Some((poly, _)) = &self.tab[t as usize]
            {
                let (tlo, thi) = bounds(poly);
                tabs.push((*poly, tlo, thi));
            }
            false
        });
    }

    /// Whether a tab shape of the list `near` was gathered for is clear of faces and of tabs (not
    /// in `skip`) at its location.
    fn clear_near(&self, m: &Move, near: &Near, poly: &[DVec2; 4]) -> bool {
        let eps = self.o.eps_mm;
        type Faces = [([DVec2; 3], DVec2, DVec2)];
        type Tabs = [([DVec2; 4], DVec2, DVec2)];
        let apart = |p: &[DVec2; 4], faces: &Faces, tabs: &Tabs| {
            let (lo, hi) = bounds(p);
            !faces.iter().any(|(t, tlo, thi)| {
                boxes_overlap(lo, hi, *tlo, *thi, eps) && convex_overlap(p, t, eps)
            }) && !tabs.iter().any(|(t, tlo, thi)| {
                // Boxes apart (strictly) mean polygons apart: the test below would say so.
                !(hi.x < tlo.x || hi.y < tlo.y || lo.x > thi.x || lo.y > thi.y)
                    && convex_overlap(p, t, eps)
            })
        };
        if !apart(poly, &near.faces, &near.tabs) {
            return false;
        }
        !near.back || apart(&moved(&m.inv, poly), &near.back_faces, &near.back_tabs)
    }

    fn free_at(&mut self, m: &Move, loc: Loc, at: DVec2, from: DVec2, cw: bool) -> f64 {
        match loc {
            Loc::Joined => {
                let mover = self.mover(m);
                let a = self.free_angle(Sel::All(m.to), at, from, cw);
                let b = self.free_angle(mover, m.inv.apply(at), m.inv.rotate(from), cw);
                a.min(b)
            }
            Loc::Rest => self.free_angle(Sel::Part(m.from, false), at, from, cw),
            Loc::Other(i) => self.free_angle(Sel::All(i), at, from, cw),
        }
    }

    /// Tries to move a part of an island onto another along cut edge side `e` (in the part) and
    /// its partner; the part is the whole island of `e` when `cut` is None, else the branch
    /// beyond fold side `cut` (whose face is in the branch). Commits and returns true when every
    /// check passes.
    fn try_move(
        &mut self,
        e: u32,
        cut: Option<(u32, &[u32])>,
        faces_checked: bool,
        stats: &mut MergeStats,
    ) -> bool {
        let pe = self.gluing.partner[e as usize];
        let from = self.island_of[(e / 3) as usize] as usize;
        let to = self.island_of[(pe / 3) as usize] as usize;
        if from == to
            || self.isl[from].as_ref().unwrap().cluster != self.isl[to].as_ref().unwrap().cluster
        {
            return false;
        }
        // Moves remembered as refused first (the part's size is known without gathering it).
        let part_len = cut.map_or_else(|| self.len(from), |c| c.1.len());
        let key = (e, cut.map_or(NONE, |c| c.0), part_len as u32, to as u32);
        // Only whole moves are ever in `face_fail` (see there).
        if cut.is_none() && self.face_fail.contains(&key) {
            stats.refused_faces += 1;
            return false;
        }
        let tab_key = (key, self.len(to) as u32);
        if self.tab_fail.contains(&tab_key) {
            stats.refused_tabs += 1;
            return false;
        }
        // The moving part.
        let whole_faces;
        let part: &[u32] = match cut {
            None => {
                whole_faces = self.isl[from].as_ref().unwrap().faces.clone();
                &whole_faces
            }
            Some((_, p)) => p,
        };
        let cut = cut.map(|c| c.0);
        for &f in part {
            self.in_part[f as usize] = true;
        }
        let (p0, p1) = self.side_of(pe);
        let (q0, q1) = self.side_of(e);
        let r = join_motion(p0, p1, q0, q1);
        let m = Move {
            from,
            to,
            whole: cut.is_none(),
            r,
            inv: r.inverse(),
        };
        let before = (stats.refused_faces, stats.refused_tabs);
        let ok = self.check_and_commit(&m, e, pe, cut, part, faces_checked, stats);
        for &f in part {
            self.in_part[f as usize] = false;
        }
        if stats.refused_faces > before.0 {
            debug_assert!(cut.is_none(), "only whole moves check their faces here");
            self.face_fail.insert(key);
        }
        if stats.refused_tabs > before.1 {
            self.tab_fail.insert(tab_key);
        }
        ok
    }

    /// The faces beyond fold side `g` (its face's side of the fold), by the island's folds, into
    /// `out`.
    fn branch(&mut self, g: u32, out: &mut Vec<u32>) {
        self.stamp += 1;
        let stamp = self.stamp;
        let pg = self.gluing.partner[g as usize];
        out.clear();
        out.push(g / 3);
        self.seen[(g / 3) as usize] = stamp;
        self.seen[(pg / 3) as usize] = stamp;
        let mut k = 0;
        while k < out.len() {
            let f = out[k];
            k += 1;
            for i in 0..3 {
                let s = 3 * f + i;
                if !self.fold[s as usize] {
                    continue;
                }
                let nf = self.gluing.partner[s as usize] / 3;
                if self.seen[nf as usize] != stamp {
                    self.seen[nf as usize] = stamp;
                    out.push(nf);
                }
            }
        }
    }

    fn check_and_commit(
        &mut self,
        m: &Move,
        e: u32,
        pe: u32,
        cut: Option<u32>,
        part: &[u32],
        faces_checked: bool,
        stats: &mut MergeStats,
    ) -> bool {
        let (from, to, r) = (m.from, m.to, m.r);
        let eps = self.o.eps_mm;
        let corners_of = |st: &Self, f: u32| {
            st.isl[from].as_ref().unwrap().corners[st.slot[f as usize] as usize]
        };

        // Edges between the part and the target: closed seams; edges between the part and the
        // rest: new cuts (the cut fold, and closed seams that reopen).
        let mut closing: Vec<(u32, u32)> = Vec::new();
        let mut new_cuts: Vec<u32> = Vec::new();
        for &face in part {
            for i in 0..3u32 {
                let s = 3 * face + i;
                let q = self.gluing.partner[s as usize];
                if q == NONE || s == e {
                    continue;
                }
                let qi = self.island_of[(q / 3) as usize] as usize;
                if qi == from && !self.in_part[(q / 3) as usize] {
                    if Some(s) == cut || self.closed[s as usize] {
                        new_cuts.push(s);
                    }
                    continue;
                }
                if qi != to || self.fold[s as usize] || self.closed[s as usize] {
                    continue;
                }
                let (a, b) = self.side_of(s);
                let (c, d) = self.side_of(q);
                let (a, b) = (r.apply(a), r.apply(b));
                let (da, db) = (a.distance(d), b.distance(c));
                if da <= self.o.close_mm && db <= self.o.close_mm {
                    closing.push((s, q));
                } else if self.o.tabs.mode == TabMode::One {
                    // Two copies meeting at one end in a gap narrower than the leanest lowest
                    // tab: neither can take a tab.
                    let tol = 1e-6;
                    let gap = if da <= tol {
                        Some((b - a).angle_to(c - d).abs())
                    } else if db <= tol {
                        Some((a - b).angle_to(d - c).abs())
                    } else {
                        None
                    };
                    if let Some(g) = gap
                        && g.to_degrees() < self.narrowest(a.distance(b))
                    {
                        stats.refused_tabs += 1;
                        return false;
                    }
                }
            }
        }
        // Faces (unless the caller checked them).
        if !faces_checked {
            for &f in part {
                let t = moved(&r, &corners_of(self, f));
                if self.hits_face(Sel::All(to), &t) {
                    stats.refused_faces += 1;
                    return false;
                }
            }
        }
        let mut removed: Vec<u32> = vec![e, pe];
        for &(s, q) in &closing {
            removed.extend([s, q]);
        }

        let tabbed = self.o.tabs.mode == TabMode::One;
        // Tabs covered by the move: the part's tabs on the target, the target's tabs on the part.
        let mut conflicts: Vec<u32> = Vec::new();
        if tabbed {
            let part_tabs: Vec<u32> = self.isl[from]
                .as_ref()
                .unwrap()
                .tabs
                .iter()
                .copied()
                .filter(|&s| self.in_part[(s / 3) as usize] || m.whole)
                .collect();
            let mut hits = Vec::new();
            for &s in &part_tabs {
                if removed.contains(&s) {
                    continue;
                }
                let poly = moved(&r, &self.tab[s as usize].unwrap().0);
                if self.hits_tab(Sel::All(to), &poly, &removed)
                    || self.hits_face(Sel::All(to), &poly)
                {
                    conflicts.push(s);
                }
            }
            for &f in part {
                let t = moved(&r, &corners_of(self, f));
                hits.clear();
                self.hit_tabs(Sel::All(to), &t, &removed, &mut hits);
                for &s in &hits {
                    if !conflicts.contains(&s) {
                        conflicts.push(s);
                    }
                }
            }
        }

        // Place tabs for the covered ones and the new cuts, on either side of their edge.
        let mut placed: Vec<(Loc, u32, [DVec2; 4], f64)> = Vec::new();
        if tabbed {
            let mut skip = removed.clone();
            skip.extend_from_slice(&conflicts);
            let todo: Vec<u32> = conflicts.iter().chain(&new_cuts).copied().collect();
            // Each edge's two sides (the side, its location and its shapes), made when first
            // needed, what each side's shapes could meet (gathered on first use), and the sides.
            type Side = (u32, Loc, crate::tabs::Shapes);
            type Sides = ([Option<Side>; 2], [Option<Near>; 2], [u32; 2]);
            let side = |st: &mut Self, s: u32| {
                let loc = st.locate(m, s);
                let (a, b) = st.side_at(m, s);
                let fa = st.free_at(m, loc, a, b - a, true);
                let fb = st.free_at(m, loc, b, a - b, false);
                (s, loc, shapes(a, b, &st.o.tabs, fa, fb))
            };
            let mut edges: Vec<Sides> = Vec::with_capacity(todo.len());
            // The lowest tabs of every edge first: when none of an edge's has room, no tab has,
            // and the move is refused before any tab is placed (tabs placed for other edges
            // play no part in this test, so its answer is the same whenever it is asked).
            for &c in &todo {
                let ends = [c, self.gluing.partner[c as usize]];
                let mut sides: [Option<Side>; 2] = [None, None];
                let mut nears: [Option<Near>; 2] = [None, None];
                let mut any = false;
                'low: for k in 0..2 {
                    let (_, loc, list) = sides[k].insert(side(self, ends[k]));
                    let Some(low) = list.last().map(|x| x.1) else {
                        continue;
                    };
                    for (poly, height) in list.iter().rev() {
                        if *height > low + 1e-12 {
                            break;
                        }
                        if nears[k].is_none() {
                            nears[k] = Some(self.near(m, *loc, list, &skip));
                        }
                        if self.clear_near(m, nears[k].as_ref().unwrap(), poly) {
                            any = true;
                            break 'low;
                        }
                    }
                }
                if !any {
                    stats.refused_tabs += 1;
                    return false;
                }
                edges.push((sides, nears, ends));
            }
            // Then each edge's best tab, clear of those placed before it.
            for (sides, nears, ends) in &mut edges {
                let mut best: Option<(Loc, u32, [DVec2; 4], f64)> = None;
                for k in 0..2 {
                    if sides[k].is_none() {
                        // The second side, not made above (the first side had room): no shape
                        // of it is taller than its full height, so when the best so far is
                        // that tall, none of them would be tried (see the loop below).
                        if let Some(b) = &best {
                            let (p, q) = self.side_at(m, ends[k]);
                            let full = crate::tabs::heights((q - p).length(), &self.o.tabs).0;
                            if b.3 >= full - 1e-9 {
                                continue;
                            }
                        }
                        sides[k] = Some(side(self, ends[k]));
                    }
                    let (s, loc, list) = sides[k].as_ref().unwrap();
                    let (s, loc) = (*s, *loc);
                    for &(poly, height) in list.iter() {
                        if best.as_ref().is_some_and(|x| x.3 >= height - 1e-9) {
                            break;
                        }
                        if nears[k].is_none() {
                            nears[k] = Some(self.near(m, loc, list, &skip));
                        }
                        if !self.clear_near(m, nears[k].as_ref().unwrap(), &poly)
                            || placed
                                .iter()
                                .any(|x| x.0 == loc && convex_overlap(&poly, &x.2, eps))
                        {
                            continue;
                        }
                        if let Loc::Other(i) = loc {
                            let w = self.isl[i].as_ref().unwrap();
                            let (lo, hi) = grow_box(w.lo, w.hi, &poly);
                            if !box_fits(lo, hi, self.o.page_mm) {
                                let mut pts = self.hull_of(i);
                                pts.extend_from_slice(&poly);
                                if !fits(&pts, self.o.page_mm) {
                                    continue;
                                }
                            }
                        }
                        best = Some((loc, s, poly, height));
                        break;
                    }
                }
                match best {
                    Some(b) => placed.push(b),
                    None => {
                        stats.refused_tabs += 1;
                        return false;
                    }
                }
            }
        }

        // The page: the joined island's box, or its hull when the box is too large.
        let mut part_pts: Vec<DVec2> = Vec::new();
        let (wt_lo, wt_hi) = {
            let w = self.isl[to].as_ref().unwrap();
            (w.lo, w.hi)
        };
        if m.whole {
            let w = self.isl[from].as_ref().unwrap();
            let (a, b) = (w.lo, w.hi);
            part_pts.extend([a, DVec2::new(b.x, a.y), b, DVec2::new(a.x, b.y)].map(|q| r.apply(q)));
        } else {
            for &f in part {
                part_pts.extend_from_slice(&moved(&r, &corners_of(self, f)));
            }
            for &s in &self.isl[from].as_ref().unwrap().tabs {
                if self.in_part[(s / 3) as usize] {
                    part_pts.extend_from_slice(&moved(&r, &self.tab[s as usize].unwrap().0));
                }
            }
        }
        for x in &placed {
            if x.0 == Loc::Joined {
                part_pts.extend_from_slice(&x.2);
            }
        }
        let (mut j_lo, mut j_hi) = grow_box(wt_lo, wt_hi, &part_pts);
        let mut j_hull = None;
        if !box_fits(j_lo, j_hi, self.o.page_mm) {
            let mut pts = self.hull_of(to);
            if m.whole {
                pts.extend(self.hull_of(from).iter().map(|&q| r.apply(q)));
                pts.extend(part_pts[4..].iter().copied());
            } else {
                pts.extend_from_slice(&part_pts);
            }
            let h = convex_hull(&pts);
            if !fits(&h, self.o.page_mm) {
                stats.refused_page += 1;
                return false;
            }
            (j_lo, j_hi) = bounds(&h);
            j_hull = Some(h);
        }
        let (rest_lo, rest_hi) = if m.whole {
            (DVec2::ZERO, DVec2::ZERO)
        } else {
            let w = self.isl[from].as_ref().unwrap();
            let mut tab_pts: Vec<DVec2> = Vec::new();
            for x in &placed {
                if x.0 == Loc::Rest {
                    tab_pts.extend_from_slice(&x.2);
                }
            }
            let (lo, hi) = grow_box(w.lo, w.hi, &tab_pts);
            if !box_fits(lo, hi, self.o.page_mm) {
                let mut pts: Vec<DVec2> = tab_pts;
                for (k, &f) in w.faces.iter().enumerate() {
                    if !self.in_part[f as usize] {
                        pts.extend_from_slice(&w.corners[k]);
                    }
                }
                for &s in &w.tabs {
                    if !self.in_part[(s / 3) as usize] && !conflicts.contains(&s) {
                        pts.extend_from_slice(&self.tab[s as usize].unwrap().0);
                    }
                }
                if !fits(&pts, self.o.page_mm) {
                    stats.refused_page += 1;
                    return false;
                }
            }
            (lo, hi)
        };

        // Commit.
        if m.whole {
            stats.merged += 1;
        } else {
            stats.branches_moved += 1;
        }
        stats.closed += closing.len();
        stats.tabs_placed += placed.len();
        self.fold[e as usize] = true;
        self.fold[pe as usize] = true;
        if let Some(g) = cut {
            let pg = self.gluing.partner[g as usize];
            self.fold[g as usize] = false;
            self.fold[pg as usize] = false;
        }
        for &s in &new_cuts {
            let q = self.gluing.partner[s as usize];
            self.closed[s as usize] = false;
            self.closed[q as usize] = false;
        }
        for &(s, q) in &closing {
            self.closed[s as usize] = true;
            self.closed[q as usize] = true;
        }
        let mut gone: Vec<u32> = removed;
        gone.extend_from_slice(&conflicts);
        for &s in &gone {
            if let Some((poly, _)) = self.tab[s as usize].take() {
                let home = self.island_of[(s / 3) as usize] as usize;
                let w = self.isl[home].as_mut().unwrap();
                let (lo, hi) = bounds(&poly);
                w.tab_grid.remove(lo, hi, s);
                w.tabs.retain(|&x| x != s);
            }
        }
        // Faces and tabs of the part into the target (out of the rest, the last face of the rest
        // taking each freed slot).
        let mut wf = self.isl[from].take().unwrap();
        {
            let wt = self.isl[to].as_mut().unwrap();
            let moving: Vec<u32> = if m.whole {
                wf.faces.clone()
            } else {
                part.to_vec()
            };
            for &face in &moving {
                let k = self.slot[face as usize] as usize;
                let t = wf.corners[k];
                if !m.whole {
                    let (lo, hi) = wf.boxes[k];
                    wf.face_grid.remove(lo, hi, k as u32);
                    let last = wf.faces.len() - 1;
                    if k != last {
                        let lf = wf.faces[last];
                        let (llo, lhi) = wf.boxes[last];
                        wf.face_grid.remove(llo, lhi, last as u32);
                        wf.face_grid.insert(llo, lhi, k as u32);
                        self.slot[lf as usize] = k as u32;
                    }
                    wf.faces.swap_remove(k);
                    wf.corners.swap_remove(k);
                    wf.boxes.swap_remove(k);
                }
                let t = moved(&r, &t);
                let id = wt.faces.len() as u32;
                let (lo, hi) = bounds(&t);
                wt.face_grid.insert(lo, hi, id);
                self.island_of[face as usize] = to as u32;
                self.slot[face as usize] = id;
                wt.faces.push(face);
                wt.corners.push(t);
                wt.boxes.push((lo, hi));
            }
            let tabs = std::mem::take(&mut wf.tabs);
            for s in tabs {
                let Some((poly, hgt)) = self.tab[s as usize] else {
                    continue;
                };
                if m.whole || self.in_part[(s / 3) as usize] {
                    if !m.whole {
                        let (lo, hi) = bounds(&poly);
                        wf.tab_grid.remove(lo, hi, s);
                    }
                    let poly = moved(&r, &poly);
                    let (lo, hi) = bounds(&poly);
                    wt.tab_grid.insert(lo, hi, s);
                    wt.tabs.push(s);
                    self.tab[s as usize] = Some((poly, hgt));
                } else {
                    wf.tabs.push(s);
                }
            }
            wt.lo = j_lo;
            wt.hi = j_hi;
            wt.hull = j_hull;
        }
        if !m.whole {
            wf.lo = rest_lo;
            wf.hi = rest_hi;
            wf.hull = None;
            self.isl[from] = Some(wf);
            self.shrunk[from] += 1;
        }
        for (loc, s, poly, height) in placed {
            let i = match loc {
                Loc::Joined => to,
                Loc::Rest => from,
                Loc::Other(i) => i,
            };
            let w = self.isl[i].as_mut().unwrap();
            let (lo, hi) = bounds(&poly);
            w.tab_grid.insert(lo, hi, s);
            w.tabs.push(s);
            if let Loc::Other(_) = loc {
                (w.lo, w.hi) = grow_box(w.lo, w.hi, &poly);
                w.hull = None;
            }
            self.tab[s as usize] = Some((poly, height));
        }
        true
    }

    /// Cut sides of island `i`'s faces whose partner lies in another island, into `out`.
    fn outer_sides(&self, i: usize, faces: &[u32], out: &mut Vec<u32>) {
        out.clear();
        for &f in faces {
            for k in 0..3 {
                let s = 3 * f + k;
                let q = self.gluing.partner[s as usize];
                if q != NONE
                    && !self.fold[s as usize]
                    && !self.closed[s as usize]
                    && self.island_of[(q / 3) as usize] as usize != i
                {
                    out.push(s);
                }
            }
        }
    }

    /// Whether any of `faces` (of the island of side `e`, in this order, stopping at the first)
    /// overlaps the island of `e`'s partner when moved onto it along `e`. Answers are kept in
    /// `cache` while that island only grows (a blocked face stays blocked; a clear one is
    /// checked again against the new faces only). What does not depend on the face (the target,
    /// the motion, the entry's validity) is found once per call.
    fn blocked(
        &self,
        e: u32,
        faces: impl IntoIterator<Item = u32>,
        cache: &mut [Option<Blocked>],
    ) -> bool {
        let pe = self.gluing.partner[e as usize];
        let from = self.island_of[(e / 3) as usize] as usize;
        let to = self.island_of[(pe / 3) as usize] as usize;
        let to_len = self.len(to);
        let ke = self.local_side(e);
        let stale = cache[ke].as_ref().is_none_or(|b| !self.cache_valid(e, b));
        if stale {
            let (p0, p1) = self.side_of(pe);
            let (q0, q1) = self.side_of(e);
            let r = join_motion(p0, p1, q0, q1);
            let n = cache.len() / 3;
            // An entry made stale keeps its buffers.
            match &mut cache[ke] {
                Some(b) => {
                    b.to = to;
                    b.shrunk = self.shrunk[to];
                    b.r = r;
                    b.state.clear();
                    b.state.resize(n, 0);
                    b.hits.clear();
                }
                slot => {
                    *slot = Some(Blocked {
                        to,
                        shrunk: self.shrunk[to],
                        r,
                        state: vec![0; n],
                        hits: Vec::new(),
                    })
                }
            }
        }
        let b = cache[ke].as_mut().unwrap();
        let eps = self.o.eps_mm;
        let w = self.isl[from].as_ref().unwrap();
        let wt = self.isl[to].as_ref().unwrap();
        for f in faces {
            let lf = self.local[f as usize] as usize;
            let (blocked, checked) = (b.state[lf] & 1 == 1, (b.state[lf] >> 1) as usize);
            if blocked {
                return true;
            }
            if checked == to_len {
                continue;
            }
            let t = moved(&b.r, &w.corners[self.slot[f as usize] as usize]);
            let (lo, hi) = bounds(&t);
            let hit = if !boxes_overlap(lo, hi, wt.lo, wt.hi, eps) {
                // Past the target's box (which holds every face box): no face box passes below.
                false
            } else if checked == 0 {
                wt.face_grid.any(lo, hi, |c| {
                    let (ulo, uhi) = wt.boxes[c as usize];
                    boxes_overlap(lo, hi, ulo, uhi, eps)
                        && convex_overlap(&t, &wt.corners[c as usize], eps)
                })
            } else {
                wt.corners[checked..]
                    .iter()
                    .zip(&wt.boxes[checked..])
                    .any(|(u, &(ulo, uhi))| {
                        boxes_overlap(lo, hi, ulo, uhi, eps) && convex_overlap(&t, u, eps)
                    })
            };
            b.state[lf] = ((to_len as u32) << 1) | hit as u32;
            if hit {
                b.hits.push(f);
                return true;
            }
        }
        false
    }

    /// Whether what `b` knows about moving faces along `e` still holds: the target is the same
    /// island and has not lost faces since.
    fn cache_valid(&self, e: u32, b: &Blocked) -> bool {
        let to = self.island_of[(self.gluing.partner[e as usize] / 3) as usize] as usize;
        b.to == to && b.shrunk == self.shrunk[to]
    }

    /// The index of side `s` among the sides of the island being dissolved (see
    /// [`State::local`]).
    fn local_side(&self, s: u32) -> usize {
        3 * self.local[(s / 3) as usize] as usize + (s % 3) as usize
    }

    /// Moves branches of island `i` onto neighbours, then the rest whole; true when it is gone.
    fn dissolve(&mut self, i: usize, stats: &mut MergeStats) -> bool {
        // Its faces only leave while it dissolves: numbered once, in increasing order (so local
        // sides order as the sides do), they index what is known about them (by side moved
        // along, then by face) and pack candidates into 64 bits.
        let mut numbered = self.isl[i].as_ref().unwrap().faces.clone();
        numbered.sort_unstable();
        let start = numbered.len();
        if 3 * start >= LOCAL_NONE as usize {
            return false;
        }
        for (k, &f) in numbered.iter().enumerate() {
            self.local[f as usize] = k as u32;
        }
        let global = |l: u64| {
            if l == LOCAL_NONE {
                NONE
            } else {
                3 * numbered[(l / 3) as usize] + (l % 3) as u32
            }
        };
        let mut cache: Vec<Option<Blocked>> = Vec::new();
        cache.resize_with(3 * start, || None);
        // What each candidate of the last round was found to be (`Known`), by candidate,
        // sorted as the candidates are: carried over to the same candidate of the next round.
        // A candidate that is not made again in a round is never made again (its branch only
        // loses faces, so a later branch beyond the same fold is smaller), so nothing is lost.
        let mut last: Vec<(u64, Known)> = Vec::new();
        let mut known: Vec<Known> = Vec::new();
        let limit = self.o.branch_faces;
        // Buffers kept from round to round.
        let (mut faces, mut parent, mut order, mut tin, mut sub, mut visited, mut stack) =
            (vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
        let (mut cands, mut big, mut outer, mut part) = (vec![], vec![], vec![], vec![]);
        let mut buckets: Vec<Vec<u64>> = Vec::new();
        loop {
            let Some(w) = self.isl[i].as_ref() else {
                return true;
            };
            faces.clear();
            faces.extend_from_slice(&w.faces);
            let m = faces.len();
            // The fold tree from slot 0: parent fold side (in the child), preorder, subtree sizes.
            parent.clear();
            parent.resize(m, NONE);
            order.clear();
            tin.clear();
            tin.resize(m, 0usize);
            sub.clear();
            sub.resize(m, 1usize);
            {
                visited.clear();
                visited.resize(m, false);
                stack.clear();
                stack.push(0u32);
                visited[0] = true;
                while let Some(k) = stack.pop() {
                    tin[k as usize] = order.len();
                    order.push(k);
                    let f = faces[k as usize];
                    for j in 0..3 {
                        let s = 3 * f + j;
                        if !self.fold[s as usize] {
                            continue;
                        }
                        let q = self.gluing.partner[s as usize];
                        let c = self.slot[(q / 3) as usize];
                        if !visited[c as usize] {
                            visited[c as usize] = true;
                            parent[c as usize] = q;
                            stack.push(c);
                        }
                    }
                }
                for &k in order.iter().rev() {
                    let q = parent[k as usize];
                    if q != NONE {
                        let pk = self.slot[(self.gluing.partner[q as usize] / 3) as usize];
                        sub[pk as usize] += sub[k as usize];
                    }
                }
            }
            // Candidate moves, whole island first, then the smallest branches (up to `limit`
            // faces) containing the face of the glued side: (branch, size, e, fold side).
            // Packed into one integer each (`pack`), which sorts as the tuple does, faster.
            cands.clear();
            // Slots whose subtree leaves at most `limit` faces outside it.
            big.clear();
            big.extend((1..m).filter(|&k| m - sub[k] <= limit));
            self.outer_sides(i, &faces, &mut outer);
            // In the order the candidates sort in without sorting them all: the whole-island
            // moves by side, then the branches by size (one bucket each), each bucket by side
            // (the sides are taken in order) and then by fold side (a small sort).
            outer.sort_unstable();
            let sizes = limit.min(m);
            for b in buckets.iter_mut() {
                b.clear();
            }
            if buckets.len() < sizes + 1 {
                buckets.resize_with(sizes + 1, Vec::new);
            }
            for &e in &outer {
                let le = self.local_side(e) as u64;
                cands.push(pack(false, m, le, LOCAL_NONE));
                let se = self.slot[(e / 3) as usize] as usize;
                let te = tin[se];
                // Subtrees holding the side's face: its own and its ancestors', while small.
                let mut k = se;
                while parent[k] != NONE && sub[k] <= limit {
                    buckets[sub[k]].push(pack(true, sub[k], le, self.local_side(parent[k]) as u64));
                    k = self.slot[(self.gluing.partner[parent[k] as usize] / 3) as usize] as usize;
                }
                // The rest outside a large subtree that does not hold it.
                for &k in &big {
                    if !(tin[k]..tin[k] + sub[k]).contains(&te) {
                        let g = self.gluing.partner[parent[k] as usize];
                        let s = m - sub[k];
                        buckets[s].push(pack(true, s, le, self.local_side(g) as u64));
                    }
                }
            }
            for b in buckets.iter_mut() {
                b.sort_unstable();
                cands.extend_from_slice(b);
            }
            debug_assert!(cands.is_sorted());
            known.clear();
            {
                let mut k = 0;
                for &c in &cands {
                    while k < last.len() && last[k].0 < c {
                        k += 1;
                    }
                    known.push(if k < last.len() && last[k].0 == c {
                        last[k].1
                    } else {
                        Known::Nothing
                    });
                }
            }
            // After a move, the other candidates of the same size are still tried (when their
            // branch is unchanged) before the candidates are made again.
            let mut moved: Option<usize> = None;
            for (ci, &c) in cands.iter().enumerate() {
                let (branch, size, e, g) = unpack(c);
                let (e, g) = (global(e), global(g));
                if moved.is_some_and(|k| size > k) {
                    break;
                }
                if moved.is_some() {
                    let pe = self.gluing.partner[e as usize];
                    if self.isl[i].is_none()
                        || self.island_of[(e / 3) as usize] as usize != i
                        || self.island_of[(pe / 3) as usize] as usize == i
                        || self.fold[e as usize]
                        || !self.fold[g as usize]
                    {
                        continue;
                    }
                }
                // Known answers first, before the part is gathered: the same part (a branch of
                // `i`, which only loses faces, is the same set while it has the same size) onto
                // the same target, unshrunk since, is blocked again; and moves `try_move`
                // remembers as refused are refused again.
                let to = self.island_of[(self.gluing.partner[e as usize] / 3) as usize];
                let to_len = self.len(to as usize) as u32;
                let shrunk = self.shrunk[to as usize];
                if known[ci].holds(to, to_len, shrunk) {
                    continue;
                }
                let key = (e, g, size as u32, to);
                if !branch && self.face_fail.contains(&key) {
                    known[ci] = Known::FaceFail { to };
                    continue;
                }
                if self.tab_fail.contains(&(key, to_len)) {
                    known[ci] = Known::TabFail { to, to_len };
                    continue;
                }
                // The part as a range of the fold tree's preorder (`order[lo..hi]`, or all but
                // it), while the tree is this round's: the checks below do not depend on the
                // order they visit its faces in, so the part is gathered (in the order
                // `try_move` takes it) only for the move itself.
                let span = if !branch {
                    Some((0, 0, false))
                } else if moved.is_none() {
                    let sg = self.slot[(g / 3) as usize] as usize;
                    Some(if parent[sg] == g {
                        (tin[sg], tin[sg] + sub[sg], true)
                    } else {
                        let k = self.slot[(self.gluing.partner[g as usize] / 3) as usize] as usize;
                        (tin[k], tin[k] + sub[k], false)
                    })
                } else {
                    None
                };
                let gathered = span.is_none();
                if gathered {
                    self.branch(g, &mut part);
                    if part.len() != size || !part.contains(&(e / 3)) {
                        continue;
                    }
                }
                // A face already known to overlap the target along `e` blocks every part
                // holding it.
                if let Some(b) = &cache[self.local_side(e)]
                    && self.cache_valid(e, b)
                    && b.hits.iter().any(|&h| {
                        if self.island_of[h as usize] as usize != i {
                            return false;
                        }
                        match span {
                            _ if !branch => true,
                            Some((lo, hi, inside)) => {
                                (lo..hi).contains(&tin[self.slot[h as usize] as usize]) == inside
                            }
                            None => part.contains(&h),
                        }
                    })
                {
                    known[ci] = Known::Dead { to, shrunk };
                    continue;
                }
                let blocked = match span {
                    _ if !branch => self.blocked(e, faces.iter().copied(), &mut cache),
                    Some((lo, hi, true)) => self.blocked(
                        e,
                        order[lo..hi].iter().map(|&k| faces[k as usize]),
                        &mut cache,
                    ),
                    Some((lo, hi, false)) => self.blocked(
                        e,
                        order[..lo]
                            .iter()
                            .chain(&order[hi..])
                            .map(|&k| faces[k as usize]),
                        &mut cache,
                    ),
                    None => self.blocked(e, part.iter().copied(), &mut cache),
                };
                if blocked {
                    known[ci] = Known::Dead { to, shrunk };
                    continue;
                }
                if branch && !gathered {
                    self.branch(g, &mut part);
                }
                let before = (stats.refused_faces, stats.refused_tabs);
                if !branch {
                    if self.try_move(e, None, true, stats) {
                        return true;
                    }
                } else if self.try_move(e, Some((g, &part)), true, stats) {
                    moved = Some(size);
                    continue;
                }
                // Refused: remembered as `try_move` remembers it (a refusal for overlapping
                // faces in `face_fail`, for want of tab room in `tab_fail`).
                if stats.refused_faces > before.0 {
                    known[ci] = Known::FaceFail { to };
                } else if stats.refused_tabs > before.1 {
                    known[ci] = Known::TabFail { to, to_len };
                }
            }
            if moved.is_none() {
                return false;
            }
            last.clear();
            last.extend(cands.iter().copied().zip(known.iter().copied()));
        }
    }
}

/// Why a dissolve candidate was passed over, while it still holds (each is a reason the
/// candidate is passed over again: see [`State::dissolve`]).
#[derive(Clone, Copy, Debug)]
enum Known {
    Nothing,
    /// A face of the part overlaps the target, which has not lost faces since.
    Dead {
        to: u32,
        shrunk: u32,
    },
    /// In `face_fail` (for good).
    FaceFail {
        to: u32,
    },
    /// In `tab_fail` with the target at this size.
    TabFail {
        to: u32,
        to_len: u32,
    },
}

impl Known {
    /// Whether the reason still holds, with the candidate's target `to` now of `to_len` faces
    /// and shrunk `shrunk` times.
    fn holds(self, to: u32, to_len: u32, shrunk: u32) -> bool {
        match self {
            Known::Nothing => false,
            Known::Dead { to: t, shrunk: s } => t == to && s == shrunk,
            Known::FaceFail { to: t } => t == to,
            Known::TabFail { to: t, to_len: l } => t == to && l == to_len,
        }
    }
}

impl Near {
    /// Room for `n` faces and tabs (the moving part's come when needed).
    fn with_capacity(n: usize) -> Near {
        Near {
            faces: Vec::with_capacity(n),
            tabs: Vec::with_capacity(n),
            ..Near::default()
        }
    }
}

/// Faces and tabs near a side's tab shapes (see [`State::near`]): those tested against a shape
/// as it is, and (for the joined island) those of the moving part, tested against the shape
/// moved back into the part's frame.
#[derive(Default)]
struct Near {
    /// Polygons with their bounds.
    faces: Vec<([DVec2; 3], DVec2, DVec2)>,
    tabs: Vec<([DVec2; 4], DVec2, DVec2)>,
    back: bool,
    back_faces: Vec<([DVec2; 3], DVec2, DVec2)>,
    back_tabs: Vec<([DVec2; 4], DVec2, DVec2)>,
}

/// A local side number ([`State::local_side`]) that stands for no side; islands whose sides
/// reach it are not dissolved (over 699,000 faces).
const LOCAL_NONE: u64 = (1 << 21) - 1;

/// A dissolve candidate (branch or whole, part size, glued side and cut fold side as local side
/// numbers, [`LOCAL_NONE`] for none) as one integer that orders as the tuple does (21 bits
/// each: sizes and local sides stay below [`LOCAL_NONE`]).
fn pack(branch: bool, size: usize, e: u64, g: u64) -> u64 {
    debug_assert!((size as u64) < LOCAL_NONE && e < LOCAL_NONE && g <= LOCAL_NONE);
    ((branch as u64) << 63) | ((size as u64) << 42) | (e << 21) | g
}

fn unpack(c: u64) -> (bool, usize, u64, u64) {
    (
        c >> 63 == 1,
        ((c >> 42) & LOCAL_NONE) as usize,
        (c >> 21) & LOCAL_NONE,
        c & LOCAL_NONE,
    )
}

/// What is known about moving faces of one island onto another along one cut edge.
struct Blocked {
    to: usize,
    shrunk: u32,
    r: Rigid,
    /// By face (its index in the dissolving island, [`State::local`]): whether it overlaps
    /// (bit 0), and how many faces of `to` it was checked against (the bits above; islands
    /// stay far below 2^31 faces).
    state: Vec<u32>,
    /// The faces found to overlap, in the order found.
    hits: Vec<u32>,
}

/// Face grid cells, in mean edge lengths.
const FACE_CELL: f64 = 1.0;

/// Joins islands of `net` while the net keeps every law (see the module docs). `tabs` are the
/// placed tabs (one per cut edge in [`TabMode::One`]); returns the new tabs, in the new island
/// frames, sorted by side.
pub fn merge_islands(
    net: &mut Net,
    gluing: &Gluing,
    tabs: Vec<Tab>,
    options: &MergeOptions,
) -> (Vec<Tab>, MergeStats) {
    let mut stats = MergeStats::default();
    if options.tabs.mode == TabMode::Both || net.islands.len() < 2 {
        return (tabs, stats);
    }
    let n = net.face_island.len();
    let mean = {
        let g: Vec<f64> = gluing.length.iter().copied().filter(|&l| l > 0.0).collect();
        g.iter().sum::<f64>() / g.len().max(1) as f64
    };
    let cell = (1.5 * mean).max(options.tabs.height_mm).max(1e-6);
    // Faces in cells of their own size: every look-up of the face grids asks only whether
    // something is there (or the least free angle), which no cell size changes.
    let face_cell = (FACE_CELL * mean).max(1e-6);
    let mut tab: Vec<Option<([DVec2; 4], f64)>> = vec![None; 3 * n];
    let mut island_tabs: Vec<Vec<u32>> = vec![Vec::new(); net.islands.len()];
    for t in &tabs {
        tab[t.side as usize] = Some((t.polygon, t.height));
        island_tabs[net.face_island[(t.side / 3) as usize] as usize].push(t.side);
    }
    let islands = net.islands.len();
    // The islands move into the state (and back into the net at the end).
    // (Their grids built in parallel, each the same on any thread.)
    let tab_ref = &tab;
    let isl: Vec<Option<Isl>> = std::mem::take(&mut net.islands)
        .into_par_iter()
        .zip(island_tabs.into_par_iter())
        .map(|(i, sides)| {
            let tab = tab_ref;
            let mut pts: Vec<DVec2> = i.corners.iter().flatten().copied().collect();
            for &s in &sides {
                pts.extend_from_slice(&tab[s as usize].unwrap().0);
            }
            let (lo, hi) = bounds(&pts);
            let mut face_grid = Grid::with_room(face_cell, i.faces.len(), lo, hi);
            let boxes: Vec<(DVec2, DVec2)> = i.corners.iter().map(|t| bounds(t)).collect();
            for (k, &(lo, hi)) in boxes.iter().enumerate() {
                face_grid.insert(lo, hi, k as u32);
            }
            let mut tab_grid = Grid::with_room(cell, sides.len(), lo, hi);
            for &s in &sides {
                let (lo, hi) = bounds(&tab[s as usize].unwrap().0);
                tab_grid.insert(lo, hi, s);
            }
            Some(Isl {
                faces: i.faces,
                corners: i.corners,
                boxes,
                face_grid,
                tabs: sides,
                tab_grid,
                lo,
                hi,
                hull: None,
                cluster: i.cluster,
            })
        })
        .collect();
    let mut st = State {
        gluing,
        o: options,
        isl,
        island_of: net.face_island.clone(),
        slot: net.face_slot.clone(),
        tab,
        fold: std::mem::take(&mut net.fold),
        closed: std::mem::take(&mut net.closed),
        in_part: vec![false; n],
        seen: vec![0; n],
        local: vec![0; n],
        stamp: 0,
        shrunk: vec![0; islands],
        face_fail: Default::default(),
        tab_fail: Default::default(),
        cand: Vec::new(),
    };
    for _ in 0..options.max_passes {
        // Every cut edge between two islands, smallest island first, from the smaller one.
        let mut pairs: Vec<(usize, usize, u32)> = (0..3 * n as u32)
            .filter_map(|h| {
                let p = gluing.partner[h as usize];
                if p == NONE || st.fold[h as usize] || st.closed[h as usize] {
                    return None;
                }
                let (a, b) = (
                    st.island_of[(h / 3) as usize] as usize,
                    st.island_of[(p / 3) as usize] as usize,
                );
                let (x, y) = (st.len(a), st.len(b));
                (a != b && (x, h) < (y, p)).then_some((x, y, h))
            })
            .collect();
        pairs.sort_unstable();
        let before = stats.merged;
        for &(_, _, h) in &pairs {
            st.try_move(h, None, false, &mut stats);
        }
        if stats.merged == before {
            break;
        }
    }
    for _ in 0..options.dissolve_rounds {
        if options.dissolve_faces == 0 {
            break;
        }
        let mut order: Vec<(usize, usize)> = (0..st.isl.len())
            .filter(|&i| st.len(i) > 0 && st.len(i) <= options.dissolve_faces)
            .map(|i| (st.len(i), i))
            .collect();
        order.sort_unstable();
        for (_, i) in order {
            if st.isl[i].is_some() {
                st.dissolve(i, &mut stats);
            }
        }
    }
    // Back into the net.
    let mut out_tabs: Vec<Tab> = Vec::new();
    net.islands = st
        .isl
        .into_iter()
        .flatten()
        .map(|w| {
            for &s in &w.tabs {
                let (polygon, height) = st.tab[s as usize].unwrap();
                out_tabs.push(Tab {
                    side: s,
                    polygon,
                    height,
                });
            }
            Island {
                faces: w.faces,
                corners: w.corners,
                cluster: w.cluster,
            }
        })
        .collect();
    net.fold = st.fold;
    net.closed = st.closed;
    net.reindex();
    out_tabs.sort_by_key(|t| t.side);
    (out_tabs, stats)
}
