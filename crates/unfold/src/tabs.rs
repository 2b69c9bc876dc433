//! Glue tabs: a trapezoid on a cut edge that tucks under the face on the other side.
//!
//! A tab on side `a -> b` of a face (the face lies to its left) is the trapezoid
//! `a, b, b + h n - h cot(beta) u, a + h n + h cot(alpha) u` with `u` along the side, `n` its
//! outward normal, height `h` and base angles `alpha` at `a` and `beta` at `b`. The full tab has
//! `h = min(height, side / 2)` (as Blender's add-on), but at least `min_height_mm` (see
//! [`heights`]), and base angles of 60 degrees, or less where the free angle outside the island
//! at that end of the side is smaller (a tab beside a narrow gap, such as the gap a cut opens at a
//! vertex, leans along the gap's far edge). On a side too short for a 60-degree tab of the
//! minimum height (shorter than about `1.3 * min_height_mm`) ends of 75 and 90 degrees are tried:
//! a narrow flap a builder can still glue, where Blender's add-on draws a sliver of half the
//! side. A tab must not overlap any face or tab of its own island
//! ([`crate::overlap::convex_overlap`]); when the full tab does, shallower base angles and lower
//! heights are tried, down to `min_fraction` of the full height and never below
//! `min_height_mm`, so a tab is never a sliver. Tabs never meet other islands because the layout
//! keeps islands apart with their tabs. Edges whose tab fits on one side only are given their
//! tabs first, so a tab that could go either way does not take the room of one that could not.
//!
//! In [`TabMode::One`] each cut edge gets exactly one tab, on the side where the larger tab fits
//! (the lower half-edge on ties): a tab that would have to shrink below the minimum on one side
//! goes to the other. When neither side has room only because tabs placed before are in the way,
//! those (at most two) move to the other side of their own edges where they fit there
//! (`move_blockers`). When there is still no room the edge is reported as a [`Conflict`] naming
//! the face in the way, and the caller cuts the island between them ([`crate::split`]) and tries
//! again.

use crate::gluing::Gluing;
use crate::islands::Net;
use crate::overlap::{Grid, bounds, boxes_overlap, convex_overlap};
use glam::DVec2;
use rayon::prelude::*;

/// Where tabs go.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum TabMode {
    /// One tab per cut edge.
    One,
    /// A tab on both sides of every cut edge where it fits (cut one off, or glue tab to tab).
    Both,
    /// No tabs: edges are taped or glued edge to edge.
    None,
}

/// Settings for [`place_tabs`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TabOptions {
    pub mode: TabMode,
    /// Full tab height on paper, mm. Default 5.
    pub height_mm: f64,
    /// The lowest tab allowed, as a fraction of the full height for its edge. Default 0.4.
    pub min_fraction: f64,
    /// The lowest tab allowed on any edge, mm (a lower tab is a sliver no one can glue; see
    /// [`heights`]). Default 1: at 5,000 faces on a 100 mm model the edges average about 2 mm,
    /// and a higher minimum cuts more islands for the room (1.5 mm gave the cow 71 islands
    /// where Blender's add-on has 70); raise it for larger models.
    pub min_height_mm: f64,
    /// When neither side of an edge has room only because placed tabs are in the way, move
    /// those (at most two) to the other side of their own edges where they fit, before the
    /// island is cut. Default true.
    pub move_blockers: bool,
}

impl Default for TabOptions {
    fn default() -> Self {
        TabOptions {
            mode: TabMode::One,
            height_mm: 5.0,
            min_fraction: 0.4,
            min_height_mm: 1.0,
            move_blockers: true,
        }
    }
}

/// A placed tab, in its island's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Tab {
    /// The face side it hangs on.
    pub side: u32,
    /// `[a, b, top at b, top at a]`.
    pub polygon: [DVec2; 4],
    pub height: f64,
}

/// A cut edge with no room for a tab on either side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conflict {
    /// The face the tab should hang on.
    pub face: u32,
    /// A face of the same island in the way (or the face of a tab in the way).
    pub blocker: u32,
}

const ANGLES: [f64; 3] = [60.0, 45.0, 30.0];
/// Steeper ends, tried only at heights the usual angles cannot reach on a short side.
const STEEP: [f64; 2] = [75.0, 90.0];
const HEIGHTS: [f64; 7] = [1.0, 0.85, 0.7, 0.6, 0.5, 0.45, 0.4];

/// The trapezoid on side `a -> b` (see the module docs), or None when its top would vanish.
pub fn trapezoid(a: DVec2, b: DVec2, h: f64, alpha_deg: f64, beta_deg: f64) -> Option<[DVec2; 4]> {
    let l = (b - a).length();
    if l == 0.0 {
        return None;
    }
    let u = (b - a) / l;
    let n = DVec2::new(u.y, -u.x);
    let (ca, cb) = (
        1.0 / alpha_deg.to_radians().tan(),
        1.0 / beta_deg.to_radians().tan(),
    );
    if l - h * (ca + cb) < 0.1 * l {
        return None;
    }
    Some([a, b, b + h * n - h * cb * u, a + h * n + h * ca * u])
}

/// The full and the lowest tab height on a side of length `l`, mm: the full height is
/// `min(height_mm, max(l / 2, min_height_mm))` and the lowest `max(min_fraction * full,
/// min_height_mm)`, never above the full height.
pub fn heights(l: f64, options: &TabOptions) -> (f64, f64) {
    let full = options.height_mm.min((0.5 * l).max(options.min_height_mm));
    let lowest = (options.min_fraction * full)
        .max(options.min_height_mm)
        .min(full);
    (full, lowest)
}

/// The tab shapes tried on side `a -> b`, best first (tallest, then steepest ends): heights
/// from the full height of [`heights`] down to the lowest, base angles of 60, 45 and 30 degrees
/// and a lean along the free angle `free_a` / `free_b` (degrees) outside the island at each end;
/// at a height none of those reach (a short side) ends of 75 and 90 degrees where the free
/// angle allows. Each comes with its height.
pub fn shapes(a: DVec2, b: DVec2, options: &TabOptions, free_a: f64, free_b: f64) -> Shapes {
    let mut out = Shapes { list: Vec::new() };
    each_shape(a, b, options, free_a, free_b, |poly, h| {
        if out.list.is_empty() {
            out.list.reserve(HEIGHTS.len() * 8);
        }
        out.list.push((poly, h));
        false
    });
    out
}

/// The first of the [`shapes`] (without making the others), if any.
pub fn first_shape(
    a: DVec2,
    b: DVec2,
    options: &TabOptions,
    free_a: f64,
    free_b: f64,
) -> Option<([DVec2; 4], f64)> {
    let mut first = None;
    each_shape(a, b, options, free_a, free_b, |poly, h| {
        first = Some((poly, h));
        true
    });
    first
}

/// Calls `f` with each of the [`shapes`] in their order until it returns true.
fn each_shape(
    a: DVec2,
    b: DVec2,
    options: &TabOptions,
    free_a: f64,
    free_b: f64,
    mut f: impl FnMut([DVec2; 4], f64) -> bool,
) {
    let l = (b - a).length();
    if l <= 0.0 {
        return;
    }
    let (full, lowest) = heights(l, options);
    let (aa, na) = end_angles(free_a);
    let (ab, nb) = end_angles(free_b);
    let cot = cot_deg;
    let (mut ca, mut cb) = ([0.0; 4], [0.0; 4]);
    for k in 0..na {
        ca[k] = cot(aa[k]);
    }
    for k in 0..nb {
        cb[k] = cot(ab[k]);
    }
    let steep = |free: f64| STEEP.map(|d| if d < free - 0.5 { cot(d) } else { f64::NAN });
    let (sa, sb) = (steep(free_a), steep(free_b));
    let u = (b - a) / l;
    let n = DVec2::new(u.y, -u.x);
    // The heights, tallest first, ending at the lowest.
    let mut hs = [0.0f64; HEIGHTS.len() + 1];
    let mut nh = 0;
    for h in HEIGHTS.iter().map(|&f| f * full) {
        if h >= lowest - 1e-9 {
            hs[nh] = h;
            nh += 1;
        }
    }
    if nh > 0 && hs[nh - 1] > lowest + 1e-9 {
        hs[nh] = lowest;
        nh += 1;
    }
    let shape = |h: f64, x: f64, y: f64| [a, b, b + h * n - h * y * u, a + h * n + h * x * u];
    for &h in &hs[..nh] {
        let mut any = false;
        for &x in &ca[..na] {
            for &y in &cb[..nb] {
                if l - h * (x + y) < 0.1 * l {
                    continue;
                }
                any = true;
                if f(shape(h, x, y), h) {
                    return;
                }
            }
        }
        if !any {
            for &x in sa.iter().filter(|x| !x.is_nan()) {
                for &y in sb.iter().filter(|y| !y.is_nan()) {
                    if l - h * (x + y) < 0.1 * l {
                        continue;
                    }
                    if f(shape(h, x, y), h) {
                        return;
                    }
                }
            }
        }
    }
}

/// The tab shapes of [`shapes`], best first (a short list on the heap: a fixed array of every
/// possible shape cost more to clear and move than the allocation).
pub struct Shapes {
    list: Vec<([DVec2; 4], f64)>,
}

impl std::ops::Deref for Shapes {
    type Target = [([DVec2; 4], f64)];
    fn deref(&self) -> &Self::Target {
        &self.list
    }
}

/// The owner face of the first placed tab of `ix` (in placing order) that `poly` overlaps.
fn tab_hit(poly: &[DVec2; 4], ix: &IslandIndex, eps: f64, _cand: &mut Vec<u32>) -> Option<u32> {
    let (lo, hi) = bounds(poly);
    // The grid's ids are placing indices, inserted in increasing order and never removed: the
    // first in a sorted query is the least that overlaps, found without sorting.
    let mut first: Option<u32> = None;
    ix.tabs.any(lo, hi, |c| {
        if first.is_some_and(|f| c > f) || ix.dead[c as usize] {
            return false;
        }
        if convex_overlap(poly, &ix.tab_list[c as usize].1, eps) {
            first = Some(c);
        }
        false
    });
    first.map(|c| ix.tab_list[c as usize].0 / 3)
}

/// The ids (in `ix.tab_list`) of every live placed tab of `ix` that `poly` overlaps.
fn tab_hits(poly: &[DVec2; 4], ix: &IslandIndex, eps: f64, cand: &mut Vec<u32>) -> Vec<u32> {
    let (lo, hi) = bounds(poly);
    ix.tabs.query(lo, hi, cand);
    cand.iter()
        .copied()
        .filter(|&c| !ix.dead[c as usize] && convex_overlap(poly, &ix.tab_list[c as usize].1, eps))
        .collect()
}

/// The face of island `isl` (indexed by `ix`) that `poly` overlaps first, if any.
fn face_hit(
    poly: &[DVec2; 4],
    isl: &crate::islands::Island,
    ix: &IslandIndex,
    eps: f64,
    cand: &mut Vec<u32>,
) -> Option<u32> {
    let _ = cand;
    let (lo, hi) = bounds(poly);
    // Face slots were inserted in increasing order and are never removed: the first in a
    // sorted query is the least that overlaps, found without sorting.
    let mut first: Option<u32> = None;
    ix.faces.any(lo, hi, |c| {
        if first.is_some_and(|f| c > f) {
            return false;
        }
        let tri = &isl.corners[c as usize];
        let (tlo, thi) = bounds(tri);
        if boxes_overlap(lo, hi, tlo, thi, eps) && convex_overlap(poly, tri, eps) {
            first = Some(c);
        }
        false
    });
    first.map(|c| isl.faces[c as usize])
}

/// The best tab on side `s` (the tallest, then steepest, clear of the island's faces and, with
/// `with_tabs`, of its placed tabs), or the face in the way of the tallest.
fn best_tab(
    net: &Net,
    s: u32,
    ix: &IslandIndex,
    options: &TabOptions,
    eps: f64,
    with_tabs: bool,
    cand: &mut Vec<u32>,
) -> Result<Tab, u32> {
    let isl = &net.islands[net.face_island[(s / 3) as usize] as usize];
    let (a, b) = net.side(s);
    let fa = free_angle(&isl.corners, &ix.faces, a, b - a, true, |_| true);
    let fb = free_angle(&isl.corners, &ix.faces, b, a - b, false, |_| true);
    let mut test = |poly: &[DVec2; 4]| {
        face_hit(poly, isl, ix, eps, cand).or_else(|| {
            if with_tabs {
                tab_hit(poly, ix, eps, cand)
            } else {
                None
            }
        })
    };
    // The first shape alone (it usually fits), then the whole list.
    let Some((first, height)) = first_shape(a, b, options, fa, fb) else {
        return Err(s / 3);
    };
    let blocker = match test(&first) {
        None => {
            return Ok(Tab {
                side: s,
                polygon: first,
                height,
            });
        }
        Some(f) => f,
    };
    let list = shapes(a, b, options, fa, fb);
    let tab = |k: usize| Tab {
        side: s,
        polygon: list[k].0,
        height: list[k].1,
    };
    // The lowest tabs next: when none of them fits, none does.
    let low = list[list.len() - 1].1;
    let mut fit = None;
    for k in (1..list.len()).rev() {
        if list[k].1 > low + 1e-12 {
            break;
        }
        if test(&list[k].0).is_none() {
            fit = Some(k);
            break;
        }
    }
    let Some(fit) = fit else {
        return Err(blocker);
    };
    for k in 1..fit {
        if test(&list[k].0).is_none() {
            return Ok(tab(k));
        }
    }
    Ok(tab(fit))
}

struct IslandIndex {
    faces: Grid,
    tabs: Grid,
    tab_list: Vec<(u32, [DVec2; 4])>,
    /// Tabs of `tab_list` taken off again (moved to the other side of their edge).
    dead: Vec<bool>,
}

/// The free angle outside the faces `corners` (found through `grid`; `take` says which count)
/// at point `at`, turning from direction `from` clockwise (`cw`) or counter-clockwise to the
/// nearest face side there, degrees, at most 180.
///
/// Each face side leaving `at` is an angle `atan2` away from `from`; the smallest (above
/// 1e-12 radians) wins. Sides clearly more than half a turn away, or clearly further than the
/// nearest found so far (by the sign of a cross product, with a margin of 1e-9 radians, far
/// above the rounding of the angles), cannot win and skip the `atan2`: the answer is the same
/// to the bit.
pub fn free_angle(
    corners: &[[DVec2; 3]],
    grid: &Grid,
    at: DVec2,
    from: DVec2,
    cw: bool,
    take: impl Fn(u32) -> bool,
) -> f64 {
    let tol = 1e-6;
    let tau = std::f64::consts::TAU;
    // The direction of `from`, once a side needs it.
    let mut base: Option<f64> = None;
    // Positive for directions less than half a turn from `from` the way it turns.
    let turn = if cw { -1.0 } else { 1.0 };
    let margin = 1e-9;
    let from_len = from.length();
    let mut best = std::f64::consts::PI;
    let mut best_dir: Option<DVec2> = None;
    grid.any(at - DVec2::splat(tol), at + DVec2::splat(tol), |c| {
        if !take(c) {
            return false;
        }
        let t = &corners[c as usize];
        for k in 0..3 {
            if t[k].distance(at) > tol {
                continue;
            }
            for d in [t[(k + 1) % 3] - t[k], t[(k + 2) % 3] - t[k]] {
                let d_len = d.length();
                if turn * from.perp_dot(d) < -margin * from_len * d_len {
                    continue;
                }
                if let Some(b) = best_dir
                    && turn * b.perp_dot(d) > margin * b.length() * d_len
                {
                    continue;
                }
                let base = *base.get_or_insert_with(|| from.to_angle());
                let mut a = if cw {
                    base - d.to_angle()
                } else {
                    d.to_angle() - base
                };
                while a <= 1e-12 {
                    a += tau;
                }
                while a > tau {
                    a -= tau;
                }
                if a < best {
                    best = a;
                    best_dir = Some(d);
                }
            }
        }
        false
    });
    best.to_degrees()
}

/// `1 / tan(d degrees)`, the cotangents of the fixed base angles ([`ANGLES`], [`STEEP`])
/// computed once (the same expression, so the same bits).
fn cot_deg(d: f64) -> f64 {
    static FIXED: std::sync::LazyLock<[(f64, f64); 5]> = std::sync::LazyLock::new(|| {
        [ANGLES[0], ANGLES[1], ANGLES[2], STEEP[0], STEEP[1]]
            .map(|d| (d, 1.0 / d.to_radians().tan()))
    });
    FIXED
        .iter()
        .find(|x| x.0 == d)
        .map_or_else(|| 1.0 / d.to_radians().tan(), |x| x.1)
}

/// The base angles tried at an end whose free angle is `free` degrees, steepest first: 60, 45
/// and 30 where they fit, and a lean one degree inside the free angle (at most 60).
fn end_angles(free: f64) -> ([f64; 4], usize) {
    let mut v = [0.0; 4];
    let mut n = 0;
    for a in ANGLES {
        if a < free - 0.5 {
            v[n] = a;
            n += 1;
        }
    }
    let lean = (free - 1.0).min(60.0);
    if lean >= 1.0 && !v[..n].contains(&lean) {
        v[n] = lean;
        n += 1;
    }
    v[..n].sort_by(|a, b| b.total_cmp(a));
    (v, n)
}

/// Places tabs on every cut edge of `net`; see the module docs. `eps` is the overlap tolerance.
/// `keep` carries the tabs of an earlier call on the same net cut into more islands since (by
/// [`crate::split::cut_fold`], which keeps every face where it was): they stay where their edge
/// is still cut, as an island that only lost faces still has room for them, and only the new
/// cut edges and those that had no tab get one. Returns the tabs and the edges that got none.
pub fn place_tabs(
    net: &Net,
    gluing: &Gluing,
    options: &TabOptions,
    eps: f64,
    keep: Option<&[Tab]>,
) -> (Vec<Tab>, Vec<Conflict>) {
    place_tabs_reusing(net, gluing, options, eps, keep, &mut FaceGrids::default())
}

/// The face grids [`place_tabs_reusing`] made, by island, for a later call on the same net cut
/// into more islands: a grid is used again only while its island is unchanged (the caller
/// forgets the grids of the islands it cuts, [`FaceGrids::forget`]).
#[derive(Default)]
pub struct FaceGrids {
    grids: Vec<Option<Grid>>,
}

impl FaceGrids {
    /// Island `i` changed (lost faces, or is new): its grid is made again.
    pub fn forget(&mut self, i: usize) {
        if let Some(g) = self.grids.get_mut(i) {
            *g = None;
        }
    }
}

/// [`place_tabs`], taking the face grids of islands unchanged since an earlier call from
/// `grids` (each is the grid this call would make: the same island, the same cells) and
/// leaving this call's grids there.
pub fn place_tabs_reusing(
    net: &Net,
    gluing: &Gluing,
    options: &TabOptions,
    eps: f64,
    keep: Option<&[Tab]>,
    grids: &mut FaceGrids,
) -> (Vec<Tab>, Vec<Conflict>) {
    if options.mode == TabMode::None {
        return (Vec::new(), Vec::new());
    }
    let mean = {
        let g: Vec<f64> = gluing.length.iter().copied().filter(|&l| l > 0.0).collect();
        g.iter().sum::<f64>() / g.len().max(1) as f64
    };
    let cell = (1.5 * mean).max(options.height_mm).max(1e-6);
    // Each island's own grids (built in parallel, each the same on any thread).
    let mut old: Vec<Option<Grid>> = std::mem::take(&mut grids.grids);
    old.resize_with(net.islands.len(), || None);
    let mut index: Vec<IslandIndex> = net
        .islands
        .par_iter()
        .zip(old.into_par_iter())
        .map(|(isl, old)| {
            let (lo, hi) = bounds(isl.corners.as_flattened());
            // Faces in cells of their own size (every look-up of this grid asks for the
            // least overlapping id or the least free angle, which no cell size changes).
            let g = old.unwrap_or_else(|| {
                let mut g = Grid::with_room(mean.max(1e-6), isl.corners.len(), lo, hi);
                for (k, t) in isl.corners.iter().enumerate() {
                    let (lo, hi) = bounds(t);
                    g.insert(lo, hi, k as u32);
                }
                g
            });
            // Tabs reach at most a tab height beyond the faces.
            let reach = DVec2::splat(options.height_mm);
            IslandIndex {
                faces: g,
                tabs: Grid::with_room(cell, isl.corners.len(), lo - reach, hi + reach),
                tab_list: Vec::new(),
                dead: Vec::new(),
            }
        })
        .collect();
    let best = |s: u32, index: &[IslandIndex], with_tabs: bool, cand: &mut Vec<u32>| {
        best_tab(
            net,
            s,
            &index[net.face_island[(s / 3) as usize] as usize],
            options,
            eps,
            with_tabs,
            cand,
        )
    };
    let add = |t: &Tab, index: &mut [IslandIndex]| {
        let isl = net.face_island[(t.side / 3) as usize] as usize;
        let ix = &mut index[isl];
        let (lo, hi) = bounds(&t.polygon);
        ix.tabs.insert(lo, hi, ix.tab_list.len() as u32);
        ix.tab_list.push((t.side, t.polygon));
        ix.dead.push(false);
    };
    let mut tabs = Vec::new();
    let mut kept_pair: crate::overlap::FastSet<u32> = Default::default();
    if let Some(old) = keep {
        for t in old {
            if !net.fold[t.side as usize] && !net.closed[t.side as usize] {
                add(t, &mut index);
                tabs.push(t.clone());
                kept_pair.insert(t.side.min(gluing.partner[t.side as usize]));
            }
        }
    }
    // Pass 1: which sides have room, faces only. Pairs with fewer options go first.
    let pairs: Vec<(u32, u32)> = net
        .cut_pairs(gluing)
        .into_iter()
        .filter(|(h, _)| !kept_pair.contains(h))
        .collect();
    let first: Vec<(Result<Tab, u32>, Result<Tab, u32>)> = pairs
        .par_iter()
        .map_init(Vec::new, |cand, &(h, p)| {
            (best(h, &index, false, cand), best(p, &index, false, cand))
        })
        .collect();
    let room: Vec<(bool, bool)> = first.iter().map(|(a, b)| (a.is_ok(), b.is_ok())).collect();
    let mut order: Vec<usize> = (0..pairs.len()).collect();
    order.sort_by_key(|&i| (u8::from(room[i].0) + u8::from(room[i].1), i));
    let mut conflicts = Vec::new();
    let mut candidates = Vec::new();
    // The tab found without other tabs, when no placed tab is in its way, else a new search.
    let again = |s: u32, found: &Result<Tab, u32>, index: &[IslandIndex], cand: &mut Vec<u32>| {
        if let Ok(t) = found {
            let ix = &index[net.face_island[(s / 3) as usize] as usize];
            if tab_hit(&t.polygon, ix, eps, cand).is_none() {
                return Ok(t.clone());
            }
        }
        best(s, index, true, cand)
    };
    for i in order {
        let (h, p) = pairs[i];
        match options.mode {
            TabMode::One => {
                let th = if room[i].0 {
                    again(h, &first[i].0, &index, &mut candidates)
                } else {
                    Err(h / 3)
                };
                let tp = if room[i].1 {
                    again(p, &first[i].1, &index, &mut candidates)
                } else {
                    Err(p / 3)
                };
                let pick = match (th, tp) {
                    (Ok(x), Ok(y)) => Some(if y.height > x.height + 1e-9 { y } else { x }),
                    (Ok(x), Err(_)) | (Err(_), Ok(x)) => Some(x),
                    (Err(_), Err(_)) => {
                        // With `move_blockers`, when there is room among the faces but placed tabs
                        // are in the way: move them to the other side of their edges when they
                        // fit there. Otherwise the edge is a conflict.
                        let mut moved = None;
                        let tries = if options.move_blockers { 2 } else { 0 };
                        for found in [&first[i].0, &first[i].1].into_iter().take(tries) {
                            let Ok(t) = found else { continue };
                            let isl = net.face_island[(t.side / 3) as usize] as usize;
                            let hits = tab_hits(&t.polygon, &index[isl], eps, &mut candidates);
                            if hits.is_empty() || hits.len() > 2 {
                                continue;
                            }
                            for &c in &hits {
                                index[isl].dead[c as usize] = true;
                            }
                            add(t, &mut index);
                            let mine = index[isl].tab_list.len() - 1;
                            let mut placed = Vec::new();
                            for &c in &hits {
                                let side = index[isl].tab_list[c as usize].0;
                                let other = gluing.partner[side as usize];
                                match best(other, &index, true, &mut candidates) {
                                    Ok(o) => {
                                        add(&o, &mut index);
                                        placed.push((side, o));
                                    }
                                    Err(_) => break,
                                }
                            }
                            if placed.len() == hits.len() {
                                moved = Some((t.clone(), placed));
                                break;
                            }
                            // Undo: the new tabs off, the old ones back.
                            for (_, o) in &placed {
                                let oi = net.face_island[(o.side / 3) as usize] as usize;
                                let last = index[oi]
                                    .tab_list
                                    .iter()
                                    .rposition(|x| x.0 == o.side)
                                    .expect("just placed");
                                index[oi].dead[last] = true;
                            }
                            index[isl].dead[mine] = true;
                            for &c in &hits {
                                index[isl].dead[c as usize] = false;
                            }
                        }
                        if let Some((t, placed)) = moved {
                            for (old_side, o) in placed {
                                tabs.retain(|x: &Tab| x.side != old_side);
                                tabs.push(o);
                            }
                            tabs.push(t);
                        } else {
                            let b = best(h, &index, true, &mut candidates)
                                .err()
                                .unwrap_or(h / 3);
                            conflicts.push(Conflict {
                                face: h / 3,
                                blocker: b,
                            });
                        }
                        None
                    }
                };
                if let Some(t) = pick {
                    add(&t, &mut index);
                    tabs.push(t);
                }
            }
            TabMode::Both => {
                let mut any = false;
                let mut first_blocker = None;
                for s in [h, p] {
                    match best(s, &index, true, &mut candidates) {
                        Ok(t) => {
                            add(&t, &mut index);
                            tabs.push(t);
                            any = true;
                        }
                        Err(b) => {
                            first_blocker.get_or_insert(b);
                        }
                    }
                }
                if !any {
                    conflicts.push(Conflict {
                        face: h / 3,
                        blocker: first_blocker.unwrap_or(h / 3),
                    });
                }
            }
            TabMode::None => {}
        }
    }
    tabs.sort_by_key(|t| t.side);
    grids.grids = index.into_iter().map(|ix| Some(ix.faces)).collect();
    (tabs, conflicts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_hangs_outside_the_face() {
        let t = trapezoid(DVec2::ZERO, DVec2::new(10.0, 0.0), 3.0, 60.0, 45.0).unwrap();
        // The face is to the left of a -> b (y > 0): the tab is below.
        assert!(t[2].y < 0.0 && t[3].y < 0.0);
        assert!((t[2].y + 3.0).abs() < 1e-12);
        assert!((t[2].x - 7.0).abs() < 1e-12);
        assert!(trapezoid(DVec2::ZERO, DVec2::new(1.0, 0.0), 3.0, 45.0, 45.0).is_none());
    }

    #[test]
    fn a_short_side_gets_a_steep_flap_of_the_minimum_height_not_a_sliver() {
        let o = TabOptions::default();
        // Half a 0.5 mm side would be a 0.25 mm sliver (Blender's add-on draws that).
        let list = shapes(DVec2::ZERO, DVec2::new(0.5, 0.0), &o, 180.0, 180.0);
        assert!(!list.is_empty());
        assert!(list.iter().all(|(_, h)| *h >= o.min_height_mm - 1e-12));
        // A 60-degree tab that high needs a side of about 1.3 mm: the ends are steeper, and the
        // top keeps at least a tenth of the side.
        let (p, _) = &list[0];
        assert!((p[2] - p[3]).length() >= 0.05 - 1e-12);
        assert!(p[2].y < -0.99 && p[3].y < -0.99);
        // Where the free angle is narrow at both ends no steep end fits: no tab at all.
        assert!(shapes(DVec2::ZERO, DVec2::new(0.5, 0.0), &o, 40.0, 40.0).is_empty());
        // A long side keeps the usual heights: full 5 mm down to 0.4 of it.
        let long = shapes(DVec2::ZERO, DVec2::new(20.0, 0.0), &o, 180.0, 180.0);
        assert_eq!(long[0].1, 5.0);
        assert!((long[long.len() - 1].1 - 2.0).abs() < 1e-12);
        assert_eq!(heights(3.0, &o), (1.5, 1.0));
    }
}
