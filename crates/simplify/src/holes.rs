//! Closing holes: every boundary loop of the surface gets a cap.
//!
//! A papercraft model is a closed paper surface, so an open scan (the Stanford bunny's base, a
//! teapot without its lid) needs caps before it is unfolded. Each boundary loop, traced along its
//! half-edges, is capped with a fan around a new vertex at the loop's centroid (one triangle for
//! a loop of three). Cap faces are wound opposite to the loop, so the result stays consistently
//! oriented. The fan is exact for planar convex holes and a reasonable patch otherwise; the
//! simplifier then smooths it into the surrounding surface.

use mesh::Mesh;
use mesh::topology::{Edges, half_edge_ends};

/// What [`close_holes`] did.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct HoleReport {
    /// Boundary loops found and capped.
    pub holes: usize,
    /// Boundary edges before capping.
    pub boundary_edges: usize,
    pub added_faces: usize,
}

/// Caps every boundary loop; `values` get the mean value of a loop at its new centre vertex.
pub fn close_holes(mesh: &Mesh, values: Option<&[f32]>) -> (Mesh, Option<Vec<f32>>, HoleReport) {
    let edges = Edges::build(&mesh.faces);
    let mut boundary: Vec<(u32, u32)> = (0..edges.len())
        .filter(|&e| !edges.is_degenerate(e) && edges.is_boundary(e))
        .map(|e| half_edge_ends(&mesh.faces, edges.half_edges(e)[0]))
        .collect();
    let mut report = HoleReport {
        boundary_edges: boundary.len(),
        ..HoleReport::default()
    };
    let mut out = mesh.clone();
    let mut out_values = values.map(<[f32]>::to_vec);
    if boundary.is_empty() {
        return (out, out_values, report);
    }
    boundary.sort_unstable();
    let mut used = vec![false; boundary.len()];
    // Outgoing boundary half-edges of a vertex: a range of the sorted list.
    let outgoing = |v: u32| {
        let lo = boundary.partition_point(|e| e.0 < v);
        let hi = boundary.partition_point(|e| e.0 <= v);
        lo..hi
    };
    for start in 0..boundary.len() {
        if used[start] {
            continue;
        }
        let mut cycle = vec![boundary[start]];
        used[start] = true;
        let first = boundary[start].0;
        let mut at = boundary[start].1;
        while at != first {
            let Some(next) = outgoing(at).find(|&i| !used[i]) else {
                break;
            };
            used[next] = true;
            cycle.push(boundary[next]);
            at = boundary[next].1;
        }
        if at != first || cycle.len() < 3 {
            continue; // an open chain (non-manifold boundary): leave it
        }
        report.holes += 1;
        if cycle.len() == 3 {
            out.faces.push([cycle[0].0, cycle[2].0, cycle[1].0]);
            report.added_faces += 1;
            continue;
        }
        let centre = cycle
            .iter()
            .map(|&(a, _)| mesh.positions[a as usize].as_dvec3())
            .sum::<glam::DVec3>()
            / cycle.len() as f64;
        let c = out.positions.len() as u32;
        out.positions.push(centre.as_vec3());
        if let (Some(ov), Some(v)) = (&mut out_values, values) {
            let mean = cycle
                .iter()
                .map(|&(a, _)| v[a as usize] as f64)
                .sum::<f64>()
                / cycle.len() as f64;
            ov.push(mean as f32);
        }
        if let Some(parts) = &mut out.parts {
            let p = parts.vertex_part[cycle[0].0 as usize];
            parts.vertex_part.push(p);
        }
        for &(a, b) in &cycle {
            out.faces.push([b, a, c]);
            report.added_faces += 1;
        }
    }
    (out, out_values, report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_meshes::uv_sphere;
    use mesh::check::{CheckOptions, check_mesh};

    #[test]
    fn a_sphere_with_its_cap_removed_is_closed_again() {
        let mut m = uv_sphere(10.0, 10, 12);
        // Drop the 12 north-pole faces: a 12-edge hole.
        m.faces.retain(|f| !f.contains(&0));
        m.remove_unreferenced();
        let values: Vec<f32> = (0..m.positions.len()).map(|i| i as f32).collect();
        let (c, v, r) = close_holes(&m, Some(&values));
        assert_eq!((r.holes, r.boundary_edges, r.added_faces), (1, 12, 12));
        let check = check_mesh(&c, &CheckOptions::default());
        assert!(check.watertight, "{check}");
        assert!(check.volume_mm3 > 0.0);
        let v = v.unwrap();
        assert_eq!(v.len(), c.positions.len());
        let mean = (0..12).map(|i| i as f32).sum::<f32>() / 12.0;
        assert!((v[v.len() - 1] - mean).abs() < 1e-4);
    }

    #[test]
    fn closed_meshes_are_unchanged() {
        let m = uv_sphere(10.0, 6, 6);
        let (c, _, r) = close_holes(&m, None);
        assert_eq!(c, m);
        assert_eq!(r.holes, 0);
    }
}
