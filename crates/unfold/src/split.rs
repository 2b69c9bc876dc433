//! Cutting an island in two along one of its folds.
//!
//! The folds of an island form a tree over its faces (the spanning forest of [`crate::islands`]),
//! so removing one fold leaves exactly two connected parts. Both keep their plane positions: a
//! part of a net that does not overlap itself does not overlap itself either. Two choices of fold
//! are offered: the middle fold of the tree path between two faces (to separate a face from
//! something it collides with), and the fold that splits the island most evenly by area (to make
//! an island small enough for its page).

use crate::gluing::Gluing;
use crate::islands::{Island, Net};
use std::collections::VecDeque;

/// The fold tree of one island: for each slot, its (neighbour slot, half-edge from this face)
/// pairs in side order (at most three: one allocation for the island, not one per face).
struct Tree(Vec<([(u32, u32); 3], u8)>);

impl Tree {
    fn len(&self) -> usize {
        self.0.len()
    }
}

impl std::ops::Index<usize> for Tree {
    type Output = [(u32, u32)];
    fn index(&self, k: usize) -> &[(u32, u32)] {
        let (list, n) = &self.0[k];
        &list[..*n as usize]
    }
}

fn tree(net: &Net, gluing: &Gluing, island: usize) -> Tree {
    let isl = &net.islands[island];
    let mut adj = vec![([(0u32, 0u32); 3], 0u8); isl.faces.len()];
    for (k, &f) in isl.faces.iter().enumerate() {
        for i in 0..3 {
            let h = 3 * f + i;
            if net.fold[h as usize] {
                let g = gluing.partner[h as usize] / 3;
                let (list, n) = &mut adj[k];
                list[*n as usize] = (net.face_slot[g as usize], h);
                *n += 1;
            }
        }
    }
    Tree(adj)
}

/// The folds on the tree path from face `from` to face `to` of one island, in order.
pub fn fold_path(net: &Net, gluing: &Gluing, from: u32, to: u32) -> Vec<u32> {
    let island = net.face_island[from as usize] as usize;
    let adj = tree(net, gluing, island);
    let (s, t) = (net.face_slot[from as usize], net.face_slot[to as usize]);
    let mut prev: Vec<(u32, u32)> = vec![(u32::MAX, u32::MAX); adj.len()];
    prev[s as usize] = (s, u32::MAX);
    let mut q = VecDeque::from([s]);
    while let Some(k) = q.pop_front() {
        if k == t {
            break;
        }
        for &(m, h) in &adj[k as usize] {
            if prev[m as usize].0 == u32::MAX {
                prev[m as usize] = (k, h);
                q.push_back(m);
            }
        }
    }
    let mut path = Vec::new();
    let mut k = t;
    while k != s && prev[k as usize].0 != u32::MAX {
        path.push(prev[k as usize].1);
        k = prev[k as usize].0;
    }
    path.reverse();
    path
}

/// The fold whose removal splits the island most evenly by face area (`area` per face).
pub fn balanced_fold(net: &Net, gluing: &Gluing, island: usize, area: &[f64]) -> Option<u32> {
    let adj = tree(net, gluing, island);
    let isl = &net.islands[island];
    let n = isl.faces.len();
    if n < 2 {
        return None;
    }
    // Iterative DFS order from slot 0, then subtree areas bottom-up.
    let mut parent = vec![(u32::MAX, u32::MAX); n];
    let mut order = Vec::with_capacity(n);
    let mut stack = vec![0u32];
    parent[0] = (0, u32::MAX);
    while let Some(k) = stack.pop() {
        order.push(k);
        for &(m, h) in &adj[k as usize] {
            if parent[m as usize].0 == u32::MAX {
                parent[m as usize] = (k, h);
                stack.push(m);
            }
        }
    }
    let mut sub: Vec<f64> = isl.faces.iter().map(|&f| area[f as usize]).collect();
    let total: f64 = sub.iter().sum();
    let mut best: Option<(f64, u32)> = None;
    for &k in order.iter().rev() {
        let (p, h) = parent[k as usize];
        if h == u32::MAX {
            continue;
        }
        sub[p as usize] += sub[k as usize];
        let imbalance = (total - 2.0 * sub[k as usize]).abs();
        if best.is_none_or(|(b, bh)| imbalance < b || (imbalance == b && h < bh)) {
            best = Some((imbalance, h));
        }
    }
    best.map(|b| b.1)
}

/// Removes fold `h` (and its partner) and splits its island into two; the new island is
/// appended. Returns the new island's index.
pub fn cut_fold(net: &mut Net, gluing: &Gluing, h: u32) -> usize {
    let p = gluing.partner[h as usize];
    net.fold[h as usize] = false;
    net.fold[p as usize] = false;
    let island = net.face_island[(h / 3) as usize] as usize;
    let adj = tree(net, gluing, island);
    let start = net.face_slot[(p / 3) as usize];
    let mut side = vec![false; adj.len()];
    side[start as usize] = true;
    let mut stack = vec![start];
    while let Some(k) = stack.pop() {
        for &(m, _) in &adj[k as usize] {
            if !side[m as usize] {
                side[m as usize] = true;
                stack.push(m);
            }
        }
    }
    let old = std::mem::replace(
        &mut net.islands[island],
        Island {
            faces: Vec::new(),
            corners: Vec::new(),
            cluster: 0,
        },
    );
    let (mut keep, mut moved) = (
        Island {
            faces: Vec::new(),
            corners: Vec::new(),
            cluster: old.cluster,
        },
        Island {
            faces: Vec::new(),
            corners: Vec::new(),
            cluster: old.cluster,
        },
    );
    for (k, (&f, t)) in old.faces.iter().zip(&old.corners).enumerate() {
        let dst = if side[k] { &mut moved } else { &mut keep };
        dst.faces.push(f);
        dst.corners.push(*t);
    }
    net.islands[island] = keep;
    net.islands.push(moved);
    // Only these two islands changed.
    net.reindex_islands(&[island, net.islands.len() - 1]);
    net.islands.len() - 1
}
