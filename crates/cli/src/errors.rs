//! Error kinds the CLI tells apart for its exit code.

use std::fmt;

/// An error in what the user gave us (a file, a flag value): exit code 2.
#[derive(Debug)]
pub struct BadInput(pub String);

impl fmt::Display for BadInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// Makes a bad-input error from a message.
pub fn bad_input(message: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(BadInput(message.into()))
}

/// 2 when the error comes from the input (a [`BadInput`] or a library's input error anywhere in
/// the chain), 1 otherwise.
pub fn exit_code(err: &anyhow::Error) -> i32 {
    let input = err.chain().any(|c| {
        c.is::<BadInput>()
            || c.is::<meshio::ReadError>()
            || c.is::<mesh::MeshError>()
            || c.is::<label::LabelError>()
            || c.is::<rankings::RankingsError>()
            || c.is::<saliency::SaliencyError>()
            || c.is::<saliency::ModelError>()
            || c.is::<render::RenderError>()
            || c.is::<report::ReportError>()
    });
    if input { 2 } else { 1 }
}
