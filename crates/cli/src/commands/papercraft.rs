//! `tactile papercraft MESH [--saliency FILE] [--faces N] [--clusters K] [--stocks FILE]
//! [--page a4] [--scale S | --height-mm H] [--tabs one|both|none] -o DIR`
//!
//! Paper section 7.1: simplify, cluster the saliency, unfold each cluster onto its own paper
//! stock, write one SVG per page and a report.

use crate::errors::bad_input;
use crate::fsutil::OutputDir;
use crate::input::{UnitsArg, load_mesh};
use crate::saliency_file::load_saliency;
use crate::ui::Ui;
use anyhow::{Context, Result};
use simplify::{SimplifyError, SimplifyOptions, Target, simplify_mesh};
use std::path::PathBuf;
use unfold::{PageSpec, PapercraftOptions, Scale, TabMode, TabOptions, papercraft};

/// Page sizes: a4, a3, letter, or WIDTHxHEIGHT in mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PageArg(pub f64, pub f64);

impl std::str::FromStr for PageArg {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let p = match s.to_ascii_lowercase().as_str() {
            "a4" => PageSpec::a4(),
            "a3" => PageSpec::a3(),
            "letter" => PageSpec::letter(),
            other => {
                let (w, h) = other.split_once('x').ok_or_else(|| {
                    format!("`{s}`: use a4, a3, letter or WIDTHxHEIGHT in mm (e.g. 200x300)")
                })?;
                let parse = |v: &str| {
                    v.trim()
                        .parse::<f64>()
                        .ok()
                        .filter(|x| *x > 0.0 && x.is_finite())
                        .ok_or_else(|| format!("`{s}`: `{v}` is not a positive number of mm"))
                };
                PageSpec::new(parse(w)?, parse(h)?)
            }
        };
        Ok(PageArg(p.width_mm, p.height_mm))
    }
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum TabsArg {
    One,
    Both,
    None,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The mesh (OBJ, STL, PLY or OFF).
    pub mesh: PathBuf,
    /// Per-vertex saliency (CSV with a `saliency` column, PLY with a `saliency` property, or a
    /// JSON array), one value per vertex of MESH. Without it the whole model is one stock.
    #[arg(long, value_name = "FILE")]
    pub saliency: Option<PathBuf>,
    /// Simplify to at most this many faces (at least 4, at most the mesh's). Default: 500, or
    /// the mesh's own count when it has fewer.
    #[arg(long, value_name = "N")]
    pub faces: Option<usize>,
    /// Instead of a face count: simplify as far as an error of this many mm allows.
    #[arg(long, value_name = "MM", conflicts_with = "faces")]
    pub max_error_mm: Option<f64>,
    /// Saliency clusters, one paper stock each (default: 4, or the number of stocks if fewer).
    #[arg(long, value_name = "K")]
    pub clusters: Option<usize>,
    /// Paper stocks, flimsiest to sturdiest (a profiles/paper/*.toml file; default: the built-in
    /// profiles/paper/default.toml: 80 gsm, 120 gsm, 160 gsm card, 300 gsm card).
    #[arg(long, value_name = "FILE")]
    pub stocks: Option<PathBuf>,
    /// Page size: a4, a3, letter, or WIDTHxHEIGHT in mm.
    #[arg(long, default_value = "a4", value_name = "SIZE")]
    pub page: PageArg,
    /// Blank border on every side of the page, mm.
    #[arg(long, default_value_t = 10.0, value_name = "MM")]
    pub margin_mm: f64,
    /// Paper mm per model mm (1 = real size, the default).
    #[arg(long, value_name = "S", conflicts_with = "height_mm")]
    pub scale: Option<f64>,
    /// Scale so the model's longest bounding-box side is this many mm on paper.
    #[arg(long, value_name = "MM")]
    pub height_mm: Option<f64>,
    /// Glue tabs: one per cut edge, on both sides, or none.
    #[arg(long, value_enum, default_value = "one")]
    pub tabs: TabsArg,
    /// Full glue-tab height, mm.
    #[arg(long, default_value_t = 5.0, value_name = "MM")]
    pub tab_height_mm: f64,
    /// Leave holes in open meshes open (their edges become free cut edges) instead of capping them.
    #[arg(long)]
    pub keep_holes: bool,
    /// Also write net.json: every face and tab polygon on its page (for checks and other tools).
    #[arg(long)]
    pub net_json: bool,
    /// Output folder: SVG pages, report.json and simplified.obj.
    #[arg(short, long, value_name = "DIR")]
    pub out: PathBuf,
    #[command(flatten)]
    pub units: UnitsArg,
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    let input = load_mesh(&args.mesh, args.units.units, ui)?;
    let saliency = match &args.saliency {
        Some(p) => Some(load_saliency(p, input.mesh.positions.len())?),
        None => None,
    };
    let stocks = match &args.stocks {
        Some(p) => {
            crate::input::check_readable(p)?;
            let f =
                std::fs::File::open(p).with_context(|| format!("cannot read {}", p.display()))?;
            unfold::read_stocks(f).map_err(|e| bad_input(format!("{}: {e}", p.display())))?
        }
        None => unfold::default_stocks(),
    };
    if let Some(s) = args.scale
        && !(s > 0.0 && s.is_finite())
    {
        return Err(bad_input(format!("--scale {s}: give a positive number")));
    }
    if let Some(h) = args.height_mm
        && !(h > 0.0 && h.is_finite())
    {
        return Err(bad_input(format!(
            "--height-mm {h}: give a positive number of mm"
        )));
    }
    if !(args.tab_height_mm > 0.0 && args.tab_height_mm.is_finite()) {
        return Err(bad_input("--tab-height-mm: give a positive number of mm"));
    }

    // Simplify (carrying the saliency).
    let mut sopts = SimplifyOptions {
        target: match (args.faces, args.max_error_mm) {
            (_, Some(e)) => Target::ErrorMm(e),
            (Some(n), None) => Target::Faces(n),
            (None, None) => Target::Faces(500),
        },
        close_holes: !args.keep_holes,
        ..SimplifyOptions::default()
    };
    let simplified = match simplify_mesh(&input.mesh, saliency.as_deref(), &sopts) {
        Err(SimplifyError::MoreThanInput { available, .. })
            if args.faces.is_none() && args.max_error_mm.is_none() =>
        {
            sopts.target = Target::Faces(available);
            simplify_mesh(&input.mesh, saliency.as_deref(), &sopts)
        }
        r => r,
    }
    .map_err(|e| bad_input(format!("{}: {e}", args.mesh.display())))?;
    let sr = &simplified.report;
    if sr.holes.holes > 0 {
        ui.note(format!(
            "{}: the mesh is open ({} boundary edges, for example vertices {:?}); capped {} holes with {} faces (pass --keep-holes to leave them open)",
            args.mesh.display(),
            sr.holes.boundary_edges,
            first_boundary_edges(&input.mesh),
            sr.holes.holes,
            sr.holes.added_faces
        ));
    }
    ui.note(format!(
        "simplified {} -> {} faces (deviation: max {:.3} mm, mean {:.3} mm)",
        sr.input_faces,
        sr.output_faces,
        sr.deviation.map_or(0.0, |d| d.max_mm),
        sr.deviation.map_or(0.0, |d| d.mean_mm)
    ));

    let clusters = match (args.clusters, &saliency) {
        (Some(k), _) => k,
        (None, Some(_)) => 4.min(stocks.stocks.len()),
        (None, None) => 1,
    };
    if clusters == 0 {
        return Err(bad_input("--clusters 0: use at least 1"));
    }
    let mut page = PageSpec::new(args.page.0, args.page.1);
    page.margin_mm = args.margin_mm;
    let title = args
        .mesh
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let options = PapercraftOptions {
        clusters,
        scale: match (args.scale, args.height_mm) {
            (Some(s), _) => Scale::Factor(s),
            (None, Some(h)) => Scale::LongestSideMm(h),
            (None, None) => Scale::Factor(1.0),
        },
        page,
        tabs: TabOptions {
            mode: match args.tabs {
                TabsArg::One => TabMode::One,
                TabsArg::Both => TabMode::Both,
                TabsArg::None => TabMode::None,
            },
            height_mm: args.tab_height_mm,
            ..TabOptions::default()
        },
        title: title.clone(),
        ..PapercraftOptions::default()
    };
    let bar = ui.progress();
    let net = papercraft(
        &simplified.mesh,
        simplified.values.as_deref(),
        &stocks,
        &options,
        &bar,
    )
    .map_err(|e| bad_input(format!("{}: {e}", args.mesh.display())))?;

    let r = &net.report;
    if r.non_manifold_edges_split > 0 {
        ui.note(format!(
            "{}: {} edges have more than two faces (for example vertex pairs {:?} of simplified.obj); each was split into sheets of two faces by the angle around the edge; to choose yourself, remove the extra faces in a modeller",
            args.mesh.display(),
            r.non_manifold_edges_split,
            &r.non_manifold_edge_examples[..r.non_manifold_edge_examples.len().min(3)]
        ));
    }
    if r.free_edges > 0 {
        ui.note(format!(
            "{}: {} free edges stay open: cut, with no tab or number (for example vertex pairs {:?} of simplified.obj); drop --keep-holes to cap holes",
            args.mesh.display(),
            r.free_edges,
            &r.free_edge_examples[..r.free_edge_examples.len().min(3)]
        ));
    }
    let mut out = OutputDir::create(&args.out)?;
    let names = papersvg::page_file_names(&net.drawing);
    let svg_options = papersvg::SvgOptions::default();
    for (page, name) in net.drawing.pages.iter().zip(&names) {
        out.write(name, |w| {
            papersvg::write_page(w, page, &title, &svg_options)
        })?;
    }
    out.write("simplified.obj", |w| {
        meshio::write(
            w,
            meshio::Format::Obj,
            &simplified.mesh,
            &Default::default(),
        )
    })?;
    if args.net_json {
        let pieces = serde_json::to_vec(&net.pieces)?;
        out.write("net.json", |w| w.write_all(&pieces))?;
    }
    let report = serde_json::json!({
        "mesh": args.mesh.display().to_string(),
        "sha256": input.sha256,
        "units": input.units.symbol(),
        "saliency": args.saliency.as_ref().map(|p| p.display().to_string()),
        "stock_set": stocks.name,
        "simplify": simplified.report,
        "papercraft": net.report,
        "files": names,
    });
    let text = serde_json::to_string_pretty(&report)?;
    out.write("report.json", |w| {
        w.write_all(text.as_bytes())?;
        w.write_all(b"\n")
    })?;
    out.commit()?;
    let r = &net.report;
    let per_stock: Vec<String> = r
        .stocks
        .iter()
        .filter(|s| s.pages > 0)
        .map(|s| format!("{}: {} pages, {} islands", s.name, s.pages, s.islands))
        .collect();
    ui.note(format!(
        "{} faces in {} islands on {} pages ({}); {} cut edges, {} tabs; wrote {}",
        r.faces,
        r.islands,
        r.pages,
        per_stock.join("; "),
        r.cut_edges,
        r.tabs,
        args.out.display()
    ));
    Ok(())
}

fn first_boundary_edges(m: &mesh::Mesh) -> Vec<[u32; 2]> {
    let e = mesh::topology::Edges::build(&m.faces);
    (0..e.len())
        .filter(|&i| e.is_boundary(i) && !e.is_degenerate(i))
        .take(3)
        .map(|i| e.edges[i])
        .collect()
}
