//! Exports for other tools, built from a styled mesh as neutral data and serialized by the
//! writers at the edge: PLY attributes (vertex colours, saliency, cluster) for `meshio`, and a
//! glTF scene for the `glb` crate with one PBR material per cluster.
//!
//! glTF materials: roughness follows saliency, from `roughness[0]` on the least salient cluster
//! down to `roughness[1]` on the most salient one, so the handled parts look worn smooth (the
//! polish of section 7.3). The base colour factor is white so the vertex colours show as they
//! are; each material's `extras` carries its cluster's saliency statistics.

use crate::clusters::Clusters;
use crate::color::srgb_to_linear;
use crate::style::Styled;
use mesh::{Attributes, Mesh};

/// Settings for [`glb_scene`].
#[derive(Clone, Debug, PartialEq)]
pub struct GlbOptions {
    pub name: String,
    /// Roughness of the least and of the most salient cluster. Default 0.85 and 0.3.
    pub roughness: [f32; 2],
    /// Material names, least salient cluster first; missing ones are "cluster N".
    pub material_names: Vec<String>,
}

impl Default for GlbOptions {
    fn default() -> Self {
        GlbOptions {
            name: "tactile".into(),
            roughness: [0.85, 0.3],
            material_names: Vec::new(),
        }
    }
}

/// PLY attributes: the style's vertex colours, `saliency`, and `cluster` when clustered.
pub fn ply_attributes(
    mesh: &Mesh,
    styled: &Styled,
    values: &[f32],
    clusters: Option<&Clusters>,
) -> Attributes {
    let mut a = Attributes {
        colors: Some(styled.surface.vertex_srgb(&mesh.positions)),
        ..Attributes::default()
    };
    a.scalars.insert("saliency".into(), values.to_vec());
    if let Some(c) = clusters {
        a.scalars.insert(
            "cluster".into(),
            c.labels.iter().map(|&l| l as f32).collect(),
        );
    }
    a
}

/// A glTF scene of the mesh (positions converted from mm to metres) with the style's vertex
/// colours, normals, a `_SALIENCY` attribute, and one primitive and material per cluster.
pub fn glb_scene(
    mesh: &Mesh,
    styled: &Styled,
    values: &[f32],
    clusters: &Clusters,
    options: &GlbOptions,
) -> glb::Scene {
    let k = clusters.k();
    let srgb = styled.surface.vertex_srgb(&mesh.positions);
    let normals = mesh::normals::vertex_normals(mesh);
    let (lo, hi) = clusters
        .mean
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &m| {
            (a.min(m), b.max(m))
        });
    let mut primitives = Vec::new();
    for c in 0..k {
        let indices: Vec<u32> = mesh
            .faces
            .iter()
            .zip(&clusters.face_labels)
            .filter(|(_, l)| **l as usize == c)
            .flat_map(|(f, _)| *f)
            .collect();
        if !indices.is_empty() {
            primitives.push(glb::Primitive {
                indices,
                material: c,
            });
        }
    }
    let materials = (0..k)
        .map(|c| {
            let t = if hi > lo {
                ((clusters.mean[c] - lo) / (hi - lo)) as f32
            } else {
                0.5
            };
            glb::Material {
                name: options
                    .material_names
                    .get(c)
                    .cloned()
                    .unwrap_or_else(|| format!("cluster {}", c + 1)),
                base_color: [1.0; 4],
                metallic: 0.0,
                roughness: options.roughness[0] + (options.roughness[1] - options.roughness[0]) * t,
                double_sided: true,
                extras: serde_json::json!({
                    "cluster": c,
                    "saliency_mean": clusters.mean[c],
                    "saliency_min": clusters.range[c][0],
                    "saliency_max": clusters.range[c][1],
                    "area_mm2": clusters.area_mm2[c],
                }),
            }
        })
        .collect();
    glb::Scene {
        name: options.name.clone(),
        generator: format!("tactile {}", env!("CARGO_PKG_VERSION")),
        positions: mesh
            .positions
            .iter()
            .map(|p| (*p * 0.001).to_array())
            .collect(),
        normals: Some(normals.iter().map(|n| n.to_array()).collect()),
        colors: Some(
            srgb.iter()
                .map(|c| {
                    [
                        srgb_to_linear(c[0]),
                        srgb_to_linear(c[1]),
                        srgb_to_linear(c[2]),
                        1.0,
                    ]
                })
                .collect(),
        ),
        scalars: vec![glb::Scalar {
            name: "saliency".into(),
            values: values.to_vec(),
        }],
        primitives,
        materials,
        extras: serde_json::json!({ "style": styled.style.name(), "clusters": k }),
    }
}
