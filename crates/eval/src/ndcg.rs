//! NDCG of a model against user rankings of a few points (section 6.3: users ranked ten points
//! on a mesh, "points that are similar in ranking are allowed"; scored with the normalised
//! discounted cumulative gain of Järvelin and Kekäläinen 2002).
//!
//! The file (`tactile eval --ndcg RANKS.json`):
//!
//! ```json
//! {"format": "tactile-ndcg", "version": 1, "modality": "grasp",
//!  "rankings": [{"mesh": "mug.obj", "sha256": "…", "user": "u1",
//!                "points": [{"vertex": 120, "rank": 1}, {"vertex": 88, "rank": 2}, {"vertex": 7, "rank": 2}]}]}
//! ```
//!
//! `mesh` is relative to the file; vertices use the canonical numbering; `rank` 1 is the most
//! salient and equal ranks are ties. A point's relevance is `max_rank + 1 − rank`. The model orders
//! the points by its saliency; DCG = Σ (2^rel − 1) / log2(position + 1), and points the model
//! scores equally share the mean discount of the positions they occupy (so ties in the model
//! neither help nor hurt by luck). NDCG = DCG / ideal DCG, in [0, 1].

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Point {
    pub vertex: u32,
    pub rank: u32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UserRanking {
    pub mesh: String,
    pub sha256: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub user: Option<String>,
    pub points: Vec<Point>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NdcgFile {
    pub format: String,
    pub version: u32,
    pub modality: String,
    pub rankings: Vec<UserRanking>,
}

/// Why an NDCG file is not usable.
#[derive(Debug, thiserror::Error)]
pub enum NdcgError {
    #[error("not an NDCG rankings file: {0}")]
    Json(#[from] serde_json::Error),
    #[error("format `{0}`: expected `tactile-ndcg`")]
    Format(String),
    #[error("version {0}: this tactile reads version 1")]
    Version(u32),
    #[error("ranking {index}: {message}")]
    Ranking { index: usize, message: String },
    #[error("no rankings in the file (`rankings` is empty)")]
    Empty,
}

/// The most points one ranking may hold (the paper's users ranked ten; beyond about a thousand
/// the gains 2^rank leave f64).
pub const MAX_POINTS: usize = 1000;

impl NdcgFile {
    /// Parses and checks the file's shape (vertices are checked against meshes by the caller).
    pub fn parse(text: &str) -> Result<NdcgFile, NdcgError> {
        let f: NdcgFile = serde_json::from_str(text)?;
        if f.format != "tactile-ndcg" {
            return Err(NdcgError::Format(f.format));
        }
        if f.version != 1 {
            return Err(NdcgError::Version(f.version));
        }
        if f.rankings.is_empty() {
            return Err(NdcgError::Empty);
        }
        for (index, r) in f.rankings.iter().enumerate() {
            let err = |message: String| NdcgError::Ranking { index, message };
            let n = r.points.len();
            if n < 2 {
                return Err(err(format!("{n} points: rank at least two")));
            }
            if n > MAX_POINTS {
                return Err(err(format!(
                    "{n} points: rank at most {MAX_POINTS} (the paper's users ranked ten)"
                )));
            }
            if r.points.iter().any(|p| p.rank == 0) {
                return Err(err("ranks start at 1 (the most salient)".into()));
            }
            // Ranks are places among the points (ties share one), so none is past their count;
            // a larger one would also overflow the gain 2^(max rank + 1 - rank).
            if let Some(p) = r.points.iter().find(|p| p.rank as usize > n) {
                return Err(err(format!(
                    "vertex {} has rank {} among {n} points: ranks are places, 1 to {n}",
                    p.vertex, p.rank
                )));
            }
            if r.points.iter().all(|p| p.rank == r.points[0].rank) {
                return Err(err(format!(
                    "every point has rank {}: there is no order to score a model against",
                    r.points[0].rank
                )));
            }
            let mut v: Vec<u32> = r.points.iter().map(|p| p.vertex).collect();
            v.sort_unstable();
            if v.windows(2).any(|w| w[0] == w[1]) {
                return Err(err("a vertex is ranked twice".into()));
            }
        }
        Ok(f)
    }
}

fn discount(position: usize) -> f64 {
    1.0 / ((position + 2) as f64).log2()
}

/// NDCG of `scores` (one per point, higher = more salient) against user `ranks` (1 = most).
pub fn ndcg(ranks: &[u32], scores: &[f32]) -> f64 {
    assert_eq!(ranks.len(), scores.len());
    let max_rank = *ranks.iter().max().unwrap_or(&1);
    let gain = |r: u32| 2f64.powi((max_rank + 1 - r) as i32) - 1.0;
    let dcg_of = |order: &[usize], key: &dyn Fn(usize) -> f64| -> f64 {
        // Groups of equal keys share the mean discount of their positions.
        let mut total = 0.0;
        let mut i = 0;
        while i < order.len() {
            let mut j = i + 1;
            while j < order.len() && key(order[j]) == key(order[i]) {
                j += 1;
            }
            let mean_discount = (i..j).map(discount).sum::<f64>() / (j - i) as f64;
            total += order[i..j].iter().map(|&k| gain(ranks[k])).sum::<f64>() * mean_discount;
            i = j;
        }
        total
    };
    let mut by_model: Vec<usize> = (0..ranks.len()).collect();
    by_model.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]));
    let mut ideal: Vec<usize> = (0..ranks.len()).collect();
    ideal.sort_by_key(|&k| ranks[k]);
    let idcg = dcg_of(&ideal, &|k| -(ranks[k] as f64));
    if idcg == 0.0 {
        return 1.0;
    }
    dcg_of(&by_model, &|k| scores[k] as f64) / idcg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_users_own_order_scores_one_and_the_reverse_less() {
        let ranks = [1, 2, 3, 4, 5];
        assert!((ndcg(&ranks, &[5.0, 4.0, 3.0, 2.0, 1.0]) - 1.0).abs() < 1e-12);
        let rev = ndcg(&ranks, &[1.0, 2.0, 3.0, 4.0, 5.0]);
        assert!(rev < 0.7, "{rev}");
    }

    #[test]
    fn ties_in_the_user_ranking_allow_either_order() {
        let ranks = [1, 2, 2, 3];
        assert!((ndcg(&ranks, &[4.0, 3.0, 2.0, 1.0]) - 1.0).abs() < 1e-12);
        assert!((ndcg(&ranks, &[4.0, 2.0, 3.0, 1.0]) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_constant_model_gets_the_mean_not_the_best() {
        let ranks = [1, 2, 3];
        let flat = ndcg(&ranks, &[0.5, 0.5, 0.5]);
        let best = ndcg(&ranks, &[3.0, 2.0, 1.0]);
        let worst = ndcg(&ranks, &[1.0, 2.0, 3.0]);
        assert!(worst < flat && flat < best, "{worst} {flat} {best}");
    }

    #[test]
    fn hand_computed_value() {
        // ranks 1,2 -> gains 3, 1. Model swaps them: DCG = 1/log2(2) + 3/log2(3).
        let got = ndcg(&[1, 2], &[0.0, 1.0]);
        let want = (1.0 + 3.0 / 3f64.log2()) / (3.0 + 1.0 / 3f64.log2());
        assert!((got - want).abs() < 1e-12);
    }

    #[test]
    fn file_validation() {
        let ok = r#"{"format":"tactile-ndcg","version":1,"modality":"grasp","rankings":[{"mesh":"m.obj","sha256":"x","points":[{"vertex":1,"rank":1},{"vertex":2,"rank":2}]}]}"#;
        assert!(NdcgFile::parse(ok).is_ok());
        assert!(matches!(
            NdcgFile::parse(&ok.replace("\"version\":1", "\"version\":2")),
            Err(NdcgError::Version(2))
        ));
        assert!(NdcgFile::parse(&ok.replace("\"vertex\":2", "\"vertex\":1")).is_err());
        assert!(NdcgFile::parse(&ok.replace("\"rank\":2", "\"rank\":0")).is_err());
    }

    /// Regression: an empty `rankings` list scored a mean NDCG of "-0.000", a rank of 3000 among
    /// two points overflowed the gain 2^rank and scored NaN, and points all of one rank scored
    /// 1.000 for any model. Each is refused, saying why.
    #[test]
    fn files_with_nothing_to_score_are_refused() {
        let ok = r#"{"format":"tactile-ndcg","version":1,"modality":"grasp","rankings":[{"mesh":"m.obj","sha256":"x","points":[{"vertex":1,"rank":1},{"vertex":2,"rank":2}]}]}"#;
        let refused = |text: String, needle: &str| {
            let e = NdcgFile::parse(&text).unwrap_err().to_string();
            assert!(e.contains(needle), "{needle}: {e}");
        };
        let empty = r#"{"format":"tactile-ndcg","version":1,"modality":"grasp","rankings":[]}"#;
        refused(empty.into(), "no rankings");
        refused(
            ok.replace("\"rank\":2", "\"rank\":3000"),
            "rank 3000 among 2 points",
        );
        refused(
            ok.replace("\"rank\":2", "\"rank\":1"),
            "every point has rank 1",
        );
        // Ties are allowed while some order remains, and the score stays finite.
        let tied = ok.replace(
            r#"{"vertex":2,"rank":2}"#,
            r#"{"vertex":2,"rank":2},{"vertex":3,"rank":2}"#,
        );
        assert!(NdcgFile::parse(&tied).is_ok());
        assert!(ndcg(&[1, 2, 2], &[0.1, 0.9, 0.5]).is_finite());
    }
}
