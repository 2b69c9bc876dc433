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

/// The sizes the 3D core works at, in millimetres: the largest side of a mesh's bounding box from
/// 1 µm to 10 km, and no coordinate farther than 10 km from the origin.
///
/// Positions are single precision. Far outside this range squared lengths and face areas
/// overflow or underflow (a tetrahedron 1e20 mm across has no area left, so every face reads as
/// degenerate and the whole mesh as one point), and far from the origin the geometry rounds
/// away. Nothing a person grasps, presses or touches comes near either end.
pub const MIN_EXTENT_MM: f32 = 1e-3;
/// See [`MIN_EXTENT_MM`].
pub const MAX_EXTENT_MM: f32 = 1e7;

/// Why a mesh, in millimetres, is outside the sizes the core works at ([`check_extent`]).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ExtentError {
    #[error(
        "the mesh is {} mm across, more than the 10 km ({} mm) the 3D core works at: check the units it was read in, or scale it down in the modelling tool",
        fmt_mm(*extent_mm),
        fmt_mm(MAX_EXTENT_MM)
    )]
    TooLarge { extent_mm: f32 },
    #[error(
        "the mesh is only {} mm across, less than the 1 µm ({} mm) the 3D core works at: check the units it was read in, or scale it up in the modelling tool",
        fmt_mm(*extent_mm),
        fmt_mm(MIN_EXTENT_MM)
    )]
    TooSmall { extent_mm: f32 },
    #[error(
        "the mesh lies {} mm from the origin, more than the 10 km ({} mm) the 3D core works within: move it to the origin in the modelling tool",
        fmt_mm(*distance_mm),
        fmt_mm(MAX_EXTENT_MM)
    )]
    FarFromOrigin { distance_mm: f32 },
}

fn fmt_mm(x: f32) -> String {
    if (1e-2..1e6).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Checks that a mesh's bounds, in millimetres, lie in the sizes the core works at
/// ([`MIN_EXTENT_MM`], [`MAX_EXTENT_MM`]). An empty box, or one of no size at all (every vertex at
/// one point), passes: that is a defect of the mesh, which the checks and repair name as such.
pub fn check_extent(bounds: &Aabb) -> Result<(), ExtentError> {
    if bounds.is_empty() {
        return Ok(());
    }
    let extent = bounds.size().max_element();
    let distance = bounds.min.abs().max(bounds.max.abs()).max_element();
    // A far box that is small itself is to be moved, not scaled.
    if distance > MAX_EXTENT_MM && extent <= MAX_EXTENT_MM {
        return Err(ExtentError::FarFromOrigin {
            distance_mm: distance,
        });
    }
    if extent > MAX_EXTENT_MM {
        return Err(ExtentError::TooLarge { extent_mm: extent });
    }
    if extent > 0.0 && extent < MIN_EXTENT_MM {
        return Err(ExtentError::TooSmall { extent_mm: extent });
    }
    Ok(())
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

    fn cube(lo: f32, side: f32) -> Aabb {
        Aabb {
            min: Vec3::splat(lo),
            max: Vec3::splat(lo + side),
        }
    }

    #[test]
    fn everyday_objects_and_buildings_are_in_the_working_range() {
        for side in [1e-3, 0.5, 100.0, 3000.0, 1e7] {
            assert_eq!(check_extent(&cube(-side / 2.0, side)), Ok(()), "{side} mm");
        }
        assert_eq!(check_extent(&Aabb::EMPTY), Ok(()));
        // Every vertex at one point is a defect the mesh checks name, not a size.
        assert_eq!(check_extent(&cube(5.0, 0.0)), Ok(()));
    }

    #[test]
    fn sizes_whose_squares_leave_single_precision_are_refused_by_size() {
        let big = check_extent(&cube(0.0, 1e20)).unwrap_err();
        assert!(matches!(big, ExtentError::TooLarge { .. }));
        let msg = big.to_string();
        assert!(msg.contains("1e20 mm across"), "{msg}");
        assert!(msg.contains("units"), "{msg}");
        let small = check_extent(&cube(0.0, 1e-17)).unwrap_err();
        assert!(matches!(small, ExtentError::TooSmall { .. }));
        assert!(small.to_string().contains("1e-17 mm across"), "{small}");
        let far = check_extent(&cube(1e9, 10.0)).unwrap_err();
        assert!(matches!(far, ExtentError::FarFromOrigin { .. }));
        assert!(far.to_string().contains("origin"), "{far}");
        // Just past either end.
        assert!(check_extent(&cube(0.0, 1.1e7)).is_err());
        assert!(check_extent(&cube(0.0, 0.9e-3)).is_err());
    }
}
