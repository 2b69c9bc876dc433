//! `tactile print MESH --model grasp|PATH | --saliency FILE --materials FILE [--clusters K]
//! [--voxel MM] [--blend N] [--slicer prusa|bambu] [--simplify MM] -o DIR`
//!
//! Paper section 7.2 as files a maker can print: a multi-material 3MF (one object, one part per
//! material, each on its own extruder), one binary STL per part, `report.json` and `report.html`,
//! all written into DIR only once everything succeeded. The saliency is computed on the input
//! mesh with the model ("We compute the grasp saliency map with the input mesh", section 7.2), or
//! read from a file; the pipeline itself is [`printjob::plan_print`].

use crate::commands::render::{Up, frame_of};
use crate::errors::bad_input;
use crate::fsutil::OutputDir;
use crate::input::{Input, UnitsArg, load_mesh};
use crate::model_arg::{Saliency, SaliencyArgs};
use crate::ui::{Ui, counted};
use anyhow::{Result, anyhow};
use printjob::{
    MaterialSet, PrintJob, PrintOptions, Report, material_of_cluster, model_3mf, plan_print,
    read_materials,
};
use render::{Frame, Geometry, StyleOptions, ViewSpec};
use report::{Block, Cell, Part, Section, SuggestionOptions, Table};
use std::path::{Path, PathBuf};
use threemf::Flavour;
use voxelize::{LabelOptions, VoxelOptions};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The mesh to print (OBJ, STL, PLY or OFF): a closed surface; overlapping shells and small
    /// holes are tolerated.
    pub mesh: PathBuf,
    /// The grasp saliency: --model (computed on the input mesh) or --saliency FILE; any scale,
    /// only the order and spacing of the values matter.
    #[command(flatten)]
    pub saliency: SaliencyArgs,
    /// Material profile, materials listed from softest to hardest (see profiles/materials/).
    #[arg(long, value_name = "FILE")]
    pub materials: PathBuf,
    /// Number of saliency clusters, hence parts and materials (default: every material of the
    /// profile; at most that many).
    #[arg(long, value_name = "K")]
    pub clusters: Option<usize>,
    /// Voxel size in millimetres.
    #[arg(long = "voxel", value_name = "MM", default_value_t = 0.5)]
    pub voxel_mm: f32,
    /// Majority-filter passes blending each voxel's cluster with its neighbours.
    #[arg(long, value_name = "N", default_value_t = 2)]
    pub blend: usize,
    /// The slicer family the 3MF is laid out for: prusa (PrusaSlicer) or bambu (Bambu Studio,
    /// OrcaSlicer).
    #[arg(long, value_name = "SLICER", default_value = "prusa")]
    pub slicer: Flavour,
    /// Simplify each part so no surface moves more than this many millimetres (shared surfaces
    /// between parts are kept as they are). Default: no simplification.
    #[arg(long, value_name = "MM")]
    pub simplify: Option<f32>,
    /// The most voxels the grid may have (bounding box plus padding).
    #[arg(long, value_name = "N", default_value_t = 64_000_000)]
    pub max_voxels: u64,
    /// Which axis is up in report.html's pictures: z (default, the mesh as it stands on the
    /// print bed), y, or auto (z for STL, y for OBJ, PLY and OFF).
    #[arg(long, value_enum, default_value = "z")]
    pub up: Up,
    /// Output folder (created if missing); existing files of the same names are replaced.
    #[arg(short = 'o', long = "output", value_name = "DIR")]
    pub output: PathBuf,
    #[command(flatten)]
    pub units: UnitsArg,
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    crate::fsutil::check_output_dir(&args.output)?;
    let set = load_materials(&args.materials)?;
    let source = args.saliency.source()?;
    let input = load_mesh(&args.mesh, args.units.units, ui)?;
    let sal = source.compute(&input.mesh, &input.path, ui)?;
    let saliency = &sal.values;
    let options = PrintOptions {
        clusters: args.clusters,
        voxel: VoxelOptions {
            voxel_mm: args.voxel_mm,
            max_voxels: args.max_voxels,
            ..Default::default()
        },
        labels: LabelOptions {
            blend_iterations: args.blend,
        },
        parts: parts::PartsOptions {
            simplify_mm: args.simplify,
            ..Default::default()
        },
        ..Default::default()
    };
    let bar = ui.progress();
    let job = plan_print(&input.mesh, saliency, &set, &options, &bar).map_err(|e| {
        if e.is_input() {
            bad_input(format!("{}: {e}", args.mesh.display()))
        } else {
            anyhow!(e)
        }
    })?;
    progress::Progress::finish(&bar);

    let stem = args
        .mesh
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "print".into());
    let three_mf = format!("{stem}.3mf");
    let model = model_3mf(&job, &set, &stem, args.slicer);
    let package =
        threemf::write_3mf(std::io::Cursor::new(Vec::new()), &model, args.slicer)?.into_inner();
    let report = Report::new(
        &job,
        &input.mesh,
        &args.mesh.display().to_string(),
        &input.sha256,
        &set,
        &options,
        args.slicer,
        &three_mf,
    );

    let mut json = serde_json::to_value(&report)?;
    json["saliency"] = saliency_json(&sal, source.modality());
    let frame = frame_of(args.up, &input);
    let doc = html_report(&args, &input, &sal, &job, &set, &report, &options, frame)?;

    let mut out = OutputDir::create(&args.output)?;
    out.write(&three_mf, |w| w.write_all(&package))?;
    for (part, entry) in job.parts.iter().zip(&report.parts) {
        out.write(&entry.stl, |mut w| {
            meshio::stl::write_stl(&mut w, &part.mesh)
        })?;
    }
    out.write("report.json", |w| {
        serde_json::to_writer_pretty(&mut *w, &json)?;
        w.write_all(b"\n")
    })?;
    out.write("report.html", |w| report::write_html(w, &doc))?;
    out.commit()?;

    for p in &report.parts {
        ui.note(format!(
            "extruder {}: {} ({}), {:.1} cm³, {:.1} g, mean saliency {:.3} -> {}",
            p.extruder,
            p.material,
            p.shore,
            p.volume_mm3 / 1000.0,
            p.mass_g,
            p.mean_saliency,
            p.stl
        ));
    }
    if !job.empty_clusters.is_empty() {
        ui.note(format!(
            "clusters {:?} ended with no voxels after blending (too small at {} mm): fewer parts than clusters",
            job.empty_clusters, args.voxel_mm
        ));
    }
    ui.note(format!(
        "wrote {} ({} flavour, {}), the part STLs, report.json and {}",
        args.output.join(&three_mf).display(),
        args.slicer.name(),
        counted(job.parts.len(), "part"),
        args.output.join("report.html").display()
    ));
    Ok(())
}

/// Where the saliency came from, for report.json.
pub fn saliency_json(sal: &Saliency, modality: Option<&str>) -> serde_json::Value {
    serde_json::json!({
        "source": sal.info.source,
        "modality": modality,
        "training_data": sal.info.training_data,
        "vertices": sal.values.len(),
    })
}

/// report.html: the parts (thumbnails, material, extruder, mean saliency, area, volume, mass),
/// the saliency renders with the clusters the parts were made from, the histogram, the
/// confidence map, the model and the settings.
#[allow(clippy::too_many_arguments)]
fn html_report(
    args: &Args,
    input: &Input,
    sal: &Saliency,
    job: &PrintJob,
    set: &MaterialSet,
    json: &Report,
    options: &PrintOptions,
    frame: Frame,
) -> Result<report::Report> {
    let mesh = &input.mesh;
    let defaults = SuggestionOptions::default();
    let figure = render::FigureOptions {
        frame,
        ..defaults.figure.clone()
    };
    let geometry = Geometry::new(mesh, figure.crease_deg);
    let k = job.clusters.k();
    let n = set.materials.len();
    let material = |c: usize| &set.materials[material_of_cluster(c, k, n)];
    let modality = sal.info.modality.clone();
    let name = args
        .mesh
        .file_name()
        .map_or("mesh".into(), |s| s.to_string_lossy().into_owned());

    let mut doc = report::Report::new(format!("Print: {name}"));
    doc.subtitle = Some(format!(
        "{} saliency, {} from the material set {}, laid out for {}",
        modality.as_deref().unwrap_or("tactile"),
        counted(job.parts.len(), "part"),
        set.name,
        args.slicer.name()
    ));
    doc.footer = Some(format!(
        "Written by tactile {} beside {} (Tactile Mesh Saliency, Lau et al., SIGGRAPH 2016, section 7.2). Self-contained: nothing in this file is loaded from elsewhere.",
        env!("CARGO_PKG_VERSION"),
        json.three_mf
    ));

    // Summary.
    let b = mesh::bounding_box(&mesh.positions).size();
    doc.push(
        Section::new("Summary")
            .with(Block::Paragraph(format!(
                "Open {} in {}: one object made of {}, part i on extruder i, softest first. The more likely a region is grasped, the softer its material (paper section 7.2). One STL per part lies beside it.",
                json.three_mf,
                match args.slicer {
                    Flavour::Prusa => "PrusaSlicer",
                    Flavour::Bambu => "Bambu Studio or OrcaSlicer",
                },
                counted(job.parts.len(), "part")
            )))
            .with(Block::KeyValues(vec![
                ("mesh".into(), name.clone()),
                ("mesh SHA-256".into(), input.sha256.clone()),
                (
                    "vertices, faces".into(),
                    format!("{}, {}", mesh.positions.len(), mesh.faces.len()),
                ),
                (
                    "size".into(),
                    format!("{:.1} x {:.1} x {:.1} mm", b.x, b.y, b.z),
                ),
                (
                    "saliency".into(),
                    crate::model_arg::SaliencySource::describe(&sal.info),
                ),
                (
                    "materials".into(),
                    format!("{} ({} materials): {}", set.name, n, set.description),
                ),
                ("parts".into(), format!("{} of {k} clusters", job.parts.len())),
                (
                    "volume".into(),
                    format!(
                        "{:.2} cm³ in the parts, {:.2} cm³ voxelized, {:.2} cm³ enclosed by the mesh",
                        json.parts_volume_mm3 / 1000.0,
                        json.voxel_volume_mm3 / 1000.0,
                        json.mesh.volume_mm3 / 1000.0
                    ),
                ),
                ("mass".into(), format!("{:.1} g", json.parts_mass_g)),
            ])),
    );

    // Parts: the assembled print in material colours, a table and a card per part.
    let mut assembled = mesh::Mesh {
        positions: Vec::new(),
        faces: Vec::new(),
        parts: None,
    };
    let mut colors = Vec::new();
    for p in &job.parts {
        let base = assembled.positions.len() as u32;
        assembled.positions.extend_from_slice(&p.mesh.positions);
        assembled
            .faces
            .extend(p.mesh.faces.iter().map(|f| f.map(|i| i + base)));
        colors.extend(std::iter::repeat_n(
            set.materials[p.material].color,
            p.mesh.positions.len(),
        ));
    }
    let mut blocks = Vec::new();
    if !assembled.faces.is_empty() {
        let mut surface = render::Surface::uniform(assembled.positions.len(), [0; 3], 0.2, 30.0);
        surface.color = render::surface::ColorSource::Vertex(
            colors
                .iter()
                .map(|&c| render::color::linear_rgb(c))
                .collect(),
        );
        let legend = render::Legend::Swatches {
            title: "materials".into(),
            entries: job
                .parts
                .iter()
                .map(|p| {
                    let m = &set.materials[p.material];
                    (m.color, format!("{}: {}", p.extruder, m.name))
                })
                .collect(),
        };
        let views = render::FigureOptions {
            views: vec![
                ViewSpec::Named(render::View::Front),
                ViewSpec::Named(render::View::ThreeQuarter),
            ],
            size: 400,
            ..figure.clone()
        };
        let img = render::render_figure(
            &Geometry::new(&assembled, views.crease_deg),
            &surface,
            Some(&legend),
            &views,
        );
        blocks.push(Block::Figures(vec![report::png_figure(
            &img,
            "The parts assembled, each in its material's display colour".into(),
        )]));
    }
    let mut rows = Vec::new();
    let mut cards = Vec::new();
    for (p, e) in job.parts.iter().zip(&json.parts) {
        let m = &set.materials[p.material];
        rows.push(vec![
            Cell::number(p.extruder as f64, 0, ""),
            Cell::Swatch {
                color: m.color,
                label: m.name.clone(),
            },
            Cell::text(format!("Shore {}", e.shore)),
            Cell::number((p.cluster + 1) as f64, 0, ""),
            Cell::number(p.mean_saliency, 3, ""),
            Cell::number(p.surface_area_mm2, 0, "mm²"),
            Cell::number(p.volume_mm3 / 1000.0, 2, "cm³"),
            Cell::number(p.mass_g, 1, "g"),
            Cell::number(p.mesh.faces.len() as f64, 0, ""),
            Cell::text(e.stl.clone()),
        ]);
        let thumb = render::thumbnail(
            &p.mesh,
            Some(&vec![m.color; p.mesh.positions.len()]),
            ViewSpec::Named(render::View::ThreeQuarter),
            frame,
            defaults.thumbnail,
        );
        cards.push(Part {
            title: format!("Extruder {}: {}", p.extruder, m.name),
            thumbnail: Some(report::Embedded::png(
                thumb.to_png(),
                format!("part {} in {}", p.extruder, m.name),
            )),
            fields: vec![
                (
                    "material".into(),
                    format!(
                        "{} (Shore {}, {:.2} g/cm³)",
                        m.name, e.shore, m.density_g_cm3
                    ),
                ),
                ("extruder".into(), p.extruder.to_string()),
                (
                    "saliency".into(),
                    format!(
                        "cluster {} of {k}, mean {:.3}",
                        p.cluster + 1,
                        p.mean_saliency
                    ),
                ),
                ("area".into(), format!("{:.0} mm²", p.surface_area_mm2)),
                ("volume".into(), format!("{:.2} cm³", p.volume_mm3 / 1000.0)),
                ("mass".into(), format!("{:.1} g", p.mass_g)),
            ],
            file: Some(e.stl.clone()),
        });
    }
    blocks.push(Block::Table(Table {
        columns: [
            "extruder",
            "material",
            "hardness",
            "cluster",
            "mean saliency",
            "area",
            "volume",
            "mass",
            "triangles",
            "file",
        ]
        .map(String::from)
        .to_vec(),
        rows,
        caption: Some(format!(
            "Softest first. Each part is one saliency cluster's voxels ({} mm, blended by {} majority-filter passes) re-meshed as a closed surface; parts meet on shared surfaces. Mass is volume times the material's density.",
            options.voxel.voxel_mm, options.labels.blend_iterations
        )),
    }));
    if !job.empty_clusters.is_empty() {
        blocks.push(Block::Note(format!(
            "Clusters {} ended with no voxels after blending (too small at {} mm): fewer parts than clusters. A smaller --voxel keeps them.",
            job.empty_clusters
                .iter()
                .map(|c| (c + 1).to_string())
                .collect::<Vec<_>>()
                .join(", "),
            options.voxel.voxel_mm
        )));
    }
    blocks.push(Block::Parts(cards));
    doc.push(Section {
        title: "Parts".into(),
        blocks,
    });

    // Saliency on the input mesh, with the clusters the parts were made from.
    let clusters = render::clusters_from_labels(
        mesh,
        &sal.values,
        job.vertex_labels.clone(),
        &job.clusters.centers,
        Some(job.islands.clone()),
    );
    let style = StyleOptions {
        clusters: k,
        islands: Some(options.islands),
        cluster_names: (0..k).map(|c| material(c).name.clone()).collect(),
        value_label: report::value_label(modality.as_deref()),
        ..StyleOptions::default()
    };
    let rerr = |e: report::ReportError| bad_input(format!("{}: {e}", args.mesh.display()));
    doc.push(
        report::saliency_section(
            mesh,
            &geometry,
            &sal.values,
            &style,
            &figure,
            Some(&clusters),
        )
        .map_err(rerr)?,
    );
    doc.push(report::histogram_section(
        &sal.values,
        defaults.histogram_bins,
        style.colormap,
    ));
    doc.push(
        report::confidence_section(mesh, &geometry, sal.confidence.as_deref(), &figure)
            .map_err(rerr)?,
    );
    doc.push(report::model_section(&sal.info));
    doc.push(Section::new("Settings").with(Block::KeyValues(vec![
        ("materials file".into(), args.materials.display().to_string()),
        ("clusters".into(), k.to_string()),
        (
            "island clean-up".into(),
            format!(
                "{} surface islands merged into their neighbours",
                job.islands.merged
            ),
        ),
        ("voxel".into(), format!("{} mm", options.voxel.voxel_mm)),
        (
            "grid".into(),
            format!(
                "{} x {} x {} voxels ({} inside, {} with a split vote)",
                json.grid[0], json.grid[1], json.grid[2], json.inside_voxels, json.contested_voxels
            ),
        ),
        (
            "blend".into(),
            format!("{} majority-filter passes", options.labels.blend_iterations),
        ),
        (
            "simplify".into(),
            options
                .parts
                .simplify_mm
                .map_or("off".into(), |e| format!("at most {e} mm")),
        ),
        ("slicer layout".into(), args.slicer.name().into()),
        ("max voxels".into(), options.voxel.max_voxels.to_string()),
        ("colour map".into(), style.colormap.name().into()),
        (
            "picture up axis".into(),
            if frame == Frame::Z_UP { "+Z" } else { "+Y" }.into(),
        ),
    ])));
    Ok(doc)
}

fn load_materials(path: &Path) -> Result<printjob::MaterialSet> {
    crate::input::check_readable(path)?;
    let file = std::fs::File::open(path)
        .map_err(|e| bad_input(format!("{}: cannot read: {e}", path.display())))?;
    read_materials(file).map_err(|e| bad_input(format!("{}: {e}", path.display())))
}
