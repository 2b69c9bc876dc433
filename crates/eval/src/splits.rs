//! Deterministic k-fold splits.

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rankings::Pair;

/// How comparisons are split into folds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Split {
    /// Comparisons are shuffled into folds (the paper's protocol): a mesh's other comparisons
    /// can be in the training folds.
    Comparison,
    /// Whole meshes are held out: the test fold's objects were never seen in training.
    Mesh,
}

/// The most folds `split` can fill, each holding out at least one comparison (split by
/// comparison) or one mesh (split by mesh): past it some folds are empty, and a split by mesh
/// of one mesh scored "0.0%" on no samples at all.
pub fn most_folds(pairs: &[Pair], split: Split) -> usize {
    match split {
        Split::Comparison => pairs.len(),
        Split::Mesh => pairs
            .iter()
            .map(|p| p.mesh)
            .collect::<std::collections::BTreeSet<_>>()
            .len(),
    }
}

/// The fold (0..folds) of every pair.
pub fn assign_folds(
    pairs: &[Pair],
    mesh_count: usize,
    folds: usize,
    split: Split,
    seed: u64,
) -> Vec<u32> {
    let folds = folds.max(1);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    match split {
        Split::Comparison => {
            let mut order: Vec<usize> = (0..pairs.len()).collect();
            order.shuffle(&mut rng);
            let mut fold = vec![0u32; pairs.len()];
            for (rank, &i) in order.iter().enumerate() {
                fold[i] = (rank % folds) as u32;
            }
            fold
        }
        Split::Mesh => {
            let mut meshes: Vec<usize> = (0..mesh_count).collect();
            meshes.shuffle(&mut rng);
            let mut mesh_fold = vec![0u32; mesh_count];
            for (rank, &m) in meshes.iter().enumerate() {
                mesh_fold[m] = (rank % folds) as u32;
            }
            pairs.iter().map(|p| mesh_fold[p.mesh as usize]).collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rankings::Relation;

    fn pairs(n: usize, meshes: u32) -> Vec<Pair> {
        (0..n)
            .map(|i| Pair {
                mesh: i as u32 % meshes,
                a: 0,
                b: 1,
                relation: Relation::More,
                line: i as u32,
            })
            .collect()
    }

    #[test]
    fn most_folds_counts_comparisons_or_meshes() {
        let p = pairs(40, 3);
        assert_eq!(most_folds(&p, Split::Comparison), 40);
        assert_eq!(most_folds(&p, Split::Mesh), 3);
        assert_eq!(most_folds(&[], Split::Mesh), 0);
    }

    #[test]
    fn folds_are_balanced_and_deterministic() {
        let p = pairs(103, 7);
        let f = assign_folds(&p, 7, 5, Split::Comparison, 1);
        assert_eq!(f, assign_folds(&p, 7, 5, Split::Comparison, 1));
        for k in 0..5 {
            let n = f.iter().filter(|&&x| x == k).count();
            assert!((20..=21).contains(&n));
        }
    }

    #[test]
    fn mesh_split_never_shares_a_mesh_between_folds() {
        let p = pairs(200, 13);
        let f = assign_folds(&p, 13, 5, Split::Mesh, 3);
        for m in 0..13 {
            let folds: std::collections::HashSet<u32> = p
                .iter()
                .zip(&f)
                .filter(|(q, _)| q.mesh == m)
                .map(|(_, &k)| k)
                .collect();
            assert_eq!(folds.len(), 1);
        }
    }
}
