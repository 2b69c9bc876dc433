//! Every SVG page of the shared real meshes' nets renders with `rsvg-convert` (issue 6): the
//! meshes simplified to 300 and 1,000 faces, unfolded with a smooth saliency into the default
//! stocks, each page written by `write_page` and rendered to a PNG that must be a real,
//! non-blank image of the page's size.
//!
//! The meshes are research-only fixtures read from `TACTILE_SHARED_MESHES` (default
//! `<repo>/../shared/meshes`); the test prints a note and passes when they or `rsvg-convert` are
//! absent (`make test` installs `librsvg2-bin`).

use mesh::{Mesh, Units};
use simplify::{SimplifyOptions, Target, simplify_mesh};
use std::path::Path;
use std::process::Command;
use unfold::{PapercraftOptions, Scale, default_stocks, papercraft};

fn load(path: &Path) -> Mesh {
    let bytes = std::fs::read(path).unwrap();
    let ext = path.extension().and_then(|e| e.to_str());
    let mut m = meshio::read_canonical(&bytes, ext)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .mesh;
    let u = Units::guess(&mesh::bounding_box(&m.positions));
    m.scale(u.to_mm());
    m
}

/// Width and height of a PNG from its IHDR chunk.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "not a PNG");
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

#[test]
fn every_page_of_the_shared_meshes_nets_renders_with_rsvg_convert() {
    let Some(dir) = testmeshes::shared::shared_meshes_dir() else {
        eprintln!("note: shared meshes not found (set TACTILE_SHARED_MESHES); skipping");
        return;
    };
    if Command::new("rsvg-convert")
        .arg("--version")
        .output()
        .is_err()
    {
        eprintln!("note: rsvg-convert not installed (apt install librsvg2-bin); skipping");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let files = testmeshes::shared::mesh_files(&dir);
    assert!(!files.is_empty());
    let mut pages = 0;
    for f in files {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        let m = load(&f);
        for faces in [300, 1000] {
            let s = match simplify_mesh(
                &m,
                None,
                &SimplifyOptions {
                    target: Target::Faces(faces),
                    ..Default::default()
                },
            ) {
                Ok(s) => s,
                Err(simplify::SimplifyError::MoreThanInput { .. }) => continue,
                Err(e) => panic!("{name}: {e}"),
            };
            let sm = &s.mesh;
            let b = mesh::bounding_box(&sm.positions);
            let sal: Vec<f32> = sm
                .positions
                .iter()
                .map(|p| ((*p - b.min) / b.size().max(mesh::Vec3::splat(1e-6))).z)
                .collect();
            let options = PapercraftOptions {
                scale: Scale::LongestSideMm(150.0),
                title: name.clone(),
                ..PapercraftOptions::default()
            };
            let pc = papercraft(
                sm,
                Some(&sal),
                &default_stocks(),
                &options,
                &progress::Silent,
            )
            .unwrap_or_else(|e| panic!("{name} at {faces}: {e}"));
            for (i, page) in pc.drawing.pages.iter().enumerate() {
                let svg = tmp.path().join(format!("{name}-{faces}-{i}.svg"));
                let png = svg.with_extension("png");
                let mut out = Vec::new();
                papersvg::write_page(&mut out, page, &name, &papersvg::SvgOptions::default())
                    .unwrap();
                std::fs::write(&svg, &out).unwrap();
                // 25.4 px per inch: one pixel per millimetre.
                let r = Command::new("rsvg-convert")
                    .args(["-d", "25.4", "-p", "25.4", "-b", "white", "-o"])
                    .arg(&png)
                    .arg(&svg)
                    .output()
                    .unwrap();
                assert!(
                    r.status.success(),
                    "{name} at {faces}, page {i}: rsvg-convert failed: {}",
                    String::from_utf8_lossy(&r.stderr)
                );
                let bytes = std::fs::read(&png).unwrap();
                let (w, h) = png_size(&bytes);
                let (pw, ph) = (page.width_mm.round() as u32, page.height_mm.round() as u32);
                assert!(
                    w.abs_diff(pw) <= 1 && h.abs_diff(ph) <= 1,
                    "{name} at {faces}, page {i}: {w} x {h} px for a {pw} x {ph} mm page"
                );
                // Lines drawn: a blank page compresses to a few hundred bytes.
                assert!(
                    bytes.len() > 2000,
                    "{name} at {faces}, page {i}: the rendered page looks blank"
                );
                pages += 1;
            }
        }
    }
    eprintln!("{pages} pages rendered");
    assert!(pages > 0);
}
