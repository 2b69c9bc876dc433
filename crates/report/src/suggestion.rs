//! The material-suggestion report of `tactile report`: what a maker needs to decide what to
//! make each region of (paper sections 7.1 to 7.3).
//!
//! Sections, each built by its own function: summary; saliency renders from several views;
//! the histogram of saliency values; the confidence map (or a note that there is none);
//! clusters with the suggested material or paper stock (area, volume and mass where known) and
//! a card per cluster; the rendering suggestions (wear and grip); the model's metadata; the
//! settings used. No timestamps: the same inputs give the same bytes.

use crate::ReportError;
use crate::document::*;
use crate::materials::{MaterialKind, MaterialSet};
use cluster::IslandOptions;
use mesh::Mesh;
use mesh::check::{CheckOptions, check_mesh};
use progress::Progress;
use render::legend::tick_label;
use render::style::cluster_color;
use render::{
    Clusters, Colormap, FigureOptions, Geometry, Style, StyleOptions, ViewSpec, render_figure,
    saliency_clusters, style_surface,
};

/// Where the saliency came from: a model's metadata, or a file of values.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ModelInfo {
    /// grasp, press, touch, ...
    pub modality: Option<String>,
    /// What the model was trained on (for example "simulated crowd on procedural objects").
    pub training_data: Option<String>,
    /// When it was trained (as the model file says).
    pub trained: Option<String>,
    /// The model file or the values file.
    pub source: String,
    /// Anything else worth showing (architecture, passes, final loss, file hash).
    pub extra: Vec<(String, String)>,
}

/// Per-vertex values and what they come from.
#[derive(Clone, Debug, PartialEq)]
pub struct SaliencyInput<'a> {
    pub values: &'a [f32],
    pub confidence: Option<&'a [f32]>,
    pub model: ModelInfo,
}

/// The mesh as the user knows it.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct MeshInfo {
    pub name: String,
    pub sha256: Option<String>,
    /// How units were decided (for example "metres, guessed from the size").
    pub units: Option<String>,
}

/// Settings for [`material_report`].
#[derive(Clone, Debug, PartialEq)]
pub struct SuggestionOptions {
    /// Number of clusters; `None` is the material count, or 4 without materials.
    pub clusters: Option<usize>,
    pub islands: Option<IslandOptions>,
    pub colormap: Colormap,
    /// Views, size and framing of the main renders (at least two views are drawn: with fewer
    /// given, front and back are used).
    pub figure: FigureOptions,
    /// Size in pixels of each cluster card's thumbnail. Default 260.
    pub thumbnail: u32,
    pub histogram_bins: usize,
    /// Caller settings to echo in the settings section (command-line flags).
    pub settings: Vec<(String, String)>,
}

impl Default for SuggestionOptions {
    fn default() -> Self {
        SuggestionOptions {
            clusters: None,
            islands: Some(IslandOptions::default()),
            colormap: Colormap::default(),
            figure: FigureOptions {
                views: vec![
                    ViewSpec::Named(render::View::Front),
                    ViewSpec::Named(render::View::Back),
                    ViewSpec::Named(render::View::ThreeQuarter),
                ],
                size: 520,
                ..FigureOptions::default()
            },
            thumbnail: 260,
            histogram_bins: 20,
            settings: Vec::new(),
        }
    }
}

/// An image as a figure (PNG inlined), its caption also its alternative text.
pub fn png_figure(img: &render::Image, caption: String) -> Figure {
    Figure {
        image: Embedded::png(img.to_png(), caption.clone()),
        caption,
    }
}

fn fmt(v: f64, decimals: usize) -> String {
    format!("{v:.decimals$}")
}

/// Builds the report, reporting each section to `progress`.
pub fn material_report(
    mesh: &Mesh,
    info: &MeshInfo,
    input: &SaliencyInput,
    materials: Option<&MaterialSet>,
    options: &SuggestionOptions,
    progress: &dyn Progress,
) -> Result<Report, ReportError> {
    let n = mesh.positions.len();
    render::check_values(input.values, n, "saliency")?;
    if let Some(c) = input.confidence {
        render::check_values(c, n, "confidence")?;
    }
    let k = options
        .clusters
        .unwrap_or_else(|| materials.map_or(4, |m| m.items.len()));
    let assigned = materials.map(|m| m.assign(k)).transpose()?;
    let clusters = saliency_clusters(mesh, input.values, k, options.islands.as_ref())?;
    let geometry = Geometry::new(mesh, options.figure.crease_deg);
    let modality = input.model.modality.clone();
    let value_label = value_label(modality.as_deref());
    let names: Vec<String> = (0..k)
        .map(|c| match (&assigned, materials) {
            (Some(a), Some(m)) => m.items[a[c]].name.clone(),
            _ => format!("cluster {}", c + 1),
        })
        .collect();
    let style = StyleOptions {
        colormap: options.colormap,
        clusters: k,
        islands: options.islands,
        cluster_names: names.clone(),
        value_label: value_label.clone(),
        ..StyleOptions::default()
    };
    let mut figure = options.figure.clone();
    if figure.views.len() < 2 {
        figure.views = vec![
            ViewSpec::Named(render::View::Front),
            ViewSpec::Named(render::View::Back),
        ];
    }

    let mut report = Report::new(format!("Material suggestions: {}", info.name));
    report.subtitle = Some(format!(
        "{} saliency, {k} clusters{}",
        modality.as_deref().unwrap_or("tactile"),
        materials.map_or(String::new(), |m| format!(", materials from {}", m.name))
    ));
    report.footer = Some(format!(
        "Written by tactile {} (Tactile Mesh Saliency, Lau et al., SIGGRAPH 2016). Self-contained: nothing in this file is loaded from elsewhere.",
        env!("CARGO_PKG_VERSION")
    ));
    progress.start("report", 8);
    let step = |section: Section, report: &mut Report| {
        report.push(section);
        progress.advance(1);
    };
    step(summary(mesh, info, input, k, materials), &mut report);
    step(
        saliency_section(
            mesh,
            &geometry,
            input.values,
            &style,
            &figure,
            Some(&clusters),
        )?,
        &mut report,
    );
    step(
        histogram_section(input.values, options.histogram_bins, options.colormap),
        &mut report,
    );
    step(
        confidence_section(mesh, &geometry, input.confidence, &figure)?,
        &mut report,
    );
    step(
        cluster_table(
            mesh,
            &geometry,
            &clusters,
            materials,
            assigned.as_deref(),
            &style,
            &figure,
            options,
        ),
        &mut report,
    );
    step(
        suggestions(mesh, &geometry, input.values, &style, &figure)?,
        &mut report,
    );
    step(model_section(&input.model), &mut report);
    step(settings(&style, &figure, options, k), &mut report);
    progress.finish();
    Ok(report)
}

fn summary(
    mesh: &Mesh,
    info: &MeshInfo,
    input: &SaliencyInput,
    k: usize,
    materials: Option<&MaterialSet>,
) -> Section {
    let check = check_mesh(mesh, &CheckOptions::default());
    let b = mesh::bounding_box(&mesh.positions).size();
    let (lo, hi) = input
        .values
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, c), &v| {
            (a.min(v), c.max(v))
        });
    let mut kv = vec![
        ("mesh".to_string(), info.name.clone()),
        ("vertices".into(), mesh.positions.len().to_string()),
        ("faces".into(), mesh.faces.len().to_string()),
        (
            "size".into(),
            format!("{:.1} x {:.1} x {:.1} mm", b.x, b.y, b.z),
        ),
        (
            "surface area".into(),
            format!("{:.0} mm²", check.surface_area_mm2),
        ),
        (
            "volume".into(),
            if check.watertight {
                format!("{:.0} mm³", check.volume_mm3)
            } else {
                "not closed (no volume)".into()
            },
        ),
        ("saliency range".into(), format!("{lo:.4} to {hi:.4}")),
        ("clusters".into(), k.to_string()),
        (
            "materials".into(),
            materials.map_or("none given (--materials FILE)".into(), |m| {
                format!(
                    "{} ({} entries){}",
                    m.name,
                    m.items.len(),
                    m.description
                        .as_ref()
                        .map_or(String::new(), |d| format!(": {d}"))
                )
            }),
        ),
    ];
    if let Some(u) = &info.units {
        kv.insert(4, ("units".into(), u.clone()));
    }
    if let Some(s) = &info.sha256 {
        kv.push(("mesh SHA-256".into(), s.clone()));
    }
    Section::new("Summary").with(Block::KeyValues(kv))
}

/// The colour-bar title for a modality's values: "grasp saliency", or "saliency".
pub fn value_label(modality: Option<&str>) -> String {
    modality.map_or("saliency".to_string(), |m| format!("{m} saliency"))
}

/// The "Saliency" section: the heat map from the figure's views and, when `clusters` is given,
/// those clusters in flat colours (named by `style.cluster_names`). Commands that cluster
/// themselves (`tactile print`) pass their own clusters so the picture matches their parts.
pub fn saliency_section(
    mesh: &Mesh,
    geometry: &Geometry,
    values: &[f32],
    style: &StyleOptions,
    figure: &FigureOptions,
    clusters: Option<&Clusters>,
) -> Result<Section, ReportError> {
    render::check_values(values, mesh.positions.len(), "saliency")?;
    let heat = style_surface(mesh, values, None, Style::Heat, style)?;
    let img = render_figure(geometry, &heat.surface, Some(&heat.legend), figure);
    let views: Vec<String> = figure.views.iter().map(|v| v.label()).collect();
    let mut figures = vec![png_figure(
        &img,
        format!(
            "{} ({} colour map)",
            style.value_label,
            style.colormap.name()
        ),
    )];
    if let Some(clusters) = clusters {
        let (surface, legend) = render::style::cluster_surface(mesh, clusters, style);
        let cimg = render_figure(geometry, &surface, Some(&legend), figure);
        figures.push(png_figure(
            &cimg,
            "Material clusters (one flat colour each)".into(),
        ));
    }
    Ok(Section::new("Saliency")
        .with(Block::Paragraph(format!(
            "How likely each point is to be {}: {} is most salient. Views: {}.",
            match style.value_label.split(' ').next() {
                Some("grasp") => "grasped",
                Some("press") => "pressed",
                Some("touch") => "touched",
                _ => "handled",
            },
            if style.colormap == Colormap::Jet {
                "red"
            } else {
                "yellow"
            },
            views.join(", ")
        )))
        .with(Block::Figures(figures)))
}

/// The "Distribution" section: a histogram of `values` in `bins` bins coloured by `colormap`.
pub fn histogram_section(values: &[f32], bins: usize, colormap: Colormap) -> Section {
    let bins = bins.max(1);
    let (lo, hi) = values
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, c), &v| {
            (a.min(v), c.max(v))
        });
    let (lo, hi) = if hi > lo {
        (lo as f64, hi as f64)
    } else {
        (lo as f64 - 0.5, lo as f64 + 0.5)
    };
    let mut counts = vec![0usize; bins];
    for &v in values {
        let b = (((v as f64 - lo) / (hi - lo)) * bins as f64).floor() as isize;
        counts[b.clamp(0, bins as isize - 1) as usize] += 1;
    }
    let step = (hi - lo) / bins as f64;
    let chart = BarChart {
        title: "Saliency values".into(),
        x_label: "saliency".into(),
        y_label: "vertices".into(),
        bars: counts
            .iter()
            .enumerate()
            .map(|(i, &c)| Bar {
                lo: lo + i as f64 * step,
                hi: lo + (i + 1) as f64 * step,
                value: c as f64,
                color: colormap.srgb((i as f32 + 0.5) / bins as f32),
            })
            .collect(),
    };
    let mean = values.iter().map(|&v| v as f64).sum::<f64>() / values.len().max(1) as f64;
    let mut sorted: Vec<f32> = values.to_vec();
    sorted.sort_by(f32::total_cmp);
    let median = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
    Section::new("Distribution")
        .with(Block::Chart(chart))
        .with(Block::Paragraph(format!(
            "{} vertices in {bins} bins of {}; mean {}, median {}.",
            values.len(),
            tick_label(step as f32, (hi - lo) as f32),
            tick_label(mean as f32, (hi - lo) as f32),
            tick_label(median, (hi - lo) as f32)
        )))
}

/// The "Confidence" section: the confidence map (cividis), or a note that there is none.
pub fn confidence_section(
    mesh: &Mesh,
    geometry: &Geometry,
    confidence: Option<&[f32]>,
    figure: &FigureOptions,
) -> Result<Section, ReportError> {
    let s = Section::new("Confidence");
    let Some(c) = confidence else {
        return Ok(s.with(Block::Note(
            "No confidence values were given: the saliency input has no `confidence` column, property or array. A model run (`tactile saliency`) writes one, from the spread of the per-view estimates (paper section 8 asks for it).".into(),
        )));
    };
    let style = StyleOptions {
        colormap: Colormap::Cividis,
        value_label: "confidence".into(),
        ..StyleOptions::default()
    };
    let heat = style_surface(mesh, c, None, Style::Heat, &style)?;
    let img = render_figure(geometry, &heat.surface, Some(&heat.legend), figure);
    let low = c.iter().filter(|&&v| v < 0.5).count();
    Ok(s
        .with(Block::Paragraph(format!(
            "How much the saliency estimate can be trusted at each vertex (cividis: dark = low). {low} of {} vertices are below 0.5.",
            c.len()
        )))
        .with(Block::Figures(vec![png_figure(&img, "Confidence".into())])))
}

#[allow(clippy::too_many_arguments)]
fn cluster_table(
    mesh: &Mesh,
    geometry: &Geometry,
    clusters: &Clusters,
    materials: Option<&MaterialSet>,
    assigned: Option<&[usize]>,
    style: &StyleOptions,
    figure: &FigureOptions,
    options: &SuggestionOptions,
) -> Section {
    let k = clusters.k();
    let total: f64 = clusters.area_mm2.iter().sum();
    let paper = materials.is_some_and(|m| m.kind == MaterialKind::Paper);
    let mut columns: Vec<String> = [
        "cluster",
        "saliency range",
        "mean",
        "vertices",
        "area",
        "share",
    ]
    .map(String::from)
    .to_vec();
    columns.extend(["volume", "mass", "suggested"].map(String::from));
    columns.push(if paper { "stock" } else { "hardness, density" }.into());
    let span = (clusters.range[k - 1][1] - clusters.range[0][0]).abs() as f32;
    let mut rows = Vec::new();
    let mut cards = Vec::new();
    for c in (0..k).rev() {
        let color = cluster_color(style.colormap, c, k);
        let mat = match (materials, assigned) {
            (Some(m), Some(a)) => Some(&m.items[a[c]]),
            _ => None,
        };
        let mass = match mat {
            Some(m) if paper => m.gsm.map(|g| clusters.area_mm2[c] * 1e-6 * g),
            _ => None,
        };
        let mut row = vec![
            Cell::Swatch {
                color,
                label: format!("{}", c + 1),
            },
            Cell::text(format!(
                "{} to {}",
                tick_label(clusters.range[c][0] as f32, span),
                tick_label(clusters.range[c][1] as f32, span)
            )),
            Cell::number(clusters.mean[c], 3, ""),
            Cell::number(clusters.vertices[c] as f64, 0, ""),
            Cell::number(clusters.area_mm2[c], 0, "mm²"),
            Cell::number(100.0 * clusters.area_mm2[c] / total.max(1e-12), 1, "%"),
            Cell::Missing(
                if paper {
                    "n/a (sheet)"
                } else {
                    "from tactile print"
                }
                .into(),
            ),
            match mass {
                Some(g) => Cell::number(g, 1, "g"),
                None if paper => Cell::Missing("needs gsm".into()),
                None => Cell::Missing("needs volume".into()),
            },
        ];
        match mat {
            Some(m) => {
                row.push(match m.color {
                    Some(col) => Cell::Swatch {
                        color: col,
                        label: m.name.clone(),
                    },
                    None => Cell::text(m.name.clone()),
                });
                let detail = if paper {
                    [
                        m.gsm.map(|g| format!("{g:.0} g/m²")),
                        m.thickness_mm.map(|t| format!("{t:.2} mm")),
                    ]
                } else {
                    [
                        m.shore.as_ref().map(|s| format!("Shore {s}")),
                        m.density_g_cm3.map(|d| format!("{d:.2} g/cm³")),
                    ]
                };
                let mut d: Vec<String> = detail.into_iter().flatten().collect();
                d.extend(m.note.clone());
                row.push(if d.is_empty() {
                    Cell::Missing("-".into())
                } else {
                    Cell::text(d.join(", "))
                });
            }
            None => {
                row.push(Cell::Missing("give --materials".into()));
                row.push(Cell::Missing("-".into()));
            }
        }
        rows.push(row);

        // A card with the cluster highlighted on the mesh.
        let highlight = render::Surface {
            color: render::surface::ColorSource::Vertex(
                clusters
                    .labels
                    .iter()
                    .map(|&l| {
                        render::color::linear_rgb(if l as usize == c {
                            color
                        } else {
                            [225, 225, 228]
                        })
                    })
                    .collect(),
            ),
            interpolation: render::surface::Interpolation::Regions,
            ..render::Surface::uniform(mesh.positions.len(), [0, 0, 0], 0.15, 30.0)
        };
        let thumb = FigureOptions {
            views: vec![
                figure
                    .views
                    .last()
                    .copied()
                    .unwrap_or(ViewSpec::Named(render::View::ThreeQuarter)),
            ],
            size: options.thumbnail,
            legend: false,
            view_labels: false,
            ..figure.clone()
        };
        let img = render_figure(geometry, &highlight, None, &thumb);
        let mut fields = vec![
            (
                "saliency".to_string(),
                format!("mean {}", fmt(clusters.mean[c], 3)),
            ),
            (
                "area".into(),
                format!(
                    "{:.0} mm² ({:.1}%)",
                    clusters.area_mm2[c],
                    100.0 * clusters.area_mm2[c] / total.max(1e-12)
                ),
            ),
        ];
        if let Some(m) = mat {
            fields.push((
                if paper { "stock" } else { "material" }.into(),
                m.name.clone(),
            ));
        }
        if let Some(g) = mass {
            fields.push(("mass".into(), format!("{g:.1} g")));
        }
        cards.push(Part {
            title: format!(
                "Cluster {} of {k}{}",
                c + 1,
                if c + 1 == k {
                    " (most salient)"
                } else if c == 0 {
                    " (least salient)"
                } else {
                    ""
                }
            ),
            thumbnail: Some(Embedded::png(
                img.to_png(),
                format!("cluster {} highlighted", c + 1),
            )),
            fields,
            file: None,
        });
    }
    let rule = match materials.map(|m| m.kind) {
        Some(MaterialKind::Print) => {
            "Printing (paper section 7.2): the more a region is grasped, the softer its material, so the most salient cluster gets the softest material of the profile."
        }
        Some(MaterialKind::Paper) => {
            "Papercraft (paper section 7.1): the more a region is handled, the sturdier its paper, so the most salient cluster gets the sturdiest stock. Mass is one layer of the stock over the cluster's surface."
        }
        None => {
            "No material profile given: pass --materials FILE (a TOML list of [[material]] softest first, or [[stock]] lightest first) to get a suggestion per cluster."
        }
    };
    Section::new("Clusters and suggested materials")
        .with(Block::Table(Table {
            columns,
            rows,
            caption: Some(format!(
                "Clusters from exact 1-D k-means of the saliency weighted by vertex area{}, most salient first. {rule} Volumes and masses of printed parts need the voxel parts of `tactile print`, which writes them in its own report.",
                if clusters.islands.is_some() { ", small islands merged into their neighbours" } else { "" }
            )),
        }))
        .with(Block::Parts(cards))
}

fn suggestions(
    mesh: &Mesh,
    geometry: &Geometry,
    values: &[f32],
    style: &StyleOptions,
    figure: &FigureOptions,
) -> Result<Section, ReportError> {
    let one = FigureOptions {
        views: vec![
            figure
                .views
                .last()
                .copied()
                .unwrap_or(ViewSpec::Named(render::View::ThreeQuarter)),
        ],
        ..figure.clone()
    };
    let mut figs = Vec::new();
    for (s, caption) in [
        (
            Style::Wear,
            "Wear: darker and shinier where it is handled most (dirt and polish)",
        ),
        (
            Style::Grip,
            "Grip: a grip texture on the most salient cluster",
        ),
    ] {
        let st = style_surface(mesh, values, None, s, style)?;
        let img = render_figure(geometry, &st.surface, Some(&st.legend), &one);
        figs.push(png_figure(&img, caption.into()));
    }
    Ok(Section::new("Rendering suggestions")
        .with(Block::Paragraph(
            "Paper section 7.3: appearance that follows how the object is handled. `tactile render --style wear|grip` draws these at any size and exports them as PLY or glTF.".into(),
        ))
        .with(Block::Figures(figs)))
}

/// The "Model" section: where the saliency came from.
pub fn model_section(m: &ModelInfo) -> Section {
    let or = |v: &Option<String>, why: &str| v.clone().unwrap_or_else(|| why.to_string());
    let mut kv = vec![
        ("modality".to_string(), or(&m.modality, "not given")),
        ("training data".into(), or(&m.training_data, "not given")),
        ("trained".into(), or(&m.trained, "not given")),
        ("source".into(), m.source.clone()),
    ];
    kv.extend(m.extra.iter().cloned());
    Section::new("Model").with(Block::KeyValues(kv))
}

fn settings(
    style: &StyleOptions,
    figure: &FigureOptions,
    options: &SuggestionOptions,
    k: usize,
) -> Section {
    let mut kv = vec![
        ("clusters".to_string(), k.to_string()),
        (
            "island clean-up".into(),
            match &options.islands {
                None => "off".into(),
                Some(o) => match o.min_area {
                    cluster::MinArea::Fraction(f) => {
                        format!("islands under {:.1}% of the surface merged", f * 100.0)
                    }
                    cluster::MinArea::Mm2(a) => format!("islands under {a} mm² merged"),
                },
            },
        ),
        ("colour map".into(), style.colormap.name().into()),
        (
            "views".into(),
            figure
                .views
                .iter()
                .map(|v| v.label())
                .collect::<Vec<_>>()
                .join(", "),
        ),
        ("view size".into(), format!("{} px", figure.size)),
        ("up axis".into(), axis_name(figure.frame.up)),
        ("histogram bins".into(), options.histogram_bins.to_string()),
    ];
    kv.extend(options.settings.iter().cloned());
    Section::new("Settings").with(Block::KeyValues(kv))
}

/// "+Z", "-Y", or the vector when it is no axis.
fn axis_name(v: glam::Vec3) -> String {
    for (axis, name) in [
        (glam::Vec3::X, "X"),
        (glam::Vec3::Y, "Y"),
        (glam::Vec3::Z, "Z"),
    ] {
        if (v - axis).length() < 1e-6 {
            return format!("+{name}");
        }
        if (v + axis).length() < 1e-6 {
            return format!("-{name}");
        }
    }
    format!("{:.3} {:.3} {:.3}", v.x, v.y, v.z)
}
