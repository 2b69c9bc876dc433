//! Blending voxel clusters with their neighbours (paper section 7.2: "these voxel clusters can
//! be blended with their neighbors to make the result more smooth"): a majority filter.
//!
//! Each pass gives every inside voxel the most common label among the inside voxels of its
//! 3 x 3 x 3 neighbourhood (itself included). A voxel keeps its label when that label ties for the
//! most common; otherwise ties go to the lowest label. Passes read the previous labels and write
//! new ones, so the result does not depend on the order or the thread count. The number of
//! passes is a setting (the paper does not say how much it blends).

use crate::OUTSIDE;
use crate::grid::Grid;
use rayon::prelude::*;

/// Runs `iterations` majority passes over `labels` (`OUTSIDE` marks outside voxels, which
/// neither vote nor change). Inside voxels must not touch the grid border.
///
/// Passes stop early, with the labels `iterations` passes give, once they repeat: at a fixed
/// point no later pass changes anything, and in a cycle of two states (the most synchronous
/// majority passes can fall into) the state left is the one of the same parity. So
/// `--blend 1000000000` ends in a few passes instead of running for days.
pub(crate) fn majority_filter(grid: &Grid, labels: &mut Vec<u8>, iterations: usize) {
    let [nx, ny, _] = grid.dims;
    let slice = nx * ny;
    // The labels two passes back, to catch a cycle of two states.
    let mut before: Option<Vec<u8>> = None;
    for pass in 1..=iterations {
        let old = std::mem::take(labels);
        let mut new = old.clone();
        new.par_chunks_mut(slice).enumerate().for_each(|(k, out)| {
            let mut counts = [0u8; 256];
            for j in 0..ny {
                for i in 0..nx {
                    let s = i + nx * j + slice * k;
                    let me = old[s];
                    if me == OUTSIDE {
                        continue;
                    }
                    let mut seen = [0u8; 27];
                    let mut n = 0;
                    let mut uniform = true;
                    for dk in [-1isize, 0, 1] {
                        for dj in [-1isize, 0, 1] {
                            let row =
                                (s as isize + dk * slice as isize + dj * nx as isize) as usize;
                            for l in &old[row - 1..=row + 1] {
                                if *l != OUTSIDE {
                                    seen[n] = *l;
                                    n += 1;
                                    uniform &= *l == me;
                                }
                            }
                        }
                    }
                    if uniform {
                        continue;
                    }
                    for &l in &seen[..n] {
                        counts[l as usize] += 1;
                    }
                    let mut best = me;
                    let mut best_count = counts[me as usize];
                    for &l in &seen[..n] {
                        let c = counts[l as usize];
                        if c > best_count || (c == best_count && l < best && best != me) {
                            best = l;
                            best_count = c;
                        }
                    }
                    for &l in &seen[..n] {
                        counts[l as usize] = 0;
                    }
                    out[i + nx * j] = best;
                }
            }
        });
        if new == old {
            *labels = new;
            return;
        }
        if before.as_ref() == Some(&new) {
            // Alternating between `old` and `new` from here: an odd number of passes left ends
            // on `old`.
            *labels = if (iterations - pass) % 2 == 1 {
                old
            } else {
                new
            };
            return;
        }
        before = Some(old);
        *labels = new;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn cube_grid(n: usize) -> (Grid, Vec<u8>) {
        let grid = Grid {
            dims: [n, n, n],
            origin: Vec3::ZERO,
            voxel_mm: 1.0,
        };
        let mut labels = vec![OUTSIDE; grid.len()];
        for k in 2..n - 2 {
            for j in 2..n - 2 {
                for i in 2..n - 2 {
                    labels[grid.index([i, j, k])] = u8::from(i >= n / 2);
                }
            }
        }
        (grid, labels)
    }

    #[test]
    fn a_lone_voxel_joins_its_neighbours_and_a_flat_border_stays() {
        let (grid, mut labels) = cube_grid(12);
        let before = labels.clone();
        labels[grid.index([3, 5, 5])] = 1;
        majority_filter(&grid, &mut labels, 1);
        assert_eq!(labels, before);
    }

    #[test]
    fn passes_past_convergence_change_nothing_and_end_at_once() {
        // `--blend 1000000000` ran for days: every pass was made, even after nothing changed.
        let (grid, start) = cube_grid(14);
        let mut noisy = start.clone();
        for (k, l) in noisy.iter_mut().enumerate() {
            if *l != OUTSIDE && k % 7 == 0 {
                *l = 2 + (k % 3) as u8;
            }
        }
        let mut each: Vec<Vec<u8>> = vec![noisy.clone()];
        for _ in 0..40 {
            let mut next = each.last().unwrap().clone();
            majority_filter(&grid, &mut next, 1);
            each.push(next);
        }
        for n in [0usize, 1, 2, 3, 5, 8, 20, 39, 40] {
            let mut l = noisy.clone();
            majority_filter(&grid, &mut l, n);
            assert_eq!(l, each[n], "{n} passes");
        }
        let mut many = noisy.clone();
        majority_filter(&grid, &mut many, 1_000_000_000);
        assert_eq!(many, each[40]);
    }

    #[test]
    fn a_two_state_cycle_ends_on_the_state_of_the_same_parity() {
        // A ring of 8 voxels joined corner to corner (a diamond), so each sees exactly its two
        // ring neighbours, labelled alternately: each sees two of the other label beside its
        // own, every pass flips all of them, and the ring swings between two states for ever.
        let ring = [
            (0, 2),
            (1, 1),
            (2, 0),
            (3, 1),
            (4, 2),
            (3, 3),
            (2, 4),
            (1, 3),
        ];
        let grid = Grid {
            dims: [9, 9, 5],
            origin: Vec3::ZERO,
            voxel_mm: 1.0,
        };
        let mut start = vec![OUTSIDE; grid.len()];
        for (k, &(i, j)) in ring.iter().enumerate() {
            start[grid.index([i + 2, j + 2, 2])] = (k % 2) as u8;
        }
        let mut flipped = start.clone();
        for l in flipped.iter_mut().filter(|l| **l != OUTSIDE) {
            *l = 1 - *l;
        }
        let mut one = start.clone();
        majority_filter(&grid, &mut one, 1);
        assert_eq!(one, flipped, "one pass flips the whole ring");
        for n in [2usize, 3, 10, 1_000_000_000, 1_000_000_001] {
            let mut l = start.clone();
            majority_filter(&grid, &mut l, n);
            assert_eq!(
                l,
                if n % 2 == 1 {
                    flipped.clone()
                } else {
                    start.clone()
                },
                "{n} passes"
            );
        }
    }

    #[test]
    fn outside_voxels_never_change() {
        let (grid, mut labels) = cube_grid(10);
        let outside: Vec<bool> = labels.iter().map(|&l| l == OUTSIDE).collect();
        majority_filter(&grid, &mut labels, 3);
        for (l, o) in labels.iter().zip(outside) {
            assert_eq!(*l == OUTSIDE, o);
        }
    }
}
