//! Latent tactile saliency: what the simulated crowd perceives at every vertex (paper section 5).
//!
//! The paper's crowd data is not published; what it says about the consensus is (section 5 and
//! figures 4, 6, 7): grasp: handles highest, and on a mug the top of the handle above its middle
//! and bottom; watches held near the middle and progressively less towards the strap ends; body
//! middles moderate; rims, spouts, blades and bottoms low. Press: buttons, keys, touch screens and
//! touchpads high, some buttons above others (game controllers), the rest low. Touch (statues): the
//! top of the head highest, then hands, mouth, tail and other protruding parts; bellies and bases
//! low.
//!
//! Each vertex's latent value is its part's prior for the modality (the table below, or a
//! family's documented override), plus the smooth variation terms the family places inside the
//! part ([`Term`]: ramps along an axis, a peak in the middle of a segment, Gaussian bumps),
//! clamped to [0, 1], then blended with its neighbours ([`LatentOptions::smoothing_passes`]
//! passes of one-ring averaging) so part boundaries are soft, as a person's judgement is.
//!
//! Priors per part kind (the family's modalities decide which columns are used; a test checks this
//! table against the code):
//!
//! | kind | grasp | press | touch | used for |
//! |---|---|---|---|---|
//! | handle | 0.85 | 0.05 | 0.40 | mug, cup, teapot, pan and trophy handles, microwave door handle |
//! | grip | 0.85 | 0.05 | 0.40 | tool handles (screwdriver, knife, hammer, shovel) |
//! | lever | 0.90 | 0.30 | 0.40 | door handle lever |
//! | arm | 0.80 | 0.05 | 0.30 | desk lamp arm |
//! | neck | 0.60 | 0.05 | 0.30 | bottle neck, trophy stem |
//! | case | 0.55 | 0.08 | 0.30 | watch case, device housing held in the hand |
//! | strap | 0.45 | 0.05 | 0.20 | watch strap |
//! | body | 0.40 | 0.05 | 0.30 | outer walls of containers and bodies |
//! | knob | 0.65 | 0.30 | 0.40 | lid knob |
//! | shaft | 0.35 | 0.03 | 0.20 | screwdriver shaft, shovel shaft collar |
//! | shade | 0.35 | 0.10 | 0.30 | lamp shade |
//! | lid | 0.30 | 0.10 | 0.30 | teapot lid |
//! | cap | 0.30 | 0.10 | 0.30 | bottle cap |
//! | stand | 0.30 | 0.05 | 0.05 | lamp and trophy bases, statue pedestals |
//! | tool_head | 0.20 | 0.05 | 0.30 | hammer head |
//! | door | 0.20 | 0.10 | 0.20 | microwave door |
//! | display | 0.15 | 0.15 | 0.20 | screens that are not touch screens, clock and watch faces |
//! | rim | 0.12 | 0.05 | 0.20 | container rims |
//! | spout | 0.12 | 0.05 | 0.30 | teapot spout |
//! | plate | 0.12 | 0.05 | 0.10 | door handle rose |
//! | interior | 0.08 | 0.03 | 0.10 | inside of containers, pan cooking surface |
//! | housing | 0.10 | 0.06 | 0.20 | device bodies (phone back, laptop base, microwave cabinet) |
//! | bottom | 0.05 | 0.03 | 0.05 | undersides |
//! | blade | 0.05 | 0.03 | 0.10 | knife and shovel blades |
//! | tip | 0.05 | 0.05 | 0.10 | screwdriver tip |
//! | bulb | 0.05 | 0.03 | 0.10 | lamp bulb |
//! | button | 0.10 | 0.85 | 0.30 | buttons (families set some above others) |
//! | key | 0.10 | 0.80 | 0.30 | laptop keys |
//! | touchpad | 0.10 | 0.85 | 0.30 | laptop touchpad |
//! | touchscreen | 0.15 | 0.75 | 0.30 | phone screen |
//! | stick | 0.15 | 0.75 | 0.30 | controller thumbsticks |
//! | trigger | 0.25 | 0.65 | 0.30 | controller shoulder buttons |
//! | head | 0.30 | 0.05 | 0.75 | statue heads (a ramp adds up to 0.25 towards the top) |
//! | hand | 0.30 | 0.05 | 0.80 | statue hands and paws held out |
//! | mouth | 0.20 | 0.05 | 0.70 | muzzles and snouts |
//! | tail | 0.30 | 0.05 | 0.65 | tails |
//! | ear | 0.20 | 0.05 | 0.60 | ears and other protrusions |
//! | limb | 0.30 | 0.05 | 0.35 | arms and legs |
//! | foot | 0.10 | 0.05 | 0.30 | feet |
//! | torso | 0.30 | 0.05 | 0.25 | chests, backs, flanks |
//! | belly | 0.20 | 0.05 | 0.12 | bellies |

use glam::Vec3;
use mesh::Mesh;
use serde::{Deserialize, Serialize};

/// A tactile modality (paper section 5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Modality {
    Grasp,
    Press,
    Touch,
}

impl Modality {
    pub const ALL: [Modality; 3] = [Modality::Grasp, Modality::Press, Modality::Touch];

    pub fn name(self) -> &'static str {
        match self {
            Modality::Grasp => "grasp",
            Modality::Press => "press",
            Modality::Touch => "touch",
        }
    }

    pub fn from_name(name: &str) -> Option<Modality> {
        Modality::ALL.into_iter().find(|m| m.name() == name)
    }

    fn column(self) -> usize {
        self as usize
    }
}

macro_rules! kinds {
    ($($variant:ident $name:literal [$g:expr, $p:expr, $t:expr]),* $(,)?) => {
        /// What a part is, which sets its prior per modality (see the module table).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
        #[serde(rename_all = "snake_case")]
        pub enum PartKind { $($variant),* }

        impl PartKind {
            pub const ALL: &'static [PartKind] = &[$(PartKind::$variant),*];

            pub fn name(self) -> &'static str {
                match self { $(PartKind::$variant => $name),* }
            }

            /// The prior latent saliency for `modality` (grasp, press, touch columns of the table).
            pub fn prior(self, modality: Modality) -> f32 {
                let row: [f32; 3] = match self { $(PartKind::$variant => [$g, $p, $t]),* };
                row[modality.column()]
            }
        }
    };
}

kinds! {
    Handle "handle" [0.85, 0.05, 0.40],
    Grip "grip" [0.85, 0.05, 0.40],
    Lever "lever" [0.90, 0.30, 0.40],
    Arm "arm" [0.80, 0.05, 0.30],
    Neck "neck" [0.60, 0.05, 0.30],
    Case "case" [0.55, 0.08, 0.30],
    Strap "strap" [0.45, 0.05, 0.20],
    Body "body" [0.40, 0.05, 0.30],
    Knob "knob" [0.65, 0.30, 0.40],
    Shaft "shaft" [0.35, 0.03, 0.20],
    Shade "shade" [0.35, 0.10, 0.30],
    Lid "lid" [0.30, 0.10, 0.30],
    Cap "cap" [0.30, 0.10, 0.30],
    Stand "stand" [0.30, 0.05, 0.05],
    ToolHead "tool_head" [0.20, 0.05, 0.30],
    Door "door" [0.20, 0.10, 0.20],
    Display "display" [0.15, 0.15, 0.20],
    Rim "rim" [0.12, 0.05, 0.20],
    Spout "spout" [0.12, 0.05, 0.30],
    Plate "plate" [0.12, 0.05, 0.10],
    Interior "interior" [0.08, 0.03, 0.10],
    Housing "housing" [0.10, 0.06, 0.20],
    Bottom "bottom" [0.05, 0.03, 0.05],
    Blade "blade" [0.05, 0.03, 0.10],
    Tip "tip" [0.05, 0.05, 0.10],
    Bulb "bulb" [0.05, 0.03, 0.10],
    Button "button" [0.10, 0.85, 0.30],
    Key "key" [0.10, 0.80, 0.30],
    Touchpad "touchpad" [0.10, 0.85, 0.30],
    Touchscreen "touchscreen" [0.15, 0.75, 0.30],
    Stick "stick" [0.15, 0.75, 0.30],
    Trigger "trigger" [0.25, 0.65, 0.30],
    Head "head" [0.30, 0.05, 0.75],
    Hand "hand" [0.30, 0.05, 0.80],
    Mouth "mouth" [0.20, 0.05, 0.70],
    Tail "tail" [0.30, 0.05, 0.65],
    Ear "ear" [0.20, 0.05, 0.60],
    Limb "limb" [0.30, 0.05, 0.35],
    Foot "foot" [0.10, 0.05, 0.30],
    Torso "torso" [0.30, 0.05, 0.25],
    Belly "belly" [0.20, 0.05, 0.12],
}

/// Smooth variation inside a part, added to its prior. Positions are in the shape's own
/// (upright, unrotated) frame, mm.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Term {
    /// `amount * t`, where `t` in [0, 1] is the position projected onto the segment `from`-`to`.
    Ramp { from: Vec3, to: Vec3, amount: f32 },
    /// `amount * 4 t (1 - t)`: largest at the middle of the segment, zero at its ends.
    Middle { from: Vec3, to: Vec3, amount: f32 },
    /// `amount * exp(-d² / (2 radius²))`, `d` the distance to `center`.
    Bump {
        center: Vec3,
        radius: f32,
        amount: f32,
    },
}

impl Term {
    pub fn value(&self, p: Vec3) -> f32 {
        let along = |from: Vec3, to: Vec3| {
            let e = to - from;
            ((p - from).dot(e) / e.length_squared().max(1e-9)).clamp(0.0, 1.0)
        };
        match *self {
            Term::Ramp { from, to, amount } => amount * along(from, to),
            Term::Middle { from, to, amount } => {
                let t = along(from, to);
                amount * 4.0 * t * (1.0 - t)
            }
            Term::Bump {
                center,
                radius,
                amount,
            } => amount * (-(p - center).length_squared() / (2.0 * radius * radius)).exp(),
        }
    }
}

/// One part of a shape: its name (the OBJ group), its kind, and its latent saliency model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PartSpec {
    pub name: String,
    pub kind: PartKind,
    /// Family overrides of the kind's prior, per modality (for example one button above another).
    pub base: Vec<(Modality, f32)>,
    pub terms: Vec<(Modality, Term)>,
}

impl PartSpec {
    pub fn new(name: &str, kind: PartKind) -> PartSpec {
        PartSpec {
            name: name.to_string(),
            kind,
            base: Vec::new(),
            terms: Vec::new(),
        }
    }

    /// The part's prior for `modality` (the family's override, else the kind's).
    pub fn prior(&self, modality: Modality) -> f32 {
        self.base
            .iter()
            .rev()
            .find(|(m, _)| *m == modality)
            .map(|(_, v)| *v)
            .unwrap_or_else(|| self.kind.prior(modality))
    }

    /// The unblended value at `p`.
    pub fn value(&self, modality: Modality, p: Vec3) -> f32 {
        let extra: f32 = self
            .terms
            .iter()
            .filter(|(m, _)| *m == modality)
            .map(|(_, t)| t.value(p))
            .sum();
        (self.prior(modality) + extra).clamp(0.0, 1.0)
    }
}

/// Settings for [`latent_saliency`].
#[derive(Clone, Debug, PartialEq)]
pub struct LatentOptions {
    /// Passes of one-ring averaging (each moves a vertex halfway to its neighbours' mean).
    /// Default 3: part boundaries blend over two or three rings.
    pub smoothing_passes: u32,
}

impl Default for LatentOptions {
    fn default() -> Self {
        LatentOptions {
            smoothing_passes: 3,
        }
    }
}

/// The latent saliency of every vertex of `mesh` for `modality`. `frame_positions` are the
/// vertices in the shape's own frame (the terms' frame); `vertex_part` indexes `parts`.
pub fn latent_saliency(
    mesh: &Mesh,
    frame_positions: &[Vec3],
    vertex_part: &[u32],
    parts: &[PartSpec],
    modality: Modality,
    options: &LatentOptions,
) -> Vec<f32> {
    let mut values: Vec<f32> = frame_positions
        .iter()
        .zip(vertex_part)
        .map(|(&p, &part)| parts[part as usize].value(modality, p))
        .collect();
    if options.smoothing_passes > 0 {
        let edges = mesh::topology::Edges::build(&mesh.faces);
        let rings = mesh::topology::vertex_rings(mesh.positions.len(), &edges);
        for _ in 0..options.smoothing_passes {
            values = (0..values.len())
                .map(|v| {
                    let ring = rings.row(v);
                    if ring.is_empty() {
                        return values[v];
                    }
                    let mean: f32 =
                        ring.iter().map(|&u| values[u as usize]).sum::<f32>() / ring.len() as f32;
                    0.5 * values[v] + 0.5 * mean
                })
                .collect();
        }
    }
    values
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The module documentation's table is the code's table.
    #[test]
    fn documented_table_matches_the_priors() {
        let doc = include_str!("latent.rs");
        let mut rows = 0;
        for line in doc.lines() {
            let Some(rest) = line.strip_prefix("//! | ") else {
                continue;
            };
            let cells: Vec<&str> = rest.split('|').map(|c| c.trim()).collect();
            let Some(kind) = PartKind::ALL.iter().find(|k| k.name() == cells[0]) else {
                continue;
            };
            for (i, m) in Modality::ALL.iter().enumerate() {
                let v: f32 = cells[i + 1].parse().unwrap();
                assert_eq!(v, kind.prior(*m), "{} {}", cells[0], m.name());
            }
            rows += 1;
        }
        assert_eq!(rows, PartKind::ALL.len(), "every kind has a documented row");
    }

    #[test]
    fn terms_vary_as_documented() {
        let (a, b) = (Vec3::ZERO, Vec3::new(0.0, 0.0, 10.0));
        let ramp = Term::Ramp {
            from: a,
            to: b,
            amount: 0.2,
        };
        assert_eq!(ramp.value(Vec3::new(3.0, 0.0, -5.0)), 0.0);
        assert!((ramp.value(Vec3::new(0.0, 1.0, 5.0)) - 0.1).abs() < 1e-6);
        let mid = Term::Middle {
            from: a,
            to: b,
            amount: 0.2,
        };
        assert!(mid.value(Vec3::new(0.0, 0.0, 5.0)) > mid.value(Vec3::new(0.0, 0.0, 9.0)));
        assert_eq!(mid.value(b), 0.0);
    }
}
