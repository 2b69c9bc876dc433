//! Cluster labels for the deep voxels: the label of the nearest surface voxel, by an exact
//! Euclidean feature transform (Felzenszwalb and Huttenlocher 2012, "Distance transforms of
//! sampled functions", the separable lower envelope of parabolas).
//!
//! Querying the closest surface point of every inside voxel costs a BVH search each, and inside
//! thick round parts (a handle's core) thousands of triangles are almost equally close, so the
//! search cannot prune. Instead the surface voxels get exact queries ([`crate::closest`]) and
//! every other voxel takes the label of the nearest surface voxel. The nearest surface voxel lies
//! within one voxel of the segment from the voxel to its closest surface point, so the two labels
//! differ only where two clusters meet, by at most about a voxel of surface position.
//!
//! Three passes, one per axis, each over independent lines (parallel): along z, then y, then x.

use crate::grid::Grid;
use rayon::prelude::*;

const FAR: f32 = f32::INFINITY;

/// No seed at this sample.
pub(crate) const NO_SEED: u8 = u8::MAX;

/// For every sample, the label of the nearest seed (`seeds[s]` is a label, or [`NO_SEED`]);
/// [`NO_SEED`] where no seed exists at all.
pub(crate) fn nearest_seed_labels(grid: &Grid, seeds: &[u8]) -> Vec<u8> {
    let [nx, ny, nz] = grid.dims;
    // Pass 1, along z: 1-D distance to the nearest seed in the same z line. Stored y-major
    // ([y][z][x]) so that each y slab is one contiguous chunk; lines are swept side by side, a
    // whole x row at a time, so every read is contiguous.
    let mut d1 = vec![FAR; grid.len()];
    let mut l1 = vec![NO_SEED; grid.len()];
    d1.par_chunks_mut(nx * nz)
        .zip(l1.par_chunks_mut(nx * nz))
        .enumerate()
        .for_each(|(j, (d, l))| {
            let mut last = vec![usize::MAX; nx];
            let mut lab = vec![NO_SEED; nx];
            for k in 0..nz {
                let row = &seeds[nx * (j + ny * k)..][..nx];
                for i in 0..nx {
                    if row[i] != NO_SEED {
                        last[i] = k;
                        lab[i] = row[i];
                    }
                    if last[i] != usize::MAX {
                        let dd = (k - last[i]) as f32;
                        d[i + nx * k] = dd * dd;
                        l[i + nx * k] = lab[i];
                    }
                }
            }
            last.fill(usize::MAX);
            for k in (0..nz).rev() {
                let row = &seeds[nx * (j + ny * k)..][..nx];
                for i in 0..nx {
                    if row[i] != NO_SEED {
                        last[i] = k;
                        lab[i] = row[i];
                    }
                    if last[i] != usize::MAX {
                        let dd = (last[i] - k) as f32;
                        if dd * dd < d[i + nx * k] {
                            d[i + nx * k] = dd * dd;
                            l[i + nx * k] = lab[i];
                        }
                    }
                }
            }
        });
    // Pass 2, along y: envelope over y of pass-1 values; stored in the normal layout.
    let mut d2 = vec![FAR; grid.len()];
    let mut l2 = vec![NO_SEED; grid.len()];
    d2.par_chunks_mut(nx * ny)
        .zip(l2.par_chunks_mut(nx * ny))
        .enumerate()
        .for_each(|(k, (d, l))| {
            let mut env = Envelope::new(ny);
            let mut f = vec![FAR; ny];
            let mut fl = vec![u8::MAX; ny];
            for i in 0..nx {
                for j in 0..ny {
                    let s = i + nx * (k + nz * j);
                    f[j] = d1[s];
                    fl[j] = l1[s];
                }
                env.run(&f, &fl, |j, dist, lab| {
                    d[i + nx * j] = dist;
                    l[i + nx * j] = lab;
                });
            }
        });
    drop((d1, l1));
    // Pass 3, along x, row by row in place.
    d2.par_chunks_mut(nx)
        .zip(l2.par_chunks_mut(nx))
        .for_each(|(d, l)| {
            let mut env = Envelope::new(nx);
            let (f, fl) = (d.to_vec(), l.to_vec());
            env.run(&f, &fl, |i, dist, lab| {
                d[i] = dist;
                l[i] = lab;
            });
        });
    l2
}

/// The lower envelope of the parabolas `f[q] + (x - q)²` over the finite `f[q]`.
struct Envelope {
    v: Vec<usize>,
    z: Vec<f32>,
}

impl Envelope {
    fn new(n: usize) -> Envelope {
        Envelope {
            v: Vec::with_capacity(n),
            z: Vec::with_capacity(n + 1),
        }
    }

    fn run(&mut self, f: &[f32], labels: &[u8], mut out: impl FnMut(usize, f32, u8)) {
        self.v.clear();
        self.z.clear();
        for q in 0..f.len() {
            if f[q] == FAR {
                continue;
            }
            loop {
                let Some(&p) = self.v.last() else {
                    self.v.push(q);
                    self.z.push(f32::NEG_INFINITY);
                    break;
                };
                let (qf, pf) = (q as f32, p as f32);
                let s = ((f[q] + qf * qf) - (f[p] + pf * pf)) / (2.0 * (qf - pf));
                if s <= *self.z.last().unwrap() {
                    self.v.pop();
                    self.z.pop();
                } else {
                    self.v.push(q);
                    self.z.push(s);
                    break;
                }
            }
        }
        if self.v.is_empty() {
            for q in 0..f.len() {
                out(q, FAR, u8::MAX);
            }
            return;
        }
        let mut j = 0;
        for q in 0..f.len() {
            while j + 1 < self.v.len() && self.z[j + 1] < q as f32 {
                j += 1;
            }
            let p = self.v[j];
            let dq = q as f32 - p as f32;
            out(q, f[p] + dq * dq, labels[p]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn every_sample_takes_the_label_of_its_nearest_seed() {
        let grid = Grid {
            dims: [9, 7, 5],
            origin: Vec3::ZERO,
            voxel_mm: 1.0,
        };
        let seeds_at = [
            ([1, 1, 1], 0u8),
            ([7, 5, 3], 1),
            ([4, 0, 4], 2),
            ([0, 6, 0], 3),
        ];
        let mut seeds = vec![NO_SEED; grid.len()];
        for (c, l) in seeds_at {
            seeds[grid.index(c)] = l;
        }
        let labels = nearest_seed_labels(&grid, &seeds);
        for s in 0..grid.len() {
            let p = grid.coords(s).map(|x| x as i64);
            let d2 = |c: [usize; 3]| (0..3).map(|a| (p[a] - c[a] as i64).pow(2)).sum::<i64>();
            let best = seeds_at.iter().map(|(c, _)| d2(*c)).min().unwrap();
            let ok: Vec<u8> = seeds_at
                .iter()
                .filter(|(c, _)| d2(*c) == best)
                .map(|x| x.1)
                .collect();
            assert!(ok.contains(&labels[s]), "sample {p:?} got {}", labels[s]);
        }
    }
}
