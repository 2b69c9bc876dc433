//! `report.json`: what was made, per part (material, extruder, mean saliency, surface area,
//! volume, mass) and overall (clusters, voxels, volumes), plus the file names of the parts.

use crate::materials::MaterialSet;
use crate::pipeline::{PrintJob, PrintOptions};
use mesh::Mesh;

/// The report of one print.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Report {
    pub tactile_version: String,
    pub mesh: MeshFacts,
    pub material_set: String,
    pub slicer: String,
    pub three_mf: String,
    pub clusters: usize,
    /// Centre (mean saliency) and range of each cluster, least salient first.
    pub cluster_centers: Vec<f64>,
    pub cluster_ranges: Vec<[f64; 2]>,
    pub islands_merged: usize,
    pub voxel_mm: f32,
    pub grid: [usize; 3],
    pub blend_iterations: usize,
    pub simplify_mm: Option<f32>,
    pub inside_voxels: usize,
    pub contested_voxels: usize,
    pub voxel_volume_mm3: f64,
    pub parts_volume_mm3: f64,
    pub parts_mass_g: f64,
    /// Clusters the blend left empty (no part).
    pub empty_clusters: Vec<usize>,
    pub parts: Vec<PartReport>,
}

/// The input mesh.
#[derive(Clone, Debug, serde::Serialize)]
pub struct MeshFacts {
    pub file: String,
    pub sha256: String,
    pub vertices: usize,
    pub faces: usize,
    pub boundary_edges: usize,
    pub surface_area_mm2: f64,
    /// Signed volume of the surface; overlapping shells count twice here, not in the voxels.
    pub volume_mm3: f64,
}

/// One part.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PartReport {
    pub stl: String,
    pub material: String,
    pub shore: String,
    pub colour: String,
    pub extruder: u32,
    pub cluster: usize,
    pub mean_saliency: f64,
    pub surface_area_mm2: f64,
    pub volume_mm3: f64,
    pub mass_g: f64,
    pub triangles: usize,
    pub voxels: usize,
    pub split_edges: usize,
    pub split_vertices: usize,
    pub simplify_error_mm: Option<f32>,
}

/// The STL file name of a part: `part-<extruder>-<material, lower case, dashes>.stl`.
pub fn part_file_name(extruder: u32, material: &str) -> String {
    let mut slug = String::new();
    for c in material.chars() {
        if c.is_ascii_alphanumeric() {
            slug.push(c.to_ascii_lowercase());
        } else if !slug.ends_with('-') {
            slug.push('-');
        }
    }
    let slug = slug.trim_matches('-');
    format!("part-{extruder}-{slug}.stl")
}

impl Report {
    /// Builds the report; `file`, `sha256` describe the input and `three_mf` names the package.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        job: &PrintJob,
        input: &Mesh,
        file: &str,
        sha256: &str,
        materials: &MaterialSet,
        options: &PrintOptions,
        slicer: threemf::Flavour,
        three_mf: &str,
    ) -> Report {
        let edges = mesh::topology::Edges::build(&input.faces);
        let parts: Vec<PartReport> = job
            .parts
            .iter()
            .map(|p| {
                let m = &materials.materials[p.material];
                PartReport {
                    stl: part_file_name(p.extruder, &m.name),
                    material: m.name.clone(),
                    shore: m.shore.to_string(),
                    colour: m.color_hex(),
                    extruder: p.extruder,
                    cluster: p.cluster,
                    mean_saliency: p.mean_saliency,
                    surface_area_mm2: p.surface_area_mm2,
                    volume_mm3: p.volume_mm3,
                    mass_g: p.mass_g,
                    triangles: p.mesh.faces.len(),
                    voxels: p.voxels,
                    split_edges: p.repair.split_edges,
                    split_vertices: p.repair.split_vertices,
                    simplify_error_mm: p.simplify_error_mm,
                }
            })
            .collect();
        Report {
            tactile_version: env!("CARGO_PKG_VERSION").to_string(),
            mesh: MeshFacts {
                file: file.to_string(),
                sha256: sha256.to_string(),
                vertices: input.positions.len(),
                faces: input.faces.len(),
                boundary_edges: (0..edges.len()).filter(|&e| edges.is_boundary(e)).count(),
                surface_area_mm2: mesh::normals::surface_area(input),
                volume_mm3: mesh::volume::signed_volume(input),
            },
            material_set: materials.name.clone(),
            slicer: slicer.name().to_string(),
            three_mf: three_mf.to_string(),
            clusters: job.clusters.k(),
            cluster_centers: job.clusters.centers.clone(),
            cluster_ranges: job.clusters.ranges.clone(),
            islands_merged: job.islands.merged,
            voxel_mm: job.grid.voxel_mm,
            grid: job.grid.dims,
            blend_iterations: options.labels.blend_iterations,
            simplify_mm: options.parts.simplify_mm,
            inside_voxels: job.solid.inside_voxels,
            contested_voxels: job.solid.contested_voxels,
            voxel_volume_mm3: job.solid.volume_mm3,
            parts_volume_mm3: job.parts.iter().map(|p| p.volume_mm3).sum(),
            parts_mass_g: job.parts.iter().map(|p| p.mass_g).sum(),
            empty_clusters: job.empty_clusters.clone(),
            parts,
        }
    }
}
