//! Which glued edges become folds first: the spanning-forest edge weights.
//!
//! Lower weight joins first. As in Blender's paper-model add-on, for a fold angle `a` (radians,
//! positive convex) and an edge of length `l`, with `mean` the mean glued edge length:
//! `w = convex * a / pi` for convex edges, `concave * |a| / pi` for concave ones, then
//! `- length * l / mean`. Defaults 0.5, 1.0 and 0.05: flat, long, convex edges become folds,
//! sharp and concave edges are cut (a concave cut is easier to glue than a concave fold is to
//! crease, and a cut along a sharp ridge is hidden by the ridge).

/// The three coefficients of the weight (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WeightOptions {
    pub convex: f64,
    pub concave: f64,
    pub length: f64,
}

impl Default for WeightOptions {
    fn default() -> Self {
        WeightOptions {
            convex: 0.5,
            concave: 1.0,
            length: 0.05,
        }
    }
}

/// The weight of a glued edge with fold angle `angle` (radians) and length `length`.
pub fn edge_weight(angle: f64, length: f64, mean_length: f64, o: &WeightOptions) -> f64 {
    let a = angle / std::f64::consts::PI;
    let bend = if a >= 0.0 {
        o.convex * a
    } else {
        -o.concave * a
    };
    bend - o.length * length / mean_length.max(f64::MIN_POSITIVE)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_long_convex_edges_come_first() {
        let o = WeightOptions::default();
        let flat_long = edge_weight(0.0, 2.0, 1.0, &o);
        let flat = edge_weight(0.0, 1.0, 1.0, &o);
        let convex = edge_weight(0.5, 1.0, 1.0, &o);
        let concave = edge_weight(-0.5, 1.0, 1.0, &o);
        assert!(flat_long < flat && flat < convex && convex < concave);
    }
}
