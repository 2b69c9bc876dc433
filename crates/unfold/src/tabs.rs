//! Glue tabs: a trapezoid on a cut edge that tucks under the face on the other side.
//!
//! A tab on side `a -> b` of a face (the face lies to its left) is the trapezoid
//! `a, b, b + h n - h cot(beta) u, a + h n + h cot(alpha) u` with `u` along the side, `n` its
//! outward normal, height `h` and base angles `alpha` at `a` and `beta` at `b`. The full tab has
//! `h = min(height, side / 2)` and base angles of 60 degrees (as Blender's add-on), or less where
//! the free angle outside the island at that end of the side is smaller (a tab beside a narrow gap,
//! such as the gap a cut opens at a vertex, leans along the gap's far edge). A tab must not
//! overlap any face or tab of its own island ([`crate::overlap::convex_overlap`]); when the full
//! tab does, shallower base angles and lower heights are tried, down to `min_fraction` of the
//! full height, so a tab is never a sliver. Tabs never meet other islands because the layout keeps
//! islands apart with their tabs. Edges whose tab fits on one side only are given their tabs
//! first, so a tab that could go either way does not take the room of one that could not.
//!
//! In [`TabMode::One`] each cut edge gets exactly one tab, on the side where the larger tab fits
//! (the lower half-edge on ties). When neither side has room the edge is reported as a
//! [`Conflict`] naming the face in the way, and the caller cuts the island between them
//! ([`crate::split`]) and tries again.

use crate::gluing::Gluing;
use crate::islands::Net;
use crate::outline::boundary;
use crate::overlap::{Grid, bounds, boxes_overlap, convex_overlap};
use glam::DVec2;
use std::collections::HashMap;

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
}

impl Default for TabOptions {
    fn default() -> Self {
        TabOptions {
            mode: TabMode::One,
            height_mm: 5.0,
            min_fraction: 0.4,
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

struct IslandIndex {
    faces: Grid,
    tabs: Grid,
    tab_list: Vec<(u32, [DVec2; 4])>,
}

/// The free angle outside the island at both ends of every boundary side, degrees.
fn free_angles(net: &Net, gluing: &Gluing) -> HashMap<u32, (f64, f64)> {
    let mut out = HashMap::new();
    let tau = std::f64::consts::TAU;
    let wrap = |mut x: f64| {
        while x <= 0.0 {
            x += tau;
        }
        while x > tau {
            x -= tau;
        }
        x
    };
    for i in 0..net.islands.len() {
        let b = boundary(net, gluing, i);
        for &s in &b.sides {
            let (a, e) = net.side(s);
            let u = e - a;
            let at_a = b.prev.get(&s).map_or(180.0, |&p| {
                let (z, _) = net.side(p);
                wrap(u.to_angle() - (z - a).to_angle()).to_degrees()
            });
            let at_b = b.next.get(&s).map_or(180.0, |&n| {
                let (_, c) = net.side(n);
                wrap((c - e).to_angle() - (-u).to_angle()).to_degrees()
            });
            out.insert(s, (at_a, at_b));
        }
    }
    out
}

fn end_angles(free: f64) -> Vec<f64> {
    let mut v: Vec<f64> = ANGLES.iter().copied().filter(|&a| a < free - 0.5).collect();
    let lean = (free - 1.0).min(60.0);
    if lean >= 1.0 && !v.contains(&lean) {
        v.push(lean);
    }
    v.sort_by(|a, b| b.total_cmp(a));
    v
}

/// Places tabs on every cut edge of `net`; see the module docs. `eps` is the overlap tolerance.
/// `keep` carries the tabs of an earlier call and which islands changed since (by current island
/// index): tabs of edges between unchanged islands stay as they were. Returns the tabs and the
/// edges that got none.
pub fn place_tabs(
    net: &Net,
    gluing: &Gluing,
    options: &TabOptions,
    eps: f64,
    keep: Option<(&[Tab], &[bool])>,
) -> (Vec<Tab>, Vec<Conflict>) {
    if options.mode == TabMode::None {
        return (Vec::new(), Vec::new());
    }
    let mean = {
        let g: Vec<f64> = gluing.length.iter().copied().filter(|&l| l > 0.0).collect();
        g.iter().sum::<f64>() / g.len().max(1) as f64
    };
    let cell = (1.5 * mean).max(options.height_mm).max(1e-6);
    let free = free_angles(net, gluing);
    let mut index: Vec<IslandIndex> = net
        .islands
        .iter()
        .map(|isl| {
            let mut g = Grid::new(cell);
            for (k, t) in isl.corners.iter().enumerate() {
                let (lo, hi) = bounds(t);
                g.insert(lo, hi, k as u32);
            }
            IslandIndex {
                faces: g,
                tabs: Grid::new(cell),
                tab_list: Vec::new(),
            }
        })
        .collect();
    let mut candidates = Vec::new();
    // The best tab on side s: Ok(tab) or Err(blocking face); `with_tabs` also avoids placed tabs.
    let mut best = |s: u32, index: &[IslandIndex], with_tabs: bool| -> Result<Tab, u32> {
        let isl = net.face_island[(s / 3) as usize] as usize;
        let (a, b) = net.side(s);
        let full = options.height_mm.min(0.5 * (b - a).length());
        let (fa, fb) = free.get(&s).copied().unwrap_or((180.0, 180.0));
        let (aa, ab) = (end_angles(fa), end_angles(fb));
        let ix = &index[isl];
        let mut blocker = None;
        for &frac in HEIGHTS
            .iter()
            .filter(|&&f| f >= options.min_fraction - 1e-12)
        {
            for &al in &aa {
                for &be in &ab {
                    let Some(poly) = trapezoid(a, b, frac * full, al, be) else {
                        continue;
                    };
                    let (lo, hi) = bounds(&poly);
                    let mut hit = None;
                    ix.faces.query(lo, hi, &mut candidates);
                    for &c in &candidates {
                        let tri = &net.islands[isl].corners[c as usize];
                        let (tlo, thi) = bounds(tri);
                        if boxes_overlap(lo, hi, tlo, thi, eps) && convex_overlap(&poly, tri, eps) {
                            hit = Some(net.islands[isl].faces[c as usize]);
                            break;
                        }
                    }
                    if hit.is_none() && with_tabs {
                        ix.tabs.query(lo, hi, &mut candidates);
                        for &c in &candidates {
                            let (side, ref other) = ix.tab_list[c as usize];
                            if convex_overlap(&poly, other, eps) {
                                hit = Some(side / 3);
                                break;
                            }
                        }
                    }
                    match hit {
                        None => {
                            return Ok(Tab {
                                side: s,
                                polygon: poly,
                                height: frac * full,
                            });
                        }
                        Some(f) => {
                            blocker.get_or_insert(f);
                        }
                    }
                }
            }
        }
        Err(blocker.unwrap_or(s / 3))
    };
    let add = |t: &Tab, index: &mut [IslandIndex]| {
        let isl = net.face_island[(t.side / 3) as usize] as usize;
        let ix = &mut index[isl];
        let (lo, hi) = bounds(&t.polygon);
        ix.tabs.insert(lo, hi, ix.tab_list.len() as u32);
        ix.tab_list.push((t.side, t.polygon));
    };
    let mut tabs = Vec::new();
    let island_of = |h: u32| net.face_island[(h / 3) as usize] as usize;
    let mut kept_pair: HashMap<u32, ()> = HashMap::new();
    if let Some((old, changed)) = keep {
        for t in old {
            let p = gluing.partner[t.side as usize];
            let unchanged = |h: u32| !changed.get(island_of(h)).copied().unwrap_or(true);
            if !net.fold[t.side as usize]
                && !net.closed[t.side as usize]
                && unchanged(t.side)
                && unchanged(p)
            {
                add(t, &mut index);
                tabs.push(t.clone());
                kept_pair.insert(t.side.min(p), ());
            }
        }
    }
    // Pass 1: which sides have room, faces only. Pairs with fewer options go first.
    let pairs: Vec<(u32, u32)> = net
        .cut_pairs(gluing)
        .into_iter()
        .filter(|(h, _)| !kept_pair.contains_key(h))
        .collect();
    let room: Vec<(bool, bool)> = pairs
        .iter()
        .map(|&(h, p)| {
            (
                best(h, &index, false).is_ok(),
                best(p, &index, false).is_ok(),
            )
        })
        .collect();
    let mut order: Vec<usize> = (0..pairs.len()).collect();
    order.sort_by_key(|&i| (u8::from(room[i].0) + u8::from(room[i].1), i));
    let mut conflicts = Vec::new();
    for i in order {
        let (h, p) = pairs[i];
        match options.mode {
            TabMode::One => {
                let th = if room[i].0 {
                    best(h, &index, true)
                } else {
                    Err(h / 3)
                };
                let tp = if room[i].1 {
                    best(p, &index, true)
                } else {
                    Err(p / 3)
                };
                let pick = match (th, tp) {
                    (Ok(x), Ok(y)) => Some(if y.height > x.height + 1e-9 { y } else { x }),
                    (Ok(x), Err(_)) | (Err(_), Ok(x)) => Some(x),
                    (Err(_), Err(_)) => {
                        let b = best(h, &index, true).err().unwrap_or(h / 3);
                        conflicts.push(Conflict {
                            face: h / 3,
                            blocker: b,
                        });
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
                    match best(s, &index, true) {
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
}
