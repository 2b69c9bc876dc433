//! Measuring saliency models (paper section 6).
//!
//! - [`splits`]: k-fold splits by comparison (as the paper) and by mesh (whole objects held out).
//! - [`metrics`]: the pairwise error on inequality pairs (section 6.2).
//! - [`cv`]: cross-validation of any [`cv::Ranker`], with C chosen per fold by an inner k-fold
//!   cross-validation on the inequality pairs only (section 6.1).
//! - [`ndcg`]: normalised discounted cumulative gain of a model against user rankings of a few
//!   points (section 6.3; Järvelin and Kekäläinen 2002).
//! - [`table`]: the Table 1 layout in Markdown and JSON.
//! - [`linear`]: the RankSVM baseline as a [`cv::Ranker`]; [`deep`]: the deep ranking.

pub mod cv;
pub mod deep;
pub mod linear;
pub mod metrics;
pub mod ndcg;
pub mod splits;
pub mod table;

/// The object family of a mesh path: the file stem without trailing digits and separators
/// (`meshes/mug_0003.obj` is `mug`), or the parent folder's name when the stem is only digits
/// (`mug/0003.obj` is `mug`).
pub fn family_of(path: &str) -> String {
    let p = std::path::Path::new(path);
    let stem = p
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let trimmed =
        stem.trim_end_matches(|c: char| c.is_ascii_digit() || c == '_' || c == '-' || c == '.');
    if trimmed.is_empty() {
        p.parent()
            .and_then(|d| d.file_name())
            .map(|d| d.to_string_lossy().into_owned())
            .unwrap_or_else(|| stem.clone())
    } else {
        trimmed.to_string()
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn families_from_paths() {
        assert_eq!(super::family_of("meshes/mug_0003.obj"), "mug");
        assert_eq!(super::family_of("grasp/cell_phone-12.obj"), "cell_phone");
        assert_eq!(super::family_of("mug/0003.obj"), "mug");
        assert_eq!(super::family_of("spot_cow.obj"), "spot_cow");
    }
}
