//! Material and paper-stock profiles (TOML) and which cluster gets which.
//!
//! Assumed format (compatible with `profiles/materials/*.toml` of `tactile print` and
//! `profiles/paper/*.toml` of `tactile papercraft`; unknown keys are ignored):
//!
//! ```toml
//! name = "TPU + PLA"            # optional: the set's name
//! description = "..."          # optional
//! [[material]]                  # print materials, softest first ([[materials]] also read)
//! name = "TPU 85A"
//! shore = "85A"                 # string or number (optional)
//! color = "#e4572e"             # optional (`colour` also read)
//! density_g_cm3 = 1.21          # optional
//!
//! [[stock]]                     # or paper stocks, lightest first
//! name = "80 gsm copy paper"
//! gsm = 80                      # optional, g/m² (`grammage_gsm` also read)
//! thickness_mm = 0.1            # optional
//! color = "#ffffff"             # optional
//! note = "office copy paper"    # optional (`description` also read)
//! ```
//!
//! Assignment follows the paper: for printing (section 7.2) the more a region is grasped, the
//! softer its material, so the most salient cluster gets the first (softest) material; for
//! papercraft (section 7.1) the more it is handled, the sturdier the paper, so the most salient
//! cluster gets the last (sturdiest) stock. With fewer clusters than materials the choice is
//! spread evenly over the list (both ends always used); more clusters than materials is an error.
//! The rule is `cluster::assign`, the same one `tactile print` and `tactile papercraft` use, so
//! the report names the materials the print and the nets really get.

use crate::ReportError;
use serde::Deserialize;

/// What the profile lists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MaterialKind {
    /// 3D-printing materials, softest first.
    Print,
    /// Paper stocks, lightest first.
    Paper,
}

/// One material or stock.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Material {
    pub name: String,
    /// Shore hardness as written (for example "85A").
    pub shore: Option<String>,
    /// sRGB colour.
    pub color: Option<[u8; 3]>,
    pub density_g_cm3: Option<f64>,
    /// Paper weight, g/m².
    pub gsm: Option<f64>,
    pub thickness_mm: Option<f64>,
    /// A remark shown beside it.
    pub note: Option<String>,
}

/// A parsed profile.
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialSet {
    pub name: String,
    pub description: Option<String>,
    pub kind: MaterialKind,
    pub items: Vec<Material>,
}

#[derive(Deserialize)]
struct RawFile {
    name: Option<String>,
    description: Option<String>,
    #[serde(default, alias = "materials")]
    material: Vec<RawMaterial>,
    #[serde(default, alias = "stocks")]
    stock: Vec<RawMaterial>,
}

#[derive(Deserialize)]
struct RawMaterial {
    name: String,
    shore: Option<toml::Value>,
    #[serde(alias = "colour")]
    color: Option<String>,
    density_g_cm3: Option<f64>,
    #[serde(alias = "grammage_gsm")]
    gsm: Option<f64>,
    thickness_mm: Option<f64>,
    #[serde(alias = "description")]
    note: Option<String>,
}

/// Parses a profile; `fallback_name` names the set when the file does not (the file stem).
pub fn parse_materials(text: &str, fallback_name: &str) -> Result<MaterialSet, ReportError> {
    let raw: RawFile = toml::from_str(text)
        .map_err(|e| ReportError::Materials(e.to_string().trim().to_string()))?;
    let (kind, list) = match (raw.material.is_empty(), raw.stock.is_empty()) {
        (false, true) => (MaterialKind::Print, raw.material),
        (true, false) => (MaterialKind::Paper, raw.stock),
        (true, true) => {
            return Err(ReportError::Materials(
                "no [[material]] or [[stock]] entries: list at least one".into(),
            ));
        }
        (false, false) => {
            return Err(ReportError::Materials(
                "both [[material]] and [[stock]] entries: a profile lists one kind".into(),
            ));
        }
    };
    let mut items = Vec::new();
    for (i, m) in list.into_iter().enumerate() {
        let color = match &m.color {
            None => None,
            Some(c) => Some(render::color::parse_hex(c).ok_or_else(|| {
                ReportError::Materials(format!(
                    "entry {} ({}): colour `{c}` is not #RRGGBB",
                    i + 1,
                    m.name
                ))
            })?),
        };
        for (what, v) in [
            ("density_g_cm3", m.density_g_cm3),
            ("gsm", m.gsm),
            ("thickness_mm", m.thickness_mm),
        ] {
            if let Some(v) = v
                && !(v > 0.0 && v.is_finite())
            {
                return Err(ReportError::Materials(format!(
                    "entry {} ({}): {what} = {v} must be a positive number",
                    i + 1,
                    m.name
                )));
            }
        }
        let shore = m.shore.map(|s| match s {
            toml::Value::String(s) => s,
            other => other.to_string(),
        });
        items.push(Material {
            name: m.name,
            shore,
            color,
            density_g_cm3: m.density_g_cm3,
            gsm: m.gsm,
            thickness_mm: m.thickness_mm,
            note: m.note,
        });
    }
    Ok(MaterialSet {
        name: raw.name.unwrap_or_else(|| fallback_name.to_string()),
        description: raw.description,
        kind,
        items,
    })
}

impl MaterialSet {
    /// For each of `k` clusters (0 = least salient), the index of its material.
    pub fn assign(&self, k: usize) -> Result<Vec<usize>, ReportError> {
        let m = self.items.len();
        if k > m {
            return Err(ReportError::TooManyClusters {
                clusters: k,
                materials: m,
                set: self.name.clone(),
            });
        }
        Ok((0..k)
            .map(|c| match self.kind {
                MaterialKind::Print => cluster::assign::softest_to_most_salient(c, k, m),
                MaterialKind::Paper => cluster::assign::sturdiest_to_most_salient(c, k, m),
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PRINT: &str = r##"
name = "four"
[[material]]
name = "TPU 85A"
shore = "85A"
color = "#e4572e"
density_g_cm3 = 1.2
[[material]]
name = "TPU 95A"
shore = 95
[[material]]
name = "PETG"
[[material]]
name = "PLA"
color = "#ffffff"
density_g_cm3 = 1.24
"##;

    #[test]
    fn parses_and_assigns_softest_to_most_salient() {
        let s = parse_materials(PRINT, "x").unwrap();
        assert_eq!(s.name, "four");
        assert_eq!(s.kind, MaterialKind::Print);
        assert_eq!(s.items[1].shore.as_deref(), Some("95"));
        assert_eq!(s.items[0].color, Some([0xe4, 0x57, 0x2e]));
        assert_eq!(s.assign(4).unwrap(), vec![3, 2, 1, 0]);
        assert_eq!(s.assign(2).unwrap(), vec![3, 0]);
        assert!(matches!(
            s.assign(5),
            Err(ReportError::TooManyClusters { .. })
        ));
    }

    #[test]
    fn paper_gives_the_sturdiest_to_the_most_salient() {
        let s = parse_materials(
            "[[stock]]\nname = \"80 gsm\"\ngsm = 80\n[[stock]]\nname = \"160 gsm\"\ngsm = 160\n[[stock]]\nname = \"300 gsm\"\ngsm = 300\n",
            "paper",
        )
        .unwrap();
        assert_eq!(s.kind, MaterialKind::Paper);
        assert_eq!(s.name, "paper");
        assert_eq!(s.assign(3).unwrap(), vec![0, 1, 2]);
        assert_eq!(s.assign(2).unwrap(), vec![0, 2]);
    }

    /// The report once had its own copy of the assignment and, with one cluster, named the
    /// softest material (the print uses the hardest) and the sturdiest stock (the nets use the
    /// middle one).
    #[test]
    fn one_cluster_gets_what_the_print_and_the_nets_use() {
        let print = parse_materials(PRINT, "x").unwrap();
        let n = print.items.len();
        assert_eq!(print.assign(1).unwrap(), vec![n - 1]);
        let paper = parse_materials(
            "[[stock]]\nname = \"a\"\n[[stock]]\nname = \"b\"\n[[stock]]\nname = \"c\"\n[[stock]]\nname = \"d\"\n",
            "x",
        )
        .unwrap();
        assert_eq!(paper.assign(1).unwrap(), vec![2]);
    }

    #[test]
    fn reads_the_print_and_papercraft_spellings() {
        let print = "name = \"TPU + PLA\"\ndescription = \"grip over a body\"\n[[materials]]\nname = \"TPU 95A\"\nshore = \"95A\"\ncolour = \"#2E7D32\"\ndensity_g_cm3 = 1.22\n[[materials]]\nname = \"PLA\"\nshore = \"83D\"\ncolour = \"#ECEFF1\"\n";
        let s = parse_materials(print, "x").unwrap();
        assert_eq!(s.kind, MaterialKind::Print);
        assert_eq!(s.description.as_deref(), Some("grip over a body"));
        assert_eq!(s.items[0].color, Some([0x2e, 0x7d, 0x32]));
        let paper = "[[stock]]\nname = \"80 gsm paper\"\ngrammage_gsm = 80\nthickness_mm = 0.10\nnote = \"soft\"\n";
        let s = parse_materials(paper, "x").unwrap();
        assert_eq!(s.kind, MaterialKind::Paper);
        assert_eq!(s.items[0].gsm, Some(80.0));
        assert_eq!(s.items[0].note.as_deref(), Some("soft"));
    }

    #[test]
    fn bad_profiles_say_what_is_wrong() {
        let e = parse_materials("[[material]]\nname = \"a\"\ncolor = \"red\"\n", "x").unwrap_err();
        assert!(e.to_string().contains("#RRGGBB"), "{e}");
        let e = parse_materials("name = \"empty\"\n", "x").unwrap_err();
        assert!(e.to_string().contains("[[material]]"), "{e}");
        let e = parse_materials("[[material]]\nname = 3\n", "x").unwrap_err();
        assert!(e.to_string().contains("line"), "{e}");
        let e =
            parse_materials("[[material]]\nname = \"a\"\ndensity_g_cm3 = -1\n", "x").unwrap_err();
        assert!(e.to_string().contains("positive"), "{e}");
    }
}
