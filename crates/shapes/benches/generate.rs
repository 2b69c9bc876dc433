//! Time to make one member of a family, end to end (sampling, surface nets, repair,
//! simplification, verification, labels, latent saliency).

use shapes::Family;

fn main() {
    divan::main();
}

#[divan::bench(args = [Family::Mug, Family::Screwdriver, Family::Controller, Family::Laptop, Family::Dog], sample_count = 5)]
fn generate(family: Family) -> shapes::Shape {
    shapes::generate(divan::black_box(family), 3).unwrap()
}
