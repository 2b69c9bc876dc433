//! Shared by the `tactile label` tests: generated meshes, the server as a child process, a small
//! WebDriver client for chromedriver, and the page's camera contract (for choosing where to click
//! independently of the page's own picking code).
#![allow(dead_code)]

use glam::Vec3;
use label::client;
use serde_json::{Value, json};
use std::io::{BufRead, BufReader, Read};
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

pub const TACTILE: &str = env!("CARGO_BIN_EXE_tactile");

// ------------------------------------------------------------------ meshes

pub struct TestMesh {
    pub positions: Vec<Vec3>,
    pub faces: Vec<[u32; 3]>,
}

impl TestMesh {
    pub fn write_obj(&self, path: &Path) {
        let mut s = String::new();
        for p in &self.positions {
            s.push_str(&format!("v {} {} {}\n", p.x, p.y, p.z));
        }
        for f in &self.faces {
            s.push_str(&format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1));
        }
        std::fs::write(path, s).unwrap();
    }
}

/// An ellipsoid (30 x 22 x 18 mm semi-axes): the unit icosphere subdivided `n` times, stretched.
pub fn ellipsoid(n: usize) -> TestMesh {
    let m = testmeshes::icosphere(Vec3::ZERO, 1.0, n as u32);
    TestMesh {
        positions: m
            .positions
            .iter()
            .map(|v| *v * Vec3::new(30.0, 22.0, 18.0))
            .collect(),
        faces: m.faces,
    }
}

/// A torus around Z (ring radius 25 mm, tube 8 mm), `u` x `v` quads.
pub fn torus(u: usize, v: usize) -> TestMesh {
    let mut positions = Vec::new();
    for i in 0..u {
        let a = i as f32 / u as f32 * std::f32::consts::TAU;
        for j in 0..v {
            let b = j as f32 / v as f32 * std::f32::consts::TAU;
            let r = 25.0 + 8.0 * b.cos();
            positions.push(Vec3::new(r * a.cos(), r * a.sin(), 8.0 * b.sin()));
        }
    }
    let id = |i: usize, j: usize| ((i % u) * v + (j % v)) as u32;
    let mut faces = Vec::new();
    for i in 0..u {
        for j in 0..v {
            faces.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            faces.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TestMesh { positions, faces }
}

// ------------------------------------------------------------------ the page's camera

/// Vertices a click can pick without doubt in the page's first view of a `w` x `h` canvas: in
/// front (nothing nearer at their pixel), facing the viewer, away from the edges, and with every
/// neighbour at least 10 px away on screen. Returns (vertex, x px, y px) from the canvas corner.
///
/// This uses the documented camera contract (orthographic along -Z, +Y up, framing the sphere
/// about the bounding-box centre like `raster::Camera::fit_sphere` with a 5% margin) and the
/// project's rasterizer, not the page's picking code.
pub fn clickable(m: &TestMesh, w: u32, h: u32) -> Vec<(u32, f32, f32)> {
    let b = mesh::bounding_box(&m.positions);
    let c = b.center();
    let r = m
        .positions
        .iter()
        .map(|p| p.distance(c))
        .fold(0.0f32, f32::max);
    clickable_from(
        m,
        &raster::Camera::fit_sphere(c, r, Vec3::Z, Vec3::Y, w, h, 0.05),
    )
}

/// [`clickable`] for any orthographic camera (for example the page's after a rotation).
pub fn clickable_from(m: &TestMesh, cam: &raster::Camera) -> Vec<(u32, f32, f32)> {
    let (w, h) = (cam.width, cam.height);
    let b = mesh::bounding_box(&m.positions);
    let r = b.diagonal() / 2.0;
    let s: Vec<Vec3> = m.positions.iter().map(|&p| cam.project(p)).collect();
    let z = raster::rasterize(&s, &m.faces, w, h);
    let mut nearest = vec![f32::INFINITY; m.positions.len()];
    for f in &m.faces {
        for k in 0..3 {
            let (a, b) = (f[k] as usize, f[(k + 1) % 3] as usize);
            let d = s[a].truncate().distance(s[b].truncate());
            nearest[a] = nearest[a].min(d);
            nearest[b] = nearest[b].min(d);
        }
    }
    let mut normals = vec![Vec3::ZERO; m.positions.len()];
    for f in &m.faces {
        let [a, b, c] = f.map(|i| m.positions[i as usize]);
        let n = (b - a).cross(c - a);
        for &i in f {
            normals[i as usize] += n;
        }
    }
    let mut out = Vec::new();
    for (v, q) in s.iter().enumerate() {
        let inside = q.x > 40.0 && q.y > 40.0 && q.x < w as f32 - 40.0 && q.y < h as f32 - 40.0;
        if !inside || nearest[v] < 10.0 || normals[v].normalize().dot(cam.eye_dir) < 0.6 {
            continue;
        }
        let Some(d) = z.depth_at(q.x, q.y) else {
            continue;
        };
        if d >= q.z - 0.01 * r {
            out.push((v as u32, q.x, q.y));
        }
    }
    out
}

/// Two clickable vertices far apart on screen.
pub fn two_apart(c: &[(u32, f32, f32)]) -> ((u32, f32, f32), (u32, f32, f32)) {
    let mut best = (0, 0, -1.0f32);
    for i in 0..c.len() {
        for j in i + 1..c.len() {
            let d = (c[i].1 - c[j].1).hypot(c[i].2 - c[j].2);
            if d > best.2 {
                best = (i, j, d);
            }
        }
    }
    assert!(best.2 > 100.0, "no two clickable vertices far apart");
    (c[best.0], c[best.1])
}

// ------------------------------------------------------------------ the server process

/// `tactile label` running as a child process.
pub struct Server {
    pub child: Child,
    pub url: String,
    pub addr: SocketAddr,
    pub stderr: Arc<Mutex<String>>,
}

impl Server {
    /// Starts `tactile label ARGS` and waits for the address it prints.
    pub fn start(args: &[&str], cwd: &Path) -> Server {
        let mut child = Command::new(TACTILE)
            .arg("label")
            .args(args)
            .current_dir(cwd)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start tactile label");
        let stderr = Arc::new(Mutex::new(String::new()));
        let mut err = child.stderr.take().unwrap();
        let sink = stderr.clone();
        std::thread::spawn(move || {
            let mut buf = [0u8; 4096];
            while let Ok(n) = err.read(&mut buf) {
                if n == 0 {
                    break;
                }
                sink.lock()
                    .unwrap()
                    .push_str(&String::from_utf8_lossy(&buf[..n]));
            }
        });
        let mut out = BufReader::new(child.stdout.take().unwrap());
        let mut url = String::new();
        out.read_line(&mut url).unwrap();
        let url = url.trim().to_string();
        if url.is_empty() {
            let _ = child.wait();
            std::thread::sleep(Duration::from_millis(100));
            panic!(
                "tactile label printed no address: {}",
                stderr.lock().unwrap()
            );
        }
        std::thread::spawn(move || {
            let mut sink = String::new();
            let _ = out.read_to_string(&mut sink);
        });
        let hostport = url
            .trim_start_matches("http://")
            .trim_end_matches('/')
            .to_string();
        Server {
            child,
            url,
            addr: hostport.parse().unwrap(),
            stderr,
        }
    }

    pub fn stderr(&self) -> String {
        self.stderr.lock().unwrap().clone()
    }

    /// SIGKILL, and wait for the process to be gone.
    pub fn kill(mut self) {
        self.child.kill().unwrap();
        self.child.wait().unwrap();
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

// ------------------------------------------------------------------ chromedriver

pub const CHROMIUM: &str = "/usr/bin/chromium";
pub const CHROMEDRIVER: &str = "/usr/bin/chromedriver";

/// A chromedriver process with one headless Chromium session.
pub struct Browser {
    driver: Child,
    addr: SocketAddr,
    session: String,
    _profile: tempfile::TempDir,
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

impl Browser {
    /// Starts chromedriver and a headless Chromium, or returns why not (the caller skips).
    pub fn start(width: u32, height: u32) -> Result<Browser, String> {
        for tool in [CHROMIUM, CHROMEDRIVER] {
            if !Path::new(tool).exists() {
                return Err(format!("{tool} is not installed"));
            }
        }
        let port = free_port();
        let driver = Command::new(CHROMEDRIVER)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| format!("cannot start chromedriver: {e}"))?;
        let addr: SocketAddr = format!("127.0.0.1:{port}").parse().unwrap();
        let profile = tempfile::tempdir().unwrap();
        let mut b = Browser {
            driver,
            addr,
            session: String::new(),
            _profile: profile,
        };
        let t0 = Instant::now();
        loop {
            if let Ok(r) = client::request(addr, "GET", "/status", None)
                && r.json().is_ok_and(|j| j["value"]["ready"] == true)
            {
                break;
            }
            if t0.elapsed() > Duration::from_secs(20) {
                return Err("chromedriver did not become ready".into());
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let args = [
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-dev-shm-usage",
            "--force-device-scale-factor=1",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([
            format!("--user-data-dir={}", b._profile.path().display()),
            format!("--window-size={width},{height}"),
        ])
        .collect::<Vec<_>>();
        let caps = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": CHROMIUM, "args": args},
        }}});
        let r = client::request(addr, "POST", "/session", Some(&caps))
            .map_err(|e| format!("chromedriver: {e}"))?;
        let j = r.json().map_err(|e| format!("chromedriver: {e}"))?;
        b.session = j["value"]["sessionId"]
            .as_str()
            .ok_or_else(|| format!("no browser session: {}", r.text()))?
            .to_string();
        Ok(b)
    }

    fn call(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        let path = format!("/session/{}{path}", self.session);
        let r = client::request(self.addr, method, &path, body.as_ref()).unwrap();
        let j = r.json().unwrap_or(Value::Null);
        assert!(r.status < 400, "webdriver {method} {path}: {}", r.text());
        j["value"].clone()
    }

    pub fn goto(&self, url: &str) {
        self.call("POST", "/url", Some(json!({ "url": url })));
    }

    pub fn refresh(&self) {
        self.call("POST", "/refresh", Some(json!({})));
    }

    /// Runs `script` (a function body; `return` gives the value) in the page.
    pub fn js(&self, script: &str) -> Value {
        self.call(
            "POST",
            "/execute/sync",
            Some(json!({ "script": script, "args": [] })),
        )
    }

    /// Polls `condition` (a JS expression) until it is true.
    pub fn wait_for(&self, condition: &str) {
        let t0 = Instant::now();
        loop {
            let probe = format!("try {{ return !!({condition}); }} catch (e) {{ return false; }}");
            if self.js(&probe) == Value::Bool(true) {
                return;
            }
            if t0.elapsed() > Duration::from_secs(30) {
                let state = self.js("return JSON.stringify({error: window.tactileLabel && window.tactileLabel.error, status: document.getElementById('status').textContent});");
                panic!("timed out waiting for `{condition}`; page: {state}");
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// A left click at viewport pixel (x, y).
    pub fn click(&self, x: f32, y: f32) {
        let actions = json!({"actions": [{
            "type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"},
            "actions": [
                {"type": "pointerMove", "duration": 0, "origin": "viewport", "x": x.round() as i64, "y": y.round() as i64},
                {"type": "pointerDown", "button": 0},
                {"type": "pointerUp", "button": 0},
            ],
        }]});
        self.call("POST", "/actions", Some(actions));
    }

    /// A drag with the left button from (x, y) by (dx, dy) pixels.
    pub fn drag(&self, x: f32, y: f32, dx: f32, dy: f32) {
        let actions = json!({"actions": [{
            "type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"},
            "actions": [
                {"type": "pointerMove", "duration": 0, "origin": "viewport", "x": x as i64, "y": y as i64},
                {"type": "pointerDown", "button": 0},
                {"type": "pointerMove", "duration": 100, "origin": "viewport", "x": (x + dx) as i64, "y": (y + dy) as i64},
                {"type": "pointerUp", "button": 0},
            ],
        }]});
        self.call("POST", "/actions", Some(actions));
    }

    /// Presses and releases one key.
    pub fn key(&self, key: &str) {
        let actions = json!({"actions": [{
            "type": "key", "id": "keyboard",
            "actions": [{"type": "keyDown", "value": key}, {"type": "keyUp", "value": key}],
        }]});
        self.call("POST", "/actions", Some(actions));
    }

    /// The viewport as PNG bytes.
    pub fn screenshot(&self) -> Vec<u8> {
        use base64::Engine;
        let v = self.call("GET", "/screenshot", None);
        base64::engine::general_purpose::STANDARD
            .decode(v.as_str().unwrap())
            .unwrap()
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        if !self.session.is_empty() {
            let _ = client::request(
                self.addr,
                "DELETE",
                &format!("/session/{}", self.session),
                None,
            );
        }
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

/// Decodes a PNG into (width, height, RGBA).
pub fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let mut d = png::Decoder::new(std::io::Cursor::new(bytes));
    d.set_transformations(png::Transformations::EXPAND | png::Transformations::ALPHA);
    let mut r = d.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    let rgba = match info.color_type {
        png::ColorType::Rgba => buf,
        png::ColorType::Rgb => buf
            .chunks(3)
            .flat_map(|c| [c[0], c[1], c[2], 255])
            .collect(),
        other => panic!("unexpected PNG colour type {other:?}"),
    };
    (info.width, info.height, rgba)
}

/// Where test artefacts (screenshots) go.
pub fn artefact(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The comparisons in a rankings file; asserts that it reads cleanly.
pub fn comparisons(path: &Path) -> Vec<rankings::Comparison> {
    let bytes = std::fs::read(path).unwrap_or_default();
    let (lines, notes) = rankings::read(&bytes[..]).unwrap();
    assert_eq!(notes, rankings::ReadNotes::default(), "{}", path.display());
    lines.into_iter().map(|l| l.comparison).collect()
}
