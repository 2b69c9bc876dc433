//! The labelling server under hostile requests (issue 9, "Security"): it listens on loopback
//! only, no request path reaches a file outside the session's meshes, oversized and malformed
//! requests get a 4xx, and after 1,000 of them labelling still works.

use glam::Vec3;
use label::client::{self, Reply};
use serde_json::json;
use std::net::SocketAddr;
use std::time::Duration;

/// An icosphere subdivided `n` times, radius 20 mm.
fn sphere(n: usize) -> mesh::Mesh {
    testmeshes::icosphere(Vec3::ZERO, 20.0, n as u32)
}

struct Fixture {
    _dir: tempfile::TempDir,
    labels: std::path::PathBuf,
    started: label::Started,
}

fn start() -> Fixture {
    start_with(Duration::from_secs(2))
}

fn start_with(read_timeout: Duration) -> Fixture {
    let dir = tempfile::tempdir().unwrap();
    let labels = dir.path().join("labels.jsonl");
    let session = label::Session {
        modality: "grasp".into(),
        meshes: vec![label::SessionMesh {
            name: "sphere.obj".into(),
            rankings_path: "sphere.obj".into(),
            sha256: rankings::sha256_hex(b"sphere"),
            mesh: sphere(2),
            size_known: true,
            up: Vec3::Y,
            front: Vec3::Z,
        }],
        options: label::Options {
            limits: label::http::Limits {
                read_timeout,
                ..Default::default()
            },
            ..Default::default()
        },
    };
    let started = label::start(session, &labels).unwrap();
    Fixture {
        _dir: dir,
        labels,
        started,
    }
}

fn label_once(addr: SocketAddr, a: u32, b: u32) -> Reply {
    client::request(
        addr,
        "POST",
        "/api/label",
        Some(&json!({"mesh": 0, "a": a, "b": b, "answer": "A"})),
    )
    .unwrap()
}

fn file_pairs(path: &std::path::Path) -> Vec<(u32, u32)> {
    let (lines, notes) = rankings::read(&std::fs::read(path).unwrap()[..]).unwrap();
    assert_eq!(notes, rankings::ReadNotes::default());
    lines
        .iter()
        .map(|l| (l.comparison.a, l.comparison.b))
        .collect()
}

/// The first address of this machine that is not loopback, if it has one.
fn outside_address() -> Option<std::net::IpAddr> {
    let s = std::net::UdpSocket::bind("0.0.0.0:0").ok()?;
    s.connect("192.0.2.1:9").ok()?; // TEST-NET-1: nothing is sent
    let ip = s.local_addr().ok()?.ip();
    (!ip.is_loopback() && !ip.is_unspecified()).then_some(ip)
}

#[test]
fn it_listens_on_loopback_only() {
    let fx = start();
    let addr = fx.started.server.addr();
    assert!(addr.ip().is_loopback(), "{addr}");
    assert!(fx.started.url.starts_with("http://127.0.0.1:"));
    match outside_address() {
        Some(ip) => {
            let r = std::net::TcpStream::connect_timeout(
                &SocketAddr::new(ip, addr.port()),
                Duration::from_secs(2),
            );
            assert!(r.is_err(), "reachable on {ip}:{}", addr.port());
        }
        None => eprintln!("note: no non-loopback address here; checked the bound address only"),
    }
}

#[test]
fn paths_name_nothing_outside_the_session() {
    let fx = start();
    let addr = fx.started.server.addr();
    for path in [
        "/../../../../etc/passwd",
        "/..%2f..%2f..%2fetc%2fpasswd",
        "/%2e%2e/%2e%2e/etc/passwd",
        "//etc/passwd",
        "/api/mesh/../../../etc/passwd",
        "/api/mesh/0/../../../../etc/passwd",
        "/api/mesh/0/geometry/../../../../../etc/passwd",
        "/api/mesh/1/geometry",
        "/api/mesh/-1/geometry",
        "/api/mesh/0x0/geometry",
        "/api/mesh/9999999999/geometry",
        "/api/mesh/%30/geometry",
        "/api/mesh//geometry",
        "/sphere.obj",
        "/labels.jsonl",
        "/app.js/../../labels.jsonl",
        "/Cargo.toml",
        "/src/lib.rs",
        "/assets/app.js",
    ] {
        let r = client::request(addr, "GET", path, None).unwrap();
        assert!((400..500).contains(&r.status), "{path}: {}", r.status);
        let body = r.text();
        assert!(!body.contains("root:"), "{path}: {body}");
        assert!(!body.contains("grasp"), "{path}: {body}");
    }
    // What is served: the page, its script and style, and mesh 0.
    for path in [
        "/",
        "/app.js",
        "/style.css",
        "/api/session",
        "/api/mesh/0/geometry",
        "/api/mesh/0/labels",
    ] {
        assert_eq!(
            client::request(addr, "GET", path, None).unwrap().status,
            200,
            "{path}"
        );
    }
}

#[test]
fn other_hosts_origins_and_content_types_are_refused() {
    let fx = start();
    let addr = fx.started.server.addr();
    let send = |head: &str, body: &str| {
        client::raw(
            addr,
            format!("{head}Content-Length: {}\r\n\r\n{body}", body.len()).as_bytes(),
            Duration::from_secs(5),
        )
        .unwrap()
        .status
    };
    let body = r#"{"mesh":0,"a":1,"b":2,"answer":"A"}"#;
    // DNS rebinding: the page was loaded from another name.
    assert_eq!(
        send("GET /api/session HTTP/1.1\r\nHost: evil.example:80\r\n", ""),
        421
    );
    assert_eq!(send("GET /api/session HTTP/1.1\r\n", ""), 421);
    // Another site posting into the tool.
    let p = addr.port();
    assert_eq!(
        send(
            &format!(
                "POST /api/label HTTP/1.1\r\nHost: 127.0.0.1:{p}\r\nOrigin: http://evil.example\r\nContent-Type: application/json\r\n"
            ),
            body
        ),
        403
    );
    assert_eq!(
        send(
            &format!(
                "POST /api/label HTTP/1.1\r\nHost: 127.0.0.1:{p}\r\nContent-Type: text/plain\r\n"
            ),
            body
        ),
        415
    );
    assert_eq!(file_pairs(&fx.labels), vec![]);
    // The page itself may.
    assert_eq!(
        send(
            &format!(
                "POST /api/label HTTP/1.1\r\nHost: localhost:{p}\r\nOrigin: http://localhost:{p}\r\nContent-Type: application/json\r\n"
            ),
            body
        ),
        200
    );
    assert_eq!(file_pairs(&fx.labels), vec![(1, 2)]);
}

/// One malformed or oversized request of kind `k` (cycling through every kind).
fn malformed(k: usize, port: u16) -> Vec<u8> {
    let host = format!("Host: 127.0.0.1:{port}\r\n");
    let post = |body: &str| {
        format!(
            "POST /api/label HTTP/1.1\r\n{host}Content-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
            body.len()
        )
        .into_bytes()
    };
    match k % 24 {
        0 => b"\x00\x01\x02\x03garbage\r\n\r\n".to_vec(),
        1 => b"GET\r\n\r\n".to_vec(),
        2 => format!("GET / HTTP/9.9\r\n{host}\r\n").into_bytes(),
        3 => format!("GET /{} HTTP/1.1\r\n{host}\r\n", "x".repeat(5000)).into_bytes(),
        4 => format!("GET / HTTP/1.1\r\n{host}X: {}\r\n\r\n", "y".repeat(40_000)).into_bytes(),
        5 => format!("GET / HTTP/1.1\r\n{host}X-Bad: caf\u{e9}\r\n\r\n").into_bytes(),
        6 => format!(
            "POST /api/label HTTP/1.1\r\n{host}Content-Type: application/json\r\nContent-Length: 10000000\r\n\r\n{}",
            "z".repeat(20_000)
        )
        .into_bytes(),
        7 => format!(
            "POST /api/label HTTP/1.1\r\n{host}Transfer-Encoding: chunked\r\n\r\n5\r\nhello\r\n0\r\n\r\n"
        )
        .into_bytes(),
        8 => post("{not json"),
        9 => post(r#"{"mesh":0,"a":1,"b":1,"answer":"A"}"#),
        10 => post(r#"{"mesh":0,"a":1,"b":999999,"answer":"A"}"#),
        11 => post(r#"{"mesh":7,"a":1,"b":2,"answer":"A"}"#),
        12 => post(r#"{"mesh":0,"a":1,"b":2,"answer":"maybe"}"#),
        13 => post(r#"{"mesh":0,"a":-1,"b":2,"answer":"A"}"#),
        14 => post(r#"{"mesh":0,"a":1,"b":2,"answer":"A","extra":true}"#),
        15 => post(r#"[1,2,3]"#),
        16 => format!("DELETE /api/label HTTP/1.1\r\n{host}\r\n").into_bytes(),
        17 => format!("GET /api/mesh/../../etc/passwd HTTP/1.1\r\n{host}\r\n").into_bytes(),
        18 => format!(
            "POST /api/label HTTP/1.1\r\n{host}Content-Length: 5\r\nContent-Length: 6\r\n\r\nhello!"
        )
        .into_bytes(),
        19 => format!("POST /api/label HTTP/1.1\r\n{host}Content-Length: 40\r\n\r\nshort").into_bytes(),
        20 => b"GET / HTTP/1.1\r\nHost: 127.0.0.1:1\r\n\r\n".to_vec(),
        21 => format!("GET / HTTP/1.1\r\n{host}Bad Header Name: x\r\n\r\n").into_bytes(),
        22 => {
            let mut v = format!("GET / HTTP/1.1\r\n{host}").into_bytes();
            for i in 0..200 {
                v.extend_from_slice(format!("X-{i}: 1\r\n").as_bytes());
            }
            v.extend_from_slice(b"\r\n");
            v
        }
        _ => post(r#"{"mesh":0,"a":"one","b":2,"answer":"A"}"#),
    }
}

#[test]
fn a_thousand_malformed_requests_then_labelling_works() {
    // A short timeout: one kind of request stops sending halfway and waits for the 408.
    let fx = start_with(Duration::from_millis(250));
    let addr = fx.started.server.addr();
    let mut by_status = std::collections::BTreeMap::new();
    for k in 0..1000 {
        let bytes = malformed(k, addr.port());
        let r = client::raw(addr, &bytes, Duration::from_secs(10))
            .unwrap_or_else(|e| panic!("request {k} (kind {}): no reply: {e}", k % 24));
        assert!(
            (400..500).contains(&r.status),
            "request {k} (kind {}): status {}",
            k % 24,
            r.status
        );
        *by_status.entry(r.status).or_insert(0) += 1;
    }
    eprintln!("statuses of 1,000 malformed requests: {by_status:?}");
    assert_eq!(
        file_pairs(&fx.labels),
        vec![],
        "nothing malformed was saved"
    );
    let r = label_once(addr, 3, 4);
    assert_eq!(r.status, 200, "{}", r.text());
    assert_eq!(r.json().unwrap()["line"], 1);
    assert_eq!(file_pairs(&fx.labels), vec![(3, 4)]);
    let s = client::request(addr, "GET", "/api/session", None).unwrap();
    assert_eq!(s.json().unwrap()["total"], 1);
}

#[test]
fn a_stalled_request_times_out_and_others_are_served_meanwhile() {
    let fx = start();
    let addr = fx.started.server.addr();
    use std::io::{Read, Write};
    let mut slow = std::net::TcpStream::connect(addr).unwrap();
    slow.write_all(b"GET / HTTP/1.1\r\nHost: ").unwrap();
    // Meanwhile the tool answers others.
    assert_eq!(label_once(addr, 5, 6).status, 200);
    let mut reply = String::new();
    slow.set_read_timeout(Some(Duration::from_secs(10)))
        .unwrap();
    let _ = slow.read_to_string(&mut reply);
    assert!(reply.starts_with("HTTP/1.1 408"), "{reply}");
}
