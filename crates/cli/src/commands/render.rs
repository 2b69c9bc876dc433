//! `tactile render MESH --model grasp|press|touch|PATH | --saliency FILE
//! --style heat|clusters|wear|grip [--view V,..] [--size N] [--colormap M] -o out.png|out.ply|out.glb`
//!
//! Draws the saliency map or a rendering suggestion (paper section 7.3) to PNG, or exports the
//! styled mesh for other tools: PLY with vertex colours (plus `saliency` and `cluster`
//! properties) or binary glTF with one PBR material per cluster.

use crate::errors::bad_input;
use crate::fsutil::write_atomic;
use crate::input::{Input, UnitsArg, load_mesh};
use crate::model_arg::SaliencyArgs;
use crate::ui::Ui;
use anyhow::Result;
use render::{
    Colormap, Edges, FigureOptions, Frame, GlbOptions, Style, StyleOptions, ViewOptions, ViewSpec,
};
use std::path::{Path, PathBuf};

/// Which way is up in the mesh file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Up {
    /// Z for STL files (CAD and printing), Y for the others (OBJ, PLY, OFF).
    Auto,
    Y,
    Z,
}

/// Lines drawn over the shading.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum EdgesArg {
    None,
    /// Silhouettes and depth jumps.
    Outline,
    /// Every triangle edge.
    Wireframe,
    Both,
}

/// The widest row of views drawn, pixels: the views sit side by side, and browsers (a canvas or
/// an image) and most image viewers stop at 32,767 px, which leaves room for the legend (about
/// half a view wide) beside 30,000.
pub const MAX_FIGURE_PX: u32 = 30_000;

/// Options shared by `render` and `report`: where values come from and how views look.
#[derive(clap::Args, Debug, Clone)]
pub struct LookArgs {
    /// The saliency: --model (computed on MESH) or --saliency FILE.
    #[command(flatten)]
    pub saliency: SaliencyArgs,
    /// Views, comma-separated: front, back, left, right, top, bottom, three-quarter, or AZ:EL
    /// (degrees round from the front towards the right, and above the horizon). Default
    /// front,three-quarter (report: front,back,three-quarter).
    #[arg(long, value_delimiter = ',', value_name = "VIEW")]
    pub view: Vec<ViewSpec>,
    /// Height and width of each view in pixels (32 to 4096). Default 800 (report: 520).
    #[arg(long, value_name = "PIXELS")]
    pub size: Option<u32>,
    /// Colour map: viridis (perceptually uniform, readable with colour-vision deficiency), jet
    /// (the paper's) or cividis.
    #[arg(long, default_value = "viridis", value_name = "MAP")]
    pub colormap: Colormap,
    /// Which axis points up in the mesh file.
    #[arg(long, value_enum, default_value = "auto")]
    pub up: Up,
    /// Antialiasing: samples per pixel along each axis (default 3 up to 600 px, else 2).
    #[arg(long, value_name = "N")]
    pub supersample: Option<u32>,
    #[command(flatten)]
    pub units: UnitsArg,
}

/// The frame `up` names for a mesh read from `input`.
pub fn frame_of(up: Up, input: &Input) -> Frame {
    match up {
        Up::Y => Frame::Y_UP,
        Up::Z => Frame::Z_UP,
        Up::Auto if input.format == meshio::Format::Stl => Frame::Z_UP,
        Up::Auto => Frame::Y_UP,
    }
}

impl LookArgs {
    pub fn frame(&self, input: &Input) -> Frame {
        frame_of(self.up, input)
    }

    /// What error messages about the values name: the values file, or the mesh the model ran on.
    pub fn origin(&self, mesh: &Path) -> String {
        match &self.saliency.saliency {
            Some(f) => f.display().to_string(),
            None => format!("{} (saliency from the model)", mesh.display()),
        }
    }

    /// Checks the numbers; `default_size` is the command's view size when --size is not given.
    pub fn check(&self, default_size: u32) -> Result<()> {
        if let Some(s) = self.size
            && !(32..=4096).contains(&s)
        {
            return Err(bad_input(format!("--size {s}: use 32 to 4096 pixels")));
        }
        let size = self.size.unwrap_or(default_size);
        if self.view.len() as u64 * size as u64 > MAX_FIGURE_PX as u64 {
            return Err(bad_input(format!(
                "--view gives {} views of {size} px: the views sit side by side, and more than {MAX_FIGURE_PX} px of them will not open in browsers and most image viewers; give at most {} views at this --size, or a smaller --size",
                self.view.len(),
                MAX_FIGURE_PX / size
            )));
        }
        if let Some(n) = self.supersample
            && !(1..=8).contains(&n)
        {
            return Err(bad_input(format!("--supersample {n}: use 1 to 8")));
        }
        Ok(())
    }
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The mesh (OBJ, STL, PLY or OFF).
    pub mesh: PathBuf,
    #[command(flatten)]
    pub look: LookArgs,
    /// heat: the saliency map; clusters: flat colours per material cluster; wear: darker and
    /// shinier where handled most; grip: a grip texture on the most salient cluster.
    #[arg(long, default_value = "heat")]
    pub style: Style,
    /// Number of material clusters [default: 4]: for the clusters and grip styles, and the
    /// materials of a .glb; with the heat or wear style on a PNG or PLY it has nothing to do and
    /// is refused.
    #[arg(long, value_name = "K")]
    pub clusters: Option<usize>,
    /// Lines over the shading.
    #[arg(long, value_enum, default_value = "outline")]
    pub edges: EdgesArg,
    /// Leave out the colour bar or legend.
    #[arg(long)]
    pub no_legend: bool,
    /// Transparent background (PNG).
    #[arg(long)]
    pub transparent: bool,
    /// A title above the views.
    #[arg(long)]
    pub title: Option<String>,
    /// Output: .png (image), .ply (vertex colours) or .glb (binary glTF).
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
}

enum Out {
    Png,
    Ply,
    Glb,
}

fn output_kind(path: &Path) -> Result<Out> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    match ext.as_str() {
        "png" => Ok(Out::Png),
        "ply" => Ok(Out::Ply),
        "glb" => Ok(Out::Glb),
        _ => Err(bad_input(format!(
            "{}: cannot tell the output from the extension `.{ext}`: use .png, .ply or .glb",
            path.display()
        ))),
    }
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    let kind = output_kind(&args.output)?;
    crate::fsutil::check_output_file(&args.output)?;
    args.look.check(800)?;
    let clusters = args.clusters.unwrap_or(StyleOptions::default().clusters);
    if clusters == 0 {
        return Err(bad_input("--clusters 0: use at least 1"));
    }
    if args.clusters.is_some()
        && matches!(args.style, Style::Heat | Style::Wear)
        && !matches!(kind, Out::Glb)
    {
        return Err(bad_input(format!(
            "--clusters with --style {}: that style shades by the saliency itself, so the clusters would not be used; leave --clusters out, or ask for --style clusters or --style grip (or a .glb, whose materials are clusters)",
            args.style.name()
        )));
    }
    let source = args.look.saliency.source()?;
    let input = load_mesh(&args.mesh, args.look.units.units, ui)?;
    let mesh = &input.mesh;
    let sal = source.compute(mesh, &input.path, ui)?;
    let values = sal.values;
    let origin = args.look.origin(&args.mesh);
    let style_options = StyleOptions {
        colormap: args.look.colormap,
        clusters,
        value_label: report::value_label(source.modality()),
        ..StyleOptions::default()
    };
    let base = input.attributes.colors.as_deref();
    let styled = render::style_surface(mesh, &values, base, args.style, &style_options)
        .map_err(|e| bad_input(format!("{origin}: {e}")))?;
    match kind {
        Out::Png => {
            let figure = FigureOptions {
                views: if args.look.view.is_empty() {
                    FigureOptions::default().views
                } else {
                    args.look.view.clone()
                },
                size: args.look.size.unwrap_or(800),
                frame: args.look.frame(&input),
                legend: !args.no_legend,
                title: args.title.clone(),
                view: ViewOptions {
                    supersample: args.look.supersample,
                    background: if args.transparent {
                        None
                    } else {
                        Some([255, 255, 255])
                    },
                    edges: Edges {
                        outline: matches!(args.edges, EdgesArg::Outline | EdgesArg::Both),
                        wireframe: matches!(args.edges, EdgesArg::Wireframe | EdgesArg::Both),
                        ..Edges::default()
                    },
                    ..ViewOptions::default()
                },
                ..FigureOptions::default()
            };
            let geometry = render::Geometry::new(mesh, figure.crease_deg);
            let img =
                render::render_figure(&geometry, &styled.surface, Some(&styled.legend), &figure);
            write_atomic(&args.output, |w| img.write_png(w))?;
            ui.note(format!(
                "wrote {} ({} x {} px, style {}, {} view{})",
                args.output.display(),
                img.width,
                img.height,
                args.style.name(),
                figure.views.len(),
                if figure.views.len() == 1 { "" } else { "s" }
            ));
        }
        Out::Ply => {
            let attrs = render::ply_attributes(mesh, &styled, &values, styled.clusters.as_ref());
            write_atomic(&args.output, |w| {
                meshio::ply::write_ply(
                    &mut &mut *w,
                    mesh,
                    &attrs,
                    meshio::ply::Encoding::BinaryLittleEndian,
                )
            })?;
            ui.note(format!(
                "wrote {} (PLY, millimetres, vertex colours of style {}, saliency{})",
                args.output.display(),
                args.style.name(),
                if styled.clusters.is_some() {
                    ", cluster"
                } else {
                    ""
                }
            ));
        }
        Out::Glb => {
            let clusters = match &styled.clusters {
                Some(c) => c.clone(),
                None => render::saliency_clusters(
                    mesh,
                    &values,
                    clusters,
                    style_options.islands.as_ref(),
                )
                .map_err(|e| bad_input(format!("{origin}: {e}")))?,
            };
            let name = args
                .mesh
                .file_stem()
                .map_or("tactile".into(), |s| s.to_string_lossy().into_owned());
            let scene = render::glb_scene(
                mesh,
                &styled,
                &values,
                &clusters,
                &GlbOptions {
                    name,
                    ..GlbOptions::default()
                },
            );
            write_atomic(&args.output, |w| glb::write_glb(w, &scene))?;
            ui.note(format!(
                "wrote {} (binary glTF, metres, {} materials, style {})",
                args.output.display(),
                scene.materials.len(),
                args.style.name()
            ));
        }
    }
    Ok(())
}
