//! The routes of the labelling tool. The page and its script are compiled into the binary; the
//! only other things served are the session's meshes, named by their index in the session, so no
//! request path ever reaches the file system.
//!
//! | method and path | answer |
//! |---|---|
//! | `GET /`, `/app.js`, `/style.css` | the page |
//! | `GET /api/session` | modality, question, meshes (name, counts, size text, framing), goal |
//! | `GET /api/mesh/{i}/geometry` | the binary payload of [`crate::geometry`] |
//! | `GET /api/mesh/{i}/labels` | the labels standing for mesh `i` |
//! | `POST /api/label` | `{"mesh":i,"a":va,"b":vb,"answer":"A"/"B"/"S"}`: saved, then answered |
//! | `POST /api/undo` | takes back the last label of the file (if it is this session's) |
//!
//! Every request must name the server itself in `Host` (`127.0.0.1:PORT` or `localhost:PORT`),
//! which defeats DNS rebinding; a POST must be `application/json` (so a page elsewhere cannot send
//! it without a CORS preflight, which is never granted) and, when it has an `Origin`, come from
//! the page itself.

use crate::http::{Request, Response};
use crate::store::Store;
use crate::{Session, prompt};
use rankings::{Comparison, Relation};
use serde::Deserialize;
use serde_json::json;
use std::sync::Mutex;

const INDEX_HTML: &str = include_str!("assets/index.html");
const APP_JS: &str = include_str!("assets/app.js");
const STYLE_CSS: &str = include_str!("assets/style.css");

/// The server's state: the session, the open labels file and what the page shows.
pub struct App {
    session: Session,
    /// One geometry payload per mesh.
    payloads: Vec<Vec<u8>>,
    store: Mutex<Store>,
    /// Notes from opening the file (a cut-off line removed), shown on the page.
    notes: Vec<String>,
    allowed_hosts: Vec<String>,
    allowed_origins: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LabelBody {
    mesh: usize,
    a: u32,
    b: u32,
    answer: String,
}

impl App {
    pub fn new(session: Session, store: Store, notes: Vec<String>, port: u16) -> App {
        let payloads = session
            .meshes
            .iter()
            .map(|m| {
                let regions = crate::geometry::coverage_regions(
                    &m.mesh.positions,
                    session.options.coverage_regions,
                );
                crate::geometry::encode(&m.mesh, &regions)
            })
            .collect();
        let hosts = [format!("127.0.0.1:{port}"), format!("localhost:{port}")];
        App {
            session,
            payloads,
            store: Mutex::new(store),
            notes,
            allowed_origins: hosts.iter().map(|h| format!("http://{h}")).collect(),
            allowed_hosts: hosts.to_vec(),
        }
    }

    /// Which session mesh a comparison is for, if any.
    fn mesh_of(&self, c: &Comparison) -> Option<usize> {
        self.session
            .meshes
            .iter()
            .position(|m| m.rankings_path == c.mesh && m.sha256 == c.sha256)
    }

    fn counts(&self, store: &Store) -> Vec<usize> {
        let mut counts = vec![0; self.session.meshes.len()];
        for e in store.entries() {
            if let Some(m) = self.mesh_of(&e.comparison) {
                counts[m] += 1;
            }
        }
        counts
    }

    fn store(&self) -> std::sync::MutexGuard<'_, Store> {
        // A panic while holding the lock cannot leave the file inconsistent (every change is
        // one write or one truncation), so a poisoned lock is still usable.
        self.store.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Answers one request.
    pub fn handle(&self, r: &Request) -> Response {
        if !r.peer.ip().is_loopback() {
            return Response::error(403, "only this computer may use the labelling tool");
        }
        match r.header("host") {
            Some(h) if self.allowed_hosts.iter().any(|a| a.eq_ignore_ascii_case(h)) => {}
            _ => return Response::error(421, "wrong Host: open the address the tool printed"),
        }
        match (r.method.as_str(), r.path.as_str()) {
            ("GET", "/") | ("GET", "/index.html") => {
                Response::new(200, "text/html; charset=utf-8", INDEX_HTML)
            }
            ("GET", "/app.js") => Response::new(200, "text/javascript; charset=utf-8", APP_JS),
            ("GET", "/style.css") => Response::new(200, "text/css; charset=utf-8", STYLE_CSS),
            ("GET", "/favicon.ico") => Response::new(204, "image/x-icon", Vec::new()),
            ("GET", "/api/session") => self.session_json(),
            ("GET", p) if p.starts_with("/api/mesh/") => self.mesh_route(&p["/api/mesh/".len()..]),
            ("POST", "/api/label") => self.post(r, |b| self.label(b)),
            ("POST", "/api/undo") => self.post(r, |_| self.undo()),
            (_, "/" | "/index.html" | "/app.js" | "/style.css" | "/api/session")
            | (_, "/api/label" | "/api/undo") => Response::error(405, "method not allowed"),
            _ => Response::error(404, "no such page"),
        }
    }

    fn post(&self, r: &Request, f: impl FnOnce(&[u8]) -> Response) -> Response {
        if let Some(o) = r.header("origin")
            && !self
                .allowed_origins
                .iter()
                .any(|a| a.eq_ignore_ascii_case(o))
        {
            return Response::error(403, "requests from other sites are refused");
        }
        let json = r
            .header("content-type")
            .is_some_and(|c| c.to_ascii_lowercase().starts_with("application/json"));
        if !json {
            return Response::error(415, "send application/json");
        }
        f(&r.body)
    }

    fn session_json(&self) -> Response {
        let store = self.store();
        let counts = self.counts(&store);
        let meshes: Vec<_> = self
            .session
            .meshes
            .iter()
            .enumerate()
            .map(|(i, m)| {
                let (center, radius) = crate::geometry::framing(&m.mesh.positions);
                let size = mesh::bounding_box(&m.mesh.positions).size();
                json!({
                    "index": i,
                    "name": m.name,
                    "vertices": m.mesh.positions.len(),
                    "faces": m.mesh.faces.len(),
                    "labels": counts[i],
                    "size_text": m.size_known.then(|| prompt::size_text(size)),
                    "center": center.to_array(),
                    "radius": radius,
                    "up": m.up.to_array(),
                    "front": m.front.to_array(),
                })
            })
            .collect();
        let question = self
            .session
            .options
            .question
            .clone()
            .unwrap_or_else(|| prompt::question(&self.session.modality));
        Response::json(
            200,
            &json!({
                "modality": self.session.modality,
                "question": question,
                "answer_rule": prompt::answer_rule(true),
                "file": store.path().display().to_string(),
                "goal_per_mesh": self.session.options.goal_per_mesh,
                "total": counts.iter().sum::<usize>(),
                "meshes": meshes,
                "notes": self.notes,
                "coverage_regions": self.session.options.coverage_regions,
            }),
        )
    }

    fn mesh_route(&self, rest: &str) -> Response {
        let Some((index, what)) = rest.split_once('/') else {
            return Response::error(404, "no such page");
        };
        let Some(i) = parse_index(index).filter(|&i| i < self.session.meshes.len()) else {
            return Response::error(404, "no such mesh in this session");
        };
        match what {
            "geometry" => Response::new(200, "application/octet-stream", self.payloads[i].clone()),
            "labels" => {
                let store = self.store();
                let labels: Vec<_> = store
                    .entries()
                    .iter()
                    .filter(|e| self.mesh_of(&e.comparison) == Some(i))
                    .map(|e| {
                        json!({
                            "a": e.comparison.a,
                            "b": e.comparison.b,
                            "relation": e.comparison.relation,
                            "line": e.line,
                        })
                    })
                    .collect();
                Response::json(200, &json!({ "mesh": i, "labels": labels }))
            }
            _ => Response::error(404, "no such page"),
        }
    }

    fn label(&self, body: &[u8]) -> Response {
        let b: LabelBody = match serde_json::from_slice(body) {
            Ok(b) => b,
            Err(e) => return Response::error(400, format!("not a label: {e}")),
        };
        let Some(m) = self.session.meshes.get(b.mesh) else {
            return Response::error(422, format!("no mesh {} in this session", b.mesh));
        };
        let n = m.mesh.positions.len() as u32;
        if b.a >= n || b.b >= n {
            return Response::error(
                422,
                format!("vertex out of range: the mesh has {n} vertices"),
            );
        }
        if b.a == b.b {
            return Response::error(
                422,
                "A and B are the same vertex: pick two different points",
            );
        }
        // a is always the more salient vertex of a `more` comparison.
        let (a, c, relation) = match b.answer.as_str() {
            "A" => (b.a, b.b, Relation::More),
            "B" => (b.b, b.a, Relation::More),
            "S" => (b.a, b.b, Relation::Same),
            _ => return Response::error(422, "answer must be A, B or S"),
        };
        let comparison = Comparison {
            mesh: m.rankings_path.clone(),
            sha256: m.sha256.clone(),
            modality: self.session.modality.clone(),
            a,
            b: c,
            relation,
            worker: self.session.options.worker.clone(),
            source: Some("tool".to_string()),
        };
        let mut store = self.store();
        let line = match store.append(&comparison) {
            Ok(e) => e.line,
            Err(e) => return Response::error(500, format!("not saved: {e}")),
        };
        let counts = self.counts(&store);
        Response::json(
            200,
            &json!({
                "saved": true,
                "line": line,
                "mesh": b.mesh,
                "a": a,
                "b": c,
                "relation": relation,
                "mesh_labels": counts[b.mesh],
                "total": counts.iter().sum::<usize>(),
            }),
        )
    }

    fn undo(&self) -> Response {
        let mut store = self.store();
        let undone = match store.undo(|c| self.mesh_of(c).is_some()) {
            Ok(Ok(e)) => e,
            Ok(Err(refused)) => return Response::error(409, refused.to_string()),
            Err(e) => return Response::error(500, format!("not undone: {e}")),
        };
        let mesh = self.mesh_of(&undone.comparison).expect("checked by undo");
        let counts = self.counts(&store);
        Response::json(
            200,
            &json!({
                "undone": true,
                "line": undone.line,
                "mesh": mesh,
                "a": undone.comparison.a,
                "b": undone.comparison.b,
                "relation": undone.comparison.relation,
                "mesh_labels": counts[mesh],
                "total": counts.iter().sum::<usize>(),
            }),
        )
    }
}

/// A mesh index in a path: plain decimal digits, at most 6.
fn parse_index(s: &str) -> Option<usize> {
    if s.is_empty() || s.len() > 6 || !s.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    s.parse().ok()
}
