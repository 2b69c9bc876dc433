//! Material profiles (`profiles/materials/*.toml`): a named set of printing materials listed from
//! softest to hardest, each with a name, a Shore hardness, a display colour and a density.
//!
//! ```toml
//! name = "TPU 95A + PLA"
//! description = "optional"
//!
//! [[materials]]
//! name = "TPU 95A"
//! shore = "95A"          # <value><scale>, scale A (elastomers) or D (rigid plastics)
//! colour = "#2E7D32"     # display colour, #RRGGBB ("color" is accepted too)
//! density_g_cm3 = 1.22
//! ```
//!
//! The order matters: paper section 7.2 gives the most grasp-salient region the softest material,
//! so the reader checks that hardness never decreases down the list. Shore A and D overlap; for
//! that check a Shore A value converts to D as `A - 50` (the usual charts give 80A ≈ 30D and
//! 95A ≈ 45D), an approximation used only for ordering.

use std::io::Read;

/// A Shore durometer scale.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum ShoreScale {
    A,
    D,
}

/// A Shore hardness such as 95A or 83D.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Shore {
    pub value: f32,
    pub scale: ShoreScale,
}

impl Shore {
    /// The approximate Shore D value used to order materials.
    pub fn d_equivalent(&self) -> f32 {
        match self.scale {
            ShoreScale::D => self.value,
            ShoreScale::A => self.value - 50.0,
        }
    }
}

impl std::fmt::Display for Shore {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}{:?}", self.value, self.scale)
    }
}

/// One printing material.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Material {
    pub name: String,
    pub shore: Shore,
    /// Display colour, sRGB.
    pub color: [u8; 3],
    pub density_g_cm3: f64,
}

impl Material {
    /// `#RRGGBB`.
    pub fn color_hex(&self) -> String {
        let [r, g, b] = self.color;
        format!("#{r:02X}{g:02X}{b:02X}")
    }
}

/// A material set, softest first.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MaterialSet {
    pub name: String,
    pub description: String,
    pub materials: Vec<Material>,
}

/// Why a material profile was refused; messages say what to change.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaterialsError {
    #[error("not a valid material profile: {0}")]
    Toml(String),
    #[error("the profile lists no materials: add at least one [[materials]] table")]
    Empty,
    #[error("more than {max} materials: a set can hold at most {max}", max = voxelize::MAX_CLUSTERS)]
    TooMany,
    #[error(
        "material `{name}`: shore `{value}` is not a Shore hardness: write a number and the scale, such as \"95A\" or \"83D\""
    )]
    Shore { name: String, value: String },
    #[error("material `{name}`: colour `{value}` is not #RRGGBB (such as \"#2E7D32\")")]
    Colour { name: String, value: String },
    #[error("material `{name}`: density {value} g/cm³ must be a positive number")]
    Density { name: String, value: f64 },
    #[error("material {index} has an empty name")]
    NoName { index: usize },
    #[error("two materials are named `{0}`: names must differ")]
    Duplicate(String),
    #[error(
        "materials go from softest to hardest, but `{harder}` ({harder_shore}) comes before the softer `{softer}` ({softer_shore}): reorder them"
    )]
    Order {
        harder: String,
        harder_shore: String,
        softer: String,
        softer_shore: String,
    },
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    materials: Vec<Entry>,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    name: String,
    shore: String,
    #[serde(alias = "color")]
    colour: String,
    density_g_cm3: f64,
}

/// Reads a material profile.
pub fn read_materials(mut reader: impl Read) -> Result<MaterialSet, MaterialsError> {
    let mut text = String::new();
    reader
        .read_to_string(&mut text)
        .map_err(|e| MaterialsError::Toml(format!("cannot read it as UTF-8 text: {e}")))?;
    parse_materials(&text)
}

/// Parses and checks a material profile.
pub fn parse_materials(text: &str) -> Result<MaterialSet, MaterialsError> {
    let file: File = toml::from_str(text).map_err(|e| MaterialsError::Toml(e.to_string()))?;
    if file.materials.is_empty() {
        return Err(MaterialsError::Empty);
    }
    if file.materials.len() > voxelize::MAX_CLUSTERS {
        return Err(MaterialsError::TooMany);
    }
    let mut materials: Vec<Material> = Vec::new();
    for (index, e) in file.materials.into_iter().enumerate() {
        let name = e.name.trim().to_string();
        if name.is_empty() {
            return Err(MaterialsError::NoName { index });
        }
        if materials.iter().any(|m| m.name == name) {
            return Err(MaterialsError::Duplicate(name));
        }
        let shore = parse_shore(&e.shore).ok_or_else(|| MaterialsError::Shore {
            name: name.clone(),
            value: e.shore.clone(),
        })?;
        let color = parse_colour(&e.colour).ok_or_else(|| MaterialsError::Colour {
            name: name.clone(),
            value: e.colour.clone(),
        })?;
        if !(e.density_g_cm3.is_finite() && e.density_g_cm3 > 0.0) {
            return Err(MaterialsError::Density {
                name,
                value: e.density_g_cm3,
            });
        }
        if let Some(prev) = materials.last()
            && prev.shore.d_equivalent() > shore.d_equivalent()
        {
            return Err(MaterialsError::Order {
                harder: prev.name.clone(),
                harder_shore: prev.shore.to_string(),
                softer: name,
                softer_shore: shore.to_string(),
            });
        }
        materials.push(Material {
            name,
            shore,
            color,
            density_g_cm3: e.density_g_cm3,
        });
    }
    Ok(MaterialSet {
        name: file.name,
        description: file.description,
        materials,
    })
}

fn parse_shore(s: &str) -> Option<Shore> {
    let s = s.trim();
    let scale = match s.chars().last()?.to_ascii_uppercase() {
        'A' => ShoreScale::A,
        'D' => ShoreScale::D,
        _ => return None,
    };
    let value: f32 = s[..s.len() - 1].trim().parse().ok()?;
    (0.0..=100.0)
        .contains(&value)
        .then_some(Shore { value, scale })
}

fn parse_colour(s: &str) -> Option<[u8; 3]> {
    let h = s.trim().strip_prefix('#')?;
    if h.len() != 6 || !h.chars().all(|c| c.is_ascii_hexdigit()) {
        return None;
    }
    let byte = |i: usize| u8::from_str_radix(&h[i..i + 2], 16).ok();
    Some([byte(0)?, byte(2)?, byte(4)?])
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r##"
name = "two"
[[materials]]
name = "TPU 95A"
shore = "95A"
colour = "#2e7d32"
density_g_cm3 = 1.22
[[materials]]
name = "PLA"
shore = "83D"
color = "#ECEFF1"
density_g_cm3 = 1.24
"##;

    #[test]
    fn a_good_profile_reads() {
        let s = parse_materials(GOOD).unwrap();
        assert_eq!(s.materials.len(), 2);
        assert_eq!(s.materials[0].color, [0x2e, 0x7d, 0x32]);
        assert_eq!(s.materials[0].color_hex(), "#2E7D32");
        assert_eq!(s.materials[1].shore.scale, ShoreScale::D);
    }

    #[test]
    fn bad_profiles_say_what_is_wrong() {
        let cases = [
            (GOOD.replace("\"95A\"", "\"95X\""), "Shore hardness"),
            (GOOD.replace("#2e7d32", "green"), "#RRGGBB"),
            (GOOD.replace("1.22", "-1.0"), "positive"),
            (GOOD.replace("\"83D\"", "\"40A\""), "softest to hardest"),
            (
                GOOD.replace("name = \"PLA\"", "name = \"TPU 95A\""),
                "named",
            ),
            (
                GOOD.replace("density_g_cm3 = 1.24", "density = 1.24"),
                "unknown field",
            ),
            ("name = \"x\"".to_string(), "no materials"),
            ("[[[".to_string(), "not a valid material profile"),
        ];
        for (text, expected) in cases {
            let e = parse_materials(&text).unwrap_err().to_string();
            assert!(e.contains(expected), "`{e}` should mention `{expected}`");
        }
    }

    #[test]
    fn the_shipped_profiles_read_and_go_from_soft_to_hard() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../profiles/materials");
        let mut counts = Vec::new();
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let set = read_materials(std::fs::File::open(&path).unwrap())
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            counts.push(set.materials.len());
        }
        counts.sort();
        assert!(counts.contains(&2) && counts.contains(&4), "{counts:?}");
    }
}
