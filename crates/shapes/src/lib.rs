//! Procedural objects for the training data (paper section 3: the 150 meshes the crowd labelled).
//!
//! Each [`Family`] draws its parameters from a seed, within real-world sizes in millimetres, and
//! builds a signed-distance tree of primitives ([`sdf`]) whose leaves carry part labels. The tree
//! is meshed with surface nets and simplified ([`mesher`]) into a closed, manifold, outward-facing
//! surface of a few thousand faces, every vertex labelled with the part that decides the surface
//! there ([`labels`] keeps the labels exact through OBJ groups). [`latent`] turns parts into the
//! per-vertex saliency the simulated crowd perceives, per modality.
//!
//! ```no_run
//! let shape = shapes::generate(shapes::Family::Mug, 7).unwrap();
//! let grasp = shape.latent(shapes::Modality::Grasp).unwrap();
//! assert_eq!(grasp.len(), shape.mesh.positions.len());
//! ```
//!
//! Output meshes are in tactile's canonical numbering already (no duplicate positions, no unused
//! vertices), so vertex `i` here is vertex `i` of the written file as `meshio::read_canonical`
//! reads it back.

pub mod blueprint;
pub mod families;
pub mod labels;
pub mod latent;
pub mod mesher;
pub mod sdf;

pub use families::Family;
pub use latent::{Modality, PartKind, PartSpec, Term};
pub use mesher::{MeshOptions, MeshStats, MeshingError};

use glam::{Quat, Vec3};
use mesh::Mesh;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// One generated object.
#[derive(Clone, Debug)]
pub struct Shape {
    pub family: Family,
    pub seed: u64,
    /// The surface in the family's upright frame (z up, resting on z = 0 where it has a bottom),
    /// millimetres, with part labels (`mesh.parts`, names = `parts[i].name`).
    pub mesh: Mesh,
    /// The parts present on the surface, indexed by the mesh's part labels.
    pub parts: Vec<PartSpec>,
    /// Latent saliency per vertex for each of the family's modalities.
    pub latent: Vec<(Modality, Vec<f32>)>,
    /// The drawn parameters, by name (mm, degrees, ratios or choice indices).
    pub params: Vec<(String, f32)>,
    pub stats: MeshStats,
}

impl Shape {
    /// The latent saliency for `modality`, when the family has that modality.
    pub fn latent(&self, modality: Modality) -> Option<&[f32]> {
        self.latent
            .iter()
            .find(|(m, _)| *m == modality)
            .map(|(_, v)| v.as_slice())
    }

    /// The part label of every vertex.
    pub fn vertex_part(&self) -> &[u32] {
        &self
            .mesh
            .parts
            .as_ref()
            .expect("shapes always have parts")
            .vertex_part
    }

    /// A copy of the mesh rotated by `rotation` about its bounding-box centre, which is moved to
    /// the origin. Vertex numbering and labels are unchanged.
    pub fn rotated(&self, rotation: Quat) -> Mesh {
        let b = mesh::bounding_box(&self.mesh.positions);
        let c = b.center();
        let mut m = self.mesh.clone();
        for p in &mut m.positions {
            *p = rotation * (*p - c);
        }
        m
    }
}

/// Why a shape could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShapeError {
    #[error("unknown shape family `{0}`: `tactile shapes --list` prints the families")]
    UnknownFamily(String),
    #[error("{family} seed {seed}: {error}")]
    Meshing {
        family: &'static str,
        seed: u64,
        error: MeshingError,
    },
}

/// Generates the member `seed` of `family`: draw, build, mesh, label, latent saliency.
pub fn generate(family: Family, seed: u64) -> Result<Shape, ShapeError> {
    let rng = ChaCha8Rng::seed_from_u64(mix_seed(family as u64, seed));
    let mut draw = blueprint::Draw::new(rng);
    let mut bp = families::blueprint(family, &mut draw);
    bp.root = bp.root.prepare();
    let (mut mesh, stats) =
        mesher::mesh_sdf(&bp.root, &bp.mesh).map_err(|error| ShapeError::Meshing {
            family: family.name(),
            seed,
            error,
        })?;
    let labels: Vec<u32> = mesh
        .positions
        .iter()
        .map(|&p| bp.part_at(p) as u32)
        .collect();
    let parts = labels::make_obj_stable(&mut mesh, labels, &bp.parts);
    let vertex_part = mesh.parts.as_ref().unwrap().vertex_part.clone();
    let latent = family
        .modalities()
        .iter()
        .map(|&m| {
            (
                m,
                latent::latent_saliency(
                    &mesh,
                    &mesh.positions,
                    &vertex_part,
                    &parts,
                    m,
                    &latent::LatentOptions::default(),
                ),
            )
        })
        .collect();
    Ok(Shape {
        family,
        seed,
        mesh,
        parts,
        latent,
        params: draw.record,
        stats,
    })
}

/// A uniformly distributed random rotation (Shoemake's method).
pub fn random_rotation(rng: &mut impl rand::Rng) -> Quat {
    let (u1, u2, u3): (f32, f32, f32) = (rng.random(), rng.random(), rng.random());
    let tau = std::f32::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    Quat::from_xyzw(
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
        b * (tau * u3).cos(),
    )
    .normalize()
}

/// Mixes a stream id into a seed (SplitMix64), so families and stages draw independent numbers.
pub fn mix_seed(stream: u64, seed: u64) -> u64 {
    let mut z = seed
        .wrapping_add(stream.wrapping_mul(0x9E37_79B9_7F4A_7C15))
        .wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Up vector of the families' frame.
pub const UP: Vec3 = Vec3::Z;
