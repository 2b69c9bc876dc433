use crate::blueprint::{Blueprint, Draw};
pub fn human(d: &mut Draw) -> Blueprint {
    super::containers::mug(d)
}
pub fn dog(d: &mut Draw) -> Blueprint {
    super::containers::mug(d)
}
pub fn rabbit(d: &mut Draw) -> Blueprint {
    super::containers::mug(d)
}
