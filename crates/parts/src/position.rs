//! One vertex position per grid cell, shared by every part that has a vertex in the cell.
//!
//! Surface nets puts one vertex in each cell the surface crosses, at the centroid of the
//! crossings on the cell's edges. Run separately per part, two parts that share a cell would put
//! their vertices in different places wherever a third material or the outside also meets there,
//! and their shared surfaces would gap and overlap along those seams. So the position is a
//! function of the cell alone, and every part uses it:
//! - a cell with an outside corner: the centroid of the inside/outside crossings, linearly
//!   interpolated in the signed distance (exactly the single-material surface-nets vertex, so the
//!   parts' outer surfaces tile the surface one would get meshing the whole solid);
//! - a cell inside the solid: the centroid of the midpoints of the edges whose ends have
//!   different clusters (the surface-nets vertex of a two-valued field).

use glam::Vec3;
use voxelize::{Grid, OUTSIDE};

/// Corner offsets of a cell, bit i of the index = offset along axis i (fast-surface-nets order).
pub(crate) const CORNERS: [[usize; 3]; 8] = [
    [0, 0, 0],
    [1, 0, 0],
    [0, 1, 0],
    [1, 1, 0],
    [0, 0, 1],
    [1, 0, 1],
    [0, 1, 1],
    [1, 1, 1],
];

const EDGES: [[usize; 2]; 12] = [
    [0b000, 0b001],
    [0b000, 0b010],
    [0b000, 0b100],
    [0b001, 0b011],
    [0b001, 0b101],
    [0b010, 0b011],
    [0b010, 0b110],
    [0b011, 0b111],
    [0b100, 0b101],
    [0b100, 0b110],
    [0b101, 0b111],
    [0b110, 0b111],
];

/// The shared vertex of the cell whose lowest corner is sample `cell`, in mm.
pub(crate) fn cell_vertex(grid: &Grid, labels: &[u8], distance: &[f32], cell: [usize; 3]) -> Vec3 {
    let mut lab = [0u8; 8];
    let mut dist = [0f32; 8];
    for (k, off) in CORNERS.iter().enumerate() {
        let s = grid.index([cell[0] + off[0], cell[1] + off[1], cell[2] + off[2]]);
        lab[k] = labels[s];
        dist[k] = distance[s];
    }
    let has_outside = lab.contains(&OUTSIDE);
    let corner = |k: usize| {
        Vec3::new(
            CORNERS[k][0] as f32,
            CORNERS[k][1] as f32,
            CORNERS[k][2] as f32,
        )
    };
    let mut sum = Vec3::ZERO;
    let mut n = 0u32;
    for [a, b] in EDGES {
        if has_outside {
            if (lab[a] == OUTSIDE) != (lab[b] == OUTSIDE) {
                let t = dist[a] / (dist[a] - dist[b]);
                sum += corner(a) + (corner(b) - corner(a)) * t;
                n += 1;
            }
        } else if lab[a] != lab[b] {
            sum += (corner(a) + corner(b)) * 0.5;
            n += 1;
        }
    }
    let local = if n == 0 {
        Vec3::splat(0.5)
    } else {
        sum / n as f32
    };
    let c = Vec3::new(cell[0] as f32, cell[1] as f32, cell[2] as f32);
    grid.origin + (c + local) * grid.voxel_mm
}
