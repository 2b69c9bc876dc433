//! Paper section 7.2 end to end: per-vertex grasp saliency into k clusters, the solid into
//! voxels that take the cluster of their closest surface point, blended, re-meshed into one
//! closed part per cluster, and each part given a material: the more salient, the softer.
//!
//! Choices the paper leaves open (each a setting): clusters are weighted by vertex area (so a
//! densely tessellated region does not outvote a coarse one) and cleaned of surface islands
//! under 1% of the area before voxelizing; when k is below the number of materials, the clusters
//! spread over the list from softest to hardest, keeping both ends (k = 2 of 4 gives the softest
//! and the hardest), and k = 1 takes the hardest; parts are numbered, and assigned extruders
//! 1, 2, ..., from softest to hardest.

use crate::materials::MaterialSet;
use cluster::{ClusterError, IslandOptions, ckmeans, merge_small_islands};
use mesh::Mesh;
use parts::{PartsError, PartsOptions, mesh_parts};
use progress::Progress;
use voxelize::{LabelOptions, VoxelError, VoxelOptions, label_voxels, voxelize};

/// Settings for [`plan_print`].
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PrintOptions {
    /// Number of clusters (materials used). Default: every material of the set.
    pub clusters: Option<usize>,
    pub voxel: VoxelOptions,
    /// The majority-filter blend (`blend_iterations`, default 2).
    pub labels: LabelOptions,
    pub islands: IslandOptions,
    /// Simplification (`simplify_mm`, default off).
    pub parts: PartsOptions,
}

/// Why a print could not be planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PrintError {
    #[error("asked for 0 clusters: use --clusters 1 or more")]
    ZeroClusters,
    #[error(
        "asked for {k} clusters but the material set `{set}` has only {materials} materials: use --clusters {materials} or fewer, or a set with more materials"
    )]
    TooManyClusters {
        k: usize,
        materials: usize,
        set: String,
    },
    #[error(
        "{values} saliency values for a mesh with {vertices} vertices: give one value per vertex"
    )]
    SaliencyCount { values: usize, vertices: usize },
    #[error("saliency value {index} is not a finite number ({value})")]
    SaliencyNotFinite { index: usize, value: f32 },
    #[error("cannot cluster the saliency: {0}")]
    Cluster(#[from] ClusterError),
    #[error("{0}")]
    Voxel(#[from] VoxelError),
    #[error("{0}")]
    Parts(#[from] PartsError),
}

impl PrintError {
    /// Whether the error is about the input (exit code 2) rather than a bug.
    pub fn is_input(&self) -> bool {
        match self {
            PrintError::Parts(p) => p.is_input(),
            _ => true,
        }
    }
}

/// One part of the print.
#[derive(Clone, Debug)]
pub struct PrintPart {
    /// The saliency cluster (0 = least salient).
    pub cluster: usize,
    /// Index into the material set.
    pub material: usize,
    /// 1-based extruder.
    pub extruder: u32,
    pub mesh: Mesh,
    /// Mean saliency of the input vertices in this cluster.
    pub mean_saliency: f64,
    pub surface_area_mm2: f64,
    pub volume_mm3: f64,
    pub mass_g: f64,
    pub voxels: usize,
    pub repair: parts::RepairStats,
    pub simplify_error_mm: Option<f32>,
}

/// The planned print: parts from softest (extruder 1) to hardest, and what the stages found.
#[derive(Clone, Debug)]
pub struct PrintJob {
    pub parts: Vec<PrintPart>,
    pub clusters: cluster::Clustering,
    /// Each input vertex's cluster after the surface clean-up (what the voxels took).
    pub vertex_labels: Vec<u32>,
    pub islands: cluster::IslandReport,
    pub grid: voxelize::Grid,
    pub solid: voxelize::SolidStats,
    /// Clusters that the blend left without voxels (so without a part).
    pub empty_clusters: Vec<usize>,
}

/// The material (index into a set of `n`) of cluster `c` of `k`; see the module docs.
pub fn material_of_cluster(c: usize, k: usize, n: usize) -> usize {
    cluster::assign::softest_to_most_salient(c, k, n)
}

/// Plans a multi-material print of `mesh` from per-vertex `saliency` (the canonical vertex
/// numbering, any scale: only the order and spacing of values matter).
pub fn plan_print(
    mesh: &Mesh,
    saliency: &[f32],
    materials: &MaterialSet,
    options: &PrintOptions,
    progress: &dyn Progress,
) -> Result<PrintJob, PrintError> {
    let n = materials.materials.len();
    let k = options.clusters.unwrap_or(n);
    if k == 0 {
        return Err(PrintError::ZeroClusters);
    }
    if k > n {
        return Err(PrintError::TooManyClusters {
            k,
            materials: n,
            set: materials.name.clone(),
        });
    }
    if saliency.len() != mesh.positions.len() {
        return Err(PrintError::SaliencyCount {
            values: saliency.len(),
            vertices: mesh.positions.len(),
        });
    }
    if let Some((index, &value)) = saliency.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(PrintError::SaliencyNotFinite { index, value });
    }
    // Refuse a bad voxel size or an oversized grid before any work.
    voxelize::Grid::around(
        &mesh::bounding_box(&mesh.positions),
        options.voxel.voxel_mm,
        options.voxel.padding.max(2),
        options.voxel.max_voxels,
    )?;

    // 1. Clusters of the saliency, then surface clean-up.
    let values: Vec<f64> = saliency.iter().map(|&s| s as f64).collect();
    let areas = mesh::normals::vertex_areas(mesh);
    let clustering = ckmeans(&values, Some(&areas), k)?;
    let mut labels = clustering.labels.clone();
    let islands = merge_small_islands(mesh, &mut labels, &options.islands);

    // 2. Voxels and their clusters; 3. parts.
    let solid = voxelize(mesh, &options.voxel, progress)?;
    let labelled = label_voxels(mesh, &solid, &labels, &options.labels, progress)?;
    let meshed = mesh_parts(&labelled, &options.parts, progress)?;

    // 4. Materials and extruders, softest first.
    let mut sum = vec![0.0f64; k];
    let mut count = vec![0usize; k];
    for (&l, &s) in labels.iter().zip(saliency) {
        sum[l as usize] += s as f64;
        count[l as usize] += 1;
    }
    let mut parts: Vec<PrintPart> = meshed
        .into_iter()
        .map(|p| {
            let c = p.label as usize;
            let material = material_of_cluster(c, k, n);
            let density = materials.materials[material].density_g_cm3;
            PrintPart {
                cluster: c,
                material,
                extruder: 0,
                mean_saliency: if count[c] > 0 {
                    sum[c] / count[c] as f64
                } else {
                    f64::NAN
                },
                surface_area_mm2: p.surface_area_mm2,
                volume_mm3: p.volume_mm3,
                mass_g: p.volume_mm3 / 1000.0 * density,
                voxels: p.voxels,
                repair: p.repair,
                simplify_error_mm: p.simplify_error_mm,
                mesh: p.mesh,
            }
        })
        .collect();
    parts.sort_by_key(|p| p.material);
    for (i, p) in parts.iter_mut().enumerate() {
        p.extruder = i as u32 + 1;
    }
    let empty_clusters = (0..k)
        .filter(|c| !parts.iter().any(|p| p.cluster == *c))
        .collect();
    Ok(PrintJob {
        parts,
        clusters: clustering,
        vertex_labels: labels,
        islands,
        grid: labelled.grid,
        solid: solid.stats,
        empty_clusters,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_most_salient_cluster_gets_the_softest_material_and_both_ends_are_used() {
        // k = n: cluster k-1 (most salient) -> material 0 (softest).
        assert_eq!(
            (0..4)
                .map(|c| material_of_cluster(c, 4, 4))
                .collect::<Vec<_>>(),
            [3, 2, 1, 0]
        );
        assert_eq!(
            (0..2)
                .map(|c| material_of_cluster(c, 2, 4))
                .collect::<Vec<_>>(),
            [3, 0]
        );
        assert_eq!(
            (0..3)
                .map(|c| material_of_cluster(c, 3, 4))
                .collect::<Vec<_>>(),
            [3, 2, 0]
        );
        assert_eq!(material_of_cluster(0, 1, 4), 3);
        // Distinct materials for distinct clusters, always.
        for n in 1..8 {
            for k in 1..=n {
                let mut m: Vec<usize> = (0..k).map(|c| material_of_cluster(c, k, n)).collect();
                m.dedup();
                assert_eq!(m.len(), k, "k {k} n {n}");
            }
        }
    }
}
