//! Renders shapes to a PNG contact sheet for looking at them (a developer tool, not part of the
//! library): one row per member, three views per row, lit by the face normal and coloured by part
//! or by a modality's latent saliency (jet).
//!
//! cargo run --release -p shapes --example render -- FAMILY|all [SEEDS] [parts|grasp|press|touch|latent] [OUT.png] [FIRST_SEED]

use glam::Vec3;
use shapes::{Family, Modality, Shape};

const CELL: u32 = 240;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let which = args.first().map(String::as_str).unwrap_or("all");
    let seeds: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(3);
    let color = args
        .get(2)
        .map(String::as_str)
        .unwrap_or("parts")
        .to_string();
    let out = args
        .get(3)
        .cloned()
        .unwrap_or_else(|| format!("out/render_{which}_{color}.png"));
    let first: u64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(0);
    let families: Vec<Family> = if which == "all" {
        Family::ALL.to_vec()
    } else {
        vec![Family::from_name(which).expect("unknown family")]
    };
    let mut rows: Vec<Vec<[u8; 3]>> = Vec::new();
    let views = [
        Vec3::new(1.0, -1.6, 0.8),
        Vec3::new(-1.2, 0.9, 0.5),
        Vec3::new(0.2, -0.3, 1.6),
    ];
    let cols = views.len() as u32;
    let mut nrows = 0u32;
    for &f in &families {
        for seed in first..first + seeds {
            let t = std::time::Instant::now();
            let shape = match shapes::generate(f, seed) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("{e}");
                    continue;
                }
            };
            eprintln!(
                "{} {seed}: {} vertices, {} faces, parts {:?}, grid {:?}, attempt {} raw {} split {} dropped {}, {:.2}s",
                f.name(),
                shape.mesh.positions.len(),
                shape.mesh.faces.len(),
                shape
                    .parts
                    .iter()
                    .map(|p| p.name.as_str())
                    .collect::<Vec<_>>(),
                shape.stats.grid,
                shape.stats.attempt,
                shape.stats.raw_faces,
                shape.stats.split_vertices,
                shape.stats.dropped_faces,
                t.elapsed().as_secs_f32()
            );
            let row: Vec<Vec<[u8; 3]>> = views.iter().map(|&v| render(&shape, v, &color)).collect();
            // Interleave the views into one row of pixels.
            let mut img = vec![[255u8; 3]; (CELL * CELL * cols) as usize];
            for y in 0..CELL {
                for (c, view) in row.iter().enumerate() {
                    for x in 0..CELL {
                        img[(y * CELL * cols + c as u32 * CELL + x) as usize] =
                            view[(y * CELL + x) as usize];
                    }
                }
            }
            rows.push(img);
            nrows += 1;
        }
    }
    let (w, h) = (CELL * cols, CELL * nrows);
    let mut data = Vec::with_capacity((w * h * 3) as usize);
    for r in &rows {
        for px in r {
            data.extend_from_slice(px);
        }
    }
    if let Some(parent) = std::path::Path::new(&out).parent() {
        std::fs::create_dir_all(parent).unwrap();
    }
    let file = std::fs::File::create(&out).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header().unwrap().write_image_data(&data).unwrap();
    eprintln!("wrote {out}");
}

fn jet(t: f32) -> [f32; 3] {
    let t = t.clamp(0.0, 1.0);
    let r = (1.5 - (4.0 * t - 3.0).abs()).clamp(0.0, 1.0);
    let g = (1.5 - (4.0 * t - 2.0).abs()).clamp(0.0, 1.0);
    let b = (1.5 - (4.0 * t - 1.0).abs()).clamp(0.0, 1.0);
    [r, g, b]
}

const PALETTE: [[f32; 3]; 10] = [
    [0.90, 0.60, 0.30],
    [0.35, 0.60, 0.90],
    [0.55, 0.85, 0.40],
    [0.90, 0.35, 0.40],
    [0.75, 0.55, 0.90],
    [0.95, 0.85, 0.35],
    [0.40, 0.85, 0.85],
    [0.85, 0.50, 0.75],
    [0.60, 0.60, 0.60],
    [0.45, 0.35, 0.25],
];

fn render(shape: &Shape, eye: Vec3, color: &str) -> Vec<[u8; 3]> {
    let m = &shape.mesh;
    let b = mesh::bounding_box(&m.positions);
    let radius = b.size().length() * 0.5;
    let cam = raster::Camera::fit_sphere(b.center(), radius, eye, Vec3::Z, CELL, CELL, 0.04);
    let screen: Vec<Vec3> = m.positions.iter().map(|&p| cam.project(p)).collect();
    let z = raster::rasterize(&screen, &m.faces, CELL, CELL);
    let normals = mesh::normals::face_normals(m);
    let light = (cam.eye_dir + cam.up * 0.6 + cam.right * 0.3).normalize();
    let parts = shape.vertex_part();
    // `latent`: the family's first modality.
    let latent = if color == "latent" {
        Some(shape.latent[0].1.as_slice())
    } else {
        Modality::from_name(color).and_then(|md| shape.latent(md))
    };
    z.face
        .iter()
        .enumerate()
        .map(|(i, &f)| {
            if f == raster::NO_FACE {
                return [255, 255, 255];
            }
            let face = m.faces[f as usize];
            let n = normals[f as usize];
            let shade = 0.25 + 0.75 * n.dot(light).abs();
            let (x, y) = (
                (i as u32 % CELL) as f32 + 0.5,
                (i as u32 / CELL) as f32 + 0.5,
            );
            let w = raster::barycentric(&screen, &face, glam::Vec2::new(x, y));
            let base = match latent {
                // Interpolate the latent value at the pixel.
                Some(l) => jet(w.x * l[face[0] as usize]
                    + w.y * l[face[1] as usize]
                    + w.z * l[face[2] as usize]),
                // The part of the nearest corner.
                None => {
                    let k = if w.x >= w.y && w.x >= w.z {
                        0
                    } else if w.y >= w.z {
                        1
                    } else {
                        2
                    };
                    PALETTE[parts[face[k] as usize] as usize % PALETTE.len()]
                }
            };
            base.map(|c| (c * shade * 255.0).clamp(0.0, 255.0) as u8)
        })
        .collect()
}
