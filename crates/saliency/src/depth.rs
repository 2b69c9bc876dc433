//! Depth images of a mesh from every viewpoint (paper section 4.1), rendered by the project's one
//! rasterizer (`raster`), in parallel over views.
//!
//! Each image is orthographic, `frame.image_px` pixels square, and records per pixel the depth in
//! millimetres along the view direction (larger = farther) and the face seen there.

use crate::views::{Frame, Viewpoint};
use glam::Vec3;
use mesh::Mesh;
use raster::{Camera, ZBuffer, rasterize_serial};
use rayon::prelude::*;

/// One rendered view.
#[derive(Clone, Debug)]
pub struct DepthView {
    pub camera: Camera,
    pub zbuffer: ZBuffer,
    /// Every vertex in screen space: x, y in pixels (row 0 at the top), depth in mm.
    pub screen: Vec<Vec3>,
}

impl DepthView {
    /// Millimetres of depth that one pixel width spans (the image plane's scale).
    pub fn mm_per_pixel(&self) -> f32 {
        self.camera.mm_per_pixel()
    }
}

/// Renders `mesh` from every viewpoint, in parallel over views.
pub fn render_views(mesh: &Mesh, frame: &Frame, views: &[Viewpoint]) -> Vec<DepthView> {
    views
        .par_iter()
        .map(|v| render_view(mesh, frame, v))
        .collect()
}

/// Renders one view.
pub fn render_view(mesh: &Mesh, frame: &Frame, view: &Viewpoint) -> DepthView {
    let camera = frame.camera(view);
    let screen: Vec<Vec3> = mesh.positions.iter().map(|&p| camera.project(p)).collect();
    // Views already run in parallel: each one rasterizes on its own thread.
    let zbuffer = rasterize_serial(&screen, &mesh.faces, camera.width, camera.height);
    DepthView {
        camera,
        zbuffer,
        screen,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synthetic::cube;
    use crate::views::{ViewOptions, viewpoints};
    use glam::Quat;

    #[test]
    fn a_cube_seen_along_each_axis_shows_its_face_at_the_expected_depth() {
        // A 20 mm cube centred at the origin: bounding radius 10 sqrt(3).
        let m = cube(20.0, 4);
        let o = ViewOptions::default();
        let frame = Frame::new(&m, &o).unwrap();
        let views = viewpoints(&o, Quat::IDENTITY);
        let r = render_views(&m, &frame, &views);
        assert_eq!(r.len(), 14);
        for v in &r[..6] {
            let z = &v.zbuffer;
            // The centre pixel shows the near face, 10 mm in front of the centre.
            let c = z.index(150, 150);
            assert!((z.depth[c] + 10.0).abs() < 1e-4, "{}", z.depth[c]);
            // The face covers 20 mm = 20 / mm_per_pixel pixels across, within a pixel per side.
            let side = 20.0 / v.mm_per_pixel();
            let covered = z.covered() as f32;
            assert!((covered.sqrt() - side).abs() < 2.0, "{covered} vs {side}²");
            // Every covered pixel is at depth -10 (an axis view sees one flat face).
            for (i, &d) in z.depth.iter().enumerate() {
                if z.face[i] != raster::NO_FACE {
                    assert!((d + 10.0).abs() < 1e-3);
                }
            }
        }
        // A corner view sees the nearest corner at 10 sqrt(3) mm in front of the centre.
        let z = &r[6].zbuffer;
        let d = z.depth[z.index(150, 150)];
        assert!((d + 10.0 * 3f32.sqrt()).abs() < 0.3, "{d}");
    }
}
