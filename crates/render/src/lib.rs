//! Seeing the result (paper figures 1, 4-7 and 14, section 7.3): saliency renders and rendering
//! suggestions, drawn in software on the raster crate's z-buffer (the project's one rasterizer).
//!
//! Pipeline, one module per stage:
//! - [`views`]: named views (front, back, left, right, top, bottom, three-quarter), orbit angles
//!   or a given camera, in a [`Frame`] that says which axis is up; framing a mesh in a view.
//! - [`style`]: per-vertex values to a [`Surface`] and a [`Legend`] for the styles heat,
//!   clusters, wear and grip ([`clusters`] groups saliency into material clusters).
//! - [`draw`]: one view: supersampled z-buffer, Lambert plus Blinn-Phong shading from
//!   camera-fixed lights, outlines or wireframe, downsampled in linear light.
//! - [`figure`]: views side by side at one scale with captions, a title and the legend.
//! - [`export`]: PLY attributes and a glTF scene (one PBR material per cluster).
//! - [`image`]: RGBA images and PNG at the edge.
//!
//! Colours: vertex colours and images are sRGB; shading, antialiasing and colour-map lookups
//! run in linear light. Same inputs, same pixels: every parallel loop writes disjoint rows.

pub mod clusters;
pub mod color;
pub mod colormap;
pub mod draw;
pub mod export;
pub mod figure;
pub mod font;
pub mod image;
pub mod legend;
pub mod style;
pub mod surface;
pub mod views;

pub use clusters::{Clusters, clusters_from_labels, saliency_clusters};
pub use colormap::Colormap;
pub use draw::{Edges, Geometry, Light, Lighting, ViewOptions, render_view};
pub use export::{GlbOptions, glb_scene, ply_attributes};
pub use figure::{FigureOptions, render_figure, thumbnail};
pub use image::Image;
pub use legend::Legend;
pub use style::{Style, StyleOptions, Styled, ValueRange, style_surface};
pub use surface::Surface;
pub use views::{Frame, View, ViewSpec};

/// Why values could not be rendered. Each variant says how to fix the input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    #[error("{got} {what} values for a mesh with {vertices} vertices: give one per vertex")]
    Length {
        what: &'static str,
        got: usize,
        vertices: usize,
    },
    #[error("{what} value {index} is not a finite number ({value}): every value must be finite")]
    NonFinite {
        what: &'static str,
        index: usize,
        value: f32,
    },
    #[error("cannot cluster the saliency: {0}")]
    Cluster(#[from] cluster::ClusterError),
    #[error("not a PNG image this reader handles: {0}")]
    Png(String),
}

/// Checks one finite value per vertex.
pub fn check_values(
    values: &[f32],
    vertices: usize,
    what: &'static str,
) -> Result<(), RenderError> {
    if values.len() != vertices {
        return Err(RenderError::Length {
            what,
            got: values.len(),
            vertices,
        });
    }
    if let Some(index) = values.iter().position(|v| !v.is_finite()) {
        return Err(RenderError::NonFinite {
            what,
            index,
            value: values[index],
        });
    }
    Ok(())
}
