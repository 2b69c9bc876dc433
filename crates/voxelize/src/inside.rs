//! Inside/outside for every voxel centre: signed ray crossings voted over six half-rays.
//!
//! Paper section 7.2 converts the shape "into voxel space" before assigning clusters. A plain
//! parity test breaks on the meshes makers actually have: overlapping shells (a handle modelled
//! as a capsule pushed into a shaft), small holes and unwelded seams. So every voxel centre casts
//! six half-rays, along +x, -x, +y, -y, +z and -z, and each half-ray counts its signed crossings
//! (+1 where it leaves the surface, -1 where it enters): for a closed, outward surface that is
//! the winding number, 1 inside, 0 outside and 2 inside two overlapping shells. A half-ray votes
//! "inside" when its count is at least 1, and a voxel is inside when at least 4 of its 6 votes
//! say so. A ray that slips through a hole miscounts by one, but only the rays through the hole
//! do, so the other directions outvote it; a voxel whose votes are split 3:3 counts as
//! undecided (outside).
//!
//! Rays run along grid rows, so one pass per row finds all crossings: each triangle is tested
//! against the rows inside its projected bounding box with exact 2-D edge functions (f32 inputs,
//! f64 products, so the sign is exact) and the top-left rule, which counts a row that passes
//! exactly through a shared edge or vertex once, never twice or zero times.

use crate::grid::Grid;
use glam::Vec3;
use rayon::prelude::*;

/// Votes (0..=6) of every sample, x fastest.
pub(crate) fn ray_votes(positions: &[Vec3], faces: &[[u32; 3]], grid: &Grid) -> Vec<u8> {
    let [nx, ny, nz] = grid.dims;
    let slice = nx * ny;
    let mut votes = vec![0u8; grid.len()];
    // Rows along x (row index y) and along y (row index x) both live in one z slice.
    let by_z = bucket(positions, faces, grid, 2);
    votes
        .par_chunks_mut(slice)
        .enumerate()
        .for_each(|(k, out)| {
            let tris = &by_z[k];
            // Along x: a = x, the row is (y = j, z = k).
            row_votes(positions, faces, tris, grid, 0, 1, 2, k, |j, i, v| {
                out[i + nx * j] += v
            });
            // Along y: a = y, the row is (x = i, z = k).
            row_votes(positions, faces, tris, grid, 1, 0, 2, k, |i, j, v| {
                out[i + nx * j] += v
            });
        });
    // Rows along z (row index x) live in one y slice: collect per slice, then add.
    let by_y = bucket(positions, faces, grid, 1);
    let along_z: Vec<Vec<u8>> = (0..ny)
        .into_par_iter()
        .map(|j| {
            let mut out = vec![0u8; nx * nz];
            row_votes(positions, faces, &by_y[j], grid, 2, 0, 1, j, |i, k, v| {
                out[i + nx * k] += v
            });
            out
        })
        .collect();
    votes
        .par_chunks_mut(slice)
        .enumerate()
        .for_each(|(k, out)| {
            for (j, zs) in along_z.iter().enumerate() {
                for i in 0..nx {
                    out[i + nx * j] += zs[i + nx * k];
                }
            }
        });
    votes
}

/// For each sample index along `axis`, the triangles whose extent along it covers that sample.
fn bucket(positions: &[Vec3], faces: &[[u32; 3]], grid: &Grid, axis: usize) -> Vec<Vec<u32>> {
    let n = grid.dims[axis];
    let mut buckets = vec![Vec::new(); n];
    for (f, face) in faces.iter().enumerate() {
        let (lo, hi) = sample_range(face.map(|v| positions[v as usize][axis]), grid, axis);
        for b in &mut buckets[lo..hi] {
            b.push(f as u32);
        }
    }
    buckets
}

/// The sample indices along `axis` within the span of `values` (widened by one: the exact tests
/// decide), as a half-open range.
fn sample_range(values: [f32; 3], grid: &Grid, axis: usize) -> (usize, usize) {
    let lo = values[0].min(values[1]).min(values[2]);
    let hi = values[0].max(values[1]).max(values[2]);
    let h = grid.voxel_mm;
    let o = grid.origin[axis];
    let n = grid.dims[axis] as f32;
    let a = (((lo - o) / h).floor() - 1.0).clamp(0.0, n) as usize;
    let b = (((hi - o) / h).ceil() + 2.0).clamp(0.0, n) as usize;
    (a, b)
}

/// One crossing of a row with a triangle: position along the row and +1 (the surface normal
/// points along +a: a ray going +a leaves) or -1.
#[derive(Clone, Copy)]
struct Crossing {
    row: u32,
    at: f32,
    sign: i8,
}

/// Finds the crossings of the rows along `a` at fixed `c = c_index` (rows indexed along `b`)
/// with the triangles `tris`, and reports each sample's votes (0..=2, from its two half-rays
/// along `a`) through `add(b_index, a_index, votes)`.
#[allow(clippy::too_many_arguments)]
fn row_votes(
    positions: &[Vec3],
    faces: &[[u32; 3]],
    tris: &[u32],
    grid: &Grid,
    a: usize,
    b: usize,
    c: usize,
    c_index: usize,
    mut add: impl FnMut(usize, usize, u8),
) {
    let qc = grid.coordinate(c, c_index);
    let mut crossings: Vec<Crossing> = Vec::new();
    for &f in tris {
        let p = faces[f as usize].map(|v| positions[v as usize]);
        let (lo, hi) = sample_range([p[0][b], p[1][b], p[2][b]], grid, b);
        for row in lo..hi {
            let qb = grid.coordinate(b, row);
            if let Some((at, sign)) = hit(&p, a, b, c, qb, qc) {
                crossings.push(Crossing {
                    row: row as u32,
                    at,
                    sign,
                });
            }
        }
    }
    crossings.sort_unstable_by(|x, y| x.row.cmp(&y.row).then(x.at.total_cmp(&y.at)));
    let na = grid.dims[a];
    let mut start = 0;
    while start < crossings.len() {
        let row = crossings[start].row;
        let mut end = start;
        while end < crossings.len() && crossings[end].row == row {
            end += 1;
        }
        let run = &crossings[start..end];
        let total: i32 = run.iter().map(|x| x.sign as i32).sum();
        // below = sum of signs strictly before the sample, through = up to and including it.
        let (mut lo, mut hi) = (0usize, 0usize);
        let (mut below, mut through) = (0i32, 0i32);
        for ia in 0..na {
            let q = grid.coordinate(a, ia);
            while lo < run.len() && run[lo].at < q {
                below += run[lo].sign as i32;
                lo += 1;
            }
            while hi < run.len() && run[hi].at <= q {
                through += run[hi].sign as i32;
                hi += 1;
            }
            // Half-ray towards -a: leaving there means a normal along -a.
            let minus = -below;
            // Half-ray towards +a.
            let plus = total - through;
            let v = u8::from(minus >= 1) + u8::from(plus >= 1);
            if v > 0 {
                add(row as usize, ia, v);
            }
        }
        start = end;
    }
}

/// Where the line along `a` through `(b, c) = (qb, qc)` crosses the triangle, with the sign of
/// the triangle normal's `a` component; `None` when it misses or the triangle is edge-on.
/// `(a, b, c)` is any ordering of the three axes.
#[inline]
fn hit(p: &[Vec3; 3], a: usize, b: usize, c: usize, qb: f32, qc: f32) -> Option<(f32, i8)> {
    // Edge function of the directed edge i -> j at q, computed from the lower-indexed endpoint
    // (by coordinates) so both triangles sharing the edge get exactly opposite values.
    let edge = |i: usize, j: usize| -> (f64, bool) {
        let (pi, pj) = (p[i], p[j]);
        let key = |v: Vec3| (v[b], v[c]);
        let (lo, hi, flip) = if key(pi) <= key(pj) {
            (pi, pj, false)
        } else {
            (pj, pi, true)
        };
        let (db, dc) = (hi[b] as f64 - lo[b] as f64, hi[c] as f64 - lo[c] as f64);
        let e = db * (qc as f64 - lo[c] as f64) - dc * (qb as f64 - lo[b] as f64);
        // Top-left rule for the direction i -> j (in a counter-clockwise triangle).
        let (eb, ec) = if flip { (-db, -dc) } else { (db, dc) };
        let top_left = ec < 0.0 || (ec == 0.0 && eb < 0.0);
        (if flip { -e } else { e }, top_left)
    };
    let (e0, t0) = edge(1, 2);
    let (e1, t1) = edge(2, 0);
    let (e2, t2) = edge(0, 1);
    let area = e0 + e1 + e2;
    if area == 0.0 {
        return None;
    }
    // For a clockwise triangle (negative area) the interior has negative edge values and the
    // top-left edges are the opposite ones.
    let s = area.signum();
    let inside = |e: f64, tl: bool| {
        let e = e * s;
        e > 0.0 || (e == 0.0 && (tl == (s > 0.0)))
    };
    if !(inside(e0, t0) && inside(e1, t1) && inside(e2, t2)) {
        return None;
    }
    let at = (e0 * p[0][a] as f64 + e1 * p[1][a] as f64 + e2 * p[2][a] as f64) / area;
    // The area in (b, c) is the normal's a component when (a, b, c) is a cyclic order of
    // (x, y, z), and its negative otherwise.
    let cyclic = b == (a + 1) % 3;
    Some((at as f32, if (area > 0.0) == cyclic { 1 } else { -1 }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_row_through_shared_edges_and_vertices_is_counted_once() {
        // A 2 x 2 tiling of unit squares at z = 0, each split along a diagonal (alternating), so
        // the centre vertex (1, 1) is shared by six triangles. Rows along z through any point
        // inside the tiling, on an inner edge or at the centre vertex hit exactly one triangle.
        let mut tris = Vec::new();
        for (i, j) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            let (x, y) = (i as f32, j as f32);
            let q = [
                Vec3::new(x, y, 0.0),
                Vec3::new(x + 1.0, y, 0.0),
                Vec3::new(x + 1.0, y + 1.0, 0.0),
                Vec3::new(x, y + 1.0, 0.0),
            ];
            if (i + j) % 2 == 0 {
                tris.push([q[0], q[1], q[2]]);
                tris.push([q[0], q[2], q[3]]);
            } else {
                tris.push([q[0], q[1], q[3]]);
                tris.push([q[1], q[2], q[3]]);
            }
        }
        for (qb, qc) in [
            (1.0, 1.0),
            (0.5, 0.5),
            (1.5, 0.5),
            (0.25, 0.25),
            (1.0, 0.3),
            (0.4, 1.0),
            (0.3, 0.7),
            (1.5, 1.5),
        ] {
            let n = tris
                .iter()
                .filter(|t| hit(t, 2, 0, 1, qb, qc).is_some())
                .count();
            assert_eq!(n, 1, "point ({qb}, {qc})");
        }
    }

    #[test]
    fn the_crossing_sign_follows_the_normal() {
        let t = [Vec3::ZERO, Vec3::X, Vec3::Y];
        assert_eq!(hit(&t, 2, 0, 1, 0.2, 0.2), Some((0.0, 1)));
        let flipped = [Vec3::ZERO, Vec3::Y, Vec3::X];
        assert_eq!(hit(&flipped, 2, 0, 1, 0.2, 0.2), Some((0.0, -1)));
        // The same facts with the two row axes swapped (a non-cyclic axis order).
        assert_eq!(hit(&t, 2, 1, 0, 0.2, 0.2), Some((0.0, 1)));
        // A triangle facing +y, seen along y with (b, c) = (x, z).
        let facing_y = [Vec3::ZERO, Vec3::Z, Vec3::X];
        assert_eq!(hit(&facing_y, 1, 0, 2, 0.2, 0.2), Some((0.0, 1)));
        assert_eq!(hit(&facing_y, 1, 2, 0, 0.2, 0.2), Some((0.0, 1)));
        assert_eq!(hit(&t, 2, 0, 1, 0.8, 0.8), None);
    }
}
