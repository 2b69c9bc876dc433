//! Optional simplification of a part under an error bound in mm (meshoptimizer's edge-collapse
//! simplifier with absolute error).
//!
//! Shared surfaces must stay shared, so every vertex on a boundary between two parts is locked
//! (as are the vertices the repair added or moved): only the outer surface away from other
//! materials is simplified, and the seams where parts meet on the outside stay where they are in
//! both parts. The edge collapses can break the link condition where two sheets of a part run
//! close together (leaving a fin of two opposite faces, or an edge with four faces): fins are
//! cancelled, and around any other defect the vertices are locked and the simplification rerun,
//! a few times at most; if the result is still not closed and manifold, the part stays as it was.

use glam::Vec3;
use mesh::Mesh;
use mesh::topology::{Edges, vertex_faces};
use meshopt::SimplifyOptions;

/// How many times the simplification is rerun with more vertices locked.
const ATTEMPTS: usize = 8;

/// Simplifies a closed part; `None` when no closed, manifold result was found. `locked` grows
/// by the vertices locked around defects.
pub(crate) fn simplify_closed(
    part: &Mesh,
    locked: &mut [bool],
    max_error_mm: f32,
) -> Option<(Mesh, f32)> {
    let rings = vertex_faces(part.positions.len(), &part.faces);
    for _ in 0..ATTEMPTS {
        let (faces, error) = simplify(&part.positions, &part.faces, locked, max_error_mm);
        let faces = mesh::repair::drop_duplicate_faces(&faces);
        let bad = defective_vertices(part.positions.len(), &faces);
        if bad.is_empty() && !faces.is_empty() {
            let mut m = Mesh {
                positions: part.positions.clone(),
                faces,
                parts: None,
            };
            m.remove_unreferenced();
            return Some((m, error));
        }
        // Lock the defects and the original one-ring around them.
        for v in bad {
            for &f in rings.row(v as usize) {
                for &w in &part.faces[f as usize] {
                    locked[w as usize] = true;
                }
            }
        }
    }
    None
}

/// Vertices on an edge without exactly two consistently wound faces, or with several fans.
fn defective_vertices(n: usize, faces: &[[u32; 3]]) -> Vec<u32> {
    let edges = Edges::build(faces);
    let mut bad = vec![false; n];
    for e in 0..edges.len() {
        if edges.valence(e) != 2 || !edges.is_consistent(faces, e) || edges.is_degenerate(e) {
            for v in edges.edges[e] {
                bad[v as usize] = true;
            }
        }
    }
    for (v, _) in crate::repair::pinched(n, faces, &edges) {
        bad[v as usize] = true;
    }
    (0..n as u32).filter(|&v| bad[v as usize]).collect()
}

/// Simplifies `faces` over `positions` with the `locked` vertices fixed; returns the new faces
/// (indices into the same positions) and the error meshoptimizer reports, mm.
pub(crate) fn simplify(
    positions: &[Vec3],
    faces: &[[u32; 3]],
    locked: &[bool],
    max_error_mm: f32,
) -> (Vec<[u32; 3]>, f32) {
    let indices: Vec<u32> = faces.iter().flatten().copied().collect();
    let points: Vec<[f32; 3]> = positions.iter().map(|p| p.to_array()).collect();
    let mut error = 0.0;
    let out = meshopt::simplify_with_locks_decoder(
        &indices,
        &points,
        locked,
        0,
        max_error_mm,
        SimplifyOptions::ErrorAbsolute,
        Some(&mut error),
    );
    (
        out.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
        error,
    )
}
