//! What people are asked (paper section 3 and figure 2): imagine the shape as a real object, of
//! its real size when that is known ("toy car of length 5 centimeters"), and say which of two
//! points is more salient for the modality, or that they are the same. Shared by the labelling
//! tool and the HIT pages so both sources ask the same question.

use glam::Vec3;

/// The question for a modality. grasp, press and touch have the paper's wording; any other name
/// gets a generic question naming it.
pub fn question(modality: &str) -> String {
    match modality {
        "grasp" => "Imagine this shape is a real object. You pick it up with your hand: which of \
                    the two points is more likely to be inside your grasp? Do not think of \
                    grasping one point alone: think of grasping the object as a whole, the way \
                    you would to pick it up."
            .to_string(),
        "press" => "Imagine this shape is a real object you use. Which of the two points are \
                    you more likely to press with a finger (as you would press a button)?"
            .to_string(),
        "touch" => "Imagine this shape is a real statue in front of you. Which of the two points \
                    would you more likely reach out and touch?"
            .to_string(),
        other => format!(
            "Imagine this shape is a real object. For the interaction \u{201c}{other}\u{201d}, \
             which of the two points is more likely to be involved?"
        ),
    }
}

/// How to answer, for keyboard (`keys = true`) or form use.
pub fn answer_rule(keys: bool) -> &'static str {
    if keys {
        "Press A if point A is more likely, B if point B is more likely, or S if both are about \
         the same."
    } else {
        "Choose A if point A is more likely, B if point B is more likely, or Same if both are \
         about the same."
    }
}

/// A length in a unit a person reads easily: mm under 1 cm, cm under 1 m, else m.
pub fn length_text(mm: f32) -> String {
    if mm < 10.0 {
        format!("{mm:.1} mm")
    } else if mm < 1000.0 {
        let cm = mm / 10.0;
        if cm < 10.0 {
            format!("{cm:.1} cm")
        } else {
            format!("{cm:.0} cm")
        }
    } else {
        format!("{:.2} m", mm / 1000.0)
    }
}

/// The size sentence for a mesh whose physical size is known (its bounding box in mm), for
/// example "Its real size: 12 cm at its largest (12 × 9.6 × 8.2 cm box)."
pub fn size_text(size_mm: Vec3) -> String {
    let mut d = [size_mm.x, size_mm.y, size_mm.z];
    d.sort_by(|a, b| b.total_cmp(a));
    let largest = d[0];
    // All three box sides in the unit of the largest.
    let (div, unit, digits) = if largest < 10.0 {
        (1.0, "mm", 1)
    } else if largest < 1000.0 {
        (10.0, "cm", 1)
    } else {
        (1000.0, "m", 2)
    };
    let f = |v: f32| format!("{:.*}", digits, v / div);
    format!(
        "Its real size: {} at its largest ({} \u{d7} {} \u{d7} {} {unit} box).",
        length_text(largest),
        f(d[0]),
        f(d[1]),
        f(d[2])
    )
}

/// A short ASCII size caption for images: "Real size: 12.0 x 9.6 x 8.2 cm".
pub fn size_caption(size_mm: Vec3) -> String {
    let mut d = [size_mm.x, size_mm.y, size_mm.z];
    d.sort_by(|a, b| b.total_cmp(a));
    let (div, unit, digits) = if d[0] < 10.0 {
        (1.0, "mm", 1)
    } else if d[0] < 1000.0 {
        (10.0, "cm", 1)
    } else {
        (1000.0, "m", 2)
    };
    let f = |v: f32| format!("{:.*}", digits, v / div);
    format!("Real size: {} x {} x {} {unit}", f(d[0]), f(d[1]), f(d[2]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_read_naturally() {
        assert_eq!(length_text(50.0), "5.0 cm");
        assert_eq!(length_text(120.0), "12 cm");
        assert_eq!(length_text(4.0), "4.0 mm");
        assert_eq!(length_text(1800.0), "1.80 m");
        assert_eq!(
            size_caption(Vec3::new(96.0, 120.0, 82.0)),
            "Real size: 12.0 x 9.6 x 8.2 cm"
        );
        assert_eq!(
            size_text(Vec3::new(96.0, 120.0, 82.0)),
            "Its real size: 12 cm at its largest (12.0 \u{d7} 9.6 \u{d7} 8.2 cm box)."
        );
    }

    #[test]
    fn every_modality_gets_a_question() {
        assert!(question("grasp").contains("as a whole"));
        assert!(question("press").contains("press"));
        assert!(question("touch").contains("statue"));
        assert!(question("squeeze").contains("squeeze"));
    }
}
