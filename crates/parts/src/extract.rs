//! One cluster's region as a signed field, meshed with fast-surface-nets (paper section 7.2:
//! "each volumetric cluster is converted back to a mesh"; the paper uses Marching Cubes, surface
//! nets gives the same surfaces with one vertex per cell, which is what lets neighbouring parts
//! share their vertices exactly).
//!
//! The field is -1 at the part's voxels and +1 elsewhere over the part's bounding box padded by
//! one sample below and two above (fast-surface-nets emits no faces on the high-side border).
//! The field decides the topology; vertex positions come from [`crate::position`], shared with
//! the other parts.

use crate::position::cell_vertex;
use fast_surface_nets::ndshape::RuntimeShape;
use fast_surface_nets::{SurfaceNetsBuffer, surface_nets};
use glam::Vec3;
use voxelize::Grid;

/// A part's raw surface: positions (mm), the grid cell of each vertex, triangles.
pub(crate) struct RawSurface {
    pub positions: Vec<Vec3>,
    pub cells: Vec<[usize; 3]>,
    pub faces: Vec<[u32; 3]>,
}

/// The lowest and highest sample of each label (inclusive), `None` for labels without voxels.
pub(crate) fn label_bounds(grid: &Grid, labels: &[u8], k: usize) -> Vec<Option<[[usize; 3]; 2]>> {
    use rayon::prelude::*;
    let [nx, ny, _] = grid.dims;
    let slices: Vec<Vec<Option<[[usize; 3]; 2]>>> = labels
        .par_chunks(nx * ny)
        .enumerate()
        .map(|(z, slice)| {
            let mut b: Vec<Option<[[usize; 3]; 2]>> = vec![None; k];
            for (s, &l) in slice.iter().enumerate() {
                if (l as usize) < k {
                    let p = [s % nx, s / nx, z];
                    let e = b[l as usize].get_or_insert([p, p]);
                    for a in 0..3 {
                        e[0][a] = e[0][a].min(p[a]);
                        e[1][a] = e[1][a].max(p[a]);
                    }
                }
            }
            b
        })
        .collect();
    let mut out: Vec<Option<[[usize; 3]; 2]>> = vec![None; k];
    for s in slices {
        for (o, b) in out.iter_mut().zip(s) {
            if let Some([lo, hi]) = b {
                let e = o.get_or_insert([lo, hi]);
                for a in 0..3 {
                    e[0][a] = e[0][a].min(lo[a]);
                    e[1][a] = e[1][a].max(hi[a]);
                }
            }
        }
    }
    out
}

/// Meshes the voxels labelled `label` (whose samples lie within `bounds`, at least one sample
/// from the low border and two from the high border of the grid).
pub(crate) fn part_surface(
    grid: &Grid,
    labels: &[u8],
    distance: &[f32],
    label: u8,
    bounds: [[usize; 3]; 2],
) -> RawSurface {
    let lo = bounds[0].map(|x| x - 1);
    let hi = bounds[1].map(|x| x + 2);
    let dims = [hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1];
    let mut field = vec![1.0f32; dims[0] * dims[1] * dims[2]];
    for z in 0..dims[2] {
        for y in 0..dims[1] {
            let row = grid.index([lo[0], lo[1] + y, lo[2] + z]);
            let out = dims[0] * (y + dims[1] * z);
            for x in 0..dims[0] {
                if labels[row + x] == label {
                    field[out + x] = -1.0;
                }
            }
        }
    }
    let shape = RuntimeShape::<u32, 3>::new(dims.map(|d| d as u32));
    let mut buffer = SurfaceNetsBuffer::default();
    surface_nets(
        &field,
        &shape,
        [0; 3],
        dims.map(|d| d as u32 - 1),
        &mut buffer,
    );
    drop(field);
    let cells: Vec<[usize; 3]> = buffer
        .surface_points
        .iter()
        .map(|p| [0, 1, 2].map(|a| lo[a] + p[a] as usize))
        .collect();
    let positions = cells
        .iter()
        .map(|&c| cell_vertex(grid, labels, distance, c))
        .collect();
    // fast-surface-nets winds triangles counter-clockwise seen from the positive side, the
    // outside here, as the mesh core expects.
    let faces = buffer
        .indices
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]])
        .collect();
    RawSurface {
        positions,
        cells,
        faces,
    }
}
