//! Length units at the edges of the tool. The core works in millimetres.

use crate::Aabb;

/// A length unit a mesh file may be written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    Mm,
    Cm,
    M,
    In,
}

impl Units {
    /// Millimetres per unit.
    pub fn to_mm(self) -> f32 {
        match self {
            Units::Mm => 1.0,
            Units::Cm => 10.0,
            Units::M => 1000.0,
            Units::In => 25.4,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Units::Mm => "millimetres",
            Units::Cm => "centimetres",
            Units::M => "metres",
            Units::In => "inches",
        }
    }

    pub fn symbol(self) -> &'static str {
        match self {
            Units::Mm => "mm",
            Units::Cm => "cm",
            Units::M => "m",
            Units::In => "in",
        }
    }

    /// Guesses the unit of a mesh from its size, for `--units auto`.
    ///
    /// The rule: the objects tactile is for (hand tools, cups, phones, statues, appliances) are
    /// between about 10 mm and 3 m across. A largest extent under 5 units is read as metres
    /// (ContactDB and YCB scans are in metres: a mug is 0.1 across); anything else as millimetres.
    /// Centimetres and inches cannot be told from millimetres by size, so they are never guessed.
    pub fn guess(bounds: &Aabb) -> Units {
        let extent = bounds.size().max_element();
        if extent < 5.0 { Units::M } else { Units::Mm }
    }
}

impl std::str::FromStr for Units {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "mm" | "millimetre" | "millimetres" | "millimeter" | "millimeters" => Ok(Units::Mm),
            "cm" | "centimetre" | "centimetres" | "centimeter" | "centimeters" => Ok(Units::Cm),
            "m" | "metre" | "metres" | "meter" | "meters" => Ok(Units::M),
            "in" | "inch" | "inches" => Ok(Units::In),
            other => Err(format!("unknown unit `{other}`: use mm, cm, m or in")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn guess_reads_small_meshes_as_metres() {
        let mug = Aabb {
            min: Vec3::ZERO,
            max: Vec3::new(0.12, 0.09, 0.1),
        };
        assert_eq!(Units::guess(&mug), Units::M);
        let mug_mm = Aabb {
            min: Vec3::ZERO,
            max: Vec3::new(120.0, 90.0, 100.0),
        };
        assert_eq!(Units::guess(&mug_mm), Units::Mm);
    }
}
