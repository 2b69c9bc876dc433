//! The viewpoints HIT images are drawn from, and which vertices each one shows.
//!
//! Fourteen directions (the same set the saliency engine's views use, paper section 4.1): the six
//! axis directions and the eight cube corners. Every view frames the mesh's bounding sphere (about
//! the bounding-box centre) with a 5% margin, so both views of an image share one scale. Screen up
//! is the mesh's up axis (`--up`: +Y for OBJ, PLY and OFF files, +Z for STL, as `tactile render`),
//! or another axis when looking along it.
//!
//! A vertex is visible in a view when, at its pixel or one of those around it (within one output
//! pixel), nothing in the z-buffer is nearer than the vertex by more than a tolerance: two output
//! pixels' worth of depth plus 0.5% of the radius ([`tolerance`]). The same rule holds at any
//! supersampling, so choosing pairs and drawing them agree.

use glam::Vec3;
use mesh::Mesh;
use raster::{Camera, ZBuffer};

/// The fourteen view directions (from the target towards the viewer), in this order.
pub fn directions() -> [Vec3; 14] {
    let c = 1.0 / 3f32.sqrt();
    [
        Vec3::Z,
        Vec3::NEG_Z,
        Vec3::X,
        Vec3::NEG_X,
        Vec3::Y,
        Vec3::NEG_Y,
        Vec3::new(c, c, c),
        Vec3::new(-c, c, c),
        Vec3::new(c, -c, c),
        Vec3::new(-c, -c, c),
        Vec3::new(c, c, -c),
        Vec3::new(-c, c, -c),
        Vec3::new(c, -c, -c),
        Vec3::new(-c, -c, -c),
    ]
}

/// The bounding-box centre and the radius of the sphere about it holding every vertex (mm).
pub fn framing(positions: &[Vec3]) -> (Vec3, f32) {
    let b = mesh::bounding_box(positions);
    let c = if b.is_empty() { Vec3::ZERO } else { b.center() };
    let r = positions
        .iter()
        .map(|p| p.distance(c))
        .fold(0.0f32, f32::max);
    (c, r.max(1e-3))
}

/// The camera of view `v` for a `px` x `px` image, with `up` (the mesh's up axis) as screen up.
pub fn camera(positions: &[Vec3], v: usize, px: u32, up: Vec3) -> Camera {
    let (c, r) = framing(positions);
    Camera::fit_sphere(c, r, directions()[v], up, px, px, 0.05)
}

/// Projects and rasterizes a mesh for one camera.
pub fn zbuffer(mesh: &Mesh, cam: &Camera) -> (Vec<Vec3>, ZBuffer) {
    let screen: Vec<Vec3> = mesh.positions.iter().map(|&p| cam.project(p)).collect();
    let z = raster::rasterize(&screen, &mesh.faces, cam.width, cam.height);
    (screen, z)
}

/// The depth tolerance (mm) of [`visible`] for views `view_px` pixels across.
pub fn tolerance(radius: f32, view_px: u32) -> f32 {
    let mm_per_px = 2.0 * radius / 0.9 / view_px as f32;
    2.0 * mm_per_px + 0.005 * radius
}

/// Whether the vertex at screen point `q` (from [`zbuffer`]) is visible: some pixel within
/// `reach` pixels has nothing nearer than `q` by more than `tol` mm.
pub fn visible(z: &ZBuffer, q: Vec3, tol: f32, reach: i64) -> bool {
    let (x, y) = (q.x.floor() as i64, q.y.floor() as i64);
    for dy in -reach..=reach {
        for dx in -reach..=reach {
            let (px, py) = (x + dx, y + dy);
            if px < 0 || py < 0 || px >= z.width as i64 || py >= z.height as i64 {
                continue;
            }
            let d = z.depth[z.index(px as u32, py as u32)];
            if d >= q.z - tol {
                return true;
            }
        }
    }
    false
}

/// For every view, which vertices it shows (rendered at `px` x `px`, `up` as screen up).
pub fn visibility(mesh: &Mesh, px: u32, up: Vec3) -> Vec<Vec<bool>> {
    let (_, r) = framing(&mesh.positions);
    let tol = tolerance(r, px);
    (0..directions().len())
        .map(|v| {
            let cam = camera(&mesh.positions, v, px, up);
            let (screen, z) = zbuffer(mesh, &cam);
            screen.iter().map(|&q| visible(&z, q, tol, 1)).collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit cube, 12 triangles, and a second small cube hidden behind it along -Z.
    fn cubes() -> Mesh {
        let mut p = Vec::new();
        let mut f = Vec::new();
        for (offset, size) in [(Vec3::ZERO, 10.0f32), (Vec3::new(0.0, 0.0, -20.0), 2.0)] {
            let base = p.len() as u32;
            for i in 0..8 {
                let c = Vec3::new(
                    (i & 1) as f32 - 0.5,
                    ((i >> 1) & 1) as f32 - 0.5,
                    ((i >> 2) & 1) as f32 - 0.5,
                );
                p.push(offset + c * size);
            }
            for q in [
                [0, 2, 3, 1],
                [4, 5, 7, 6],
                [0, 1, 5, 4],
                [2, 6, 7, 3],
                [1, 3, 7, 5],
                [0, 4, 6, 2],
            ] {
                f.push([base + q[0], base + q[1], base + q[2]]);
                f.push([base + q[0], base + q[2], base + q[3]]);
            }
        }
        Mesh::new(p, f, None).unwrap()
    }

    #[test]
    fn front_corners_are_visible_and_the_hidden_cube_is_not() {
        let m = cubes();
        let vis = visibility(&m, 200, Vec3::Y);
        // View 6 looks from the (+, +, +) corner: that corner shows, the opposite one (hidden
        // behind the cube's centre) does not.
        assert!(vis[6][7]);
        assert!(!vis[6][0]);
        // View 0 looks from +Z: the small cube behind the big one is hidden.
        for v in 8..16 {
            assert!(!vis[0][v], "hidden vertex {v}");
        }
        // From -Z the small cube shows.
        assert!((8..16).any(|v| vis[1][v]));
        // Every corner of the big cube shows in some view.
        for v in 0..8 {
            assert!(vis.iter().any(|w| w[v]), "vertex {v}");
        }
    }
}
