//! Papercraft-ready coarse meshes (paper section 7.1: "An input mesh is simplified to a smaller
//! number of faces while maintaining the overall shape").
//!
//! [`simplify_mesh`] runs three named stages and carries one per-vertex value (the saliency)
//! through all of them:
//! 1. repair ([`mesh::repair::repair_mesh`]: weld, drop degenerate and duplicate faces, orient
//!    consistently and outward); values follow the vertex each repaired vertex was taken from;
//! 2. [`holes::close_holes`]: every boundary loop gets a fan of faces around its centroid, so an
//!    open scan becomes a closed paper model (a new vertex takes the mean value of its loop);
//! 3. [`decimate::decimate`]: meshoptimizer's attribute-aware edge collapse to a face count or an
//!    error bound; the value is one of the attributes, so collapses keep saliency boundaries, and
//!    every kept vertex keeps its own value.
//!
//! The geometric error reached is measured afterwards by [`deviation::surface_deviation`]: the
//! largest and mean distance, in mm, from the vertices of the repaired input to the simplified
//! surface.

pub mod decimate;
pub mod deviation;
pub mod holes;

use mesh::Mesh;
use mesh::repair::{RepairOptions, RepairReport, repair_mesh};
use std::collections::HashMap;

pub use decimate::{DecimateReport, decimate};
pub use deviation::{Deviation, surface_deviation};
pub use holes::{HoleReport, close_holes};

/// The fewest faces a target may ask for: a tetrahedron, the smallest closed paper model.
pub const MIN_FACES: usize = 4;

/// How far to simplify.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    /// At most this many faces (at least [`MIN_FACES`]). A count equal to the input's keeps the input.
    Faces(usize),
    /// As few faces as possible while the estimated deviation stays below this many mm.
    ErrorMm(f64),
}

/// Settings for [`simplify_mesh`].
#[derive(Clone, Debug)]
pub struct SimplifyOptions {
    pub target: Target,
    /// Weight of the per-vertex value (scaled to 0..1 over its range) against the geometric error
    /// in meshoptimizer's quadrics: 0 ignores it. Default 0.5 (meshoptimizer's own example weight
    /// for normals).
    pub value_weight: f32,
    /// Close boundary loops before simplifying (see [`holes`]). Default true.
    pub close_holes: bool,
    /// Measure the deviation of the result from the input (see [`deviation`]). Default true.
    pub measure: bool,
    pub repair: RepairOptions,
}

impl Default for SimplifyOptions {
    fn default() -> Self {
        SimplifyOptions {
            target: Target::Faces(500),
            value_weight: 0.5,
            close_holes: true,
            measure: true,
            repair: RepairOptions::default(),
        }
    }
}

/// Why a mesh could not be simplified; each message says how to fix the request.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimplifyError {
    #[error(
        "asked for {asked} faces: a closed paper model needs at least {MIN_FACES} (use --faces {MIN_FACES} or more)"
    )]
    TooFewFaces { asked: usize },
    #[error(
        "asked for {asked} faces but the mesh has only {available} after repair: use --faces {available} or fewer (simplification only removes faces)"
    )]
    MoreThanInput { asked: usize, available: usize },
    #[error("the error bound must be a positive number of mm, not {0}")]
    BadError(f64),
    #[error("{values} per-vertex values for {vertices} vertices: give one value per vertex")]
    ValueCount { values: usize, vertices: usize },
    #[error("value {index} is not a finite number ({value})")]
    NonFinite { index: usize, value: f32 },
    #[error("nothing left after repair: every face was degenerate or duplicated")]
    EmptyAfterRepair,
}

/// A simplified mesh and what it took.
#[derive(Clone, Debug)]
pub struct Simplified {
    pub mesh: Mesh,
    /// The carried value of every vertex of `mesh` (when one was given).
    pub values: Option<Vec<f32>>,
    pub report: SimplifyReport,
}

/// What [`simplify_mesh`] did, for report files.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct SimplifyReport {
    pub input_faces: usize,
    pub repaired_faces: usize,
    pub repair: RepairReport,
    pub holes: HoleReport,
    pub decimate: DecimateReport,
    pub output_faces: usize,
    pub output_vertices: usize,
    /// Measured deviation from the repaired input, mm (None when not measured).
    pub deviation: Option<Deviation>,
}

fn key(p: mesh::Vec3) -> [u32; 3] {
    p.to_array().map(|c| if c == 0.0 { 0 } else { c.to_bits() })
}

/// Repairs, closes and simplifies `mesh`, carrying `values` (one per vertex); see the crate docs.
pub fn simplify_mesh(
    mesh: &Mesh,
    values: Option<&[f32]>,
    options: &SimplifyOptions,
) -> Result<Simplified, SimplifyError> {
    if let Some(v) = values {
        if v.len() != mesh.positions.len() {
            return Err(SimplifyError::ValueCount {
                values: v.len(),
                vertices: mesh.positions.len(),
            });
        }
        if let Some(index) = v.iter().position(|x| !x.is_finite()) {
            return Err(SimplifyError::NonFinite {
                index,
                value: v[index],
            });
        }
    }
    match options.target {
        Target::Faces(n) if n < MIN_FACES => return Err(SimplifyError::TooFewFaces { asked: n }),
        Target::ErrorMm(e) if !(e > 0.0 && e.is_finite()) => {
            return Err(SimplifyError::BadError(e));
        }
        _ => {}
    }

    // Stage 1: repair. Welding keeps each group's first vertex and its position, so the value of
    // a repaired vertex is the value of the first input vertex at that exact position.
    let (repaired, repair) = repair_mesh(mesh, &options.repair);
    if repaired.faces.is_empty() {
        return Err(SimplifyError::EmptyAfterRepair);
    }
    let repaired_values = values.map(|v| {
        let mut first: HashMap<[u32; 3], u32> = HashMap::with_capacity(mesh.positions.len());
        for (i, p) in mesh.positions.iter().enumerate() {
            first.entry(key(*p)).or_insert(i as u32);
        }
        repaired
            .positions
            .iter()
            .map(|p| first.get(&key(*p)).map_or(0.0, |&i| v[i as usize]))
            .collect::<Vec<f32>>()
    });
    let repaired_faces = repaired.faces.len();

    // Stage 2: close holes.
    let (closed, closed_values, holes) = if options.close_holes {
        close_holes(&repaired, repaired_values.as_deref())
    } else {
        (
            repaired.clone(),
            repaired_values.clone(),
            HoleReport::default(),
        )
    };

    // Stage 3: decimate.
    if let Target::Faces(n) = options.target
        && n > closed.faces.len()
    {
        return Err(SimplifyError::MoreThanInput {
            asked: n,
            available: closed.faces.len(),
        });
    }
    let (out, out_values, decimate_report) = decimate(
        &closed,
        closed_values.as_deref(),
        options.target,
        options.value_weight,
    );
    // Without decimation every input face is still there: the deviation is zero.
    let decimated = out.faces.len() != closed.faces.len();
    let deviation = options.measure.then(|| {
        if decimated {
            surface_deviation(&repaired.positions, &out)
        } else {
            Deviation::default()
        }
    });
    Ok(Simplified {
        report: SimplifyReport {
            input_faces: mesh.faces.len(),
            repaired_faces,
            repair,
            holes,
            decimate: decimate_report,
            output_faces: out.faces.len(),
            output_vertices: out.positions.len(),
            deviation,
        },
        mesh: out,
        values: out_values,
    })
}

#[cfg(test)]
pub(crate) mod test_meshes {
    use glam::Vec3;
    use mesh::Mesh;

    /// A UV sphere of radius `r` with `rings` x `segments` quads (poles as fans).
    pub fn uv_sphere(r: f32, rings: usize, segments: usize) -> Mesh {
        let mut p = vec![Vec3::new(0.0, 0.0, r)];
        for i in 1..rings {
            let t = std::f32::consts::PI * i as f32 / rings as f32;
            for j in 0..segments {
                let a = std::f32::consts::TAU * j as f32 / segments as f32;
                p.push(Vec3::new(
                    r * t.sin() * a.cos(),
                    r * t.sin() * a.sin(),
                    r * t.cos(),
                ));
            }
        }
        p.push(Vec3::new(0.0, 0.0, -r));
        let south = (p.len() - 1) as u32;
        let id = |i: usize, j: usize| (1 + (i - 1) * segments + j % segments) as u32;
        let mut f = Vec::new();
        for j in 0..segments {
            f.push([0, id(1, j), id(1, j + 1)]);
            f.push([south, id(rings - 1, j + 1), id(rings - 1, j)]);
        }
        for i in 1..rings - 1 {
            for j in 0..segments {
                f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        Mesh::new(p, f, None).unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mesh::check::{CheckOptions, check_mesh};

    #[test]
    fn sphere_reaches_the_target_and_stays_closed() {
        let m = test_meshes::uv_sphere(50.0, 40, 80);
        let values: Vec<f32> = m.positions.iter().map(|p| p.z).collect();
        let s = simplify_mesh(
            &m,
            Some(&values),
            &SimplifyOptions {
                target: Target::Faces(300),
                ..Default::default()
            },
        )
        .unwrap();
        assert!(
            s.mesh.faces.len() <= 300 && s.mesh.faces.len() >= 270,
            "{}",
            s.mesh.faces.len()
        );
        let c = check_mesh(&s.mesh, &CheckOptions::default());
        assert!(c.watertight, "{c}");
        // Each kept vertex keeps its own value: z.
        let v = s.values.unwrap();
        for (p, x) in s.mesh.positions.iter().zip(&v) {
            assert_eq!(p.z, *x);
        }
        let d = s.report.deviation.unwrap();
        assert!(d.max_mm > 0.0 && d.max_mm < 5.0, "{d:?}");
    }

    #[test]
    fn face_counts_out_of_range_are_errors() {
        let m = test_meshes::uv_sphere(10.0, 8, 8);
        let n = m.faces.len();
        let ask = |t| {
            simplify_mesh(
                &m,
                None,
                &SimplifyOptions {
                    target: t,
                    ..Default::default()
                },
            )
        };
        assert_eq!(
            ask(Target::Faces(3)).unwrap_err(),
            SimplifyError::TooFewFaces { asked: 3 }
        );
        assert!(matches!(
            ask(Target::Faces(n + 1)).unwrap_err(),
            SimplifyError::MoreThanInput { .. }
        ));
        assert_eq!(ask(Target::Faces(n)).unwrap().mesh.faces.len(), n);
    }

    #[test]
    fn error_bound_is_respected() {
        let m = test_meshes::uv_sphere(50.0, 40, 80);
        let s = simplify_mesh(
            &m,
            None,
            &SimplifyOptions {
                target: Target::ErrorMm(0.5),
                ..Default::default()
            },
        )
        .unwrap();
        assert!(s.mesh.faces.len() < m.faces.len() / 4);
        // meshoptimizer's bound is an estimate; the measured vertex deviation stays close to it.
        assert!(s.report.deviation.unwrap().max_mm < 1.0);
    }
}
