//! Which material or paper stock each cluster gets (paper sections 7.1 and 7.2), the one rule
//! that the print, the papercraft and the report all follow.
//!
//! Clusters are numbered from least salient (0) to most salient (k - 1); a list of n materials
//! is ordered from softest to hardest, a list of n stocks from flimsiest to sturdiest. With
//! fewer clusters than items the choice is spread evenly over the list, both ends always used
//! (rounded to the nearest item, halves up). The caller checks k <= n.

/// Print (section 7.2): the more a region is grasped, the softer its material, so the most
/// salient cluster gets material 0 and the least salient material n - 1. One cluster (a
/// single-material print) gets the hardest, n - 1: the rigid body a grip would sit on.
pub fn softest_to_most_salient(c: usize, k: usize, n: usize) -> usize {
    if k <= 1 {
        return n - 1;
    }
    let rank = k - 1 - c; // 0 = most salient
    (rank * (n - 1) + (k - 1) / 2) / (k - 1)
}

/// Papercraft (section 7.1): the more a region is handled, the sturdier the paper, so the least
/// salient cluster gets stock 0 and the most salient stock n - 1. One cluster gets the middle
/// stock, n / 2: neither the flimsiest nor card for a whole model.
pub fn sturdiest_to_most_salient(c: usize, k: usize, n: usize) -> usize {
    if k <= 1 {
        return n / 2;
    }
    (c * (n - 1) + (k - 1) / 2) / (k - 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_ends_are_used_and_the_order_is_kept() {
        for n in 1..8 {
            for k in 2..=n {
                let print: Vec<usize> = (0..k).map(|c| softest_to_most_salient(c, k, n)).collect();
                let paper: Vec<usize> =
                    (0..k).map(|c| sturdiest_to_most_salient(c, k, n)).collect();
                assert_eq!((print[k - 1], print[0]), (0, n - 1), "{n} {k}");
                assert_eq!((paper[0], paper[k - 1]), (0, n - 1), "{n} {k}");
                assert!(print.windows(2).all(|w| w[0] > w[1]), "{print:?}");
                assert!(paper.windows(2).all(|w| w[0] < w[1]), "{paper:?}");
            }
        }
        assert_eq!(softest_to_most_salient(0, 1, 4), 3);
        assert_eq!(sturdiest_to_most_salient(0, 1, 4), 2);
    }
}
