//! Mapping saliency to [0, 1] while keeping the ranking (paper section 5: "mapping these values
//! (while maintaining the ranking) to [0, 1]"). The network's values are relative: only their
//! order within one mesh means something.
//!
//! Two mappings keep the order: [`Mapping::MinMax`] (the default) stretches the values linearly
//! so the least salient vertex gets 0 and the most salient 1, keeping the gaps between values
//! (so clustering into materials still sees where the big steps are); [`Mapping::Rank`] gives
//! each vertex its rank divided by n - 1 (ties share their mean rank), a uniform spread.

use serde::{Deserialize, Serialize};

/// How values are mapped to [0, 1].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mapping {
    #[default]
    MinMax,
    Rank,
}

/// Maps `values` to [0, 1] keeping their order. All-equal values map to 0.
pub fn map_to_unit(values: &[f32], mapping: Mapping) -> Vec<f32> {
    if values.is_empty() {
        return Vec::new();
    }
    match mapping {
        Mapping::MinMax => {
            let lo = values.iter().copied().fold(f32::INFINITY, f32::min);
            let hi = values.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            let span = (hi - lo) as f64;
            if span.is_nan() || span <= 0.0 {
                return vec![0.0; values.len()];
            }
            values
                .iter()
                .map(|&v| (((v - lo) as f64 / span) as f32).clamp(0.0, 1.0))
                .collect()
        }
        Mapping::Rank => {
            let n = values.len();
            if n == 1 {
                return vec![0.0];
            }
            let mut order: Vec<u32> = (0..n as u32).collect();
            order.sort_by(|&a, &b| values[a as usize].total_cmp(&values[b as usize]));
            let mut out = vec![0.0f32; n];
            let mut i = 0;
            while i < n {
                let mut j = i;
                while j + 1 < n && values[order[j + 1] as usize] == values[order[i] as usize] {
                    j += 1;
                }
                let r = ((i + j) as f64 / 2.0 / (n - 1) as f64) as f32;
                for k in i..=j {
                    out[order[k] as usize] = r;
                }
                i = j + 1;
            }
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_mappings_keep_the_order_and_span_0_to_1() {
        let v = [0.3f32, 0.9, 0.31, 0.5, 0.5, 0.7];
        for m in [Mapping::MinMax, Mapping::Rank] {
            let u = map_to_unit(&v, m);
            for i in 0..v.len() {
                for j in 0..v.len() {
                    if v[i] < v[j] {
                        assert!(u[i] < u[j], "{m:?}");
                    }
                    if v[i] == v[j] {
                        assert_eq!(u[i], u[j]);
                    }
                }
            }
            assert_eq!(u.iter().copied().fold(f32::INFINITY, f32::min), 0.0);
            assert_eq!(u.iter().copied().fold(0.0, f32::max), 1.0);
        }
        assert_eq!(map_to_unit(&[2.0, 2.0], Mapping::MinMax), vec![0.0, 0.0]);
        assert_eq!(
            map_to_unit(&[0.2, 0.9, 0.5], Mapping::Rank),
            vec![0.0, 1.0, 0.5]
        );
    }
}
