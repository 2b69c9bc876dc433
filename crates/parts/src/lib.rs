//! Labelled voxels back to part meshes (paper section 7.2: "each volumetric cluster is converted
//! back to a mesh"). Every part is closed, manifold and outward; neighbouring parts meet on
//! shared surfaces (the same vertices and triangles, opposite winding) and do not overlap.
//!
//! The pipeline per cluster, each stage its own module:
//! 1. [`extract`]: the cluster's voxels as a padded signed field, meshed with fast-surface-nets;
//!    vertex positions come from [`position`], one per grid cell shared by all parts;
//! 2. [`repair`]: the edges and vertices surface nets makes non-manifold where voxels touch only
//!    along an edge or at a corner are split, and the pieces pulled apart slightly;
//! 3. [`simplify`] (optional): meshoptimizer under an error bound in mm, with the shared
//!    vertices locked.
//!
//! Parts are numbered by cluster; clusters without voxels (a blend can swallow a tiny one) yield
//! no part.

pub mod extract;
pub mod position;
pub mod repair;
pub mod simplify;

pub use repair::RepairStats;

use mesh::Mesh;
use mesh::topology::Edges;
use progress::Progress;
use rayon::prelude::*;
use voxelize::{Grid, Labelled, OUTSIDE};

/// Settings for [`mesh_parts`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PartsOptions {
    /// Simplify every part so no surface moves more than this, mm. Default `None` (no
    /// simplification).
    pub simplify_mm: Option<f32>,
    /// How far the copies of a split vertex move towards the centroid of their own ring, as a
    /// fraction of the way. Default 0.3.
    pub pull_apart: f32,
}

impl Default for PartsOptions {
    fn default() -> Self {
        PartsOptions {
            simplify_mm: None,
            pull_apart: 0.3,
        }
    }
}

/// Why parts could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PartsError {
    #[error("simplification error bound {0} mm: give a positive size in millimetres")]
    BadSimplify(f32),
    #[error("labels ({labels}) and distances ({distances}) do not cover the grid ({grid} voxels)")]
    Size {
        labels: usize,
        distances: usize,
        grid: usize,
    },
    #[error("inside voxels touch the grid border: voxelize with a padding of at least 2")]
    Padding,
    /// A bug, not a problem with the input.
    #[error("internal error while re-meshing: {0}")]
    Topology(String),
}

impl PartsError {
    /// Whether the error comes from the caller's input (as opposed to a bug).
    pub fn is_input(&self) -> bool {
        !matches!(self, PartsError::Topology(_))
    }
}

/// One part: the region of one cluster as a closed, outward mesh.
#[derive(Clone, Debug)]
pub struct Part {
    /// The cluster (voxel label) this part is made of.
    pub label: u8,
    pub mesh: Mesh,
    /// Inside voxels of the cluster.
    pub voxels: usize,
    pub surface_area_mm2: f64,
    pub volume_mm3: f64,
    pub repair: RepairStats,
    /// Triangles before simplification (equal to the mesh's when not simplified).
    pub triangles_before_simplify: usize,
    /// The error meshoptimizer reached, mm; `None` when not simplified or when the simplified
    /// mesh was not closed and the unsimplified one was kept.
    pub simplify_error_mm: Option<f32>,
}

/// Meshes every cluster of a labelled solid; parts come in label order.
pub fn mesh_parts(
    solid: &Labelled,
    options: &PartsOptions,
    progress: &dyn Progress,
) -> Result<Vec<Part>, PartsError> {
    mesh_labels(
        &solid.grid,
        &solid.labels,
        &solid.distance,
        solid.counts.len(),
        options,
        progress,
    )
}

/// [`mesh_parts`] over plain arrays: `labels` (cluster per voxel or [`OUTSIDE`]), `distance`
/// (signed, negative exactly where a label is set), `k` clusters.
pub fn mesh_labels(
    grid: &Grid,
    labels: &[u8],
    distance: &[f32],
    k: usize,
    options: &PartsOptions,
    progress: &dyn Progress,
) -> Result<Vec<Part>, PartsError> {
    if labels.len() != grid.len() || distance.len() != grid.len() {
        return Err(PartsError::Size {
            labels: labels.len(),
            distances: distance.len(),
            grid: grid.len(),
        });
    }
    if let Some(e) = options.simplify_mm
        && !(e.is_finite() && e > 0.0)
    {
        return Err(PartsError::BadSimplify(e));
    }
    let bounds = extract::label_bounds(grid, labels, k);
    for [lo, hi] in bounds.iter().flatten() {
        if (0..3).any(|a| lo[a] < 1 || hi[a] + 3 > grid.dims[a]) {
            return Err(PartsError::Padding);
        }
    }
    let present: Vec<(u8, [[usize; 3]; 2])> = bounds
        .iter()
        .enumerate()
        .filter_map(|(l, b)| b.map(|b| (l as u8, b)))
        .collect();
    progress.start("parts", present.len() as u64);
    let parts = present
        .par_iter()
        .map(|&(label, b)| {
            let part = one_part(grid, labels, distance, label, b, options);
            progress.advance(1);
            part
        })
        .collect::<Result<Vec<Part>, PartsError>>();
    progress.finish();
    parts
}

fn one_part(
    grid: &Grid,
    labels: &[u8],
    distance: &[f32],
    label: u8,
    bounds: [[usize; 3]; 2],
    options: &PartsOptions,
) -> Result<Part, PartsError> {
    let raw = extract::part_surface(grid, labels, distance, label, bounds);
    let cells = raw.cells.clone();
    let inside = |s: [usize; 3]| labels[grid.index(s)] == label;
    let repaired = repair::repair(raw, inside, options.pull_apart)?;
    let mut mesh = Mesh {
        positions: repaired.positions,
        faces: repaired.faces,
        parts: None,
    };
    check_part(&mesh, label)?;
    let before = mesh.faces.len();
    let mut simplify_error_mm = None;
    if let Some(max_error) = options.simplify_mm {
        // Lock what other parts share and what the repair placed or split.
        let mut locked: Vec<bool> = repaired
            .origin
            .iter()
            .map(|&o| {
                o == u32::MAX || borders_other_cluster(grid, labels, cells[o as usize], label)
            })
            .collect();
        for (v, &o) in repaired.origin.iter().enumerate() {
            if o != u32::MAX && v != o as usize {
                locked[v] = true;
                locked[o as usize] = true;
            }
        }
        if let Some((simplified, error)) = simplify::simplify_closed(&mesh, &mut locked, max_error)
        {
            mesh = simplified;
            simplify_error_mm = Some(error);
        } else {
            mesh.remove_unreferenced();
        }
    } else {
        mesh.remove_unreferenced();
    }
    let voxels = labels.iter().filter(|&&l| l == label).count();
    Ok(Part {
        label,
        surface_area_mm2: mesh::normals::surface_area(&mesh),
        volume_mm3: mesh::volume::signed_volume(&mesh),
        voxels,
        repair: repaired.stats,
        triangles_before_simplify: before,
        simplify_error_mm,
        mesh,
    })
}

/// Whether the cell has a corner of another cluster (its vertex lies on a shared surface).
fn borders_other_cluster(grid: &Grid, labels: &[u8], cell: [usize; 3], label: u8) -> bool {
    position::CORNERS.iter().any(|o| {
        let l = labels[grid.index([cell[0] + o[0], cell[1] + o[1], cell[2] + o[2]])];
        l != label && l != OUTSIDE
    })
}

/// A part must be closed, manifold (every edge has two faces, every vertex one fan),
/// consistently wound, free of collapsed faces and enclose a positive volume.
fn check_part(mesh: &Mesh, label: u8) -> Result<(), PartsError> {
    let edges = Edges::build(&mesh.faces);
    let mut bad_edges = 0;
    let mut example = None;
    for e in 0..edges.len() {
        if edges.valence(e) != 2 || edges.is_degenerate(e) || !edges.is_consistent(&mesh.faces, e) {
            bad_edges += 1;
            example.get_or_insert(edges.edges[e]);
        }
    }
    let pinched = repair::pinched(mesh.positions.len(), &mesh.faces, &edges).len();
    let volume = mesh::volume::signed_volume(mesh);
    if bad_edges == 0 && pinched == 0 && volume > 0.0 {
        Ok(())
    } else {
        Err(PartsError::Topology(format!(
            "part {label}: {bad_edges} edges without two consistent faces (such as {example:?}), {pinched} vertices with several fans, volume {volume:.3} mm³"
        )))
    }
}
