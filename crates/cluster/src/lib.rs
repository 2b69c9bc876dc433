//! Per-vertex saliency into k material clusters (paper sections 7.1 and 7.2: "the saliency values
//! are separated into a fixed number of clusters").
//!
//! Two stages, each its own module:
//! - [`ckmeans`]: optimal 1-D k-means by dynamic programming (Wang and Song 2011, the method of the
//!   R package Ckmeans.1d.dp). Exact and deterministic, unlike Lloyd's iterations, which stop at a
//!   local optimum that depends on the start.
//! - [`islands`]: surface islands of one cluster smaller than a minimum area join the neighbouring
//!   cluster they share the longest border with, so no material region is too small to make.
//!
//! - [`assign`]: which material or paper stock each cluster gets, shared by print, papercraft and
//!   the report.
//!
//! Clusters are numbered from least salient (0) to most salient (k - 1).

pub mod assign;
pub mod ckmeans;
pub mod islands;

pub use ckmeans::{Clustering, ckmeans};
pub use islands::{IslandOptions, IslandReport, MinArea, face_labels, merge_small_islands};

/// Why values could not be clustered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ClusterError {
    #[error("asked for 0 clusters: use at least 1")]
    ZeroClusters,
    #[error("nothing to cluster: the list of values is empty")]
    Empty,
    #[error("value {index} is not a finite number ({value}): saliency must be finite")]
    NonFinite { index: usize, value: f64 },
    #[error("weight {index} is negative or not finite ({value}): weights are areas, at least 0")]
    BadWeight { index: usize, value: f64 },
    #[error("{values} values and {weights} weights: give one weight per value")]
    WeightCount { values: usize, weights: usize },
    #[error(
        "asked for {k} clusters but the values take only {distinct} distinct levels: use --clusters {distinct} or fewer"
    )]
    TooFewDistinct { k: usize, distinct: usize },
}
