//! Solid voxelization and per-voxel material clusters (paper section 7.2: "the whole shape is
//! then separated into different volumetric parts by first converting it into voxel space. Each
//! voxel is assigned to the cluster of its closest surface point. These voxel clusters can be
//! blended with their neighbors").
//!
//! Two entry points, run in this order:
//! 1. [`voxelize`]: which voxel centres are inside the mesh ([`inside`]: signed ray crossings
//!    voted over six half-rays, so overlapping shells, small holes and unwelded seams do not
//!    matter), on a [`Grid`] of the asked voxel size with a cap on the voxel count.
//! 2. [`label_voxels`]: each inside voxel's cluster, from its closest surface point ([`closest`]
//!    for the surface voxels, [`feature`] for the deeper ones), then blended by a majority filter
//!    ([`blend`]); and the signed distance of the voxels at the surface, which the re-mesher
//!    interpolates.
//!
//! Hole tolerance: a ray through a hole miscounts, so the voxels it passes get a split vote. An
//! open mesh is voxelized when the split votes are at most
//! [`VoxelOptions::max_contested_fraction`] (default 1%) of the inside voxels; otherwise
//! [`VoxelError::Open`] says how many boundary edges the mesh has.

pub mod blend;
pub mod closest;
pub mod feature;
pub mod grid;
pub mod inside;

pub use grid::Grid;

use mesh::Mesh;
use mesh::topology::Edges;
use progress::Progress;
use rayon::prelude::*;

/// The label of an outside voxel.
pub const OUTSIDE: u8 = u8::MAX;

/// The most clusters a labelling can hold (labels are bytes and [`OUTSIDE`] is taken).
pub const MAX_CLUSTERS: usize = 254;

/// Settings for [`voxelize`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VoxelOptions {
    /// Edge length of a voxel, mm. Default 0.5.
    pub voxel_mm: f32,
    /// The most voxels the grid may have (bounding box plus padding). Default 64 million: the
    /// whole print pipeline then peaks at about 1 GB (measured: 1.0 GB at 60 million voxels).
    pub max_voxels: u64,
    /// Empty voxels added on each side of the bounding box. Default 2 (the re-mesher needs at
    /// least 1 below and 2 above every inside voxel).
    pub padding: usize,
    /// The most voxels with a split inside/outside vote, as a fraction of the inside voxels,
    /// before the mesh counts as too open to voxelize. Default 0.01.
    pub max_contested_fraction: f64,
}

impl Default for VoxelOptions {
    fn default() -> Self {
        VoxelOptions {
            voxel_mm: 0.5,
            max_voxels: 64_000_000,
            padding: 2,
            max_contested_fraction: 0.01,
        }
    }
}

/// Why a mesh could not be voxelized. Each message says how to fix the input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VoxelError {
    #[error("voxel size {} mm: give a positive size in millimetres, such as 0.5", fmt_size(*voxel_mm))]
    BadVoxelSize { voxel_mm: f32 },
    #[error(
        "at {} mm per voxel the mesh ({} x {} x {} mm) needs {} voxels, more than the cap of {cap}: use a voxel size of {fits_mm} mm or more",
        fmt_size(*voxel_mm), fmt_mm(size_mm[0]), fmt_mm(size_mm[1]), fmt_mm(size_mm[2]), fmt_count(*voxels)
    )]
    TooManyVoxels {
        voxels: u64,
        cap: u64,
        voxel_mm: f32,
        size_mm: [f32; 3],
        fits_mm: f32,
    },
    #[error(
        "the mesh is open: it has {boundary_edges} boundary edges, and its holes leave {contested} voxels ({:.2}% of the inside) with a split inside/outside vote, more than the {:.2}% tolerated; close the holes first (`tactile repair` welds open seams) or use a coarser voxel size",
        100.0 * *contested as f64 / (*inside).max(1) as f64, 100.0 * tolerated
    )]
    Open {
        boundary_edges: usize,
        contested: usize,
        inside: usize,
        tolerated: f64,
    },
    #[error(
        "the surface is inconsistent: {contested} voxels ({:.2}% of the inside) get a split inside/outside vote, more than the {:.2}% tolerated (are some faces inside out?); run `tactile repair` first",
        100.0 * *contested as f64 / (*inside).max(1) as f64, 100.0 * tolerated
    )]
    Inconsistent {
        contested: usize,
        inside: usize,
        tolerated: f64,
    },
    #[error(
        "no voxel centre is inside the mesh at {} mm per voxel: the mesh is thinner than a voxel or not a closed surface; use a smaller voxel size",
        fmt_size(*voxel_mm)
    )]
    Empty { voxel_mm: f32 },
    #[error(
        "{labels} cluster labels for a mesh with {vertices} vertices: give one label per vertex"
    )]
    LabelCount { labels: usize, vertices: usize },
    #[error("cluster label {label} is out of range: labels must be below {MAX_CLUSTERS}")]
    LabelRange { label: u32 },
}

/// A voxel size as given, in exponent form when far from millimetres (1e-30, not 0.000...0001
/// with 29 zeros).
fn fmt_size(x: f32) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn fmt_mm(x: f32) -> String {
    format!("{:.1}", x)
}

/// A voxel count; the count saturates at `u64::MAX`, which is said as such, not as a number.
fn fmt_count(voxels: u64) -> String {
    if voxels == u64::MAX {
        format!("more than {:.1e}", u64::MAX as f64)
    } else {
        voxels.to_string()
    }
}

/// Which voxel centres are inside, with what the vote found.
#[derive(Clone, Debug)]
pub struct Solid {
    pub grid: Grid,
    pub inside: Vec<bool>,
    /// The voxels whose votes were split, in index order.
    pub contested: Vec<u32>,
    pub stats: SolidStats,
}

/// Facts about a voxelization, for reports.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SolidStats {
    pub inside_voxels: usize,
    /// Voxels whose six half-ray votes were not unanimous (rays through holes).
    pub contested_voxels: usize,
    /// Boundary edges of the input (0 for a closed mesh).
    pub boundary_edges: usize,
    /// Faces reversed before voxelizing because the input was not consistently outward.
    pub reoriented_faces: usize,
    /// Inside voxels times the voxel volume, mm³.
    pub volume_mm3: f64,
}

/// Voxelizes a mesh: see the crate docs.
pub fn voxelize(
    mesh: &Mesh,
    options: &VoxelOptions,
    progress: &dyn Progress,
) -> Result<Solid, VoxelError> {
    let bounds = mesh::bounding_box(&mesh.positions);
    let grid = Grid::around(
        &bounds,
        options.voxel_mm,
        options.padding.max(2),
        options.max_voxels,
    )?;
    voxelize_on(mesh, grid, options, progress)
}

/// [`voxelize`] on a given grid (for sampling several meshes at the same points); only
/// `max_contested_fraction` of the options is used. The grid should cover the mesh.
pub fn voxelize_on(
    mesh: &Mesh,
    grid: Grid,
    options: &VoxelOptions,
    progress: &dyn Progress,
) -> Result<Solid, VoxelError> {
    progress.start("voxelize", 3);
    let edges = Edges::build(&mesh.faces);
    let boundary_edges = (0..edges.len()).filter(|&e| edges.is_boundary(e)).count();
    let (faces, reoriented_faces) = outward_faces(mesh, &edges);
    progress.advance(1);
    let votes = inside::ray_votes(&mesh.positions, &faces, &grid);
    progress.advance(1);
    let inside: Vec<bool> = votes.par_iter().map(|&v| v >= 4).collect();
    let inside_voxels = inside.par_iter().filter(|&&x| x).count();
    let contested: Vec<u32> = votes
        .par_iter()
        .enumerate()
        .filter(|(_, v)| **v != 0 && **v != 6)
        .map(|(i, _)| i as u32)
        .collect();
    let contested_voxels = contested.len();
    progress.advance(1);
    progress.finish();
    if inside_voxels == 0 {
        return Err(VoxelError::Empty {
            voxel_mm: grid.voxel_mm,
        });
    }
    if contested_voxels as f64 > options.max_contested_fraction * inside_voxels as f64 {
        return Err(if boundary_edges > 0 {
            VoxelError::Open {
                boundary_edges,
                contested: contested_voxels,
                inside: inside_voxels,
                tolerated: options.max_contested_fraction,
            }
        } else {
            VoxelError::Inconsistent {
                contested: contested_voxels,
                inside: inside_voxels,
                tolerated: options.max_contested_fraction,
            }
        });
    }
    Ok(Solid {
        grid,
        inside,
        contested,
        stats: SolidStats {
            inside_voxels,
            contested_voxels,
            boundary_edges,
            reoriented_faces,
            volume_mm3: inside_voxels as f64 * grid.voxel_volume_mm3(),
        },
    })
}

/// The faces, oriented so crossings count the winding number: as they are when every edge is
/// consistent (the whole surface turned over when its volume is negative); otherwise made
/// consistent and each component turned outward. Returns how many faces were reversed.
fn outward_faces(mesh: &Mesh, edges: &Edges) -> (Vec<[u32; 3]>, usize) {
    let consistent =
        (0..edges.len()).all(|e| edges.valence(e) != 2 || edges.is_consistent(&mesh.faces, e));
    let mut m = mesh.clone();
    if consistent {
        if mesh::volume::signed_volume(mesh) < 0.0 {
            m.flip();
            return (m.faces, mesh.faces.len());
        }
        return (m.faces, 0);
    }
    mesh::repair::orient_consistently(&mut m.faces);
    mesh::repair::orient_outward(&mut m);
    let changed = m
        .faces
        .iter()
        .zip(&mesh.faces)
        .filter(|(a, b)| a != b)
        .count();
    (m.faces, changed)
}

/// Settings for [`label_voxels`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LabelOptions {
    /// Majority-filter passes blending each voxel's cluster with its neighbours. Default 2.
    pub blend_iterations: usize,
}

impl Default for LabelOptions {
    fn default() -> Self {
        LabelOptions {
            blend_iterations: 2,
        }
    }
}

/// A voxelized solid whose inside voxels carry a cluster label.
#[derive(Clone, Debug)]
pub struct Labelled {
    pub grid: Grid,
    /// For each voxel, its cluster, or [`OUTSIDE`].
    pub labels: Vec<u8>,
    /// Signed distance to the mesh surface (mm, negative inside): exact for the voxels with a
    /// face neighbour on the other side of the surface, clamped to one voxel size, and `±voxel`
    /// elsewhere. Never zero, and its sign always agrees with `labels`.
    pub distance: Vec<f32>,
    /// Inside voxels of each cluster.
    pub counts: Vec<usize>,
}

/// Gives every inside voxel of `solid` the cluster of its closest surface point and blends the
/// clusters (see the crate docs). `vertex_labels` has one cluster per mesh vertex, below
/// [`MAX_CLUSTERS`].
pub fn label_voxels(
    mesh: &Mesh,
    solid: &Solid,
    vertex_labels: &[u32],
    options: &LabelOptions,
    progress: &dyn Progress,
) -> Result<Labelled, VoxelError> {
    if vertex_labels.len() != mesh.positions.len() {
        return Err(VoxelError::LabelCount {
            labels: vertex_labels.len(),
            vertices: mesh.positions.len(),
        });
    }
    if let Some(&label) = vertex_labels.iter().find(|&&l| l as usize >= MAX_CLUSTERS) {
        return Err(VoxelError::LabelRange { label });
    }
    let grid = solid.grid;
    let h = grid.voxel_mm;
    let inside = &solid.inside;
    let band = closest::band(&grid, inside);
    let index = closest::SurfaceIndex::build(mesh).ok_or(VoxelError::Empty { voxel_mm: h })?;
    progress.start("closest points", band.len() as u64);
    let chunk = 4096;
    let found: Vec<closest::Closest> = band
        .par_chunks(chunk)
        .flat_map_iter(|c| {
            let out: Vec<closest::Closest> = c
                .iter()
                .map(|&s| {
                    let p = grid.position(grid.coords(s as usize));
                    index.closest(p, 2.0 * h, inside[s as usize].then_some(vertex_labels))
                })
                .collect();
            progress.advance(c.len() as u64);
            out
        })
        .collect();
    progress.finish();

    // Signed distance: exact in the band, clamped to [h * 1e-4, h].
    let mut distance: Vec<f32> = inside.par_iter().map(|&i| if i { -h } else { h }).collect();
    let mut seeds = vec![feature::NO_SEED; grid.len()];
    for (&s, c) in band.iter().zip(&found) {
        let s = s as usize;
        let d = c.distance.clamp(h * 1e-4, h);
        if inside[s] {
            distance[s] = -d;
            seeds[s] = c.label;
        } else {
            distance[s] = d;
        }
    }
    progress.start("labels", 2);
    let nearest = feature::nearest_seed_labels(&grid, &seeds);
    drop(seeds);
    let mut labels: Vec<u8> = nearest
        .par_iter()
        .zip(inside.par_iter())
        .map(|(&l, &i)| if i { l } else { OUTSIDE })
        .collect();
    drop(nearest);
    progress.advance(1);
    blend::majority_filter(&grid, &mut labels, options.blend_iterations);
    progress.advance(1);
    progress.finish();
    let k = vertex_labels.iter().max().map_or(0, |&m| m as usize + 1);
    let mut counts = vec![0usize; k];
    for &l in &labels {
        if l != OUTSIDE {
            counts[l as usize] += 1;
        }
    }
    Ok(Labelled {
        grid,
        labels,
        distance,
        counts,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn voxel_sizes_far_from_millimetres_print_in_exponent_form() {
        // It printed "at 1000000000000000000000000000000 mm per voxel".
        let huge = VoxelError::Empty { voxel_mm: 1e30 }.to_string();
        assert!(huge.contains("at 1e30 mm per voxel"), "{huge}");
        let tiny = VoxelError::Empty { voxel_mm: 1e-30 }.to_string();
        assert!(tiny.contains("at 1e-30 mm per voxel"), "{tiny}");
        let usual = VoxelError::BadVoxelSize { voxel_mm: 0.25 }.to_string();
        assert!(usual.starts_with("voxel size 0.25 mm"), "{usual}");
        let zero = VoxelError::BadVoxelSize { voxel_mm: 0.0 }.to_string();
        assert!(zero.starts_with("voxel size 0 mm"), "{zero}");
    }
}
