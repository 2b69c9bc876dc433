//! Which vertex pairs the crowd is asked about, and from which two views each is shown (paper
//! section 3: "we generated images of pairs of vertices on virtual 3D meshes").
//!
//! Choices made here (the paper does not say): vertices are drawn with probability proportional
//! to their area (so dense tessellation does not crowd the pairs), both must be visible together
//! in at least one of the fourteen views, and they must be at least
//! [`PairOptions::min_separation`] of the bounding radius apart, so the two markers never overlap.
//! The first view is the one that faces both vertices best and shows them far apart (the score is
//! the smaller of the two facing cosines plus half their on-screen distance over the bounding
//! diameter, so an end-on view of a long handle loses to a side view); the second is at least 60
//! degrees away and shows as many of the two as possible, so the shape can be read in depth.

use crate::views;
use glam::Vec3;
use mesh::Mesh;
use rand::RngExt;

/// Settings for drawing pairs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairOptions {
    /// Minimum distance between the two vertices, as a fraction of the bounding radius
    /// (default 0.2).
    pub min_separation: f32,
    /// Draws per wanted pair before giving up on a mesh (default 200).
    pub tries_per_pair: usize,
}

impl Default for PairOptions {
    fn default() -> PairOptions {
        PairOptions {
            min_separation: 0.2,
            tries_per_pair: 200,
        }
    }
}

/// What pair drawing needs of a mesh, computed once.
#[derive(Clone, Debug)]
pub struct MeshViews {
    /// `visible[view][vertex]`.
    pub visible: Vec<Vec<bool>>,
    pub normals: Vec<Vec3>,
    pub areas: Vec<f64>,
    pub radius: f32,
    pub positions: Vec<Vec3>,
}

impl MeshViews {
    /// Visibility at `px` x `px` pixels, with `up` (the mesh's up axis) as screen up.
    pub fn new(mesh: &Mesh, px: u32, up: Vec3) -> MeshViews {
        MeshViews {
            visible: views::visibility(mesh, px, up),
            normals: mesh::normals::vertex_normals(mesh),
            areas: mesh::normals::vertex_areas(mesh),
            radius: views::framing(&mesh.positions).1,
            positions: mesh.positions.clone(),
        }
    }

    /// The distance between two vertices on screen in view `v`, over the bounding diameter.
    fn spread(&self, v: usize, a: u32, b: u32) -> f32 {
        let d = self.positions[a as usize] - self.positions[b as usize];
        let dir = views::directions()[v];
        (d - dir * d.dot(dir)).length() / (2.0 * self.radius)
    }

    /// How well view `v` faces vertex `i` (cosine; negative when facing away).
    fn facing(&self, v: usize, i: u32) -> f32 {
        let n = self.normals[i as usize];
        if n.is_finite() {
            n.dot(views::directions()[v])
        } else {
            0.0
        }
    }

    /// Whether some view shows both vertices.
    pub fn seen_together(&self, a: u32, b: u32) -> bool {
        self.visible.iter().any(|w| w[a as usize] && w[b as usize])
    }

    /// The two views for a pair (see the module docs), or `None` when no view shows both.
    pub fn choose_views(&self, a: u32, b: u32) -> Option<[usize; 2]> {
        let dirs = views::directions();
        let both = |v: usize| self.visible[v][a as usize] && self.visible[v][b as usize];
        let first_score =
            |v: usize| self.facing(v, a).min(self.facing(v, b)) + 0.5 * self.spread(v, a, b);
        let first = (0..dirs.len())
            .filter(|&v| both(v))
            .max_by(|&x, &y| first_score(x).total_cmp(&first_score(y)).then(y.cmp(&x)))?;
        let score = |v: usize| {
            let shown = self.visible[v][a as usize] as u32 + self.visible[v][b as usize] as u32;
            (shown, self.facing(v, a) + self.facing(v, b))
        };
        let far = |v: usize| v != first && dirs[v].dot(dirs[first]) <= 0.5;
        let second = (0..dirs.len())
            .filter(|&v| far(v))
            .max_by(|&x, &y| {
                let (sx, fx) = score(x);
                let (sy, fy) = score(y);
                sx.cmp(&sy).then(fx.total_cmp(&fy)).then(y.cmp(&x))
            })
            .unwrap_or((first + 1) % dirs.len());
        Some([first, second])
    }
}

/// Draws an area-weighted vertex among those visible in some view.
fn draw_vertex(cumulative: &[f64], rng: &mut impl rand::Rng) -> u32 {
    let total = *cumulative.last().expect("non-empty");
    let t = rng.random::<f64>() * total;
    cumulative
        .partition_point(|&c| c <= t)
        .min(cumulative.len() - 1) as u32
}

/// Up to `count` distinct pairs of one mesh (fewer when the mesh cannot give more), each with its
/// two views. Deterministic for a given `rng` state.
pub fn sample_pairs(
    mesh: &Mesh,
    mv: &MeshViews,
    count: usize,
    options: &PairOptions,
    avoid: &std::collections::HashSet<(u32, u32)>,
    rng: &mut impl rand::Rng,
) -> Vec<(u32, u32, [usize; 2])> {
    let n = mesh.positions.len();
    let seen: Vec<bool> = (0..n).map(|i| mv.visible.iter().any(|w| w[i])).collect();
    let mut acc = 0.0;
    let cumulative: Vec<f64> = (0..n)
        .map(|i| {
            if seen[i] {
                acc += mv.areas[i].max(0.0);
            }
            acc
        })
        .collect();
    if acc.is_nan() || acc <= 0.0 {
        return Vec::new();
    }
    let min_d = options.min_separation * mv.radius;
    let mut taken = std::collections::HashSet::new();
    let mut out = Vec::new();
    let mut tries = 0;
    while out.len() < count && tries < count * options.tries_per_pair {
        tries += 1;
        let a = draw_vertex(&cumulative, rng);
        let b = draw_vertex(&cumulative, rng);
        let key = (a.min(b), a.max(b));
        if a == b || taken.contains(&key) || avoid.contains(&key) {
            continue;
        }
        if mesh.positions[a as usize].distance(mesh.positions[b as usize]) < min_d {
            continue;
        }
        if let Some(v) = mv.choose_views(a, b) {
            taken.insert(key);
            out.push((a, b, v));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn sphere() -> Mesh {
        // A UV sphere of radius 10 mm.
        let (u, v) = (24, 12);
        let mut p = vec![Vec3::new(0.0, 10.0, 0.0)];
        for j in 1..v {
            let t = j as f32 / v as f32 * std::f32::consts::PI;
            for i in 0..u {
                let a = i as f32 / u as f32 * std::f32::consts::TAU;
                p.push(10.0 * Vec3::new(t.sin() * a.cos(), t.cos(), t.sin() * a.sin()));
            }
        }
        p.push(Vec3::new(0.0, -10.0, 0.0));
        let last = (p.len() - 1) as u32;
        let ring = |j: u32, i: u32| 1 + j * u + i % u;
        let mut f = Vec::new();
        for i in 0..u {
            f.push([0, ring(0, i + 1), ring(0, i)]);
            for j in 0..v - 2 {
                f.push([ring(j, i), ring(j, i + 1), ring(j + 1, i + 1)]);
                f.push([ring(j, i), ring(j + 1, i + 1), ring(j + 1, i)]);
            }
            f.push([last, ring(v - 2, i), ring(v - 2, i + 1)]);
        }
        Mesh::new(p, f, None).unwrap()
    }

    #[test]
    fn pairs_are_distinct_separated_and_shown_together() {
        let m = sphere();
        let mv = MeshViews::new(&m, 200, Vec3::Y);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let pairs = sample_pairs(
            &m,
            &mv,
            40,
            &PairOptions::default(),
            &Default::default(),
            &mut rng,
        );
        assert_eq!(pairs.len(), 40);
        let mut keys = std::collections::HashSet::new();
        for &(a, b, [v1, v2]) in &pairs {
            assert!(keys.insert((a.min(b), a.max(b))));
            assert!(m.positions[a as usize].distance(m.positions[b as usize]) >= 2.0);
            assert!(mv.visible[v1][a as usize] && mv.visible[v1][b as usize]);
            assert_ne!(v1, v2);
            let d = views::directions();
            assert!(d[v1].dot(d[v2]) <= 0.5 + 1e-6);
        }
        // Same seed, same pairs.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let again = sample_pairs(
            &m,
            &mv,
            40,
            &PairOptions::default(),
            &Default::default(),
            &mut rng,
        );
        assert_eq!(pairs, again);
    }

    #[test]
    fn the_first_view_faces_both_vertices() {
        let m = sphere();
        let mv = MeshViews::new(&m, 200, Vec3::Y);
        // Two vertices near the +X side of the equator: the +X view faces both best.
        let near = |target: Vec3| {
            (0..m.positions.len())
                .min_by(|&i, &j| {
                    m.positions[i]
                        .distance(target)
                        .total_cmp(&m.positions[j].distance(target))
                })
                .unwrap() as u32
        };
        let a = near(Vec3::new(10.0, 2.0, 1.0));
        let b = near(Vec3::new(10.0, -2.0, -1.0));
        assert_eq!(mv.choose_views(a, b).unwrap()[0], 2);
    }
}
