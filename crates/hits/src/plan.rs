//! Making the HIT set (paper section 3): pairs to ask about, known pairs for worked examples, a
//! qualification test and controls, and HITs of `per_hit` images of which `controls` are
//! controls, all decided here and recorded in a [`Manifest`]; images are drawn afterwards from it.
//!
//! Known answers are balanced so that answering always A (or always B) fails: the qualification
//! has both answers (3 A and 2 B for 5 items, in shuffled order), and each HIT's controls are half
//! A, half B. Someone answering at random passes the qualification (4 of 5) with probability
//! 4.5% and a HIT's controls (3 of 4) with probability 11%.
//!
//! Everything is deterministic for a seed (ChaCha8); image ids are hashes of the seed and the
//! image's content, so they do not reveal which images are controls.

use crate::known::{KnownPair, ObviousOptions, obvious_pairs};
use crate::manifest::{
    Answer, FORMAT, HitEntry, ImageEntry, Manifest, MeshEntry, QUALIFICATION_ID, Role, Settings,
    VERSION,
};
use crate::pairs::{MeshViews, PairOptions, sample_pairs};
use mesh::Mesh;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rayon::prelude::*;
use std::collections::HashSet;

/// A mesh to make HITs for (loaded by the caller: millimetres, canonical numbering).
#[derive(Clone, Debug)]
pub struct MeshInput {
    /// Its path relative to the HIT folder (`/` separators).
    pub path: String,
    pub sha256: String,
    pub mesh: Mesh,
    /// The size caption for its images, when its units are known.
    pub size_text: Option<String>,
    /// A trusted saliency map (one value per vertex) to draw obvious known pairs from.
    pub saliency: Option<Vec<f32>>,
    /// The mesh's up axis (unit): screen up in its images.
    pub up: glam::Vec3,
}

/// Settings for [`plan`].
#[derive(Clone, Debug, PartialEq)]
pub struct MakeOptions {
    pub modality: String,
    /// Images per HIT (default 24, the paper's; at most [`MAX_PER_HIT`]).
    pub per_hit: usize,
    /// Control images per HIT (default 4).
    pub controls: usize,
    /// Controls a worker must get right for the HIT to be kept (default 3).
    pub min_controls_right: usize,
    /// Qualification items (default 5).
    pub qualification_items: usize,
    /// Qualification items a worker must get right (default 4).
    pub min_qualification_right: usize,
    /// Worked examples in the instructions (default 2, as figure 2a).
    pub examples: usize,
    /// Pairs asked about per mesh (default 40; 1 to [`MAX_PAIRS_PER_MESH`]).
    pub pairs_per_mesh: usize,
    /// Known pairs drawn from each trusted saliency map (default 8).
    pub known_per_mesh: usize,
    /// The URL `public/` will be served from, ending in `/` (default none: relative URLs).
    pub base_url: Option<String>,
    pub seed: u64,
    /// Pixels across each view (default 400; [`MIN_VIEW_PX`] to [`MAX_VIEW_PX`]).
    pub view_px: u32,
    pub pairs: PairOptions,
    pub obvious: ObviousOptions,
}

impl Default for MakeOptions {
    fn default() -> MakeOptions {
        MakeOptions {
            modality: "grasp".into(),
            per_hit: 24,
            controls: 4,
            min_controls_right: 3,
            qualification_items: 5,
            min_qualification_right: 4,
            examples: 2,
            pairs_per_mesh: 40,
            known_per_mesh: 8,
            base_url: None,
            seed: 1,
            view_px: 400,
            pairs: PairOptions::default(),
            obvious: ObviousOptions::default(),
        }
    }
}

/// The most images one HIT may hold: a worker answers each in a few seconds, and a HIT is meant
/// to take minutes (the paper's had 24).
pub const MAX_PER_HIT: usize = 200;
/// The most pairs asked about per mesh (the paper asked about 113 per mesh on average: 17,000
/// over 150 meshes); every pair is an image to draw and to pay a worker for.
pub const MAX_PAIRS_PER_MESH: usize = 10_000;
/// The view sizes allowed, pixels across each of an image's two views (a browser shows the
/// pair side by side; far larger images are only slow to make and to load).
pub const MIN_VIEW_PX: u32 = 32;
pub const MAX_VIEW_PX: u32 = 2048;

/// Why HITs cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    #[error("no meshes to make HITs for")]
    NoMeshes,
    #[error("{0}: the mesh has no faces")]
    EmptyMesh(String),
    #[error(
        "--per-hit {per_hit} with --controls {controls}: a HIT needs at least one pair besides its controls"
    )]
    Sizes { per_hit: usize, controls: usize },
    #[error(
        "the controls need at least {need} right of {controls}, which cannot be: lower the threshold or add controls"
    )]
    Threshold { need: usize, controls: usize },
    #[error(
        "only {found} known pairs usable, but {need} are needed ({qualification} for the qualification, {examples} worked examples and at least {controls} controls): give more known answers (--known FILE or --known-saliency)"
    )]
    TooFewKnown {
        found: usize,
        need: usize,
        qualification: usize,
        examples: usize,
        controls: usize,
    },
    #[error("{mesh}: its saliency map has {got} values but the mesh has {vertices} vertices")]
    SaliencyLength {
        mesh: String,
        got: usize,
        vertices: usize,
    },
    #[error("no pairs could be drawn: every mesh is too small or shows no two vertices together")]
    NoPairs,
    #[error("--base-url must start with https:// or http:// and end with `/`: {0}")]
    BaseUrl(String),
    #[error("--per-hit {0}: give at most {MAX_PER_HIT} images per HIT (the paper's had 24)")]
    PerHit(usize),
    #[error(
        "--pairs-per-mesh {0}: give 1 to {MAX_PAIRS_PER_MESH} (each pair is an image to draw and pay for; the paper asked about 113 per mesh)"
    )]
    PairsPerMesh(usize),
    #[error(
        "--view-px {0}: give {MIN_VIEW_PX} to {MAX_VIEW_PX} pixels across each view (400 is the default)"
    )]
    ViewPx(u32),
}

/// Plans every image and HIT. `known` are trusted pairs from a rankings file (mesh indices into
/// `meshes`); `progress` sees one step per mesh.
pub fn plan(
    meshes: &[MeshInput],
    known: &[KnownPair],
    o: &MakeOptions,
    progress: &dyn progress::Progress,
) -> Result<Manifest, PlanError> {
    check(meshes, o)?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(o.seed);

    // Visibility of every mesh (the expensive part), in parallel.
    progress.start("views", meshes.len() as u64);
    let mv: Vec<MeshViews> = meshes
        .par_iter()
        .map(|m| {
            let v = MeshViews::new(&m.mesh, o.view_px, m.up);
            progress.advance(1);
            v
        })
        .collect();
    progress.finish();

    // Known pairs: the trusted file's, then obvious ones from saliency maps; only those some view
    // shows together.
    let mut pool: Vec<KnownPair> = Vec::new();
    for k in known {
        let n = meshes[k.mesh].mesh.positions.len() as u32;
        if k.more < n
            && k.less < n
            && k.more != k.less
            && mv[k.mesh].seen_together(k.more, k.less)
            && !pool.contains(k)
        {
            pool.push(*k);
        }
    }
    for (i, m) in meshes.iter().enumerate() {
        if let Some(s) = &m.saliency {
            let usable = |a: u32, b: u32| mv[i].seen_together(a, b);
            pool.extend(
                obvious_pairs(i, s, usable, o.known_per_mesh, &o.obvious, &mut rng)
                    .into_iter()
                    .filter(|p| !known.contains(p)),
            );
        }
    }
    let need = o.qualification_items + o.examples + o.controls;
    if pool.len() < need {
        return Err(PlanError::TooFewKnown {
            found: pool.len(),
            need,
            qualification: o.qualification_items,
            examples: o.examples,
            controls: o.controls,
        });
    }
    pool.shuffle(&mut rng);

    let mut images = Images {
        list: Vec::new(),
        mv: &mv,
        meshes,
        o,
    };
    let balanced = |n: usize| -> Vec<Answer> {
        (0..n)
            .map(|i| if i % 2 == 0 { Answer::A } else { Answer::B })
            .collect()
    };
    let mut rest = pool.into_iter();

    // Qualification and worked examples.
    let mut qual_answers = balanced(o.qualification_items);
    qual_answers.shuffle(&mut rng);
    let mut qual = Vec::new();
    for ans in qual_answers {
        let k = rest.next().expect("counted");
        qual.push(images.add_known(&k, Role::Qualification, ans));
    }
    let mut examples = Vec::new();
    for ans in balanced(o.examples) {
        let k = rest.next().expect("counted");
        examples.push(images.add_known(&k, Role::Example, ans));
    }
    // Controls: every remaining known pair, alternately with answer A and B.
    let mut control_a = Vec::new();
    let mut control_b = Vec::new();
    for (i, k) in rest.enumerate() {
        if i % 2 == 0 {
            control_a.push(images.add_known(&k, Role::Control, Answer::A));
        } else {
            control_b.push(images.add_known(&k, Role::Control, Answer::B));
        }
    }

    // Pairs: per mesh, never a known pair, rounded up to whole HITs.
    let slots = o.per_hit - o.controls;
    let wanted = (meshes.len() * o.pairs_per_mesh).div_ceil(slots) * slots;
    let deficit = wanted - meshes.len() * o.pairs_per_mesh;
    let mut pairs: Vec<(usize, u32, u32)> = Vec::new();
    for (i, m) in meshes.iter().enumerate() {
        let extra = deficit / meshes.len() + usize::from(i < deficit % meshes.len());
        let avoid: HashSet<(u32, u32)> = known
            .iter()
            .filter(|k| k.mesh == i)
            .map(|k| (k.more.min(k.less), k.more.max(k.less)))
            .chain(
                images
                    .list
                    .iter()
                    .filter(|im| im.mesh == i)
                    .map(|im| (im.a.min(im.b), im.a.max(im.b))),
            )
            .collect();
        let got = sample_pairs(
            &m.mesh,
            &mv[i],
            o.pairs_per_mesh + extra,
            &o.pairs,
            &avoid,
            &mut rng,
        );
        pairs.extend(got.into_iter().map(|(a, b, _)| (i, a, b)));
    }
    if pairs.is_empty() {
        return Err(PlanError::NoPairs);
    }
    pairs.shuffle(&mut rng);

    // HITs: `slots` pairs and the controls, half A and half B, in shuffled slots.
    let mut hits = Vec::new();
    let (mut ca, mut cb) = (0usize, 0usize);
    for (h, chunk) in pairs.chunks(slots).enumerate() {
        let mut items: Vec<usize> = chunk
            .iter()
            .map(|&(m, a, b)| images.add(m, a, b, Role::Pair, None))
            .collect();
        for c in 0..o.controls {
            // Alternate answers; take from the other list when one is empty.
            let from_a = (c % 2 == 0 && !control_a.is_empty()) || control_b.is_empty();
            if from_a {
                items.push(control_a[ca % control_a.len()]);
                ca += 1;
            } else {
                items.push(control_b[cb % control_b.len()]);
                cb += 1;
            }
        }
        items.shuffle(&mut rng);
        hits.push(HitEntry {
            id: format!("hit-{:04}", h + 1),
            items,
        });
    }

    let manifest = Manifest {
        format: FORMAT.into(),
        version: VERSION,
        modality: o.modality.clone(),
        base_url: o.base_url.clone(),
        settings: Settings {
            per_hit: o.per_hit,
            controls: o.controls,
            min_controls_right: o.min_controls_right,
            qualification_items: o.qualification_items,
            min_qualification_right: o.min_qualification_right,
            seed: o.seed,
            view_px: o.view_px,
        },
        meshes: meshes
            .iter()
            .map(|m| MeshEntry {
                path: m.path.clone(),
                sha256: m.sha256.clone(),
                vertices: m.mesh.positions.len(),
                size_text: m.size_text.clone(),
                up: m.up.to_array(),
            })
            .collect(),
        images: images.list,
        qualification: HitEntry {
            id: QUALIFICATION_ID.into(),
            items: qual,
        },
        examples,
        hits,
    };
    debug_assert!(manifest.check().is_ok());
    Ok(manifest)
}

/// The images planned so far.
struct Images<'a> {
    list: Vec<ImageEntry>,
    mv: &'a [MeshViews],
    meshes: &'a [MeshInput],
    o: &'a MakeOptions,
}

impl Images<'_> {
    /// Adds an image of vertices `a` (marked A) and `b` (marked B); returns its index.
    fn add(&mut self, mesh: usize, a: u32, b: u32, role: Role, answer: Option<Answer>) -> usize {
        let views = self.mv[mesh]
            .choose_views(a, b)
            .expect("checked: some view shows both");
        let key = format!(
            "{}:{}:{}:{a}:{b}:{}",
            self.o.seed,
            self.list.len(),
            self.meshes[mesh].sha256,
            self.o.modality
        );
        self.list.push(ImageEntry {
            id: rankings::sha256_hex(key.as_bytes())[..16].to_string(),
            mesh,
            a,
            b,
            views,
            role,
            answer,
            markers: None,
        });
        self.list.len() - 1
    }

    /// Adds a known pair so that `answer` is right (A: the more salient vertex is marked A).
    fn add_known(&mut self, k: &KnownPair, role: Role, answer: Answer) -> usize {
        let (a, b) = match answer {
            Answer::B => (k.less, k.more),
            _ => (k.more, k.less),
        };
        self.add(k.mesh, a, b, role, Some(answer))
    }
}

fn check(meshes: &[MeshInput], o: &MakeOptions) -> Result<(), PlanError> {
    if meshes.is_empty() {
        return Err(PlanError::NoMeshes);
    }
    if let Some(m) = meshes.iter().find(|m| m.mesh.faces.is_empty()) {
        return Err(PlanError::EmptyMesh(m.path.clone()));
    }
    for m in meshes {
        if let Some(s) = &m.saliency
            && s.len() != m.mesh.positions.len()
        {
            return Err(PlanError::SaliencyLength {
                mesh: m.path.clone(),
                got: s.len(),
                vertices: m.mesh.positions.len(),
            });
        }
    }
    if o.per_hit > MAX_PER_HIT {
        return Err(PlanError::PerHit(o.per_hit));
    }
    if !(1..=MAX_PAIRS_PER_MESH).contains(&o.pairs_per_mesh) {
        return Err(PlanError::PairsPerMesh(o.pairs_per_mesh));
    }
    if !(MIN_VIEW_PX..=MAX_VIEW_PX).contains(&o.view_px) {
        return Err(PlanError::ViewPx(o.view_px));
    }
    if o.per_hit <= o.controls {
        return Err(PlanError::Sizes {
            per_hit: o.per_hit,
            controls: o.controls,
        });
    }
    if o.min_controls_right > o.controls {
        return Err(PlanError::Threshold {
            need: o.min_controls_right,
            controls: o.controls,
        });
    }
    if o.min_qualification_right > o.qualification_items {
        return Err(PlanError::Threshold {
            need: o.min_qualification_right,
            controls: o.qualification_items,
        });
    }
    if let Some(u) = &o.base_url
        && (!(u.starts_with("https://") || u.starts_with("http://")) || !u.ends_with('/'))
    {
        return Err(PlanError::BaseUrl(u.clone()));
    }
    Ok(())
}
