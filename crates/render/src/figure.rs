//! A figure: one or more views side by side (as in the paper's figure 1, "two views each"),
//! sharing one scale, with view captions, an optional title and a legend strip on the right.

use crate::draw::{Geometry, ViewOptions, render_view};
use crate::font::{draw_text, line_height, text_width};
use crate::image::Image;
use crate::legend::{Legend, text_scale};
use crate::surface::Surface;
use crate::views::{Frame, View, ViewSpec, extent, frame_camera};

/// Settings for [`render_figure`].
#[derive(Clone, Debug, PartialEq)]
pub struct FigureOptions {
    /// Views left to right. Default: front and three-quarter.
    pub views: Vec<ViewSpec>,
    /// Each view is `size` x `size` pixels. Default 800.
    pub size: u32,
    pub frame: Frame,
    /// Free space on each side of the mesh, a fraction of the view. Default 0.06.
    pub margin: f32,
    /// All views at one scale (mm per pixel), so parts compare across views. Default true.
    pub same_scale: bool,
    /// Caption each view with its name. Default true.
    pub view_labels: bool,
    /// Draw the legend. Default true.
    pub legend: bool,
    /// A title line above the views.
    pub title: Option<String>,
    /// Corners shade flat across edges sharper than this, in degrees. Default 40.
    pub crease_deg: f32,
    pub view: ViewOptions,
}

impl Default for FigureOptions {
    fn default() -> Self {
        FigureOptions {
            views: vec![
                ViewSpec::Named(View::Front),
                ViewSpec::Named(View::ThreeQuarter),
            ],
            size: 800,
            frame: Frame::default(),
            margin: 0.06,
            same_scale: true,
            view_labels: true,
            legend: true,
            title: None,
            crease_deg: 40.0,
            view: ViewOptions::default(),
        }
    }
}

const CAPTION: [u8; 3] = [90, 90, 96];
const TITLE: [u8; 3] = [25, 25, 30];

/// Renders the views of `surface` on the mesh of `geometry` into one image.
pub fn render_figure(
    geometry: &Geometry,
    surface: &Surface,
    legend: Option<&Legend>,
    options: &FigureOptions,
) -> Image {
    let size = options.size.max(16);
    let views: Vec<ViewSpec> = if options.views.is_empty() {
        FigureOptions::default().views
    } else {
        options.views.clone()
    };
    let s = text_scale(size);
    let legend = legend.filter(|_| options.legend);
    let legend_w = legend.map_or(0, |l| l.width(size));
    let title_h = options.title.as_ref().map_or(0, |_| line_height(s) + 8 * s);
    let width = size * views.len() as u32 + legend_w;
    let height = size + title_h;
    let bg = options.view.background;
    let mut img = Image::new(
        width,
        height,
        bg.map_or([255, 255, 255, 0], |c| [c[0], c[1], c[2], 255]),
    );
    if bg.is_none() && legend.is_some() {
        // Legend text needs a backdrop even on a transparent image.
        img.fill_rect(
            (width - legend_w) as i64,
            title_h as i64,
            legend_w as i64,
            size as i64,
            [255, 255, 255],
        );
    }

    let points = &geometry.mesh.positions;
    let shared = options.same_scale.then(|| {
        views
            .iter()
            .filter(|v| !matches!(v, ViewSpec::Camera(_)))
            .map(|v| {
                let (d, u) = v.direction(&options.frame);
                extent(points, d, u, size, size, options.margin).1
            })
            .fold(0.0f32, f32::max)
    });
    for (i, view) in views.iter().enumerate() {
        let cam = frame_camera(
            points,
            view,
            &options.frame,
            size,
            size,
            options.margin,
            shared.filter(|&h| h > 0.0),
        );
        let tile = render_view(geometry, surface, &cam, &options.view);
        let x = (i as u32 * size) as i64;
        img.draw_image(&tile, x, title_h as i64);
        if options.view_labels {
            let label = view.label();
            draw_text(
                &mut img,
                x + 6 * s as i64,
                (title_h + size - line_height(s) - 6 * s) as i64,
                &label,
                s,
                CAPTION,
            );
        }
    }
    if let Some(title) = &options.title {
        let tw = text_width(title, s);
        let x = (width.saturating_sub(tw) / 2) as i64;
        draw_text(&mut img, x, (4 * s) as i64, title, s, TITLE);
    }
    if let Some(l) = legend {
        l.draw(
            &mut img,
            (width - legend_w) as i64,
            title_h as i64,
            legend_w,
            size,
        );
    }
    img
}

/// A small picture of a mesh for cards and part lists: one view, no legend or caption, vertex
/// colours (sRGB) or a neutral grey, on white. For example a printed part or a papercraft piece
/// in a report.
pub fn thumbnail(
    mesh: &mesh::Mesh,
    colors: Option<&[[u8; 3]]>,
    view: ViewSpec,
    frame: Frame,
    size: u32,
) -> Image {
    let n = mesh.positions.len();
    let mut surface = Surface::uniform(n, [190, 190, 195], 0.2, 30.0);
    if let Some(c) = colors.filter(|c| c.len() == n) {
        surface.color = crate::surface::ColorSource::Vertex(
            c.iter().map(|&c| crate::color::linear_rgb(c)).collect(),
        );
    }
    let options = FigureOptions {
        views: vec![view],
        size,
        frame,
        legend: false,
        view_labels: false,
        ..FigureOptions::default()
    };
    render_figure(
        &Geometry::new(mesh, options.crease_deg),
        &surface,
        None,
        &options,
    )
}
