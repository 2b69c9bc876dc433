//! `tactile papercraft MESH --model touch|grasp|PATH | --saliency FILE [--faces N] [--clusters K]
//! [--stocks FILE] [--page a4] [--scale S | --height-mm H] [--tabs one|both|none] -o DIR`
//!
//! Paper section 7.1: simplify, compute the saliency on the simplified mesh ("We compute the
//! saliency map for the simplified shape") or carry a precomputed one through simplification,
//! cluster it, unfold each cluster onto its own paper stock, write one SVG per page,
//! report.json and report.html (page thumbnails are the SVG pages themselves, inlined).

use crate::commands::render::{Up, frame_of};
use crate::errors::bad_input;
use crate::fsutil::OutputDir;
use crate::input::{Input, UnitsArg, load_mesh};
use crate::model_arg::{Saliency, SaliencyArgs, SaliencySource};
use crate::saliency_file::load_saliency;
use crate::ui::{Ui, counted};
use anyhow::{Context, Result};
use render::{Frame, Geometry, StyleOptions};
use report::{Block, Cell, Part, Section, SuggestionOptions, Table};
use simplify::{Simplified, SimplifyError, SimplifyOptions, Target, simplify_mesh};
use std::path::PathBuf;
use unfold::{
    PageSpec, Papercraft, PapercraftOptions, PieceKind, Scale, SearchOptions, StockSet, TabMode,
    TabOptions, papercraft,
};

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
    /// The saliency: --model (computed on the simplified mesh, as the paper does) or
    /// --saliency FILE (one value per vertex of MESH, carried through simplification).
    #[command(flatten)]
    pub saliency: SaliencyArgs,
    /// Simplify to at most this many faces (at least 4, at most the mesh's). Default: 500, or
    /// the mesh's own count when it has fewer.
    #[arg(long, value_name = "N")]
    pub faces: Option<usize>,
    /// Instead of a face count: simplify as far as an error of this many mm allows.
    #[arg(long, value_name = "MM", conflicts_with = "faces")]
    pub max_error_mm: Option<f64>,
    /// Saliency clusters, one paper stock each (default: 4, or the number of stocks if fewer;
    /// 1 cuts the whole model from one stock).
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
    /// Full glue-tab height, mm [default: 5]. Not with `--tabs none`.
    #[arg(long, value_name = "MM")]
    pub tab_height_mm: Option<f64>,
    /// The lowest glue tab allowed, mm [default: 1]: a tab that would shrink below it goes to the
    /// other side of its edge, or the island is cut to make room (short edges get steep, narrow
    /// flaps). Not with `--tabs none`.
    #[arg(long, value_name = "MM")]
    pub min_tab_mm: Option<f64>,
    /// Islands of at most this many faces are taken apart, branch by branch, and rejoined onto
    /// their neighbours [default: 100]. More usually gives fewer islands, for more time: 200 took
    /// the 17 shared test meshes (100 mm tall, one stock, 300 and 1,000 faces) from 328 to 271
    /// islands in all (none got more), at up to 1.5 times the time, though not every mesh gains
    /// (a generated ball at 600 faces went from 5 to 7: larger islands that then fit no page).
    /// 0 rejoins only whole islands. Not with `--tabs both`, whose nets are not rejoined.
    #[arg(long, value_name = "N")]
    pub rejoin_faces: Option<usize>,
    /// Leave holes in open meshes open (their edges become free cut edges) instead of capping them.
    #[arg(long)]
    pub keep_holes: bool,
    /// Also write net.json: every face and tab polygon on its page (for checks and other tools).
    #[arg(long)]
    pub net_json: bool,
    /// Which axis is up in report.html's pictures: auto (z for STL, y for OBJ, PLY and OFF), y
    /// or z.
    #[arg(long, value_enum, default_value = "auto")]
    pub up: Up,
    /// Output folder: SVG pages, report.json, report.html and simplified.obj.
    #[arg(short, long, value_name = "DIR")]
    pub out: PathBuf,
    #[command(flatten)]
    pub units: UnitsArg,
}

impl Args {
    /// `--tab-height-mm`, or the tabs' default.
    fn tab_height(&self) -> f64 {
        self.tab_height_mm
            .unwrap_or(TabOptions::default().height_mm)
    }
    /// `--min-tab-mm`, or the tabs' default.
    fn min_tab(&self) -> f64 {
        self.min_tab_mm
            .unwrap_or(TabOptions::default().min_height_mm)
    }
    /// `--rejoin-faces`, or the search's default.
    fn rejoin_faces(&self) -> usize {
        self.rejoin_faces
            .unwrap_or(SearchOptions::default().dissolve_faces)
    }
}

/// The simplification's deviation from the mesh as read (max, mean), mm; 0 when none was
/// measured.
fn deviation_mm(sr: &simplify::SimplifyReport) -> (f64, f64) {
    sr.deviation.map_or((0.0, 0.0), |d| (d.max_mm, d.mean_mm))
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    crate::fsutil::check_output_dir(&args.out)?;
    let source = args.saliency.source()?;
    let input = load_mesh(&args.mesh, args.units.units, ui)?;
    // A values file describes the input mesh: simplification carries it. A model runs on the
    // simplified mesh below.
    let carried = match &source {
        SaliencySource::File(p) => Some(load_saliency(p, input.mesh.positions.len())?),
        SaliencySource::Model(_) => None,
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
    // Tab sizes mean nothing without tabs: said, not ignored.
    if matches!(args.tabs, TabsArg::None) {
        for (given, flag) in [
            (args.tab_height_mm, "--tab-height-mm"),
            (args.min_tab_mm, "--min-tab-mm"),
        ] {
            if given.is_some() {
                return Err(bad_input(format!(
                    "{flag} with --tabs none: a net without tabs has no tab size; leave {flag} out, or ask for tabs with --tabs one or --tabs both"
                )));
            }
        }
    }
    if matches!(args.tabs, TabsArg::Both) && args.rejoin_faces.is_some() {
        return Err(bad_input(
            "--rejoin-faces with --tabs both: nets with tabs on both sides of every cut are not rejoined; leave --rejoin-faces out, or use --tabs one or --tabs none",
        ));
    }
    let tab_height_mm = args.tab_height();
    let min_tab_mm = args.min_tab();
    if !(tab_height_mm > 0.0 && tab_height_mm.is_finite()) {
        return Err(bad_input("--tab-height-mm: give a positive number of mm"));
    }
    if !(min_tab_mm >= 0.0 && min_tab_mm.is_finite()) {
        return Err(bad_input("--min-tab-mm: give a number of mm, 0 or more"));
    }
    if min_tab_mm > tab_height_mm {
        return Err(bad_input(format!(
            "--min-tab-mm {min_tab_mm} is above --tab-height-mm {tab_height_mm}: the lowest tab allowed cannot be taller than a full tab; lower it or raise --tab-height-mm"
        )));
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
    let simplified = match simplify_mesh(&input.mesh, carried.as_deref(), &sopts) {
        Err(SimplifyError::MoreThanInput { available, .. })
            if args.faces.is_none() && args.max_error_mm.is_none() =>
        {
            // Fewer faces than the default target: keep them all (the user asked for no count,
            // so a mesh too small for a paper model is its own error, not "asked for 3").
            if available < simplify::MIN_FACES {
                return Err(bad_input(format!(
                    "{}: the mesh has only {available} faces after repair{}; a closed paper model needs at least {}",
                    args.mesh.display(),
                    if args.keep_holes { " (with --keep-holes: drop it to cap holes)" } else { "" },
                    simplify::MIN_FACES
                )));
            }
            sopts.target = Target::Faces(available);
            simplify_mesh(&input.mesh, carried.as_deref(), &sopts)
        }
        r => r,
    }
    .map_err(|e| bad_input(format!("{}: {e}", args.mesh.display())))?;
    let sr = &simplified.report;
    if sr.holes.holes > 0 {
        ui.note(format!(
            "{}: the mesh is open ({}, for example vertices {:?}); capped {} with {} (pass --keep-holes to leave them open)",
            args.mesh.display(),
            counted(sr.holes.boundary_edges, "boundary edge"),
            first_boundary_edges(&input.mesh),
            counted(sr.holes.holes, "hole"),
            counted(sr.holes.added_faces, "face")
        ));
    }
    // Faces reach the decimation repaired and capped; when it removed none, say so rather
    // than "simplified 4 -> 8".
    if sr.output_faces < sr.repaired_faces + sr.holes.added_faces {
        let (max, mean) = deviation_mm(sr);
        ui.note(format!(
            "simplified {} -> {} faces (deviation on the mesh as read: max {max:.3} mm, mean {mean:.3} mm)",
            sr.input_faces, sr.output_faces
        ));
    } else {
        ui.note(format!(
            "not simplified: all {} faces kept",
            sr.output_faces
        ));
    }

    let sal = match &source {
        SaliencySource::Model(_) => source.compute(&simplified.mesh, &args.mesh, ui)?,
        SaliencySource::File(_) => Saliency {
            values: simplified
                .values
                .clone()
                .expect("simplification carries the values it is given"),
            confidence: None,
            info: source.info(),
        },
    };
    let clusters = args.clusters.unwrap_or(4.min(stocks.stocks.len()));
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
            height_mm: tab_height_mm,
            min_height_mm: min_tab_mm,
            ..TabOptions::default()
        },
        title: title.clone(),
        search: SearchOptions {
            dissolve_faces: args.rejoin_faces(),
            ..SearchOptions::default()
        },
        ..PapercraftOptions::default()
    };
    let bar = ui.progress();
    let net = papercraft(&simplified.mesh, Some(&sal.values), &stocks, &options, &bar)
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
            "{}: {} free edges stay open: cut, with no tab or number (for example vertex pairs {:?} of simplified.obj); {}",
            args.mesh.display(),
            r.free_edges,
            &r.free_edge_examples[..r.free_edge_examples.len().min(3)],
            if args.keep_holes {
                "drop --keep-holes to cap holes"
            } else {
                "they are rims of the sheets split off edges with more than two faces: remove the extra faces in a modeller to close them"
            }
        ));
    }
    let names = papersvg::page_file_names(&net.drawing);
    let svg_options = papersvg::SvgOptions::default();
    let svgs = papersvg::write_pages(&net.drawing.pages, &title, &svg_options);
    let frame = frame_of(args.up, &input);
    let doc = html_report(
        &args,
        &input,
        &simplified,
        &sal,
        &stocks,
        &net,
        &options,
        &names,
        &svgs,
        matches!(source, SaliencySource::Model(_)),
        frame,
    )?;
    let mut out = OutputDir::create(&args.out)?;
    for (bytes, name) in svgs.iter().zip(&names) {
        out.write(name, |w| w.write_all(bytes))?;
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
        "saliency": crate::commands::print::saliency_json(&sal, source.modality()),
        "saliency_on": match &source {
            SaliencySource::Model(_) => "simplified mesh",
            SaliencySource::File(_) => "input mesh, carried through simplification",
        },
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
    out.write("report.html", |w| report::write_html(w, &doc))?;
    out.commit()?;
    let r = &net.report;
    let per_stock: Vec<String> = r
        .stocks
        .iter()
        .filter(|s| s.pages > 0)
        .map(|s| {
            format!(
                "{}: {}, {}",
                s.name,
                counted(s.pages, "page"),
                counted(s.islands, "island")
            )
        })
        .collect();
    ui.note(format!(
        "{} faces in {} on {} ({}); {}, {}; wrote {}",
        r.faces,
        counted(r.islands, "island"),
        counted(r.pages, "page"),
        per_stock.join("; "),
        counted(r.cut_edges, "cut edge"),
        counted(r.tabs, "tab"),
        args.out.display()
    ));
    let median = r.median_edge_mm;
    if median < SMALLEST_HANDY_EDGE_MM {
        ui.note(format!(
            "edges are {} mm long on paper (the median): too small to cut, fold and number by hand; make the model larger (--height-mm, --scale) or use fewer faces (--faces)",
            if median >= 0.01 {
                format!("{median:.2}")
            } else {
                format!("{median:.1e}")
            }
        ));
    }
    if r.edges_without_tab > 0 {
        ui.note(format!(
            "{} cut edges have no tab: not even a single face left room for a tab of {} mm (--min-tab-mm) on either side; glue them edge to edge with tape, or give a larger --scale or a lower --min-tab-mm",
            r.edges_without_tab,
            args.min_tab()
        ));
    }
    Ok(())
}

/// Below this median edge length on paper (mm) the note says the net is too small to build by
/// hand (at 5,000 faces on a 100 mm model edges are about 2 mm, which builders already find
/// fiddly; see ../shared/docs/papercraft-peer.md).
const SMALLEST_HANDY_EDGE_MM: f64 = 1.5;

/// `#rrggbb` as sRGB bytes (grey when it is not one).
fn parse_hex(c: &str) -> [u8; 3] {
    let h = c.trim_start_matches('#');
    let byte = |i: usize| h.get(i..i + 2).and_then(|b| u8::from_str_radix(b, 16).ok());
    match (h.len(), byte(0), byte(2), byte(4)) {
        (6, Some(r), Some(g), Some(b)) => [r, g, b],
        _ => [200, 200, 200],
    }
}

/// report.html: the pages (the SVG pages themselves as thumbnails), paper per stock (sheets,
/// area, mass), the saliency of the simplified mesh and the stock of every face, the histogram,
/// the confidence map, the model and the settings.
#[allow(clippy::too_many_arguments)]
fn html_report(
    args: &Args,
    input: &Input,
    simplified: &Simplified,
    sal: &Saliency,
    stocks: &StockSet,
    net: &Papercraft,
    options: &PapercraftOptions,
    names: &[String],
    svgs: &[Vec<u8>],
    on_simplified: bool,
    frame: Frame,
) -> Result<report::Report> {
    let mesh = &simplified.mesh;
    let r = &net.report;
    let defaults = SuggestionOptions::default();
    let figure = render::FigureOptions {
        frame,
        ..defaults.figure.clone()
    };
    let geometry = Geometry::new(mesh, figure.crease_deg);
    let modality = sal.info.modality.clone();
    let name = args
        .mesh
        .file_name()
        .map_or("mesh".into(), |s| s.to_string_lossy().into_owned());
    let sheet_mm2 = r.page_width_mm * r.page_height_mm;

    let mut doc = report::Report::new(format!("Papercraft: {name}"));
    doc.subtitle = Some(format!(
        "{} saliency, {} faces in {} on {} of {}",
        modality.as_deref().unwrap_or("tactile"),
        r.faces,
        counted(r.islands, "island"),
        counted(r.pages, "page"),
        counted(r.stocks.iter().filter(|s| s.pages > 0).count(), "stock")
    ));
    doc.footer = Some(format!(
        "Written by tactile {} beside the SVG pages (Tactile Mesh Saliency, Lau et al., SIGGRAPH 2016, section 7.1). Self-contained: nothing in this file is loaded from elsewhere.",
        env!("CARGO_PKG_VERSION")
    ));

    // Summary.
    let total_sheets: f64 = r.stocks.iter().map(|s| s.pages as f64 * sheet_mm2).sum();
    let total_mass: f64 = r
        .stocks
        .iter()
        .map(|s| s.pages as f64 * sheet_mm2 * 1e-6 * s.grammage_gsm)
        .sum();
    let sr = &simplified.report;
    doc.push(
        Section::new("Summary")
            .with(Block::Paragraph(format!(
                "Print each SVG page at 100% on its stock, cut the solid lines, fold mountain folds (dash-dot) away from you and valley folds (dashed) towards you, and glue each tab under the edge with the same number. The more likely a region is {} the sturdier its paper (paper section 7.1).",
                match modality.as_deref() {
                    Some("grasp") => "grasped,",
                    Some("press") => "pressed,",
                    Some("touch") => "touched,",
                    _ => "handled,",
                }
            )))
            .with(Block::KeyValues(vec![
                ("mesh".into(), name.clone()),
                ("mesh SHA-256".into(), input.sha256.clone()),
                (
                    "simplified".into(),
                    {
                        // Measured on the mesh as read; the paper model is that times the
                        // scale, which is what a builder compares with the paper.
                        let (max, mean) = deviation_mm(sr);
                        format!(
                            "{} to {} faces (deviation: max {max:.3} mm, mean {mean:.3} mm on the mesh as read; max {:.3} mm, mean {:.3} mm on paper at scale {:.4})",
                            sr.input_faces,
                            sr.output_faces,
                            max * r.scale,
                            mean * r.scale,
                            r.scale
                        )
                    },
                ),
                (
                    "saliency".into(),
                    crate::model_arg::SaliencySource::describe(&sal.info),
                ),
                (
                    "saliency computed on".into(),
                    if on_simplified {
                        format!("the simplified mesh ({} vertices)", mesh.positions.len())
                    } else {
                        "the input mesh, carried through simplification".into()
                    },
                ),
                ("stock set".into(), stocks.name.clone()),
                (
                    "net".into(),
                    format!(
                        "{}, {}, {}, {}, {}",
                        counted(r.islands, "island"),
                        counted(r.pages, "page"),
                        counted(r.cut_edges, "cut edge"),
                        counted(r.tabs, "tab"),
                        counted(r.folds, "fold")
                    ),
                ),
                (
                    "scale".into(),
                    format!("{:.4} paper mm per model mm", r.scale),
                ),
                (
                    "page".into(),
                    format!(
                        "{} x {} mm, margin {} mm",
                        r.page_width_mm, r.page_height_mm, r.margin_mm
                    ),
                ),
                (
                    "paper".into(),
                    format!(
                        "{:.3} m² of sheets, {:.1} g",
                        total_sheets * 1e-6,
                        total_mass
                    ),
                ),
            ])),
    );

    // Pages: each SVG page as its own thumbnail.
    let mut page_faces = vec![0usize; svgs.len()];
    let mut page_area = vec![0.0f64; svgs.len()];
    let mut page_islands: Vec<std::collections::BTreeSet<usize>> =
        vec![Default::default(); svgs.len()];
    for p in &net.pieces {
        if matches!(p.kind, PieceKind::Face(_)) {
            page_faces[p.page] += 1;
        }
        page_islands[p.page].insert(p.island);
        let poly = &p.polygon;
        let mut a = 0.0;
        for i in 0..poly.len() {
            let (u, v) = (poly[i], poly[(i + 1) % poly.len()]);
            a += u[0] * v[1] - v[0] * u[1];
        }
        page_area[p.page] += 0.5 * a.abs();
    }
    let cards = net
        .drawing
        .pages
        .iter()
        .enumerate()
        .map(|(i, page)| Part {
            title: format!("{}: page {} of {}", page.stock_name, page.number, page.of),
            thumbnail: Some(report::Embedded {
                mime: report::Mime::Svg,
                bytes: svgs[i].clone(),
                alt: format!("page {} ({})", i + 1, names[i]),
            }),
            fields: vec![
                ("stock".into(), page.stock_name.clone()),
                ("islands".into(), page_islands[i].len().to_string()),
                ("faces".into(), page_faces[i].to_string()),
                (
                    "paper cut".into(),
                    format!(
                        "{:.0} cm² ({:.0}% of the sheet)",
                        page_area[i] / 100.0,
                        100.0 * page_area[i] / sheet_mm2
                    ),
                ),
            ],
            file: Some(names[i].clone()),
        })
        .collect();
    doc.push(Section::new("Pages").with(Block::Parts(cards)));

    // Paper per stock.
    let rows = r
        .stocks
        .iter()
        .zip(&stocks.stocks)
        .map(|(s, st)| {
            let sheets = s.pages as f64 * sheet_mm2;
            vec![
                Cell::Swatch {
                    color: parse_hex(&st.color),
                    label: s.name.clone(),
                },
                Cell::number(s.grammage_gsm, 0, "g/m²"),
                Cell::text(if s.clusters.is_empty() {
                    "-".to_string()
                } else {
                    s.clusters
                        .iter()
                        .map(|c| (c + 1).to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                }),
                Cell::number(s.faces as f64, 0, ""),
                Cell::number(s.islands as f64, 0, ""),
                Cell::number(s.pages as f64, 0, ""),
                Cell::number(s.face_area_mm2 / 100.0, 0, "cm²"),
                Cell::number(s.tab_area_mm2 / 100.0, 0, "cm²"),
                Cell::number(
                    (s.face_area_mm2 + s.tab_area_mm2) * 1e-6 * s.grammage_gsm,
                    1,
                    "g",
                ),
                Cell::number(sheets * 1e-6 * s.grammage_gsm, 1, "g"),
            ]
        })
        .collect();
    doc.push(
        Section::new("Paper stocks").with(Block::Table(Table {
            columns: [
                "stock",
                "grammage",
                "clusters",
                "faces",
                "islands",
                "pages",
                "faces area",
                "tabs area",
                "model mass",
                "sheets mass",
            ]
            .map(String::from)
            .to_vec(),
            rows,
            caption: Some(format!(
                "Flimsiest first; clusters are numbered from the least salient (1), and the most salient cluster gets the sturdiest stock. Model mass is the paper of its faces and tabs; sheets mass is the whole {} x {} mm sheets used.",
                r.page_width_mm, r.page_height_mm
            )),
        })),
    );

    // Saliency of the simplified mesh, and the stock of every face.
    let style = StyleOptions {
        clusters: r.clusters,
        islands: Some(options.cluster_islands),
        value_label: report::value_label(modality.as_deref()),
        ..StyleOptions::default()
    };
    let rerr = |e: report::ReportError| bad_input(format!("{}: {e}", args.mesh.display()));
    let mut sal_section =
        report::saliency_section(mesh, &geometry, &sal.values, &style, &figure, None)
            .map_err(rerr)?;
    // Faces drawn flat in their stock's colour: each face its own three corners.
    let mut faceted = mesh::Mesh {
        positions: Vec::with_capacity(3 * mesh.faces.len()),
        faces: Vec::with_capacity(mesh.faces.len()),
        parts: None,
    };
    let mut colors = Vec::with_capacity(3 * mesh.faces.len());
    for (f, face) in mesh.faces.iter().enumerate() {
        let base = faceted.positions.len() as u32;
        faceted
            .positions
            .extend(face.iter().map(|&v| mesh.positions[v as usize]));
        faceted.faces.push([base, base + 1, base + 2]);
        let c = render::color::linear_rgb(parse_hex(&stocks.stocks[net.face_stock[f]].color));
        colors.extend([c; 3]);
    }
    let mut surface = render::Surface::uniform(faceted.positions.len(), [0; 3], 0.15, 30.0);
    surface.color = render::surface::ColorSource::Vertex(colors);
    let legend = render::Legend::Swatches {
        title: "paper stocks".into(),
        entries: r
            .stocks
            .iter()
            .zip(&stocks.stocks)
            .rev()
            .filter(|(s, _)| s.faces > 0)
            .map(|(s, st)| (parse_hex(&st.color), s.name.clone()))
            .collect(),
    };
    let edged = render::FigureOptions {
        view: render::ViewOptions {
            edges: render::Edges {
                wireframe: true,
                ..render::Edges::default()
            },
            ..figure.view.clone()
        },
        ..figure.clone()
    };
    let img = render::render_figure(
        &Geometry::new(&faceted, 0.0),
        &surface,
        Some(&legend),
        &edged,
    );
    sal_section
        .blocks
        .push(Block::Figures(vec![report::png_figure(
            &img,
            "The paper stock of every face (edges drawn)".into(),
        )]));
    doc.push(sal_section);
    doc.push(report::histogram_section(
        &sal.values,
        defaults.histogram_bins,
        style.colormap,
    ));
    let mut conf = report::confidence_section(mesh, &geometry, sal.confidence.as_deref(), &figure)
        .map_err(rerr)?;
    if sal.confidence.is_none() {
        conf.blocks = vec![Block::Note(
            "No confidence values: precomputed saliency is carried through simplification without its confidence. Pass --model to compute both on the simplified mesh.".into(),
        )];
    }
    doc.push(conf);
    doc.push(report::model_section(&sal.info));
    doc.push(Section::new("Settings").with(Block::KeyValues(vec![
        ("clusters".into(), r.clusters.to_string()),
        (
            "simplification".into(),
            match (args.faces, args.max_error_mm) {
                (_, Some(e)) => format!("as far as an error of {e} mm allows"),
                (Some(f), None) => format!("to {f} faces"),
                (None, None) => "to 500 faces (the default), or the mesh's own count".into(),
            },
        ),
        (
            "tabs".into(),
            {
                let sizes = format!(
                    "{} mm high, at least {} mm",
                    args.tab_height(),
                    args.min_tab()
                );
                match args.tabs {
                    TabsArg::One => format!("one per cut edge, {sizes}"),
                    TabsArg::Both => format!("on both sides of each cut edge, {sizes}"),
                    TabsArg::None => "none".into(),
                }
            },
        ),
        (
            "rejoining".into(),
            match (args.tabs, args.rejoin_faces()) {
                (TabsArg::Both, _) => "none (tabs on both sides)".into(),
                (_, 0) => "whole islands only".into(),
                (_, n) => format!("islands of up to {n} faces, branch by branch"),
            },
        ),
        (
            "holes".into(),
            if args.keep_holes { "kept open" } else { "capped" }.into(),
        ),
        ("page".into(), format!("{} x {} mm", r.page_width_mm, r.page_height_mm)),
        ("margin".into(), format!("{} mm", r.margin_mm)),
        ("scale".into(), format!("{:.4}", r.scale)),
        (
            "stocks file".into(),
            args.stocks
                .as_ref()
                .map_or("built-in profiles/paper/default.toml".into(), |p| p.display().to_string()),
        ),
        ("colour map".into(), style.colormap.name().into()),
        (
            "picture up axis".into(),
            if frame == Frame::Z_UP { "+Z" } else { "+Y" }.into(),
        ),
    ])));
    Ok(doc)
}

fn first_boundary_edges(m: &mesh::Mesh) -> Vec<[u32; 2]> {
    let e = mesh::topology::Edges::build(&m.faces);
    (0..e.len())
        .filter(|&i| e.is_boundary(i) && !e.is_degenerate(i))
        .take(3)
        .map(|i| e.edges[i])
        .collect()
}
