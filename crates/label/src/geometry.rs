//! What the page needs of a mesh: positions, vertex normals, faces and coverage regions, in one
//! little-endian binary payload; and the framing (centre and radius) of its first view.
//!
//! Payload layout (all little-endian, 4-byte aligned):
//!
//! | bytes | content |
//! |---|---|
//! | 4 | magic `TMSH` |
//! | 4 | u32 version (1) |
//! | 4 | u32 vertex count `n` |
//! | 4 | u32 face count `f` |
//! | 12 n | f32 positions (mm, canonical numbering) |
//! | 12 n | f32 unit vertex normals |
//! | 12 f | u32 face indices |
//! | n, padded to 4 | u8 coverage region per vertex |
//!
//! Coverage regions drive the "spread your picks" hint (paper section 3: "We asked users to try
//! to select vertices over the whole mesh"): [`coverage_regions`] splits the vertices into `k`
//! areas around seeds placed by farthest-point sampling, and the page highlights the area with the
//! fewest picks.

use glam::Vec3;
use mesh::Mesh;

/// Payload format version.
pub const PAYLOAD_VERSION: u32 = 1;

/// Splits vertices into at most `k` areas: seeds by farthest-point sampling (starting from the
/// vertex farthest from the centroid), each vertex in the area of its nearest seed (Euclidean).
/// Deterministic.
pub fn coverage_regions(positions: &[Vec3], k: usize) -> Vec<u8> {
    let n = positions.len();
    let k = k.clamp(1, 255).min(n.max(1));
    if n == 0 {
        return Vec::new();
    }
    let centroid = positions.iter().copied().sum::<Vec3>() / n as f32;
    let first = argmax(positions.iter().map(|p| p.distance_squared(centroid)));
    let mut nearest = vec![f32::INFINITY; n];
    let mut region = vec![0u8; n];
    let mut seed = first;
    for r in 0..k {
        let s = positions[seed];
        for (i, p) in positions.iter().enumerate() {
            let d = p.distance_squared(s);
            if d < nearest[i] {
                nearest[i] = d;
                region[i] = r as u8;
            }
        }
        seed = argmax(nearest.iter().copied());
    }
    region
}

fn argmax(values: impl Iterator<Item = f32>) -> usize {
    let mut best = (0, f32::NEG_INFINITY);
    for (i, v) in values.enumerate() {
        if v > best.1 {
            best = (i, v);
        }
    }
    best.0
}

/// The centre of the bounding box and the radius of the sphere about it that holds every
/// vertex (mm). The page's first view frames this sphere like `raster::Camera::fit_sphere` with
/// a 5% margin, looking at the mesh's front with its up axis on top.
pub fn framing(positions: &[Vec3]) -> (Vec3, f32) {
    let b = mesh::bounding_box(positions);
    let c = if b.is_empty() { Vec3::ZERO } else { b.center() };
    let r = positions
        .iter()
        .map(|p| p.distance(c))
        .fold(0.0f32, f32::max);
    (c, r.max(1e-3))
}

/// Encodes the payload described in the module docs.
pub fn encode(mesh: &Mesh, regions: &[u8]) -> Vec<u8> {
    let n = mesh.positions.len();
    let f = mesh.faces.len();
    let normals = mesh::normals::vertex_normals(mesh);
    let mut out = Vec::with_capacity(16 + 24 * n + 12 * f + n + 4);
    out.extend_from_slice(b"TMSH");
    for v in [PAYLOAD_VERSION, n as u32, f as u32] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    for p in &mesh.positions {
        for c in p.to_array() {
            out.extend_from_slice(&c.to_le_bytes());
        }
    }
    for nrm in &normals {
        let nrm = if nrm.is_finite() { *nrm } else { Vec3::Z };
        for c in nrm.to_array() {
            out.extend_from_slice(&c.to_le_bytes());
        }
    }
    for tri in &mesh.faces {
        for v in tri {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    out.extend_from_slice(regions);
    while !out.len().is_multiple_of(4) {
        out.push(0);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regions_cover_a_line_of_points_in_contiguous_runs() {
        let p: Vec<Vec3> = (0..100).map(|i| Vec3::new(i as f32, 0.0, 0.0)).collect();
        let r = coverage_regions(&p, 4);
        let mut seen = r.clone();
        seen.dedup();
        assert_eq!(seen.len(), 4, "four contiguous areas: {seen:?}");
        // Farthest-point seeds at 0, 99, 49 and 24: areas of 13, 25, 25 and 37 points.
        for a in 0..4u8 {
            let c = r.iter().filter(|&&x| x == a).count();
            assert!((12..=38).contains(&c), "area {a}: {c}");
        }
    }

    #[test]
    fn payload_has_the_documented_layout() {
        let m = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![[0, 1, 2]], None).unwrap();
        let bytes = encode(&m, &[0, 0, 1]);
        assert_eq!(&bytes[..4], b"TMSH");
        assert_eq!(bytes.len(), 16 + 36 + 36 + 12 + 4);
        assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()), 3);
        // Vertex 1 is (1, 0, 0); its normal is +Z.
        assert_eq!(f32::from_le_bytes(bytes[28..32].try_into().unwrap()), 1.0);
        assert_eq!(f32::from_le_bytes(bytes[60..64].try_into().unwrap()), 1.0);
        assert_eq!(bytes[16 + 72 + 12 + 2], 1);
    }
}
