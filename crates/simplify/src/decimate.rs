//! Decimation with meshoptimizer's attribute-aware edge collapse
//! (`meshopt_simplifyWithAttributes`), keeping the topology.
//!
//! The carried per-vertex value, scaled to 0..1 over its range, is the one attribute, so a
//! collapse across a saliency boundary costs more than one inside a flat region. The result
//! indexes the input's vertices, so every kept vertex keeps its own value exactly: no transfer is
//! needed. Meshoptimizer can stop short of a face target when only topology-changing collapses
//! remain; a second pass without the attribute then tries to go further, and the report says what
//! was reached. Face targets use meshoptimizer's light regularisation (more even triangles,
//! fewer slivers to cut and glue, at a small cost in fidelity); error bounds do not, so the bound
//! means what it says.

use crate::Target;
use mesh::Mesh;

/// What [`decimate`] reached.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct DecimateReport {
    pub target_faces: Option<usize>,
    pub target_error_mm: Option<f64>,
    pub faces: usize,
    /// Meshoptimizer's own estimate of the deviation, mm (its quadric error, made absolute).
    pub estimated_error_mm: f64,
}

fn run(
    mesh: &Mesh,
    indices: &[u32],
    attributes: &[f32],
    weight: f32,
    target: Target,
) -> (Vec<u32>, f32) {
    let positions: Vec<[f32; 3]> = mesh.positions.iter().map(|p| p.to_array()).collect();
    let locks = vec![false; positions.len()];
    let (count, error, options) = match target {
        Target::Faces(n) => (3 * n, 1.0f32, meshopt::SimplifyOptions::RegularizeLight),
        Target::ErrorMm(e) => (12, e as f32, meshopt::SimplifyOptions::ErrorAbsolute),
    };
    let mut reached = 0.0f32;
    let out = meshopt::simplify_with_attributes_and_locks_decoder(
        indices,
        &positions,
        attributes,
        &[weight],
        std::mem::size_of::<f32>(),
        &locks,
        count,
        error,
        options,
        Some(&mut reached),
    );
    let absolute = match target {
        Target::Faces(_) => reached * meshopt::simplify_scale_decoder(&positions),
        Target::ErrorMm(_) => reached,
    };
    (out, absolute)
}

/// Decimates `mesh` to `target`; returns the compacted mesh, the kept vertices' values and the
/// report. A face target at or above the input's count returns the input unchanged.
pub fn decimate(
    mesh: &Mesh,
    values: Option<&[f32]>,
    target: Target,
    value_weight: f32,
) -> (Mesh, Option<Vec<f32>>, DecimateReport) {
    let mut report = DecimateReport {
        target_faces: match target {
            Target::Faces(n) => Some(n),
            _ => None,
        },
        target_error_mm: match target {
            Target::ErrorMm(e) => Some(e),
            _ => None,
        },
        ..Default::default()
    };
    if matches!(target, Target::Faces(n) if n >= mesh.faces.len()) {
        report.faces = mesh.faces.len();
        return (mesh.clone(), values.map(<[f32]>::to_vec), report);
    }
    let indices: Vec<u32> = mesh.faces.iter().flatten().copied().collect();
    let attributes: Vec<f32> = match values {
        Some(v) => {
            let (lo, hi) = v
                .iter()
                .fold((f32::INFINITY, f32::NEG_INFINITY), |(l, h), &x| {
                    (l.min(x), h.max(x))
                });
            let span = if hi > lo { hi - lo } else { 1.0 };
            v.iter().map(|&x| (x - lo) / span).collect()
        }
        None => vec![0.0; mesh.positions.len()],
    };
    let weight = if values.is_some() { value_weight } else { 0.0 };
    let (mut out, mut error) = run(mesh, &indices, &attributes, weight, target);
    if let Target::Faces(n) = target
        && out.len() > 3 * n
        && weight > 0.0
    {
        let (again, e) = run(mesh, &out, &attributes, 0.0, target);
        out = again;
        error = error.max(e);
    }
    // Compact: keep used vertices in first-use order.
    let mut map = vec![u32::MAX; mesh.positions.len()];
    let mut keep: Vec<u32> = Vec::new();
    for &i in &out {
        if map[i as usize] == u32::MAX {
            map[i as usize] = keep.len() as u32;
            keep.push(i);
        }
    }
    let faces: Vec<[u32; 3]> = out
        .chunks_exact(3)
        .map(|c| [map[c[0] as usize], map[c[1] as usize], map[c[2] as usize]])
        .collect();
    let positions = keep.iter().map(|&k| mesh.positions[k as usize]).collect();
    let parts = mesh.parts.as_ref().map(|p| mesh::PartLabels {
        names: p.names.clone(),
        vertex_part: keep.iter().map(|&k| p.vertex_part[k as usize]).collect(),
    });
    let kept_values = values.map(|v| keep.iter().map(|&k| v[k as usize]).collect());
    report.faces = faces.len();
    report.estimated_error_mm = error as f64;
    (
        Mesh {
            positions,
            faces,
            parts,
        },
        kept_values,
        report,
    )
}
