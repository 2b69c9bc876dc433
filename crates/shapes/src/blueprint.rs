//! What a family generator returns ([`Blueprint`]) and the helpers it draws and names parts with.

use crate::latent::{Modality, PartKind, PartSpec, Term};
use crate::mesher::MeshOptions;
use crate::sdf::{Node, PartId};
use glam::Vec3;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// Moves a vertex at a position (upright frame, mm) from the part the tree gives it to another,
/// for regions no primitive isolates (the underside of a lathe body, the top of a wall).
pub type Relabel = Box<dyn Fn(Vec3, PartId) -> PartId + Send + Sync>;

/// A shape before meshing: its SDF tree, its parts (indexed by the leaves' part ids), label
/// overrides and how finely to mesh it.
pub struct Blueprint {
    pub root: Node,
    pub parts: Vec<PartSpec>,
    pub relabel: Option<Relabel>,
    pub mesh: MeshOptions,
}

impl std::fmt::Debug for Blueprint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Blueprint")
            .field("root", &self.root)
            .field("parts", &self.parts)
            .field("relabel", &self.relabel.is_some())
            .field("mesh", &self.mesh)
            .finish()
    }
}

impl Blueprint {
    /// The part of the surface at `p`.
    pub fn part_at(&self, p: Vec3) -> PartId {
        let part = self.root.eval(p).1;
        match &self.relabel {
            Some(f) => f(p, part),
            None => part,
        }
    }
}

/// Draws a family's parameters from the seed and records them by name (for the data summary).
#[derive(Debug)]
pub struct Draw {
    rng: ChaCha8Rng,
    pub record: Vec<(String, f32)>,
}

impl Draw {
    pub fn new(rng: ChaCha8Rng) -> Draw {
        Draw {
            rng,
            record: Vec::new(),
        }
    }

    /// A value uniform in [lo, hi] (mm, degrees or a ratio, as the name says).
    pub fn range(&mut self, name: &str, lo: f32, hi: f32) -> f32 {
        let v = if hi > lo {
            lo + (hi - lo) * self.rng.random::<f32>()
        } else {
            lo
        };
        self.record.push((name.to_string(), v));
        v
    }

    /// One of `n` choices, uniformly.
    pub fn pick(&mut self, name: &str, n: usize) -> usize {
        let i = self.rng.random_range(0..n);
        self.record.push((name.to_string(), i as f32));
        i
    }

    /// True with probability `p`.
    pub fn chance(&mut self, name: &str, p: f64) -> bool {
        let b = self.rng.random_bool(p);
        self.record.push((name.to_string(), b as u8 as f32));
        b
    }

    /// A whole number in [lo, hi].
    pub fn count(&mut self, name: &str, lo: u32, hi: u32) -> u32 {
        let n = self.rng.random_range(lo..=hi);
        self.record.push((name.to_string(), n as f32));
        n
    }
}

/// Collects a family's parts in order; leaves refer to them by the returned ids.
#[derive(Debug, Default)]
pub struct Parts {
    pub specs: Vec<PartSpec>,
}

impl Parts {
    /// Adds a part (its name becomes the OBJ group) and returns its id.
    pub fn add(&mut self, name: &str, kind: PartKind) -> PartId {
        debug_assert!(
            self.specs.iter().all(|s| s.name != name),
            "part {name} twice"
        );
        debug_assert!(!name.contains(char::is_whitespace));
        self.specs.push(PartSpec::new(name, kind));
        (self.specs.len() - 1) as PartId
    }

    /// Overrides the kind's prior for one modality.
    pub fn base(&mut self, part: PartId, modality: Modality, value: f32) {
        self.specs[part as usize].base.push((modality, value));
    }

    /// Adds a variation term inside a part.
    pub fn term(&mut self, part: PartId, modality: Modality, term: Term) {
        self.specs[part as usize].terms.push((modality, term));
    }

    pub fn finish(self, root: Node, mesh: MeshOptions) -> Blueprint {
        Blueprint {
            root,
            parts: self.specs,
            relabel: None,
            mesh,
        }
    }

    /// As [`Parts::finish`], with label overrides.
    pub fn finish_with(
        self,
        root: Node,
        mesh: MeshOptions,
        relabel: impl Fn(Vec3, PartId) -> PartId + Send + Sync + 'static,
    ) -> Blueprint {
        Blueprint {
            root,
            parts: self.specs,
            relabel: Some(Box::new(relabel)),
            mesh,
        }
    }
}
