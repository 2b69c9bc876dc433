//! Hand-made per-vertex shape descriptors, the features of the paper's linear baseline (section
//! 6.2: "D2 Shape Distribution, Gaussian Image, Light Field Descriptors, and Gaussian and Mean
//! curvatures", each "computed for a vertex relative to the whole model").
//!
//! Every descriptor is computed for one vertex, relative to the vertex: distances from it,
//! normals relative to its normal, image patches centred on it, curvatures averaged around it.
//! Lengths are divided by the bounding-box diagonal so the features do not depend on the mesh's
//! size or units, and nothing depends on the mesh's orientation in space (the model must work on
//! meshes in any pose). One module per descriptor; [`vertex_features`] runs them all and
//! concatenates the results in a documented order ([`FeatureOptions::names`]).

pub mod curvature;
pub mod d2;
pub mod egi;
pub mod lightfield;
pub mod neighbourhood;

use mesh::Mesh;
use rayon::prelude::*;

/// Settings for [`vertex_features`]; the defaults are the baseline's.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FeatureOptions {
    /// Neighbourhood radii for the EGI and the averaged curvatures, as fractions of the
    /// bounding-box diagonal. Default 0.02, 0.05, 0.12.
    pub radii: Vec<f32>,
    /// D2: surface sample points (area-weighted, seeded) and histogram bins over [0, 1] diagonal.
    /// Defaults 1024 and 16.
    pub d2_samples: usize,
    pub d2_bins: usize,
    /// EGI: bins of the angle between a face normal and the vertex normal over [0, π]. Default 8.
    pub egi_bins: usize,
    /// Light field: depth-image size in pixels and the number of rings in the window. Defaults
    /// 200 and 4; the window radius is 0.08 of the image.
    pub lightfield_size: u32,
    pub lightfield_rings: usize,
    /// Seed for the D2 surface samples.
    pub seed: u64,
}

impl Default for FeatureOptions {
    fn default() -> Self {
        FeatureOptions {
            radii: vec![0.02, 0.05, 0.12],
            d2_samples: 1024,
            d2_bins: 16,
            egi_bins: 8,
            lightfield_size: 200,
            lightfield_rings: 4,
            seed: 2016,
        }
    }
}

impl FeatureOptions {
    /// The name of every feature, in order.
    pub fn names(&self) -> Vec<String> {
        let mut n = Vec::new();
        for b in 0..self.d2_bins {
            n.push(format!("d2[{b}]"));
        }
        for r in &self.radii {
            for b in 0..self.egi_bins {
                n.push(format!("egi(r={r})[{b}]"));
            }
        }
        for k in 0..self.lightfield_rings {
            n.push(format!("lf_cover[{k}]"));
            n.push(format!("lf_depth[{k}]"));
        }
        n.push("lf_visible_views".into());
        for r in &self.radii {
            n.push(format!("gauss_curv(r={r})"));
            n.push(format!("mean_curv(r={r})"));
        }
        n
    }

    pub fn dims(&self) -> usize {
        self.d2_bins
            + self.radii.len() * self.egi_bins
            + 2 * self.lightfield_rings
            + 1
            + 2 * self.radii.len()
    }
}

/// Features of the listed vertices, row-major (`vertices.len() x options.dims()`).
pub fn vertex_features(mesh: &Mesh, vertices: &[u32], options: &FeatureOptions) -> Vec<f32> {
    let ctx = neighbourhood::Context::new(mesh);
    let d2 = d2::SurfaceSamples::new(mesh, options.d2_samples, options.seed);
    let lf = lightfield::Views::new(mesh, options.lightfield_size);
    let curv = curvature::vertex_curvatures(mesh, &ctx);
    let dims = options.dims();
    let rows: Vec<Vec<f32>> = vertices
        .par_iter()
        .map(|&v| {
            let mut row = Vec::with_capacity(dims);
            row.extend(d2.histogram(mesh.positions[v as usize], ctx.diagonal, options.d2_bins));
            let radii: Vec<f32> = options.radii.iter().map(|&r| r * ctx.diagonal).collect();
            let balls = ctx.balls(v, &radii);
            let largest = balls
                .iter()
                .max_by(|a, b| a.radius.total_cmp(&b.radius))
                .unwrap();
            for h in egi::histograms(&ctx, v, largest, &radii, options.egi_bins) {
                row.extend(h);
            }
            row.extend(lf.descriptor(mesh, v, options.lightfield_rings, ctx.diagonal));
            for ball in &balls {
                let (k, h) = curvature::averaged(&curv, ball, ctx.diagonal);
                row.push(k);
                row.push(h);
            }
            debug_assert_eq!(row.len(), dims);
            row
        })
        .collect();
    rows.into_iter().flatten().collect()
}
