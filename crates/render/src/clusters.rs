//! Saliency into k material clusters, the grouping every output shares (paper sections 7.1 to
//! 7.3: "the saliency values are discretized into a fixed number of clusters").
//!
//! Stages: exact 1-D k-means over the vertex values weighted by vertex area (so a densely
//! meshed region does not pull the split points), then small surface islands join a neighbour
//! ([`cluster::merge_small_islands`]), then per-cluster statistics. Cluster 0 is the least salient.

use crate::RenderError;
use cluster::{IslandOptions, IslandReport, ckmeans, face_labels, merge_small_islands};
use mesh::Mesh;
use mesh::normals::{face_areas, vertex_areas};

/// The clusters of one mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Clusters {
    /// Per vertex, its cluster (0 = least salient).
    pub labels: Vec<u32>,
    /// Per face, its cluster (the majority of its corners).
    pub face_labels: Vec<u32>,
    /// Area-weighted mean saliency of each cluster (after island merging).
    pub mean: Vec<f64>,
    /// Smallest and largest vertex value in each cluster.
    pub range: Vec<[f64; 2]>,
    /// Surface area of each cluster's faces, mm².
    pub area_mm2: Vec<f64>,
    /// Vertices in each cluster.
    pub vertices: Vec<usize>,
    pub islands: Option<IslandReport>,
}

impl Clusters {
    pub fn k(&self) -> usize {
        self.mean.len()
    }
}

/// Clusters `values` (one per vertex) into `k` groups; `islands` merges small islands when given.
pub fn saliency_clusters(
    mesh: &Mesh,
    values: &[f32],
    k: usize,
    islands: Option<&IslandOptions>,
) -> Result<Clusters, RenderError> {
    let n = mesh.positions.len();
    crate::check_values(values, n, "saliency")?;
    let x: Vec<f64> = values.iter().map(|&v| v as f64).collect();
    let w = vertex_areas(mesh);
    let c = ckmeans(&x, Some(&w), k)?;
    let mut labels = c.labels;
    let report = islands.map(|o| merge_small_islands(mesh, &mut labels, o));
    Ok(clusters_from_labels(
        mesh, values, labels, &c.centers, report,
    ))
}

/// The statistics of clusters already labelled (by [`saliency_clusters`], or by a command that
/// clusters itself, such as `tactile print`): `labels` per vertex (0 = least salient), `centers`
/// per cluster (their count is k; an empty cluster reports its centre as mean and range).
/// `values` and `labels` must have one entry per vertex and every label must be below k.
pub fn clusters_from_labels(
    mesh: &Mesh,
    values: &[f32],
    labels: Vec<u32>,
    centers: &[f64],
    islands: Option<IslandReport>,
) -> Clusters {
    let n = mesh.positions.len();
    let k = centers.len();
    assert_eq!(values.len(), n, "one value per vertex");
    assert_eq!(labels.len(), n, "one label per vertex");
    let x: Vec<f64> = values.iter().map(|&v| v as f64).collect();
    let w = vertex_areas(mesh);
    let faces = face_labels(&mesh.faces, &labels);
    let mut sum = vec![0.0; k];
    let mut weight = vec![0.0; k];
    let mut range = vec![[f64::INFINITY, f64::NEG_INFINITY]; k];
    let mut vertices = vec![0; k];
    for v in 0..n {
        let l = labels[v] as usize;
        sum[l] += x[v] * w[v];
        weight[l] += w[v];
        range[l][0] = range[l][0].min(x[v]);
        range[l][1] = range[l][1].max(x[v]);
        vertices[l] += 1;
    }
    let mut area = vec![0.0; k];
    for (f, a) in face_areas(mesh).into_iter().enumerate() {
        area[faces[f] as usize] += a;
    }
    let mean = (0..k)
        .map(|l| {
            if weight[l] > 0.0 {
                sum[l] / weight[l]
            } else if vertices[l] > 0 {
                0.5 * (range[l][0] + range[l][1])
            } else {
                centers[l]
            }
        })
        .collect();
    for l in 0..k {
        if vertices[l] == 0 {
            range[l] = [centers[l], centers[l]];
        }
    }
    Clusters {
        labels,
        face_labels: faces,
        mean,
        range,
        area_mm2: area,
        vertices,
        islands,
    }
}
