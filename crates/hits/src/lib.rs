//! Crowd rankings through Amazon Mechanical Turk, as the paper collected them (section 3,
//! figure 2a and 2b): images of vertex pairs marked A and B, HITs of 24 images with 4 controls of
//! known answer, a 5-image qualification test, worked examples, and reading the results back with
//! the paper's filters into the rankings format (`rankings` crate).
//!
//! Pipeline, one module per stage:
//! - [`views`]: the fourteen viewpoints and which vertices each shows;
//! - [`pairs`]: which pairs to ask about and from which two views;
//! - [`known`]: pairs with known answers (a trusted rankings file or a trusted saliency map);
//! - [`plan`]: the whole HIT set, recorded in a [`manifest::Manifest`];
//! - [`picture`]: drawing one image (the function to switch to the shared renderer);
//! - [`mturk`]: batch CSVs, the HIT layout, the qualification test and the instructions;
//! - [`results`]: writing answers in MTurk's results format (for simulated crowds and tests);
//! - [`ingest`]: results back to kept answers and a report.
//!
//! The library does no file I/O: the CLI (`tactile hits make` and `tactile hits ingest`) reads
//! meshes and writes files.

pub mod csv;
pub mod ingest;
pub mod known;
pub mod manifest;
pub mod mturk;
pub mod pairs;
pub mod picture;
pub mod plan;
pub mod results;
pub mod views;

pub use ingest::{IngestOptions, KeptAnswer, Report, ResultsFile, ingest};
pub use manifest::{Answer, Manifest, Role};
pub use plan::{MakeOptions, MeshInput, plan};

use picture::{MarkerSpot, PictureOptions, Prepared};

/// Draws image `i` of a manifest: the PNG bytes and where A and B landed in each view.
/// `prepared` holds one [`Prepared`] per manifest mesh.
pub fn draw_image(
    m: &Manifest,
    prepared: &[Prepared],
    i: usize,
    o: &PictureOptions,
) -> (Vec<u8>, [[MarkerSpot; 2]; 2]) {
    let im = &m.images[i];
    let caption = m.meshes[im.mesh].size_text.as_deref();
    let (pic, spots) = picture::pair_image(&prepared[im.mesh], im.views, im.a, im.b, caption, o);
    (pic.to_png(), spots)
}
