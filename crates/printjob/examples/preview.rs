//! Renders the demo print to PNG to look at: the screwdriver's parts coloured by material, seen
//! from outside, and a slice through its axis (the x = 0 plane) showing which material fills the
//! inside, each part's solid sampled at 0.2 mm by the voxelizer's inside test.
//!
//! `cargo run --release -p printjob --example preview -- OUT_DIR [VOXEL_MM]`

use glam::Vec3;
use printjob::*;
use progress::Silent;
use raster::{Camera, NO_FACE, rasterize};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| ".".into()));
    let voxel_mm: f32 = std::env::args().nth(2).map_or(Ok(0.5), |s| s.parse())?;
    std::fs::create_dir_all(&out)?;
    let mesh = testmeshes::screwdriver();
    let saliency = testmeshes::bump_along(&mesh, Vec3::Z, 55.0, 30.0);
    let set_path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../profiles/materials/tpu-petg-pla.toml");
    let set = read_materials(std::fs::File::open(set_path)?)?;
    let options = PrintOptions {
        voxel: voxelize::VoxelOptions {
            voxel_mm,
            ..Default::default()
        },
        ..Default::default()
    };
    let job = plan_print(&mesh, &saliency, &set, &options, &Silent)?;
    let path = out.join("preview.png");
    render(&job, &set, &path)?;
    eprintln!("wrote {}", path.display());
    let path = out.join("preview-slice.png");
    slice(&job, &set, &path)?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// The x = 0 section: each pixel is a 0.2 mm sample coloured by the part containing it.
fn slice(
    job: &PrintJob,
    set: &MaterialSet,
    path: &std::path::Path,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut b = mesh::Aabb::EMPTY;
    for p in &job.parts {
        b = b.union(&mesh::bounding_box(&p.mesh.positions));
    }
    let h = 0.2f32;
    let (ny, nz) = (
        (b.size().y / h).ceil() as usize + 3,
        (b.size().z / h).ceil() as usize + 3,
    );
    let grid = voxelize::Grid {
        dims: [1, ny, nz],
        origin: Vec3::new(0.0, b.min.y - h, b.min.z - h),
        voxel_mm: h,
    };
    let mut rgb = vec![255u8; ny * nz * 3];
    for p in &job.parts {
        let s = voxelize::voxelize_on(&p.mesh, grid, &Default::default(), &Silent)?;
        let c = set.materials[p.material].color;
        for (i, &inside) in s.inside.iter().enumerate() {
            if inside {
                let (y, z) = (i % ny, i / ny);
                let px = 3 * ((nz - 1 - z) * ny + y);
                rgb[px..px + 3].copy_from_slice(&c);
            }
        }
    }
    write_png(path, ny as u32, nz as u32, &rgb)
}

fn write_png(
    path: &std::path::Path,
    w: u32,
    h: u32,
    rgb: &[u8],
) -> Result<(), Box<dyn std::error::Error>> {
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut enc = png::Encoder::new(file, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header()?.write_image_data(rgb)?;
    Ok(())
}

fn render(
    job: &PrintJob,
    set: &MaterialSet,
    path: &std::path::Path,
) -> Result<(), Box<dyn std::error::Error>> {
    let (w, h) = (400u32, 1000u32);
    let mut all = mesh::Mesh::default();
    let mut colour = Vec::new();
    for p in &job.parts {
        let m = p.mesh.clone();
        let c = set.materials[p.material].color;
        colour.extend(std::iter::repeat_n(c, m.faces.len()));
        all.append(&m);
    }
    let b = mesh::bounding_box(&all.positions);
    let eye = Vec3::new(1.0, -0.35, 0.25).normalize();
    let camera = Camera::new(b.center(), eye, Vec3::Z, b.size().z * 0.52, w, h);
    let screen: Vec<Vec3> = all.positions.iter().map(|&p| camera.project(p)).collect();
    let z = rasterize(&screen, &all.faces, w, h);
    let normals = mesh::normals::face_normals(&all);
    let light = (eye + Vec3::new(0.0, 0.0, 0.6)).normalize();
    let mut rgb = vec![255u8; (w * h * 3) as usize];
    for (i, &f) in z.face.iter().enumerate() {
        if f == NO_FACE {
            continue;
        }
        let n = normals[f as usize];
        let shade = 0.35 + 0.65 * n.dot(light).max(0.0);
        for k in 0..3 {
            rgb[3 * i + k] = (colour[f as usize][k] as f32 * shade).min(255.0) as u8;
        }
    }
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut enc = png::Encoder::new(file, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header()?.write_image_data(&rgb)?;
    Ok(())
}
