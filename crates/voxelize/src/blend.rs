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
pub(crate) fn majority_filter(grid: &Grid, labels: &mut Vec<u8>, iterations: usize) {
    let [nx, ny, _] = grid.dims;
    let slice = nx * ny;
    for _ in 0..iterations {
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
    fn outside_voxels_never_change() {
        let (grid, mut labels) = cube_grid(10);
        let outside: Vec<bool> = labels.iter().map(|&l| l == OUTSIDE).collect();
        majority_filter(&grid, &mut labels, 3);
        for (l, o) in labels.iter().zip(outside) {
            assert_eq!(*l == OUTSIDE, o);
        }
    }
}
