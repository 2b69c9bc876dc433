use crate::Format;

/// Why a file could not be read as a mesh. Locations are 1-based lines for text formats and byte
/// offsets for binary ones; the caller adds the file name.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("cannot read: {0}")]
    Io(#[source] std::io::Error),
    #[error("the file is empty")]
    Empty,
    #[error("not a mesh file tactile can read (OBJ, STL, PLY or OFF){detail}")]
    UnknownFormat { detail: String },
    #[error("{format} line {line}: {message}")]
    Syntax {
        format: &'static str,
        line: usize,
        message: String,
    },
    #[error("{format} at byte {offset}: {message}")]
    Binary {
        format: &'static str,
        offset: u64,
        message: String,
    },
    #[error("{format}: {message}")]
    Invalid {
        format: &'static str,
        message: String,
    },
    #[error("{0}")]
    Mesh(#[from] mesh::MeshError),
}

impl ReadError {
    pub(crate) fn syntax(format: Format, line: usize, message: impl Into<String>) -> ReadError {
        ReadError::Syntax {
            format: format.name(),
            line,
            message: message.into(),
        }
    }

    pub(crate) fn binary(format: Format, offset: usize, message: impl Into<String>) -> ReadError {
        ReadError::Binary {
            format: format.name(),
            offset: offset as u64,
            message: message.into(),
        }
    }

    pub(crate) fn invalid(format: Format, message: impl Into<String>) -> ReadError {
        ReadError::Invalid {
            format: format.name(),
            message: message.into(),
        }
    }
}

/// One coordinate of a text format: a number that single precision holds, or why not. Parsed
/// as `f32` directly (rounding once, as before), and only a failure is looked at more closely.
pub(crate) fn coordinate(tok: &str) -> Result<f32, String> {
    let x: f32 = tok
        .parse()
        .map_err(|_| format!("`{tok}` is not a number"))?;
    if x.is_finite() {
        Ok(x)
    } else if tok.parse::<f64>().is_ok_and(f64::is_finite) {
        Err(format!(
            "coordinate `{tok}` is too large: single precision holds up to 3.4e38 (scale the model down)"
        ))
    } else {
        Err(format!("coordinate `{tok}` is not a finite number"))
    }
}
