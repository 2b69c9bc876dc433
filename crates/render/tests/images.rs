//! Golden images and laws of the renderer, on small generated meshes.
//!
//! Goldens live in `tests/golden/`; run with `TACTILE_UPDATE_GOLDENS=1` to rewrite them after a
//! deliberate change, then look at every one before committing.

mod common;

use glam::Vec3;
use render::image::count_differing_pixels;
use render::*;
use std::path::PathBuf;

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn figure(views: &[View], size: u32) -> FigureOptions {
    FigureOptions {
        views: views.iter().map(|&v| ViewSpec::Named(v)).collect(),
        size,
        ..FigureOptions::default()
    }
}

fn styled(mesh: &mesh::Mesh, style: Style) -> Styled {
    let s = common::mug_saliency(mesh);
    let options = StyleOptions {
        clusters: 3,
        ..StyleOptions::default()
    };
    style_surface(mesh, &s, None, style, &options).unwrap()
}

fn draw(mesh: &mesh::Mesh, st: &Styled, options: &FigureOptions) -> Image {
    let g = Geometry::new(mesh, options.crease_deg);
    render_figure(&g, &st.surface, Some(&st.legend), options)
}

/// Compares with the golden, allowing a few pixels to differ (float rounding at edges).
fn check_golden(name: &str, img: &Image) {
    let path = golden_dir().join(format!("{name}.png"));
    if std::env::var_os("TACTILE_UPDATE_GOLDENS").is_some() {
        std::fs::create_dir_all(golden_dir()).unwrap();
        std::fs::write(&path, img.to_png()).unwrap();
        eprintln!("updated {}", path.display());
        return;
    }
    let bytes = std::fs::read(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (run with TACTILE_UPDATE_GOLDENS=1)",
            path.display()
        )
    });
    let golden = Image::read_png(&bytes[..]).unwrap();
    let (count, worst) = count_differing_pixels(img, &golden, 24).unwrap_or_else(|| {
        panic!(
            "{name}: size {}x{} differs from the golden's {}x{}",
            img.width, img.height, golden.width, golden.height
        )
    });
    let allowed = (img.width * img.height) as usize / 200; // 0.5%
    if count > allowed {
        let out = std::env::temp_dir().join(format!("{name}.actual.png"));
        std::fs::write(&out, img.to_png()).unwrap();
        panic!(
            "{name}: {count} pixels differ (worst {worst}), allowed {allowed}; actual written to {}",
            out.display()
        );
    }
}

#[test]
fn golden_styles_on_a_mug() {
    let mug = common::mug();
    let opts = figure(&[View::ThreeQuarter], 160);
    for style in Style::ALL {
        let img = draw(&mug, &styled(&mug, style), &opts);
        check_golden(&format!("mug_{}", style.name()), &img);
    }
}

#[test]
fn golden_two_views_jet_with_wireframe() {
    let sphere = common::sphere(Vec3::ZERO, 30.0, 12, 16);
    let values: Vec<f32> = sphere.positions.iter().map(|p| p.y).collect();
    let options = StyleOptions {
        colormap: Colormap::Jet,
        ..StyleOptions::default()
    };
    let st = style_surface(&sphere, &values, None, Style::Heat, &options).unwrap();
    let mut opts = figure(&[View::Front, View::Top], 120);
    opts.view.edges.wireframe = true;
    check_golden("sphere_jet_front_top_wire", &draw(&sphere, &st, &opts));
}

#[test]
fn every_style_gives_a_different_image() {
    let mug = common::mug();
    let mut opts = figure(&[View::ThreeQuarter], 160);
    opts.legend = false;
    let imgs: Vec<(Style, Image)> = Style::ALL
        .into_iter()
        .map(|s| (s, draw(&mug, &styled(&mug, s), &opts)))
        .collect();
    for i in 0..imgs.len() {
        for j in i + 1..imgs.len() {
            let (n, _) = count_differing_pixels(&imgs[i].1, &imgs[j].1, 16).unwrap();
            assert!(
                n > 500,
                "{} and {} differ in only {n} pixels",
                imgs[i].0.name(),
                imgs[j].0.name()
            );
        }
    }
}

#[test]
fn same_input_same_pixels_on_any_thread_count() {
    let mug = common::mug();
    let st = styled(&mug, Style::Grip);
    let opts = figure(&[View::Front, View::ThreeQuarter], 300);
    let a = draw(&mug, &st, &opts);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let b = one.install(|| draw(&mug, &st, &opts));
    assert_eq!(a, b);
    assert_eq!(a.to_png(), draw(&mug, &st, &opts).to_png());
}

fn transparent(size: u32, ss: u32, view: ViewSpec, margin: f32) -> FigureOptions {
    FigureOptions {
        views: vec![view],
        size,
        margin,
        legend: false,
        view_labels: false,
        view: ViewOptions {
            supersample: Some(ss),
            background: None,
            edges: Edges {
                outline: false,
                ..Edges::default()
            },
            ..ViewOptions::default()
        },
        ..FigureOptions::default()
    }
}

#[test]
fn a_framed_cube_covers_the_expected_area_and_antialiasing_softens_its_edges() {
    let cube = common::cube(20.0);
    let surface = Surface::uniform(8, [200, 200, 200], 0.2, 30.0);
    let g = Geometry::new(&cube, 40.0);
    let opts = transparent(200, 1, ViewSpec::Named(View::Front), 0.1);
    let img = render_figure(&g, &surface, None, &opts);
    let alpha: Vec<u8> = img.rgba.chunks_exact(4).map(|p| p[3]).collect();
    let covered = alpha.iter().filter(|&&a| a > 0).count();
    // The face fills 80% x 80% of the view.
    assert_eq!(covered, 160 * 160);
    assert!(alpha.iter().all(|&a| a == 0 || a == 255));
    // Rotated by 30 degrees, 3 x 3 supersampling gives partial coverage on the slanted edges,
    // and the total coverage still matches the exact area.
    let tilted = ViewSpec::Orbit {
        azimuth_deg: 30.0,
        elevation_deg: 0.0,
    };
    let opts = transparent(200, 3, tilted, 0.1);
    let img = render_figure(&g, &surface, None, &opts);
    let alpha: Vec<f32> = img
        .rgba
        .chunks_exact(4)
        .map(|p| p[3] as f32 / 255.0)
        .collect();
    let partial = alpha.iter().filter(|&&a| a > 0.05 && a < 0.95).count();
    assert!(partial > 100, "only {partial} partly covered pixels");
    let area: f32 = alpha.iter().sum();
    // Seen from 30 degrees round, the cube is 20 (cos 30 + sin 30) wide and 20 tall; that width
    // is 80% of the view.
    let mm_per_px = 20.0 * (30f32.to_radians().cos() + 30f32.to_radians().sin()) / 160.0;
    let expected = 20.0 * (30f32.to_radians().cos() + 30f32.to_radians().sin()) * 20.0
        / (mm_per_px * mm_per_px);
    assert!(
        (area - expected).abs() / expected < 0.01,
        "{area} vs {expected}"
    );
}

#[test]
fn the_key_light_comes_from_the_upper_left() {
    let sphere = common::sphere(Vec3::ZERO, 10.0, 48, 64);
    let surface = Surface::uniform(sphere.positions.len(), [180, 180, 180], 0.0, 1.0);
    let g = Geometry::new(&sphere, 40.0);
    let img = render_figure(
        &g,
        &surface,
        None,
        &transparent(200, 2, ViewSpec::Named(View::Front), 0.05),
    );
    let mut best = (0u32, 0u32, 0u8);
    for y in 0..200 {
        for x in 0..200 {
            let p = img.pixel(x, y);
            if p[3] == 255 && p[0] > best.2 {
                best = (x, y, p[0]);
            }
        }
    }
    assert!(best.0 < 100 && best.1 < 100, "brightest at {best:?}");
    // The lit side is clearly brighter than the opposite side.
    let at = |x: u32, y: u32| img.pixel(x, y)[0] as i32;
    assert!(
        at(60, 60) - at(140, 140) > 40,
        "{} vs {}",
        at(60, 60),
        at(140, 140)
    );
}

#[test]
fn views_put_things_where_they_belong() {
    // A red ball at +X and a blue ball at +Z, Y up.
    let mut m = common::sphere(Vec3::new(30.0, 0.0, 0.0), 8.0, 10, 12);
    let n_red = m.positions.len();
    m.append(&common::sphere(Vec3::new(0.0, 0.0, 30.0), 8.0, 10, 12));
    m.append(&common::sphere(Vec3::new(0.0, 30.0, 0.0), 8.0, 10, 12));
    let colors: Vec<Vec3> = (0..m.positions.len())
        .map(|v| {
            if v < n_red {
                Vec3::new(1.0, 0.0, 0.0)
            } else if v < 2 * n_red {
                Vec3::new(0.0, 0.0, 1.0)
            } else {
                Vec3::new(0.0, 1.0, 0.0)
            }
        })
        .collect();
    let surface = Surface {
        color: surface::ColorSource::Vertex(colors),
        ..Surface::uniform(m.positions.len(), [0, 0, 0], 0.0, 1.0)
    };
    let g = Geometry::new(&m, 40.0);
    // Mean x and y of the pixels where a channel dominates.
    let centroid = |img: &Image, ch: usize| {
        let (mut sx, mut sy, mut n) = (0.0, 0.0, 0.0);
        for y in 0..img.height {
            for x in 0..img.width {
                let p = img.pixel(x, y);
                let others = (0..3).filter(|&c| c != ch).map(|c| p[c]).max().unwrap();
                if p[3] == 255 && p[ch] > 60 && p[ch] as i32 > 3 * others as i32 {
                    sx += x as f64;
                    sy += y as f64;
                    n += 1.0;
                }
            }
        }
        assert!(n > 0.0, "channel {ch} not seen");
        (sx / n, sy / n)
    };
    let shot = |v: View| {
        render_figure(
            &g,
            &surface,
            None,
            &transparent(120, 1, ViewSpec::Named(v), 0.05),
        )
    };
    let front = shot(View::Front);
    let (red, green) = (centroid(&front, 0), centroid(&front, 1));
    assert!(red.0 > 80.0, "+X is on the right from the front: {red:?}");
    assert!(green.1 < 40.0, "+Y is at the top: {green:?}");
    let right = shot(View::Right);
    assert!(
        centroid(&right, 2).0 < 40.0,
        "from the right, +Z (front) is on the left"
    );
    let top = shot(View::Top);
    assert!(
        centroid(&top, 2).1 > 80.0,
        "from the top, the front is at the bottom"
    );
    let back = shot(View::Back);
    assert!(
        centroid(&back, 0).0 < 40.0,
        "from the back, +X is on the left"
    );
}

#[test]
fn outlines_and_wireframe_add_lines() {
    let mug = common::mug();
    let st = styled(&mug, Style::Heat);
    let mut opts = figure(&[View::ThreeQuarter], 200);
    opts.legend = false;
    opts.view_labels = false;
    let dark = |img: &Image| {
        img.rgba
            .chunks_exact(4)
            .filter(|p| p[0] < 70 && p[1] < 70 && p[2] < 70)
            .count()
    };
    opts.view.edges.outline = false;
    let plain = draw(&mug, &st, &opts);
    opts.view.edges.outline = true;
    let outlined = draw(&mug, &st, &opts);
    opts.view.edges.wireframe = true;
    let wired = draw(&mug, &st, &opts);
    assert!(
        dark(&outlined) > dark(&plain) + 200,
        "{} vs {}",
        dark(&outlined),
        dark(&plain)
    );
    assert!(
        dark(&wired) > dark(&outlined) + 1000,
        "{} vs {}",
        dark(&wired),
        dark(&outlined)
    );
}

#[test]
fn values_of_the_wrong_length_or_not_finite_are_errors() {
    let mug = common::mug();
    let short = vec![0.0; 3];
    let e = style_surface(&mug, &short, None, Style::Heat, &StyleOptions::default()).unwrap_err();
    assert!(matches!(e, RenderError::Length { got: 3, .. }), "{e}");
    let mut nan = common::mug_saliency(&mug);
    nan[7] = f32::NAN;
    let e = style_surface(&mug, &nan, None, Style::Clusters, &StyleOptions::default()).unwrap_err();
    assert!(e.to_string().contains("value 7"), "{e}");
    let flat = vec![0.5; mug.positions.len()];
    let e = style_surface(&mug, &flat, None, Style::Grip, &StyleOptions::default()).unwrap_err();
    assert!(e.to_string().contains("distinct"), "{e}");
}

#[test]
fn thumbnails_show_the_mesh_in_its_colours() {
    let mug = common::mug();
    let red = vec![[200, 30, 30]; mug.positions.len()];
    let img = thumbnail(
        &mug,
        Some(&red),
        ViewSpec::Named(View::ThreeQuarter),
        Frame::Y_UP,
        96,
    );
    assert_eq!((img.width, img.height), (96, 96));
    let reddish = img
        .rgba
        .chunks_exact(4)
        .filter(|p| p[0] > 80 && p[1] < 90 && p[0] > 2 * p[1])
        .count();
    assert!(reddish > 96 * 96 / 5, "{reddish}");
    let grey = thumbnail(&mug, None, ViewSpec::Named(View::Front), Frame::Y_UP, 96);
    assert!(!grey.is_uniform());
}

#[test]
fn culling_back_faces_of_closed_outward_meshes_changes_no_pixel() {
    let mut mug = common::mug();
    mesh::repair::orient_outward(&mut mug);
    let g = Geometry::new(&mug, 40.0);
    assert!(g.closed_outward);
    let mut uncull = g.clone();
    uncull.closed_outward = false;
    let st = styled(&mug, Style::Heat);
    let opts = figure(&[View::Front, View::ThreeQuarter, View::Top], 200);
    let a = render_figure(&g, &st.surface, Some(&st.legend), &opts);
    let b = render_figure(&uncull, &st.surface, Some(&st.legend), &opts);
    assert_eq!(count_differing_pixels(&a, &b, 0), Some((0, 0)));
    // Inside out, or open, nothing is culled.
    let mut inverted = mug.clone();
    inverted.flip();
    assert!(!Geometry::new(&inverted, 40.0).closed_outward);
    let mut open = mug.clone();
    open.faces.pop();
    assert!(!Geometry::new(&open, 40.0).closed_outward);
}
