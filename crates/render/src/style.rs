//! The rendering suggestions of paper section 7.3 and figure 14, plus the plain saliency map:
//!
//! - `heat`: the saliency map in a colour map (figures 1, 4-7).
//! - `clusters`: one flat colour per material cluster (figures 12 and 13, third column).
//! - `wear`: the base colour darkened towards grime, and the surface made shinier, where it is
//!   handled most: the paper's dirt and polish effect. The paper says only that colour and
//!   shininess are modulated by saliency; here the grime share grows with the normalised
//!   saliency raised to `gamma`, broken up by blotchy noise, and the specular strength and
//!   exponent rise linearly with it (all settings in [`WearOptions`]).
//! - `grip`: a procedural grip texture (a bumped rubber knurl) on the most salient cluster, the
//!   rest in the base material ("we map different textures (e.g. grip textures) ... to indicate
//!   the parts that are more graspable").

use crate::RenderError;
use crate::clusters::{Clusters, saliency_clusters};
use crate::color::linear_rgb;
use crate::colormap::Colormap;
use crate::legend::{Legend, tick_label};
use crate::surface::{ColorSource, Grime, Grip, Interpolation, Surface};
use cluster::IslandOptions;
use mesh::Mesh;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Style {
    #[default]
    Heat,
    Clusters,
    Wear,
    Grip,
}

impl Style {
    pub const ALL: [Style; 4] = [Style::Heat, Style::Clusters, Style::Wear, Style::Grip];

    pub fn name(self) -> &'static str {
        match self {
            Style::Heat => "heat",
            Style::Clusters => "clusters",
            Style::Wear => "wear",
            Style::Grip => "grip",
        }
    }
}

impl std::fmt::Display for Style {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Style {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Style::ALL
            .into_iter()
            .find(|v| v.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| format!("unknown style `{s}`: use heat, clusters, wear or grip"))
    }
}

/// Which values map to the ends of the colour map.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum ValueRange {
    /// The smallest and largest value given.
    #[default]
    Data,
    Fixed {
        lo: f32,
        hi: f32,
    },
}

/// Dirt and polish settings for `wear`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WearOptions {
    /// Largest share of grime colour (0 to 1) on the most handled surface. Default 0.9.
    pub darken: f32,
    /// sRGB grime colour. Default a greasy brown-grey.
    pub grime_color: [u8; 3],
    /// Exponent on normalised saliency: above 1 keeps the dirt on the most handled parts.
    /// Default 1.3.
    pub gamma: f32,
    /// Noise feature size in mm; `None` is 1/12 of the bounding-box diagonal.
    pub noise_mm: Option<f32>,
    /// Specular strength from least to most handled. Default 0.08 to 0.7.
    pub specular: [f32; 2],
    /// Blinn-Phong exponent from least to most handled. Default 10 to 140.
    pub shininess: [f32; 2],
}

impl Default for WearOptions {
    fn default() -> Self {
        WearOptions {
            darken: 0.9,
            grime_color: [62, 46, 30],
            gamma: 1.3,
            noise_mm: None,
            specular: [0.08, 0.7],
            shininess: [10.0, 140.0],
        }
    }
}

/// Grip texture settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GripOptions {
    /// Knurl period in mm; `None` is 1/45 of the bounding-box diagonal.
    pub period_mm: Option<f32>,
    /// Bump strength. Default 0.8.
    pub depth: f32,
    /// sRGB rubber colour. Default a warm dark orange-brown rubber that stays visible.
    pub color: [u8; 3],
}

impl Default for GripOptions {
    fn default() -> Self {
        GripOptions {
            period_mm: None,
            depth: 0.8,
            color: [70, 72, 78],
        }
    }
}

/// Settings shared by the styles.
#[derive(Clone, Debug, PartialEq)]
pub struct StyleOptions {
    pub colormap: Colormap,
    pub range: ValueRange,
    /// Number of clusters for `clusters` and `grip` (and for glTF materials). Default 4.
    pub clusters: usize,
    /// Small-island clean-up of the clusters; `None` keeps the raw k-means labels.
    pub islands: Option<IslandOptions>,
    /// sRGB base material where the mesh has no vertex colours. Default a light warm grey.
    pub base_color: [u8; 3],
    /// Names shown for clusters in legends, least salient first (for example material names);
    /// missing ones read "cluster N".
    pub cluster_names: Vec<String>,
    /// Colour-bar title. Default "saliency".
    pub value_label: String,
    pub wear: WearOptions,
    pub grip: GripOptions,
}

impl Default for StyleOptions {
    fn default() -> Self {
        StyleOptions {
            colormap: Colormap::default(),
            range: ValueRange::Data,
            clusters: 4,
            islands: Some(IslandOptions::default()),
            base_color: [206, 200, 188],
            cluster_names: Vec::new(),
            value_label: "saliency".into(),
            wear: WearOptions::default(),
            grip: GripOptions::default(),
        }
    }
}

/// A style applied to a mesh: the surface to draw, its legend, and the clusters it used.
#[derive(Clone, Debug, PartialEq)]
pub struct Styled {
    pub style: Style,
    pub surface: Surface,
    pub legend: Legend,
    pub clusters: Option<Clusters>,
    /// Values mapped to [0, 1] by the range.
    pub normalized: Vec<f32>,
    /// The values at 0 and 1.
    pub range: (f32, f32),
}

/// Maps values to [0, 1] by `range`; returns the mapped values and the ends used. Equal ends map
/// everything to 0.5.
pub fn normalize(values: &[f32], range: ValueRange) -> (Vec<f32>, (f32, f32)) {
    let (lo, hi) = match range {
        ValueRange::Fixed { lo, hi } => (lo, hi),
        ValueRange::Data => values
            .iter()
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            }),
    };
    let span = hi - lo;
    let t = values
        .iter()
        .map(|&v| {
            if span.abs() > 0.0 && span.is_finite() {
                ((v - lo) / span).clamp(0.0, 1.0)
            } else {
                0.5
            }
        })
        .collect();
    (t, (lo, hi))
}

/// The colour of cluster `i` of `k`: evenly spaced along the colour map.
pub fn cluster_color(colormap: Colormap, i: usize, k: usize) -> [u8; 3] {
    let t = if k <= 1 {
        0.5
    } else {
        i as f32 / (k - 1) as f32
    };
    colormap.srgb(t)
}

fn cluster_label(options: &StyleOptions, c: &Clusters, i: usize) -> String {
    let span = (c.range[c.k() - 1][1] - c.range[0][0]).abs() as f32;
    let r = format!(
        "{} to {}",
        tick_label(c.range[i][0] as f32, span),
        tick_label(c.range[i][1] as f32, span)
    );
    match options.cluster_names.get(i) {
        Some(name) => format!("{name} ({r})"),
        None => format!("cluster {} ({r})", i + 1),
    }
}

/// The `clusters` style for clusters already computed (so a picture can show exactly the
/// clusters a command made its parts from): one flat colour per cluster with crisp borders, and
/// a swatch legend naming them (`options.cluster_names`), most salient first.
pub fn cluster_surface(mesh: &Mesh, c: &Clusters, options: &StyleOptions) -> (Surface, Legend) {
    let n = mesh.positions.len();
    let k = c.k();
    let colors: Vec<_> = (0..k)
        .map(|i| cluster_color(options.colormap, i, k))
        .collect();
    let entries = (0..k)
        .rev()
        .map(|i| (colors[i], cluster_label(options, c, i)))
        .collect();
    (
        Surface {
            color: ColorSource::Vertex(
                c.labels
                    .iter()
                    .map(|&l| linear_rgb(colors[l as usize]))
                    .collect(),
            ),
            interpolation: Interpolation::Regions,
            specular: vec![0.18; n],
            shininess: vec![30.0; n],
            grime: None,
            grip: None,
        },
        Legend::Swatches {
            title: "clusters".into(),
            entries,
        },
    )
}

/// Builds the surface for `style`. `base_colors` are the mesh's own vertex colours (sRGB), used
/// as the base material of `wear` and `grip` when present.
pub fn style_surface(
    mesh: &Mesh,
    values: &[f32],
    base_colors: Option<&[[u8; 3]]>,
    style: Style,
    options: &StyleOptions,
) -> Result<Styled, RenderError> {
    let n = mesh.positions.len();
    crate::check_values(values, n, "saliency")?;
    if let Some(c) = base_colors
        && c.len() != n
    {
        return Err(RenderError::Length {
            what: "vertex colours",
            got: c.len(),
            vertices: n,
        });
    }
    let (t, range) = normalize(values, options.range);
    let diagonal = mesh::bounding_box(&mesh.positions).diagonal().max(1e-6);
    let base = |v: usize| linear_rgb(base_colors.map_or(options.base_color, |c| c[v]));
    let bar = Legend::ColorBar {
        colormap: options.colormap,
        lo: range.0,
        hi: range.1,
        title: options.value_label.clone(),
    };
    let clusters = match style {
        Style::Clusters | Style::Grip => Some(saliency_clusters(
            mesh,
            values,
            options.clusters,
            options.islands.as_ref(),
        )?),
        _ => None,
    };
    let (surface, legend) = match style {
        Style::Heat => (
            Surface {
                color: ColorSource::Scalar {
                    values: t.clone(),
                    lut: options.colormap.lut(),
                },
                interpolation: Interpolation::Smooth,
                specular: vec![0.22; n],
                shininess: vec![40.0; n],
                grime: None,
                grip: None,
            },
            bar,
        ),
        Style::Clusters => cluster_surface(
            mesh,
            clusters.as_ref().expect("clusters computed above"),
            options,
        ),
        Style::Wear => {
            let w = &options.wear;
            let amount: Vec<f32> = t.iter().map(|&x| w.darken * x.powf(w.gamma)).collect();
            let lerp = |r: [f32; 2], x: f32| r[0] + (r[1] - r[0]) * x;
            let grime_srgb = crate::color::srgb(
                linear_rgb(options.base_color).lerp(linear_rgb(w.grime_color), w.darken * 0.8),
            );
            (
                Surface {
                    color: ColorSource::Vertex((0..n).map(base).collect()),
                    interpolation: Interpolation::Smooth,
                    specular: t.iter().map(|&x| lerp(w.specular, x)).collect(),
                    shininess: t.iter().map(|&x| lerp(w.shininess, x)).collect(),
                    grime: Some(Grime {
                        amount,
                        color: linear_rgb(w.grime_color),
                        scale_mm: w.noise_mm.unwrap_or(diagonal / 12.0),
                    }),
                    grip: None,
                },
                Legend::Swatches {
                    title: "wear".into(),
                    entries: vec![
                        (grime_srgb, "handled most: dirt, polish".into()),
                        (options.base_color, "handled least".into()),
                    ],
                },
            )
        }
        Style::Grip => {
            let c = clusters.as_ref().expect("clusters computed above");
            let top = (c.k() - 1) as u32;
            let g = &options.grip;
            (
                Surface {
                    color: ColorSource::Vertex((0..n).map(base).collect()),
                    interpolation: Interpolation::Smooth,
                    specular: vec![0.35; n],
                    shininess: vec![60.0; n],
                    grime: None,
                    grip: Some(Grip {
                        mask: c
                            .labels
                            .iter()
                            .map(|&l| if l == top { 1.0 } else { 0.0 })
                            .collect(),
                        color: linear_rgb(g.color),
                        period_mm: g.period_mm.unwrap_or(diagonal / 45.0),
                        depth: g.depth,
                        specular: 0.1,
                        shininess: 14.0,
                    }),
                },
                Legend::Swatches {
                    title: "grip".into(),
                    entries: vec![
                        (
                            g.color,
                            format!("grip: {}", cluster_label(options, c, top as usize)),
                        ),
                        (options.base_color, "plain".into()),
                    ],
                },
            )
        }
    };
    Ok(Styled {
        style,
        surface,
        legend,
        clusters,
        normalized: t,
        range,
    })
}
