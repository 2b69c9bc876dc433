//! The papercraft pipeline (paper section 7.1): per-vertex saliency into clusters, clusters into
//! paper stocks, and the mesh into islands, tabs, labels and pages.
//!
//! [`papercraft`] takes a mesh that is already coarse (see the `simplify` crate: papercraft wants
//! hundreds of faces) and optional per-vertex saliency on it, and returns the [`Drawing`], the
//! placed pieces (faces and tabs on their pages, for checks and other writers) and a report.
//! Without saliency, or with one cluster, everything is cut from one stock.

use crate::drawing::{Drawing, Page, Polyline, Role, Text};
use crate::flatten::place_face;
use crate::geom::Rigid;
use crate::gluing::{NONE, glue};
use crate::islands::{IslandOptions, grow_islands};
use crate::labels::{
    LabelSpace, SideLabel, along_side, disc_radius, edge_number_text, incircle, island_id,
    number_box, place_along_side, size_in_circle,
};
use crate::layout::{PageSpec, best_orientation, layout};
use crate::outline::cut_loops;
use crate::overlap::FastMap as HashMap;
use crate::split::{balanced_fold, cut_fold, fold_path};
use crate::stocks::{StockError, StockSet, assign_stocks};
use crate::tabs::{FaceGrids, Tab, TabMode, TabOptions, place_tabs_reusing};
use crate::weights::WeightOptions;
use glam::{DVec2, DVec3};
use mesh::Mesh;
use progress::Progress;
use rayon::prelude::*;

/// How model millimetres become paper millimetres.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub enum Scale {
    /// Paper mm per model mm (1 = real size).
    Factor(f64),
    /// The model's longest bounding-box side becomes this many mm on paper.
    LongestSideMm(f64),
}

/// Settings for [`papercraft`].
#[derive(Clone, Debug)]
pub struct PapercraftOptions {
    /// Saliency clusters, one stock each (at most the number of stocks). Default 4.
    pub clusters: usize,
    /// Clean-up of small cluster regions before unfolding (default: regions under 2% of the
    /// surface join a neighbour: tiny patches of another stock are fiddly to build).
    pub cluster_islands: cluster::IslandOptions,
    pub scale: Scale,
    pub page: PageSpec,
    pub tabs: TabOptions,
    pub weights: WeightOptions,
    /// Overlap tolerance, paper mm. Default 1e-7.
    pub eps_mm: f64,
    /// Largest and smallest edge-number size, mm. Defaults 3 and 1.2.
    pub number_mm: f64,
    pub min_number_mm: f64,
    /// Largest island-id size, mm. Default 8.
    pub island_id_mm: f64,
    /// Shown in every legend (for example the model's file name).
    pub title: String,
    /// How the islands are found (see [`SearchOptions`]).
    pub search: SearchOptions,
}

/// How hard the unfolder works at few islands: the forest of [`crate::islands`], then the
/// joins of [`crate::merge`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SearchOptions {
    /// Islands with at most this many joinable edges left have them tried first. Default 4.
    pub urgent_options: usize,
    /// Edge weight noise and its seed (restarts with other forests). Defaults 0 and 0.
    pub jitter: f64,
    pub seed: u64,
    /// The narrowest slit a join of the forest may leave at a vertex, degrees. Default 20.
    pub min_slit_deg: f64,
    /// Cut edges whose two copies meet within this distance are closed (paper continues across),
    /// mm. Default 0.1 (about one sheet's thickness).
    pub close_mm: f64,
    /// Passes of whole-island joins. Default 4.
    pub merge_passes: usize,
    /// Islands of at most this many faces are dissolved onto their neighbours branch by branch,
    /// in this many rounds, moving at most `branch_faces` faces at once. Defaults 100, 2 and 20.
    pub dissolve_faces: usize,
    pub dissolve_rounds: usize,
    pub branch_faces: usize,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            urgent_options: 4,
            jitter: 0.0,
            seed: 0,
            min_slit_deg: 20.0,
            close_mm: 0.1,
            merge_passes: 4,
            dissolve_faces: 100,
            dissolve_rounds: 2,
            branch_faces: 20,
        }
    }
}

impl Default for PapercraftOptions {
    fn default() -> Self {
        PapercraftOptions {
            clusters: 4,
            cluster_islands: cluster::IslandOptions {
                min_area: cluster::MinArea::Fraction(0.02),
                max_rounds: 64,
            },
            scale: Scale::Factor(1.0),
            page: PageSpec::a4(),
            tabs: TabOptions::default(),
            weights: WeightOptions::default(),
            eps_mm: 1e-7,
            number_mm: 3.0,
            min_number_mm: 1.2,
            island_id_mm: 8.0,
            title: String::new(),
            search: SearchOptions::default(),
        }
    }
}

/// Why a net could not be made; each message says how to fix the input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PapercraftError {
    #[error("{values} saliency values for {vertices} vertices: give one value per vertex")]
    SaliencyLength { values: usize, vertices: usize },
    #[error("saliency value {index} is not a finite number")]
    SaliencyNotFinite { index: usize },
    #[error("the scale must be a positive number, not {0}")]
    BadScale(f64),
    #[error(
        "the page is too small: at scale {} the largest face needs {} x {} mm{}, but the printable area is {avail_w:.1} x {avail_h:.1} mm; use --scale {} or less (or a larger page, smaller margins{})",
        significant_3(*scale),
        mm_1(*need_w),
        mm_1(*need_h),
        if *tabs { " with its tabs" } else { "" },
        significant_3(*fit),
        if *tabs { " or tabs" } else { "" }
    )]
    PageTooSmall {
        scale: f64,
        /// Whether the need counts glue tabs.
        tabs: bool,
        need_w: f64,
        need_h: f64,
        avail_w: f64,
        avail_h: f64,
        fit: f64,
    },
    #[error("the page leaves no printable area: margins and legend are larger than the page")]
    NoPrintableArea,
    #[error(
        "glue tabs {} mm high leave no room on the printable area ({width:.1} x {height:.1} mm): a face needs a tab's height on every side; use tabs under {} mm (--tab-height-mm), --tabs none, or a larger page",
        significant_3(*tab_mm),
        significant_3(round_down_3(0.5 * width.min(*height) * 0.999))
    )]
    TabsTooTall {
        tab_mm: f64,
        /// The printable area, mm.
        width: f64,
        height: f64,
    },
    #[error("{0}")]
    Cluster(#[from] cluster::ClusterError),
    #[error("{0}")]
    Stocks(#[from] StockError),
}

/// What a placed piece is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PieceKind {
    /// A face of the mesh.
    Face(u32),
    /// A glue tab on a face side (half-edge `3 * face + corner`).
    Tab(u32),
}

/// A face or tab on its page, in drawing coordinates (mm, y down).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Piece {
    pub page: usize,
    pub island: usize,
    pub kind: PieceKind,
    pub polygon: Vec<[f64; 2]>,
}

/// Per-stock figures.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StockReport {
    pub name: String,
    pub grammage_gsm: f64,
    /// The saliency clusters cut from it (0 = least salient).
    pub clusters: Vec<u32>,
    pub faces: usize,
    pub islands: usize,
    pub pages: usize,
    /// Paper covered by faces and by tabs, mm².
    pub face_area_mm2: f64,
    pub tab_area_mm2: f64,
}

/// What [`papercraft`] made.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PapercraftReport {
    pub faces: usize,
    pub vertices: usize,
    pub islands: usize,
    pub pages: usize,
    pub tabs: usize,
    pub tab_mode: TabMode,
    pub cut_edges: usize,
    pub folds: usize,
    /// Folds flatter than 0.5 degrees (writers hide them).
    pub flat_folds: usize,
    /// Edges with one face (free edges: cut, no tab, no number).
    pub free_edges: usize,
    pub non_manifold_edges_split: usize,
    /// Some of them, as vertex pairs of the (simplified) mesh.
    pub non_manifold_edge_examples: Vec<[u32; 2]>,
    /// Some free edges (vertex pairs), when the mesh is open.
    pub free_edge_examples: Vec<[u32; 2]>,
    pub clusters: usize,
    /// Upper saliency bound of each cluster.
    pub cluster_ranges: Vec<[f64; 2]>,
    pub scale: f64,
    pub page_width_mm: f64,
    pub page_height_mm: f64,
    pub margin_mm: f64,
    /// Islands cut because a tab had no room, or because they were larger than a page.
    pub splits_for_tabs: usize,
    pub splits_for_pages: usize,
    /// Joins of the spanning forest: made, and refused by each rule; seams closed.
    pub joins: crate::islands::JoinStats,
    /// Islands joined after the tabs were placed ([`crate::merge`]).
    pub merges: crate::merge::MergeStats,
    /// Cut edges left without a tab because no island cut could make room (0 unless a face is
    /// degenerate).
    pub edges_without_tab: usize,
    /// The median length of the face sides on paper, mm (every side of every face counted):
    /// under about 1.5 mm a net is too small to cut, fold and number by hand.
    pub median_edge_mm: f64,
    /// The smallest tab height and edge-number size used, mm.
    pub smallest_tab_mm: Option<f64>,
    pub smallest_number_mm: Option<f64>,
    /// Pairs of pieces found overlapping by the unfolder's own final check (always 0 unless a
    /// bug).
    pub overlaps: usize,
    pub stocks: Vec<StockReport>,
}

/// The result of [`papercraft`].
#[derive(Clone, Debug)]
pub struct Papercraft {
    pub drawing: Drawing,
    pub pieces: Vec<Piece>,
    pub report: PapercraftReport,
    /// The cluster and stock of every face.
    pub face_cluster: Vec<u32>,
    pub face_stock: Vec<usize>,
    /// For every cut edge (lower half-edge), its number.
    pub edge_numbers: Vec<(u32, usize)>,
    /// Wall-clock milliseconds from the start to the end of each stage (clusters, islands, tabs,
    /// merge, layout, drawing, legends, check), for benchmarks; not part of the report, which
    /// stays the same from run to run.
    pub stage_ms: Vec<(&'static str, f64)>,
}

/// An edge number waiting for its place: the text it fills, the face (index in its island) or
/// tab it sits in, and its side (from `o` along `u`, `len` mm).
struct NumberRequest {
    text: usize,
    face: Option<usize>,
    poly: [DVec2; 4],
    corners: usize,
    o: DVec2,
    u: DVec2,
    len: f64,
    chars: usize,
    max: f64,
}

impl NumberRequest {
    fn side(&self, min: f64) -> SideLabel<'_> {
        SideLabel {
            poly: &self.poly[..self.corners],
            o: self.o,
            u: self.u,
            length: self.len,
            chars: self.chars,
            max: self.max,
            min,
        }
    }
}

/// Each face's cluster, the number of clusters, and each cluster's saliency range.
type FaceClusters = (Vec<u32>, usize, Vec<[f64; 2]>);

fn face_clusters(
    mesh: &Mesh,
    saliency: Option<&[f32]>,
    options: &PapercraftOptions,
) -> Result<FaceClusters, PapercraftError> {
    let Some(s) = saliency.filter(|_| options.clusters > 1) else {
        let range = saliency
            .map(|s| {
                s.iter().fold([f64::INFINITY, f64::NEG_INFINITY], |r, &x| {
                    [r[0].min(x as f64), r[1].max(x as f64)]
                })
            })
            .unwrap_or([0.0, 0.0]);
        return Ok((vec![0; mesh.faces.len()], 1, vec![range]));
    };
    let values: Vec<f64> = s.iter().map(|&x| x as f64).collect();
    let areas = mesh::normals::vertex_areas(mesh);
    let c = cluster::ckmeans(&values, Some(&areas), options.clusters)?;
    let mut labels = c.labels.clone();
    cluster::merge_small_islands(mesh, &mut labels, &options.cluster_islands);
    Ok((
        cluster::face_labels(&mesh.faces, &labels),
        c.k(),
        c.ranges.clone(),
    ))
}

/// `x` rounded down to three significant digits (a scale that still fits), 0 for none. The
/// step is applied as an exact power of ten (dividing by 10^k rather than multiplying by
/// 10^-k, which is inexact), so the result prints as its three digits: 0.238, not
/// 0.23800000000000002.
fn round_down_3(x: f64) -> f64 {
    if !(x > 0.0 && x.is_finite()) {
        return 0.0;
    }
    let k = 2 - x.log10().floor() as i32;
    if k >= 0 {
        let s = 10f64.powi(k);
        (x * s).floor() / s
    } else {
        let d = 10f64.powi(-k);
        (x / d).floor() * d
    }
}

/// A length in mm to one decimal, in exponent form from a million mm up (a scale of 1e30 made
/// faces "36906642647305340844705207812096.0 mm" wide).
fn mm_1(x: f64) -> String {
    if x.abs() >= 1e6 && x.is_finite() {
        format!("{x:.2e}")
    } else {
        format!("{x:.1}")
    }
}

/// `x` to three significant digits, for messages (in exponent form outside 1e-4 to 1e6).
fn significant_3(x: f64) -> String {
    if x > 0.0 && x.is_finite() && !(1e-4..1e6).contains(&x) {
        format!("{x:.2e}")
    } else if x > 0.0 && x.is_finite() {
        let decimals = (2.0 - x.log10().floor()).max(0.0) as usize;
        without_trailing_zeros(format!("{x:.decimals$}"))
    } else {
        format!("{x}")
    }
}

/// A scale factor with up to four decimals and no trailing zeros.
fn trim_number(x: f64) -> String {
    without_trailing_zeros(format!("{x:.4}"))
}

/// A fixed-decimals number without the zeros (and point) that end its decimals.
fn without_trailing_zeros(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The median of `values` (the upper one of an even count), 0 for none.
fn median(values: &[f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let mut v = values.to_vec();
    let mid = v.len() / 2;
    *v.select_nth_unstable_by(mid, f64::total_cmp).1
}

fn to_page(p: DVec2, page: &PageSpec) -> [f64; 2] {
    [p.x, page.height_mm - p.y]
}

fn page_angle(dir: DVec2) -> f64 {
    (-dir.y).atan2(dir.x).to_degrees()
}

fn polygon_area(p: &[DVec2]) -> f64 {
    let mut a = 0.0;
    for i in 0..p.len() {
        a += p[i].perp_dot(p[(i + 1) % p.len()]);
    }
    0.5 * a.abs()
}

/// Makes the net; see the module docs.
pub fn papercraft(
    mesh: &Mesh,
    saliency: Option<&[f32]>,
    stocks: &StockSet,
    options: &PapercraftOptions,
    progress: &dyn Progress,
) -> Result<Papercraft, PapercraftError> {
    if let Some(s) = saliency {
        if s.len() != mesh.positions.len() {
            return Err(PapercraftError::SaliencyLength {
                values: s.len(),
                vertices: mesh.positions.len(),
            });
        }
        if let Some(index) = s.iter().position(|x| !x.is_finite()) {
            return Err(PapercraftError::SaliencyNotFinite { index });
        }
    }
    let bounds = mesh::bounding_box(&mesh.positions);
    let scale = match options.scale {
        Scale::Factor(f) => f,
        Scale::LongestSideMm(l) => l / bounds.size().max_element().max(f32::MIN_POSITIVE) as f64,
    };
    if !(scale > 0.0 && scale.is_finite()) {
        return Err(PapercraftError::BadScale(scale));
    }
    let page = options.page;
    let (pw, ph) = page.printable();
    if pw <= 0.0 || ph <= 0.0 {
        return Err(PapercraftError::NoPrintableArea);
    }
    progress.start("papercraft", 6);
    let clock = std::time::Instant::now();
    // Milliseconds since the start at the end of each stage.
    let mut stage_ms: Vec<(&'static str, f64)> = Vec::with_capacity(8);
    let pos: Vec<DVec3> = mesh
        .positions
        .iter()
        .map(|p| p.as_dvec3() * scale)
        .collect();
    let faces = &mesh.faces;

    // Clusters and stocks.
    let (face_cluster, k, cluster_ranges) = face_clusters(mesh, saliency, options)?;
    let cluster_stock = assign_stocks(k, stocks.stocks.len())?;
    let face_stock: Vec<usize> = face_cluster
        .iter()
        .map(|&c| cluster_stock[c as usize])
        .collect();
    progress.advance(1);
    stage_ms.push(("clusters", clock.elapsed().as_secs_f64() * 1e3));

    // The page must hold every single face with its tabs.
    let tab_h = if options.tabs.mode == TabMode::None {
        0.0
    } else {
        options.tabs.height_mm
    };
    let (avail_w, avail_h) = (pw - 2.0 * tab_h, ph - 2.0 * tab_h);
    if avail_w <= 0.0 || avail_h <= 0.0 {
        return Err(PapercraftError::TabsTooTall {
            tab_mm: tab_h,
            width: pw,
            height: ph,
        });
    }
    // Each face's best fit (in parallel), then the worst of them in face order.
    let fits: Vec<Option<(f64, f64, f64)>> = faces
        .par_iter()
        .map(|face| {
            let t = place_face(
                pos[face[0] as usize],
                pos[face[1] as usize],
                pos[face[2] as usize],
            );
            let boxes = crate::geom::hull_boxes(&t);
            let mut best: Option<(f64, f64, f64)> = None;
            for o in boxes {
                for (w, h) in [(o.width, o.height), (o.height, o.width)] {
                    let fit = (avail_w / w.max(1e-12)).min(avail_h / h.max(1e-12));
                    if best.is_none_or(|b| fit > b.0) {
                        best = Some((fit, w, h));
                    }
                }
            }
            best
        })
        .collect();
    let mut worst: Option<(f64, f64, f64)> = None; // (fit factor, w, h)
    for b in fits.into_iter().flatten() {
        if worst.is_none_or(|w| b.0 < w.0) {
            worst = Some(b);
        }
    }
    if let Some((fit, w, h)) = worst
        && (fit < 1.0 || avail_w <= 0.0 || avail_h <= 0.0)
    {
        return Err(PapercraftError::PageTooSmall {
            scale,
            tabs: tab_h > 0.0,
            need_w: w + 2.0 * tab_h,
            need_h: h + 2.0 * tab_h,
            avail_w: pw,
            avail_h: ph,
            fit: round_down_3(scale * fit.max(0.0) * 0.999),
        });
    }

    // Islands.
    let gluing = glue(mesh, &pos);
    let mut net = grow_islands(
        faces,
        &pos,
        &gluing,
        &face_cluster,
        &IslandOptions {
            weights: options.weights,
            eps_mm: options.eps_mm,
            max_size_mm: Some((avail_w, avail_h)),
            tab_mm: tab_h,
            tab_fraction: options.tabs.min_fraction,
            min_slit_deg: options.search.min_slit_deg,
            close_mm: options.search.close_mm,
            urgent_options: options.search.urgent_options,
            jitter: options.search.jitter,
            seed: options.search.seed,
        },
    );
    progress.advance(1);
    stage_ms.push(("islands", clock.elapsed().as_secs_f64() * 1e3));

    // Tabs, cutting islands until every tab fits and every island fits a page.
    let areas: Vec<f64> = (0..faces.len())
        .map(|f| {
            0.5 * (pos[faces[f][1] as usize] - pos[faces[f][0] as usize])
                .cross(pos[faces[f][2] as usize] - pos[faces[f][0] as usize])
                .length()
        })
        .collect();
    let (mut splits_for_tabs, mut splits_for_pages) = (0, 0);
    let mut previous: Option<Vec<Tab>> = None;
    let mut untabbed = 0;
    // The face grids of islands no cut has changed, from one round to the next.
    let mut grids = FaceGrids::default();
    let tabs: Vec<Tab> = loop {
        let keep = previous.as_deref();
        let (tabs, conflicts) = place_tabs_reusing(
            &net,
            &gluing,
            &options.tabs,
            options.eps_mm,
            keep,
            &mut grids,
        );
        let mut changed = vec![false; net.islands.len()];
        if !conflicts.is_empty() {
            for c in &conflicts {
                let isl = net.face_island[c.face as usize] as usize;
                if changed[isl] || net.face_island[c.blocker as usize] as usize != isl {
                    continue;
                }
                let path = fold_path(&net, &gluing, c.face, c.blocker);
                let cut = if path.is_empty() {
                    balanced_fold(&net, &gluing, isl, &areas)
                } else {
                    Some(path[path.len() / 2])
                };
                if let Some(h) = cut {
                    changed[isl] = true;
                    changed.push(true);
                    cut_fold(&mut net, &gluing, h);
                    grids.forget(isl);
                    splits_for_tabs += 1;
                }
            }
            if changed.iter().any(|&c| c) {
                previous = Some(tabs);
                continue;
            }
            // Nothing left to cut (a single face with no room): those edges go without a tab.
            untabbed = conflicts.len();
        }
        // Islands too large for a page with their tabs.
        let mut tab_points: Vec<Vec<DVec2>> = vec![Vec::new(); net.islands.len()];
        for t in &tabs {
            tab_points[net.face_island[(t.side / 3) as usize] as usize]
                .extend_from_slice(&t.polygon[2..]);
        }
        let mut oversize = Vec::new();
        for (i, isl) in net.islands.iter().enumerate() {
            if isl.faces.len() < 2 {
                continue;
            }
            // The unturned bounding box is one of the boxes `fitting_box` tries: when it fits,
            // the island does (the hull and its other boxes are needed only when it does not).
            let (lo, hi) = crate::overlap::bounds(isl.corners.as_flattened());
            let (tlo, thi) = crate::overlap::bounds(&tab_points[i]);
            let d = hi.max(thi) - lo.min(tlo);
            if (d.x <= pw && d.y <= ph) || (d.y <= pw && d.x <= ph) {
                continue;
            }
            let mut pts: Vec<DVec2> = isl.corners.iter().flatten().copied().collect();
            pts.extend_from_slice(&tab_points[i]);
            if crate::geom::fitting_box(&pts, &[], pw, ph).is_none() {
                oversize.push(i);
            }
        }
        if oversize.is_empty() {
            break tabs;
        }
        for i in oversize {
            if let Some(h) = balanced_fold(&net, &gluing, i, &areas) {
                cut_fold(&mut net, &gluing, h);
                grids.forget(i);
                splits_for_pages += 1;
            }
        }
        previous = Some(tabs);
    };
    stage_ms.push(("tabs", clock.elapsed().as_secs_f64() * 1e3));
    let (tabs, merge_stats) = crate::merge::merge_islands(
        &mut net,
        &gluing,
        tabs,
        &crate::merge::MergeOptions {
            eps_mm: options.eps_mm,
            close_mm: options.search.close_mm,
            page_mm: (pw, ph),
            tabs: options.tabs,
            max_passes: options.search.merge_passes,
            dissolve_faces: options.search.dissolve_faces,
            branch_faces: options.search.branch_faces,
            dissolve_rounds: options.search.dissolve_rounds,
        },
    );
    progress.advance(1);
    stage_ms.push(("merge", clock.elapsed().as_secs_f64() * 1e3));

    // Layout.
    let island_stock: Vec<usize> = net
        .islands
        .iter()
        .map(|i| cluster_stock[i.cluster as usize])
        .collect();
    let mut outlines: Vec<Vec<DVec2>> = net
        .islands
        .iter()
        .map(|i| i.corners.iter().flatten().copied().collect())
        .collect();
    for t in &tabs {
        outlines[net.face_island[(t.side / 3) as usize] as usize]
            .extend_from_slice(&t.polygon[2..]);
    }
    // A single face may need its own edge directions to fit (the page check above used them).
    let extra: Vec<Vec<f64>> = net
        .islands
        .iter()
        .map(|i| {
            if i.faces.len() == 1 {
                let t = i.corners[0];
                (0..3)
                    .map(|k| -(t[(k + 1) % 3] - t[k]).to_angle())
                    .collect()
            } else {
                Vec::new()
            }
        })
        .collect();
    let (pages, placements) = layout(&outlines, &extra, &island_stock, stocks.stocks.len(), &page)
        .map_err(|e| PapercraftError::PageTooSmall {
            scale,
            tabs: tab_h > 0.0,
            need_w: e.width,
            need_h: e.height,
            avail_w: pw,
            avail_h: ph,
            fit: round_down_3(scale * (pw / e.width.max(1e-9)).min(ph / e.height.max(1e-9)) * 0.99),
        })?;
    let _ = best_orientation;
    progress.advance(1);
    stage_ms.push(("layout", clock.elapsed().as_secs_f64() * 1e3));

    // Ids in page order, then edge numbers in island order.
    let mut island_order: Vec<usize> = Vec::new();
    for p in &pages {
        island_order.extend_from_slice(&p.islands);
    }
    let mut island_name = vec![String::new(); net.islands.len()];
    for (k, &i) in island_order.iter().enumerate() {
        island_name[i] = island_id(k);
    }
    let mut number: HashMap<u32, usize> = HashMap::default();
    let mut edge_numbers = Vec::new();
    for &i in &island_order {
        for &f in &net.islands[i].faces {
            for c in 0..3 {
                let h = 3 * f + c;
                let p = gluing.partner[h as usize];
                if p == NONE || net.fold[h as usize] || net.closed[h as usize] {
                    continue;
                }
                let key = h.min(p);
                if !number.contains_key(&key) {
                    let n = number.len() + 1;
                    number.insert(key, n);
                    edge_numbers.push((key, n));
                }
            }
        }
    }
    let tab_of: HashMap<u32, [DVec2; 4]> = tabs.iter().map(|t| (t.side, t.polygon)).collect();

    // Drawing and pieces.
    let stock_pages: Vec<usize> = (0..stocks.stocks.len())
        .map(|s| pages.iter().filter(|p| p.stock == s).count())
        .collect();
    let mut drawing = Drawing {
        title: options.title.clone(),
        pages: Vec::with_capacity(pages.len()),
    };
    let mut seen_in_stock = vec![0usize; stocks.stocks.len()];
    for pl in &pages {
        seen_in_stock[pl.stock] += 1;
        let st = &stocks.stocks[pl.stock];
        drawing.pages.push(Page {
            width_mm: page.width_mm,
            height_mm: page.height_mm,
            stock: pl.stock,
            stock_name: st.name.clone(),
            stock_color: st.color.clone(),
            number: seen_in_stock[pl.stock],
            of: stock_pages[pl.stock],
            lines: Vec::new(),
            texts: Vec::new(),
        });
    }
    // Each page's islands drawn in page order (one label space per page), the pages in
    // parallel; pieces and figures gathered in page order, as one loop over the islands in page
    // order would give them.
    let ctx = DrawContext {
        net: &net,
        gluing: &gluing,
        placements: &placements,
        page: &page,
        tab_of: &tab_of,
        number: &number,
        island_name: &island_name,
        options,
    };
    let drawn: Vec<DrawnPage> = drawing
        .pages
        .par_iter_mut()
        .zip(&pages)
        .map(|(out, pl)| draw_page(&ctx, &pl.islands, out))
        .collect();
    let mut pieces = Vec::new();
    let mut smallest_number: Option<f64> = None;
    let (mut folds, mut flat_folds) = (0, 0);
    for d in drawn {
        pieces.extend(d.pieces);
        smallest_number = match (smallest_number, d.smallest_number) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        folds += d.folds;
        flat_folds += d.flat_folds;
    }
    progress.advance(1);
    stage_ms.push(("drawing", clock.elapsed().as_secs_f64() * 1e3));

    // Legends.
    let scale_text = if (scale - 1.0).abs() < 1e-9 {
        "real size (1:1)".to_string()
    } else {
        format!("scale {}:1", trim_number(scale))
    };
    for p in &mut drawing.pages {
        let y = page.height_mm - page.margin_mm - 0.3 * page.legend_mm;
        let mut legend = format!(
            "{} · page {} of {} · {}",
            p.stock_name, p.number, p.of, scale_text
        );
        if !options.title.is_empty() {
            legend = format!("{} · {}", options.title, legend);
        }
        p.texts.push(Text {
            role: Role::Legend,
            text: legend,
            at: [page.margin_mm + 10.0, y],
            angle_deg: 0.0,
            size_mm: 3.0,
            side: None,
        });
        p.texts.push(Text {
            role: Role::Legend,
            text: "cut: solid · mountain fold: dash-dot · valley fold: dashed · glue the shaded tabs under the edge with the same number".into(),
            at: [page.margin_mm + 10.0, y + 3.5],
            angle_deg: 0.0,
            size_mm: 2.0,
            side: None,
        });
        let x1 = page.width_mm - page.margin_mm;
        let x0 = x1 - 50.0;
        let yb = y - 1.0;
        p.lines.push(Polyline {
            role: Role::Legend,
            points: vec![[x0, yb - 1.5], [x0, yb], [x1, yb], [x1, yb - 1.5]],
            closed: false,
            fold_deg: None,
        });
        p.texts.push(Text {
            role: Role::Legend,
            text: "50 mm".into(),
            at: [0.5 * (x0 + x1), yb + 3.5],
            angle_deg: 0.0,
            size_mm: 2.5,
            side: None,
        });
    }
    progress.advance(1);
    stage_ms.push(("legends", clock.elapsed().as_secs_f64() * 1e3));
    progress.finish();

    // Report.
    let mut stock_reports: Vec<StockReport> = stocks
        .stocks
        .iter()
        .enumerate()
        .map(|(s, st)| StockReport {
            name: st.name.clone(),
            grammage_gsm: st.grammage_gsm,
            clusters: (0..k as u32)
                .filter(|&c| cluster_stock[c as usize] == s)
                .collect(),
            faces: face_stock.iter().filter(|&&x| x == s).count(),
            islands: island_stock.iter().filter(|&&x| x == s).count(),
            pages: stock_pages[s],
            face_area_mm2: 0.0,
            tab_area_mm2: 0.0,
        })
        .collect();
    for (f, &s) in face_stock.iter().enumerate() {
        stock_reports[s].face_area_mm2 += areas[f];
    }
    for t in &tabs {
        stock_reports[face_stock[(t.side / 3) as usize]].tab_area_mm2 += polygon_area(&t.polygon);
    }
    let overlaps = count_overlaps(&pieces, options.eps_mm);
    stage_ms.push(("check", clock.elapsed().as_secs_f64() * 1e3));
    let report = PapercraftReport {
        faces: faces.len(),
        vertices: mesh.positions.len(),
        islands: net.islands.len(),
        pages: pages.len(),
        tabs: tabs.len(),
        tab_mode: options.tabs.mode,
        cut_edges: edge_numbers.len(),
        folds,
        flat_folds,
        free_edges: gluing.free_sides,
        non_manifold_edges_split: gluing.non_manifold_edges,
        non_manifold_edge_examples: gluing.non_manifold_examples.clone(),
        free_edge_examples: gluing.free_examples.clone(),
        clusters: k,
        cluster_ranges,
        scale,
        page_width_mm: page.width_mm,
        page_height_mm: page.height_mm,
        margin_mm: page.margin_mm,
        splits_for_tabs,
        splits_for_pages,
        joins: net.stats,
        merges: merge_stats,
        edges_without_tab: untabbed,
        median_edge_mm: median(&gluing.length),
        smallest_tab_mm: tabs.iter().map(|t| t.height).reduce(f64::min),
        smallest_number_mm: smallest_number,
        overlaps,
        stocks: stock_reports,
    };
    Ok(Papercraft {
        drawing,
        pieces,
        report,
        face_cluster,
        face_stock,
        edge_numbers,
        stage_ms,
    })
}

/// What [`draw_page`] reads.
struct DrawContext<'a> {
    net: &'a crate::islands::Net,
    gluing: &'a crate::gluing::Gluing,
    placements: &'a [crate::layout::Placement],
    page: &'a PageSpec,
    tab_of: &'a HashMap<u32, [DVec2; 4]>,
    number: &'a HashMap<u32, usize>,
    island_name: &'a [String],
    options: &'a PapercraftOptions,
}

/// What [`draw_page`] gives besides the page's lines and texts.
struct DrawnPage {
    pieces: Vec<Piece>,
    smallest_number: Option<f64>,
    folds: usize,
    flat_folds: usize,
}

/// Draws `islands` (in this order) onto page `out`: cut loops, folds, tabs, edge numbers and
/// island ids, each label clear of those placed before it on the page.
fn draw_page(ctx: &DrawContext, islands: &[usize], out: &mut Page) -> DrawnPage {
    let DrawContext {
        net,
        gluing,
        placements,
        page,
        tab_of,
        number,
        island_name,
        options,
    } = *ctx;
    let mut pieces = Vec::new();
    let mut smallest_number: Option<f64> = None;
    let (mut folds, mut flat_folds) = (0, 0);
    let fold_role = |deg: f64| {
        if deg >= 0.0 {
            Role::Mountain
        } else {
            Role::Valley
        }
    };
    let mut requests: Vec<NumberRequest> = Vec::new();
    let mut space = LabelSpace::default();
    for &i in islands {
        let isl = &net.islands[i];
        let m: Rigid = placements[i].motion;
        let pg = placements[i].page;
        let page_out = &mut *out;
        let tp = |p: DVec2| to_page(m.apply(p), page);
        // Cut loops.
        for lp in cut_loops(net, gluing, i, tab_of) {
            page_out.lines.push(Polyline {
                role: Role::Cut,
                points: lp.iter().map(|&p| tp(p)).collect(),
                closed: true,
                fold_deg: None,
            });
        }
        // Per face, the band along its sides that its own edge numbers take, mm.
        let mut number_band = vec![0.0f64; isl.faces.len()];
        for (k, &f) in isl.faces.iter().enumerate() {
            let t = isl.corners[k];
            pieces.push(Piece {
                page: pg,
                island: i,
                kind: PieceKind::Face(f),
                polygon: t.iter().map(|&p| tp(p)).collect(),
            });
            for c in 0..3u32 {
                let h = 3 * f + c;
                let p = gluing.partner[h as usize];
                let (a, b) = (t[c as usize], t[((c + 1) % 3) as usize]);
                let deg = gluing.fold_angle[h as usize].to_degrees();
                if net.fold[h as usize] || net.closed[h as usize] {
                    if h < p {
                        folds += 1;
                        if deg.abs() < 0.5 {
                            flat_folds += 1;
                        }
                        page_out.lines.push(Polyline {
                            role: fold_role(deg),
                            points: vec![tp(a), tp(b)],
                            closed: false,
                            fold_deg: Some(deg),
                        });
                    }
                    continue;
                }
                if p == NONE {
                    continue;
                }
                let text = edge_number_text(number[&h.min(p)]);
                let chars = text.len();
                let len = (b - a).length();
                let request = if let Some(tab) = tab_of.get(&h) {
                    page_out.lines.push(Polyline {
                        role: Role::Tab,
                        points: tab.iter().map(|&q| tp(q)).collect(),
                        closed: true,
                        fold_deg: None,
                    });
                    page_out.lines.push(Polyline {
                        role: fold_role(deg),
                        points: vec![tp(a), tp(b)],
                        closed: false,
                        fold_deg: Some(deg),
                    });
                    pieces.push(Piece {
                        page: pg,
                        island: i,
                        kind: PieceKind::Tab(h),
                        polygon: tab.iter().map(|&q| tp(q)).collect(),
                    });
                    let u = (a - b) / len.max(1e-12);
                    let tab_max = options.number_mm.min(
                        0.8 * (tab[3] - tab[0]).dot(u.perp()).abs() / crate::labels::CAP_HEIGHT,
                    );
                    NumberRequest {
                        text: page_out.texts.len(),
                        face: None,
                        poly: *tab,
                        corners: 4,
                        o: b,
                        u,
                        len,
                        chars,
                        max: tab_max.max(options.min_number_mm),
                    }
                } else {
                    NumberRequest {
                        text: page_out.texts.len(),
                        face: Some(k),
                        poly: [t[0], t[1], t[2], t[2]],
                        corners: 3,
                        o: a,
                        u: (b - a) / len.max(1e-12),
                        len,
                        chars,
                        max: options.number_mm,
                    }
                };
                requests.push(request);
                // Placed below, once every number of the island is known.
                page_out.texts.push(Text {
                    role: Role::Number,
                    text,
                    at: [0.0, 0.0],
                    angle_deg: 0.0,
                    size_mm: 0.0,
                    side: Some(h),
                });
            }
        }
        // Edge numbers clear of each other: the most cramped first (smallest size that fits its
        // face or tab alone), each at the best place along its side whose box keeps clear of
        // the numbers placed before it.
        let min_mm = options.min_number_mm;
        let alone: Vec<f64> = requests
            .iter()
            .map(|r| along_side(&r.side(min_mm)).size)
            .collect();
        let mut order: Vec<usize> = (0..requests.len()).collect();
        order.sort_by(|&x, &y| alone[x].total_cmp(&alone[y]).then(x.cmp(&y)));
        // Kept in page coordinates: labels of neighbouring islands must keep clear too.
        let space = &mut space;
        let on_page = |q: [DVec2; 4]| {
            q.map(|p| {
                let x = tp(p);
                DVec2::new(x[0], x[1])
            })
        };
        // The band each face's own numbers take along its sides, at the sizes they would
        // take alone.
        for (r, &size) in requests.iter().zip(&alone) {
            if let Some(k) = r.face {
                number_band[k] = number_band[k].max(crate::labels::band(size) + 0.2 * size);
            }
        }
        // The island id first (the numbers can slide and shrink around it): in the face with
        // the largest incircle clear of the face's own edge numbers
        // (the incircle less the band they take along the sides), among the faces where it
        // also keeps clear of every label on the page, largest first; where no face has room
        // at the size its incircle allows, the first face with room at the smallest size.
        let mut spots: Vec<(DVec2, f64)> = isl
            .corners
            .iter()
            .zip(&number_band)
            .map(|(t, &band)| {
                let (c, r) = incircle(t);
                (c, r - band)
            })
            .collect();
        spots.sort_by(|x, y| y.1.total_cmp(&x.1));
        let name = &island_name[i];
        let size_at = |r: f64| {
            size_in_circle(r, name.len())
                .min(options.island_id_mm)
                .max(options.min_number_mm)
        };
        let free = |c: DVec2, size: f64| {
            let at = tp(c);
            space.disc_is_free(DVec2::new(at[0], at[1]), disc_radius(size, name.len()))
        };
        let (centre, size) = spots
            .iter()
            .map(|&(c, r)| (c, size_at(r)))
            .find(|&(c, size)| free(c, size))
            .or_else(|| {
                // The smallest size, in a face or astride a fold (whose two faces give it room).
                let (fold, partner) = (&net.fold, &gluing.partner);
                let folds = isl.faces.iter().enumerate().flat_map(|(k, &f)| {
                    (0..3u32).filter_map(move |c| {
                        let h = (3 * f + c) as usize;
                        (fold[h] && (h as u32) < partner[h]).then(|| {
                            let t = isl.corners[k];
                            0.5 * (t[c as usize] + t[((c + 1) % 3) as usize])
                        })
                    })
                });
                // Then anywhere on the island's faces (a grid of points in each).
                let grid = isl.corners.iter().flat_map(|t| {
                    (1..6).flat_map(move |i| {
                        (1..6 - i).map(move |j| {
                            let (a, b) = (i as f64 / 6.0, j as f64 / 6.0);
                            t[0] + a * (t[1] - t[0]) + b * (t[2] - t[0])
                        })
                    })
                });
                spots
                    .iter()
                    .map(|&(c, _)| c)
                    .chain(folds)
                    .chain(grid)
                    .map(|c| (c, options.min_number_mm))
                    .find(|&(c, size)| free(c, size))
            })
            .unwrap_or_else(|| {
                let (c, r) = spots.first().copied().unwrap_or((DVec2::ZERO, 0.0));
                (c, size_at(r))
            });
        let c = tp(centre);
        space.add_disc(DVec2::new(c[0], c[1]), disc_radius(size, name.len()));
        for &q in &order {
            let r = &requests[q];
            let placed = place_along_side(
                &r.side(min_mm),
                |p| space.box_is_free(&on_page(number_box(p, r.chars))),
                |p, bound| space.box_crowding(&on_page(number_box(p, r.chars)), bound),
            );
            space.add_box(on_page(number_box(&placed, r.chars)));
            smallest_number =
                Some(smallest_number.map_or(placed.size, |s: f64| s.min(placed.size)));
            let text = &mut page_out.texts[r.text];
            text.at = tp(placed.at);
            text.angle_deg = page_angle(m.rotate(placed.dir));
            text.size_mm = placed.size;
        }
        requests.clear();
        page_out.texts.push(Text {
            role: Role::IslandId,
            text: name.clone(),
            at: [c[0], c[1] + 0.5 * crate::labels::CAP_HEIGHT * size],
            angle_deg: 0.0,
            size_mm: size,
            side: None,
        });
    }
    DrawnPage {
        pieces,
        smallest_number,
        folds,
        flat_folds,
    }
}

/// Pairs of pieces on the same page that overlap (the unfolder's own test, over a grid).
fn count_overlaps(pieces: &[Piece], eps: f64) -> usize {
    // Every corner in one buffer, each piece a range of it, with its bounds.
    let mut pts: Vec<DVec2> = Vec::with_capacity(4 * pieces.len());
    let mut span: Vec<(usize, usize)> = Vec::with_capacity(pieces.len());
    for p in pieces {
        let start = pts.len();
        pts.extend(p.polygon.iter().map(|q| DVec2::new(q[0], q[1])));
        span.push((start, pts.len()));
    }
    let poly = |i: usize| &pts[span[i].0..span[i].1];
    let bnd: Vec<(DVec2, DVec2)> = (0..pieces.len())
        .map(|i| crate::overlap::bounds(poly(i)))
        .collect();
    let mut by_page: HashMap<usize, Vec<usize>> = HashMap::default();
    for (i, p) in pieces.iter().enumerate() {
        by_page.entry(p.page).or_default().push(i);
    }
    let pages: Vec<Vec<usize>> = by_page.into_values().collect();
    // A count: the same in any order, so pages and pieces are counted in parallel.
    pages
        .par_iter()
        .map(|list| {
            let (lo, hi) = list.iter().map(|&i| bnd[i]).fold(
                (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
                |(l, h), (a, b)| (l.min(a), h.max(b)),
            );
            let mut grid = crate::overlap::Grid::with_room(5.0, list.len(), lo, hi);
            for (k, &i) in list.iter().enumerate() {
                let (lo, hi) = bnd[i];
                grid.insert(lo, hi, k as u32);
            }
            list.par_iter()
                .enumerate()
                .map(|(k, &i)| {
                    let (lo, hi) = bnd[i];
                    let mut count = 0;
                    grid.any(lo, hi, |c| {
                        let j = list[c as usize];
                        let (clo, chi) = bnd[j];
                        // Boxes apart (strictly) mean polygons apart: the test would say so.
                        if (c as usize) > k
                            && !(hi.x < clo.x || hi.y < clo.y || lo.x > chi.x || lo.y > chi.y)
                            && crate::overlap::convex_overlap(poly(i), poly(j), eps)
                        {
                            count += 1;
                        }
                        false
                    });
                    count
                })
                .sum::<usize>()
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::{mm_1, round_down_3, significant_3, trim_number};
    use crate::{PapercraftError, PapercraftOptions, TabMode, default_stocks, papercraft};

    /// Regression: the suggested scale was `floor(x / 10^-k) * 10^-k`, and one in five printed
    /// with rounding noise ("use --scale 0.23800000000000002 or less").
    #[test]
    fn suggested_scales_round_down_to_three_digits_and_print_as_them() {
        for (x, want) in [
            (0.238_04, "0.238"),
            (0.005_629, "0.00562"),
            (0.475_9, "0.475"),
            (2.931_179_260_074_747_7, "2.93"),
            (7.77, "7.77"),
            (12_345.6, "12300"),
            (1.0, "1"),
        ] {
            let r = round_down_3(x);
            assert!(r <= x * (1.0 + 1e-15), "{x} -> {r}");
            assert_eq!(r.to_string(), want, "{x}");
        }
        let mut x = 1e-4;
        while x < 1e4 {
            let r = round_down_3(x);
            let digits: String = r
                .to_string()
                .chars()
                .filter(|c| c.is_ascii_digit())
                .collect();
            let significant = digits.trim_start_matches('0').trim_end_matches('0');
            assert!(significant.len() <= 3, "{x} -> {r}");
            assert!(
                r > 0.0 && r <= x * (1.0 + 1e-15) && r >= x * 0.99,
                "{x} -> {r}"
            );
            x *= 1.0137;
        }
        assert_eq!(round_down_3(0.0), 0.0);
        assert_eq!(round_down_3(-1.0), 0.0);
    }

    #[test]
    fn numbers_for_messages_lose_their_trailing_zeros() {
        assert_eq!(significant_3(2.931_179), "2.93");
        assert_eq!(significant_3(250.4), "250");
        assert_eq!(significant_3(0.5), "0.5");
        assert_eq!(trim_number(0.25), "0.25");
        assert_eq!(trim_number(2.0), "2");
    }

    /// Regression: at --scale 1e30 the message read "at scale 1000000000000000019884624838656
    /// the largest face needs 36906642647305340844705207812096.0 x ... mm".
    #[test]
    fn numbers_far_from_millimetres_print_in_exponent_form() {
        assert_eq!(significant_3(1e30), "1.00e30");
        assert_eq!(significant_3(1.234e-30), "1.23e-30");
        assert_eq!(significant_3(0.000_238), "0.000238");
        assert_eq!(mm_1(3.690_664e31), "3.69e31");
        assert_eq!(mm_1(123.26), "123.3");
        assert_eq!(mm_1(999_999.94), "999999.9");
    }

    /// Regression: tabs of 1e9 mm were "the page is too small ... use --scale 0 or less".
    #[test]
    fn tabs_taller_than_the_page_allows_are_named_not_blamed_on_the_scale() {
        let cube = testmeshes::cuboid(glam::Vec3::ZERO, glam::Vec3::splat(20.0), 1);
        let mut options = PapercraftOptions {
            clusters: 1,
            ..PapercraftOptions::default()
        };
        options.tabs.height_mm = 1e9;
        let err =
            papercraft(&cube, None, &default_stocks(), &options, &progress::Silent).unwrap_err();
        assert!(
            matches!(err, PapercraftError::TabsTooTall { .. }),
            "{err:?}"
        );
        let message = err.to_string();
        assert!(
            message.starts_with("glue tabs 1.00e9 mm high leave no room")
                && message.contains("use tabs under 94.9 mm (--tab-height-mm)")
                && !message.contains("--scale"),
            "{message}"
        );
        // Without tabs the same options make a net.
        options.tabs.mode = TabMode::None;
        assert!(papercraft(&cube, None, &default_stocks(), &options, &progress::Silent).is_ok());
    }
}
