//! Part labels that survive a round trip through OBJ groups.
//!
//! The OBJ writer (`meshio::obj::write_obj`) starts a group whenever the part of a face's first
//! vertex changes, and the reader gives each vertex the group of the first face that uses it
//! (groups of the same name are one part, named in first-seen order). So labels come back
//! unchanged when, for every vertex, the first face that uses it starts at a vertex of the same
//! part. [`make_obj_stable`] orders and rotates the faces (rotation keeps the winding) so that
//! holds:
//! 1. faces whose three vertices share a part, part by part, in mesh order;
//! 2. for each vertex still unclaimed (all its faces straddle a part boundary), a face through it
//!    whose other vertices are already claimed or of its part, started at it;
//! 3. the rest, grouped by the part of their first vertex.
//!
//! When step 2 finds no such face (a vertex whose faces all reach unclaimed vertices of other
//! parts, which only happens on slivers of a part one vertex wide), the vertex takes the part of
//! the face that claims it: the only case where a label moves. Parts that end up without
//! vertices are dropped and the rest are numbered in the order the file will name them.

use crate::latent::PartSpec;
use mesh::{Mesh, PartLabels};

/// Orders `mesh.faces` so that `labels` (one part id per vertex, into `parts`) survive OBJ
/// groups; sets `mesh.parts` and returns the parts in their new numbering.
pub fn make_obj_stable(mesh: &mut Mesh, mut labels: Vec<u32>, parts: &[PartSpec]) -> Vec<PartSpec> {
    let n = mesh.positions.len();
    let faces = std::mem::take(&mut mesh.faces);
    let vf = mesh::topology::vertex_faces(n, &faces);
    let mut claimed = vec![false; n];
    let mut emitted = vec![false; faces.len()];
    let mut order: Vec<[u32; 3]> = Vec::with_capacity(faces.len());
    let emit = |f: usize,
                start: usize,
                order: &mut Vec<[u32; 3]>,
                claimed: &mut Vec<bool>,
                emitted: &mut Vec<bool>| {
        let g = faces[f];
        let r = [g[start], g[(start + 1) % 3], g[(start + 2) % 3]];
        for &v in &r {
            claimed[v as usize] = true;
        }
        emitted[f] = true;
        order.push(r);
    };
    // 1. Faces inside one part.
    for part in 0..parts.len() as u32 {
        for (f, g) in faces.iter().enumerate() {
            if g.iter().all(|&v| labels[v as usize] == part) {
                emit(f, 0, &mut order, &mut claimed, &mut emitted);
            }
        }
    }
    // 2. One face per unclaimed vertex, started at it.
    for v in 0..n {
        if claimed[v] {
            continue;
        }
        let mine = labels[v];
        let fits = |f: u32| {
            faces[f as usize]
                .iter()
                .all(|&u| u as usize == v || claimed[u as usize] || labels[u as usize] == mine)
        };
        let row = vf.row(v);
        let f = row.iter().copied().find(|&f| fits(f)).or_else(|| {
            // No face fits: the vertex joins the part of a face started at a claimed neighbour,
            // or failing that at any face through it.
            row.first().copied()
        });
        let Some(f) = f else { continue };
        let g = faces[f as usize];
        let start = if fits(f) {
            g.iter().position(|&u| u as usize == v).unwrap()
        } else {
            let s = (0..3)
                .find(|&i| claimed[g[i] as usize])
                .unwrap_or_else(|| g.iter().position(|&u| u as usize == v).unwrap());
            let l = labels[g[s] as usize];
            for &u in &g {
                if !claimed[u as usize] {
                    labels[u as usize] = l;
                }
            }
            s
        };
        emit(f as usize, start, &mut order, &mut claimed, &mut emitted);
    }
    // 3. The rest, grouped by the part of the vertex they start at.
    let mut rest: Vec<(u32, [u32; 3])> = (0..faces.len())
        .filter(|&f| !emitted[f])
        .map(|f| {
            let g = faces[f];
            (labels[g[0] as usize], g)
        })
        .collect();
    rest.sort_by_key(|(l, _)| *l);
    order.extend(rest.into_iter().map(|(_, g)| g));
    // Number the parts in the order the file names them (first face of each group).
    let mut new_id = vec![u32::MAX; parts.len()];
    let mut kept = Vec::new();
    for f in &order {
        let l = labels[f[0] as usize] as usize;
        if new_id[l] == u32::MAX {
            new_id[l] = kept.len() as u32;
            kept.push(parts[l].clone());
        }
    }
    for l in &mut labels {
        *l = new_id[*l as usize];
        debug_assert_ne!(*l, u32::MAX);
    }
    mesh.faces = order;
    mesh.parts = Some(PartLabels {
        names: kept.iter().map(|s| s.name.clone()).collect(),
        vertex_part: labels,
    });
    kept
}

/// The labels an OBJ reader would give: each vertex takes the part of the first face's first
/// vertex among the faces that use it (for tests and checks).
pub fn labels_as_read(mesh: &Mesh) -> Vec<u32> {
    let parts = &mesh.parts.as_ref().expect("labels").vertex_part;
    let mut out = vec![u32::MAX; mesh.positions.len()];
    for f in &mesh.faces {
        let g = parts[f[0] as usize];
        for &v in f {
            if out[v as usize] == u32::MAX {
                out[v as usize] = g;
            }
        }
    }
    out
}
