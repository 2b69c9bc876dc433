//! The direct-selection labelling tool (paper section 3, figure 2c): a web page on this computer
//! where a person rotates a mesh, clicks two vertices and says which one is more salient for a
//! modality (or that both are the same). Every answer becomes one line of a rankings file (see the
//! `rankings` crate), on disk before the page says "saved".
//!
//! - [`start`] opens the labels file ([`store`]: append, undo by truncation, resume, cut-off
//!   lines), binds `127.0.0.1` only (never any other address), and serves the page and its API
//!   ([`app`]) with a strict HTTP/1.1 server ([`http`]).
//! - The page (`src/assets/`) is compiled into the binary and needs no network: WebGL 2 drawing,
//!   orthographic camera with rotate, pan and zoom, picking by casting the click's ray against
//!   every triangle and taking the nearest corner of the front-most hit, keys A, B, S, U, N, P.
//! - Vertices are in the canonical numbering (`meshio::read_canonical`), like every rankings file.
//!
//! What is not in the paper and is a choice made here: the page's first view (orthographic, from
//! the mesh's front with its up axis on top, framing the bounding sphere about the box centre with
//! a 5% margin, like `raster::Camera::fit_sphere`), the coverage
//! hint ([`geometry::coverage_regions`], 12 areas by default) and the per-mesh goal (50 labels by
//! default) after which the page suggests moving to the next mesh.

pub mod app;
pub mod client;
pub mod geometry;
pub mod http;
pub mod prompt;
pub mod store;

use std::net::{Ipv4Addr, TcpListener};
use std::path::Path;
use std::sync::Arc;

/// One mesh of a session, loaded by the caller (in millimetres, canonical numbering).
#[derive(Clone, Debug)]
pub struct SessionMesh {
    /// Shown on the page (for example the file name).
    pub name: String,
    /// The `mesh` field of its rankings lines: its path relative to the labels file.
    pub rankings_path: String,
    /// SHA-256 of the mesh file's bytes (lower-case hex).
    pub sha256: String,
    pub mesh: mesh::Mesh,
    /// Whether the mesh's units are known (given with `--units`), so its size can be shown.
    pub size_known: bool,
    /// The mesh's up axis and the direction towards a viewer in front of it (unit, orthogonal):
    /// the page's first view looks at its front with up on top.
    pub up: glam::Vec3,
    pub front: glam::Vec3,
}

/// Settings of a session.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Options {
    /// Labels per mesh after which the page suggests the next mesh (default 50).
    pub goal_per_mesh: usize,
    /// Areas of the coverage hint (default 12, at most 255).
    pub coverage_regions: usize,
    /// The `worker` field written with every label (default none).
    pub worker: Option<String>,
    /// Replaces the modality's question (default: [`prompt::question`]).
    pub question: Option<String>,
    /// Port on 127.0.0.1 (0, the default, picks a free one).
    pub port: u16,
    pub limits: http::Limits,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            goal_per_mesh: 50,
            coverage_regions: 12,
            worker: None,
            question: None,
            port: 0,
            limits: http::Limits::default(),
        }
    }
}

/// What to label.
#[derive(Clone, Debug)]
pub struct Session {
    pub modality: String,
    pub meshes: Vec<SessionMesh>,
    pub options: Options,
}

/// Why a session cannot start.
#[derive(Debug, thiserror::Error)]
pub enum LabelError {
    #[error(transparent)]
    Store(#[from] store::StoreError),
    #[error("no meshes to label")]
    NoMeshes,
    #[error("{0}: the mesh has no faces to click on")]
    EmptyMesh(String),
    #[error("the modality name is empty")]
    EmptyModality,
    #[error(
        "{file}: line {line} labels {mesh} with SHA-256 {old}, but the file now has {new}: the mesh changed since it was labelled; label it into a new file"
    )]
    MeshChanged {
        file: String,
        line: usize,
        mesh: String,
        old: String,
        new: String,
    },
    #[error("cannot listen on 127.0.0.1:{port}: {message} (pick another --port, or 0 for any)")]
    Bind { port: u16, message: String },
}

/// A running session.
pub struct Started {
    pub server: http::Running,
    /// The page's address, `http://127.0.0.1:PORT/`.
    pub url: String,
    pub report: store::OpenReport,
    /// Labels already in the file for each session mesh.
    pub existing: Vec<usize>,
}

/// Opens `labels_path` and serves the session on 127.0.0.1 from background threads.
pub fn start(session: Session, labels_path: &Path) -> Result<Started, LabelError> {
    if session.modality.trim().is_empty() {
        return Err(LabelError::EmptyModality);
    }
    if session.meshes.is_empty() {
        return Err(LabelError::NoMeshes);
    }
    if let Some(m) = session.meshes.iter().find(|m| m.mesh.faces.is_empty()) {
        return Err(LabelError::EmptyMesh(m.name.clone()));
    }
    let (store, report) = store::Store::open(labels_path, &session.modality)?;
    let mut existing = vec![0; session.meshes.len()];
    for e in store.entries() {
        let c = &e.comparison;
        for (i, m) in session.meshes.iter().enumerate() {
            if m.rankings_path != c.mesh {
                continue;
            }
            if m.sha256 != c.sha256 {
                return Err(LabelError::MeshChanged {
                    file: labels_path.display().to_string(),
                    line: e.line,
                    mesh: c.mesh.clone(),
                    old: c.sha256.clone(),
                    new: m.sha256.clone(),
                });
            }
            existing[i] += 1;
        }
    }
    let mut notes = Vec::new();
    if let Some(cut) = &report.cut_off {
        notes.push(format!(
            "{}: line {} was cut off ({} bytes, an earlier session crashed while saving it); it was skipped, removed and kept in {}",
            labels_path.display(),
            cut.line,
            cut.bytes,
            cut.saved_to.display()
        ));
    }
    let port = session.options.port;
    let listener =
        TcpListener::bind((Ipv4Addr::LOCALHOST, port)).map_err(|e| LabelError::Bind {
            port,
            message: e.to_string(),
        })?;
    let actual = listener
        .local_addr()
        .map_err(|e| LabelError::Bind {
            port,
            message: e.to_string(),
        })?
        .port();
    let limits = session.options.limits;
    let app = Arc::new(app::App::new(session, store, notes, actual));
    let handler: http::Handler = Arc::new(move |r| app.handle(r));
    let server = http::serve(listener, limits, handler).map_err(|e| LabelError::Bind {
        port,
        message: e.to_string(),
    })?;
    Ok(Started {
        server,
        url: format!("http://127.0.0.1:{actual}/"),
        report,
        existing,
    })
}
