//! Which views see each vertex (paper sections 4.1 and 4.3).
//!
//! A vertex is visible in a view when its projection falls inside the image and nothing lies in
//! front of it there: the face the z-buffer shows at its pixel is one of the vertex's own faces,
//! or the pixel is empty (the vertex sits on the silhouette), or the z-buffer depth is within
//! `visibility_tolerance_px` pixel widths (in mm) of the vertex's own depth. A vertex visible in
//! no view uses the `fallback_views` views where it is least occluded, that is where the surface
//! in front of it is nearest (paper section 4.3: "we can take a set of views even if the vertex is
//! occluded").

use crate::depth::DepthView;
use crate::views::ViewOptions;
use mesh::Mesh;
use raster::NO_FACE;
use rayon::prelude::*;

/// One view a vertex is seen (or, for occluded vertices, looked for) in: the view and the pixel
/// its projection falls in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ViewSample {
    pub view: u16,
    pub x: u16,
    pub y: u16,
    /// True for a fallback view in which the vertex is hidden.
    pub occluded: bool,
}

/// For each vertex of a list, the views it uses, as compressed rows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VertexViews {
    pub offsets: Vec<u32>,
    pub samples: Vec<ViewSample>,
}

impl VertexViews {
    /// The samples of the `i`-th vertex of the list.
    pub fn of(&self, i: usize) -> &[ViewSample] {
        &self.samples[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// How many views see the `i`-th vertex (not counting fallback views).
    pub fn visible_count(&self, i: usize) -> usize {
        self.of(i).iter().filter(|s| !s.occluded).count()
    }
}

/// Where vertex `v` lands in a view: `Ok(sample)` when visible, `Err(gap_mm)` when hidden behind
/// a surface `gap_mm` in front of it (infinite when outside the image).
#[inline]
pub fn classify(
    mesh: &Mesh,
    view: &DepthView,
    v: u32,
    tolerance_mm: f32,
) -> Result<(u16, u16), f32> {
    let s = view.screen[v as usize];
    let z = &view.zbuffer;
    let (w, h) = (z.width as f32, z.height as f32);
    // Points on the image border (within half a pixel) count as inside.
    if !(s.x >= -0.5 && s.y >= -0.5 && s.x < w + 0.5 && s.y < h + 0.5) {
        return Err(f32::INFINITY);
    }
    let x = (s.x.max(0.0) as u32).min(z.width - 1);
    let y = (s.y.max(0.0) as u32).min(z.height - 1);
    let i = z.index(x, y);
    let f = z.face[i];
    if f == NO_FACE || mesh.faces[f as usize].contains(&v) || s.z <= z.depth[i] + tolerance_mm {
        Ok((x as u16, y as u16))
    } else {
        Err(s.z - z.depth[i])
    }
}

/// The views each vertex of `vertices` uses, in view order (fallback views in order of
/// increasing occlusion).
pub fn vertex_views(
    mesh: &Mesh,
    views: &[DepthView],
    vertices: &[u32],
    options: &ViewOptions,
) -> VertexViews {
    const CHUNK: usize = 2048;
    let parts: Vec<(Vec<u32>, Vec<ViewSample>)> = vertices
        .par_chunks(CHUNK)
        .map(|chunk| {
            let mut counts = Vec::with_capacity(chunk.len());
            let mut samples = Vec::with_capacity(chunk.len() * 8);
            let mut hidden: Vec<(f32, u16, u16, u16)> = Vec::with_capacity(views.len());
            for &v in chunk {
                let before = samples.len();
                hidden.clear();
                for (k, view) in views.iter().enumerate() {
                    let tol = options.visibility_tolerance_px * view.mm_per_pixel();
                    match classify(mesh, view, v, tol) {
                        Ok((x, y)) => samples.push(ViewSample {
                            view: k as u16,
                            x,
                            y,
                            occluded: false,
                        }),
                        Err(gap) if gap.is_finite() => {
                            let s = view.screen[v as usize];
                            let z = &view.zbuffer;
                            let x = (s.x.max(0.0) as u32).min(z.width - 1) as u16;
                            let y = (s.y.max(0.0) as u32).min(z.height - 1) as u16;
                            hidden.push((gap, k as u16, x, y));
                        }
                        Err(_) => {}
                    }
                }
                if samples.len() == before {
                    hidden.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                    for &(_, k, x, y) in hidden.iter().take(options.fallback_views as usize) {
                        samples.push(ViewSample {
                            view: k,
                            x,
                            y,
                            occluded: true,
                        });
                    }
                }
                counts.push((samples.len() - before) as u32);
            }
            (counts, samples)
        })
        .collect();
    let mut offsets = Vec::with_capacity(vertices.len() + 1);
    offsets.push(0u32);
    let mut samples = Vec::with_capacity(parts.iter().map(|p| p.1.len()).sum());
    for (counts, s) in parts {
        for c in counts {
            offsets.push(offsets.last().unwrap() + c);
        }
        samples.extend(s);
    }
    VertexViews { offsets, samples }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::depth::render_views;
    use crate::synthetic::cube;
    use crate::views::{Frame, viewpoints};
    use glam::{Quat, Vec3};

    fn all(n: usize) -> Vec<u32> {
        (0..n as u32).collect()
    }

    #[test]
    fn a_vertex_behind_another_surface_is_not_visible_from_the_front() {
        // Two parallel squares facing +Z, 10 mm apart; the back one is smaller, so it is hidden
        // from +Z but seen from -Z.
        let p = vec![
            Vec3::new(-10.0, -10.0, 5.0),
            Vec3::new(10.0, -10.0, 5.0),
            Vec3::new(10.0, 10.0, 5.0),
            Vec3::new(-10.0, 10.0, 5.0),
            Vec3::new(-5.0, -5.0, -5.0),
            Vec3::new(5.0, -5.0, -5.0),
            Vec3::new(5.0, 5.0, -5.0),
            Vec3::new(-5.0, 5.0, -5.0),
            Vec3::new(0.0, 0.0, -5.0),
        ];
        let f = vec![
            [0, 1, 2],
            [0, 2, 3],
            [4, 5, 8],
            [5, 6, 8],
            [6, 7, 8],
            [7, 4, 8],
        ];
        let m = Mesh::new(p, f, None).unwrap();
        let o = ViewOptions::default();
        let frame = Frame::new(&m, &o).unwrap();
        let vp = viewpoints(&o, Quat::IDENTITY);
        let views = render_views(&m, &frame, &vp);
        let front = &views[4]; // +Z
        let back = &views[5]; // -Z
        assert_eq!(vp[4].direction, Vec3::Z);
        let tol = o.visibility_tolerance_px * front.mm_per_pixel();
        for v in 4..9 {
            assert!(
                classify(&m, front, v, tol).is_err(),
                "vertex {v} seen through the front square"
            );
            assert!(
                classify(&m, back, v, tol).is_ok(),
                "vertex {v} hidden from behind"
            );
        }
        for v in 0..4 {
            assert!(classify(&m, front, v, tol).is_ok());
        }
        // The hidden gap is the 10 mm between the squares.
        let gap = classify(&m, front, 8, tol).unwrap_err();
        assert!((gap - 10.0).abs() < 1e-3, "{gap}");
        let vv = vertex_views(&m, &views, &all(9), &o);
        assert!(vv.of(8).iter().all(|s| s.view != 4));
    }

    #[test]
    fn every_vertex_of_a_closed_convex_mesh_is_visible_in_some_view() {
        for m in [testmeshes::icosphere(Vec3::ZERO, 30.0, 3), cube(20.0, 6)] {
            let o = ViewOptions::default();
            let frame = Frame::new(&m, &o).unwrap();
            let views = render_views(&m, &frame, &viewpoints(&o, Quat::IDENTITY));
            let vv = vertex_views(&m, &views, &all(m.positions.len()), &o);
            for i in 0..m.positions.len() {
                assert!(
                    vv.visible_count(i) > 0,
                    "vertex {i} at {} is seen in no view",
                    m.positions[i]
                );
            }
            // And no vertex is seen from a view all its faces turn away from (a convex mesh
            // cannot see its back; silhouette vertices have a face seen edge-on or better).
            let dirs = o.directions.unit_vectors();
            let normals = mesh::normals::face_normals(&m);
            let vf = mesh::topology::vertex_faces(m.positions.len(), &m.faces);
            for i in 0..m.positions.len() {
                for s in vv.of(i) {
                    let d = dirs[s.view as usize];
                    let best = vf
                        .row(i)
                        .iter()
                        .map(|&f| normals[f as usize].dot(d))
                        .fold(-1.0, f32::max);
                    assert!(
                        best > -0.05,
                        "vertex {i} seen from behind in view {}: {best}",
                        s.view
                    );
                }
            }
        }
    }

    #[test]
    fn an_occluded_vertex_uses_its_least_occluded_views() {
        // A vertex in the middle of a closed box is hidden in every view.
        let mut m = cube(20.0, 2);
        let n = m.positions.len() as u32;
        m.positions.push(Vec3::new(0.0, 0.0, 1.0));
        m.positions.push(Vec3::new(1.0, 0.0, 1.0));
        m.positions.push(Vec3::new(0.0, 1.0, 1.0));
        m.faces.push([n, n + 1, n + 2]);
        let o = ViewOptions::default();
        let frame = Frame::new(&m, &o).unwrap();
        let views = render_views(&m, &frame, &viewpoints(&o, Quat::IDENTITY));
        let vv = vertex_views(&m, &views, &[n], &o);
        assert_eq!(vv.of(0).len(), 3);
        assert!(vv.of(0).iter().all(|s| s.occluded));
        // From +Z the inner point is 9 mm behind the top face: the least occluded view.
        assert_eq!(vv.of(0)[0].view, 4);
    }
}
