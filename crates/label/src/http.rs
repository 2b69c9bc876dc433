//! A small, strict HTTP/1.1 server for the loopback labelling tool.
//!
//! Why not `tiny_http` (the workspace's pinned server): it reads header lines into an unbounded
//! buffer, has no read timeouts, and closes the connection without any response when a header is
//! not ASCII. The tool must answer every oversized or malformed request with a 4xx and keep
//! running, so the parsing here is bounded and explicit:
//!
//! - the request head (request line and headers) is at most [`Limits::max_head_bytes`]; longer
//!   heads get 431, a request target longer than [`Limits::max_target_bytes`] gets 414;
//! - bodies need a `Content-Length` (chunked bodies get 411) of at most
//!   [`Limits::max_body_bytes`] (413 beyond);
//! - anything that is not `METHOD SP /target SP HTTP/1.0|1.1` with `name: value` headers in
//!   visible ASCII gets 400;
//! - a client that stalls mid-request for [`Limits::read_timeout`] gets 408;
//! - at most [`Limits::max_connections`] connections are served at once; more get 503 and are
//!   closed.
//!
//! Every error response closes the connection (after an error the stream position is unknown).
//! The handler sees only complete, well-formed requests.

use std::io::{self, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

/// Bounds on what a client may send.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Request line plus headers, in bytes (default 16 KiB).
    pub max_head_bytes: usize,
    /// The request target (path and query), in bytes (default 2 KiB).
    pub max_target_bytes: usize,
    /// A request body, in bytes (default 16 KiB: a label is about 100 bytes).
    pub max_body_bytes: usize,
    /// Longest wait for the next bytes of a request (default 10 s).
    pub read_timeout: Duration,
    /// Connections served at once (default 32; a browser opens about 6).
    pub max_connections: usize,
    /// Requests served on one keep-alive connection before it is closed (default 10,000).
    pub max_requests_per_connection: usize,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            max_head_bytes: 16 * 1024,
            max_target_bytes: 2048,
            max_body_bytes: 16 * 1024,
            read_timeout: Duration::from_secs(10),
            max_connections: 32,
            max_requests_per_connection: 10_000,
        }
    }
}

/// A complete, well-formed request.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Request {
    pub method: String,
    /// The path, without the query.
    pub path: String,
    pub query: Option<String>,
    /// Header names in lower case, values trimmed, in the order sent.
    pub headers: Vec<(String, String)>,
    pub body: Vec<u8>,
    pub peer: SocketAddr,
}

impl Request {
    /// The first header with this (lower-case) name.
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }
}

/// A response; `Content-Length`, `Connection` and the security headers are added when sent.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Response {
    pub status: u16,
    pub content_type: &'static str,
    pub headers: Vec<(&'static str, String)>,
    pub body: Vec<u8>,
}

impl Response {
    pub fn new(status: u16, content_type: &'static str, body: impl Into<Vec<u8>>) -> Response {
        Response {
            status,
            content_type,
            headers: Vec::new(),
            body: body.into(),
        }
    }

    /// A JSON body.
    pub fn json(status: u16, value: &serde_json::Value) -> Response {
        Response::new(
            status,
            "application/json; charset=utf-8",
            serde_json::to_vec(value).unwrap_or_default(),
        )
    }

    /// An error as `{"error": message}`.
    pub fn error(status: u16, message: impl Into<String>) -> Response {
        Response::json(status, &serde_json::json!({ "error": message.into() }))
    }

    pub fn with_header(mut self, name: &'static str, value: impl Into<String>) -> Response {
        self.headers.push((name, value.into()));
        self
    }
}

/// The request handler: called from connection threads, so it must be `Sync`.
pub type Handler = Arc<dyn Fn(&Request) -> Response + Send + Sync>;

/// A running server; [`Running::shutdown`] (or drop) stops accepting connections.
pub struct Running {
    addr: SocketAddr,
    stop: Arc<AtomicBool>,
    accept: Option<std::thread::JoinHandle<()>>,
}

impl Running {
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Blocks until the server stops (it stops only on [`Running::shutdown`] from another
    /// thread, or when the process ends).
    pub fn wait(mut self) {
        if let Some(h) = self.accept.take() {
            let _ = h.join();
        }
    }

    /// Stops accepting connections; open connections finish their current request.
    pub fn shutdown(mut self) {
        self.stop_now();
    }

    fn stop_now(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        // Wake the blocking accept.
        let _ = TcpStream::connect_timeout(&self.addr, Duration::from_millis(200));
        if let Some(h) = self.accept.take() {
            let _ = h.join();
        }
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        if self.accept.is_some() {
            self.stop_now();
        }
    }
}

/// Serves `handler` on `listener` from a background accept thread, one thread per connection.
pub fn serve(listener: TcpListener, limits: Limits, handler: Handler) -> io::Result<Running> {
    let addr = listener.local_addr()?;
    let stop = Arc::new(AtomicBool::new(false));
    let active = Arc::new(AtomicUsize::new(0));
    let stop2 = stop.clone();
    let accept = std::thread::Builder::new()
        .name("label-accept".into())
        .spawn(move || {
            for stream in listener.incoming() {
                if stop2.load(Ordering::SeqCst) {
                    break;
                }
                let Ok(stream) = stream else { continue };
                if active.fetch_add(1, Ordering::SeqCst) >= limits.max_connections {
                    active.fetch_sub(1, Ordering::SeqCst);
                    let mut s = stream;
                    let _ = s.set_write_timeout(Some(Duration::from_secs(1)));
                    let _ = write_response(
                        &mut s,
                        &Response::error(503, "too many connections"),
                        false,
                    );
                    continue;
                }
                let handler = handler.clone();
                let done = active.clone();
                let spawned =
                    std::thread::Builder::new()
                        .name("label-conn".into())
                        .spawn(move || {
                            connection(stream, &limits, &handler);
                            done.fetch_sub(1, Ordering::SeqCst);
                        });
                if spawned.is_err() {
                    // The connection was dropped with the closure; free its slot.
                    active.fetch_sub(1, Ordering::SeqCst);
                }
            }
        })?;
    Ok(Running {
        addr,
        stop,
        accept: Some(accept),
    })
}

/// Why a request could not be read.
#[derive(Debug, PartialEq, Eq)]
enum ReadFail {
    /// The client closed the connection (or went idle) between requests: close quietly.
    Closed,
    /// Answer with this status and close.
    Status(u16, &'static str),
}

fn connection(stream: TcpStream, limits: &Limits, handler: &Handler) {
    let Ok(peer) = stream.peer_addr() else { return };
    let _ = stream.set_read_timeout(Some(limits.read_timeout));
    let _ = stream.set_write_timeout(Some(limits.read_timeout));
    let _ = stream.set_nodelay(true);
    let mut reader = match stream.try_clone() {
        Ok(s) => s,
        Err(_) => return,
    };
    let mut writer = stream;
    // Bytes read past the end of the previous request (pipelining).
    let mut carry: Vec<u8> = Vec::new();
    for _ in 0..limits.max_requests_per_connection {
        match read_request(&mut reader, &mut carry, limits, peer) {
            Ok((request, keep_alive)) => {
                let response = handler(&request);
                let keep = keep_alive && response.status < 400;
                if write_response(&mut writer, &response, keep).is_err() || !keep {
                    return;
                }
            }
            Err(ReadFail::Closed) => return,
            Err(ReadFail::Status(status, message)) => {
                let _ = write_response(&mut writer, &Response::error(status, message), false);
                // Let the client read the answer before the socket goes away.
                let _ = writer.shutdown(std::net::Shutdown::Write);
                drain_briefly(&mut reader);
                return;
            }
        }
    }
}

/// Reads (and throws away) what the client is still sending for a moment, so that closing the
/// socket does not reset the connection before the client has read the error response.
fn drain_briefly(reader: &mut TcpStream) {
    let _ = reader.set_read_timeout(Some(Duration::from_millis(100)));
    let mut buf = [0u8; 4096];
    let mut total = 0usize;
    while let Ok(n) = reader.read(&mut buf) {
        if n == 0 {
            break;
        }
        total += n;
        if total > 1 << 20 {
            break;
        }
    }
}

fn find_head_end(buf: &[u8]) -> Option<usize> {
    buf.windows(4).position(|w| w == b"\r\n\r\n").map(|p| p + 4)
}

fn read_request(
    reader: &mut impl Read,
    carry: &mut Vec<u8>,
    limits: &Limits,
    peer: SocketAddr,
) -> Result<(Request, bool), ReadFail> {
    // The head.
    let mut buf = std::mem::take(carry);
    let mut chunk = [0u8; 4096];
    let head_end = loop {
        // Browsers may send a stray CRLF between requests (RFC 9112 section 2.2).
        while buf.starts_with(b"\r\n") {
            buf.drain(..2);
        }
        if let Some(end) = find_head_end(&buf) {
            break end;
        }
        if buf.len() > limits.max_head_bytes {
            return Err(ReadFail::Status(431, "the request head is too large"));
        }
        match reader.read(&mut chunk) {
            Ok(0) if buf.is_empty() => return Err(ReadFail::Closed),
            Ok(0) => return Err(ReadFail::Status(400, "the request ended inside its head")),
            Ok(n) => buf.extend_from_slice(&chunk[..n]),
            Err(e) if is_timeout(&e) => {
                return if buf.is_empty() {
                    Err(ReadFail::Closed)
                } else {
                    Err(ReadFail::Status(
                        408,
                        "the request was not completed in time",
                    ))
                };
            }
            Err(_) => return Err(ReadFail::Closed),
        }
    };
    if head_end > limits.max_head_bytes {
        return Err(ReadFail::Status(431, "the request head is too large"));
    }
    let head = &buf[..head_end - 4];
    let (method, target, http10, headers) = parse_head(head, limits)?;
    let (path, query) = match target.split_once('?') {
        Some((p, q)) => (p.to_string(), Some(q.to_string())),
        None => (target.clone(), None),
    };

    // The body.
    if headers.iter().any(|(n, _)| n == "transfer-encoding") {
        return Err(ReadFail::Status(
            411,
            "chunked bodies are not accepted: send a Content-Length",
        ));
    }
    let mut lengths = headers.iter().filter(|(n, _)| n == "content-length");
    let length = match lengths.next() {
        None => 0,
        Some((_, v)) => {
            if lengths.any(|(_, w)| w != v) {
                return Err(ReadFail::Status(400, "conflicting Content-Length headers"));
            }
            if v.is_empty() || v.len() > 12 || !v.bytes().all(|b| b.is_ascii_digit()) {
                return Err(ReadFail::Status(400, "Content-Length is not a number"));
            }
            let n: usize = v
                .parse()
                .map_err(|_| ReadFail::Status(400, "Content-Length is not a number"))?;
            if n > limits.max_body_bytes {
                return Err(ReadFail::Status(413, "the request body is too large"));
            }
            n
        }
    };
    let mut body = buf[head_end..].to_vec();
    while body.len() < length {
        match reader.read(&mut chunk) {
            Ok(0) => return Err(ReadFail::Status(400, "the body is shorter than its length")),
            Ok(n) => body.extend_from_slice(&chunk[..n]),
            Err(e) if is_timeout(&e) => {
                return Err(ReadFail::Status(408, "the body was not completed in time"));
            }
            Err(_) => return Err(ReadFail::Closed),
        }
    }
    *carry = body.split_off(length);

    let connection = headers
        .iter()
        .find(|(n, _)| n == "connection")
        .map(|(_, v)| v.to_ascii_lowercase());
    let keep_alive = match connection.as_deref() {
        Some(v) if v.contains("close") => false,
        Some(v) if v.contains("keep-alive") => true,
        _ => !http10,
    };
    Ok((
        Request {
            method,
            path,
            query,
            headers,
            body,
            peer,
        },
        keep_alive,
    ))
}

fn is_timeout(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
    )
}

/// RFC 9110 token characters (methods and header names).
fn is_token(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b"!#$%&'*+-.^_`|~".contains(&b)
}

type Head = (String, String, bool, Vec<(String, String)>);

fn parse_head(head: &[u8], limits: &Limits) -> Result<Head, ReadFail> {
    const BAD: ReadFail = ReadFail::Status(400, "malformed request");
    let text = std::str::from_utf8(head).map_err(|_| BAD)?;
    if !text.is_ascii() {
        return Err(ReadFail::Status(400, "the request head is not ASCII"));
    }
    let mut lines = text.split("\r\n");
    let request_line = lines.next().ok_or(BAD)?;
    let mut parts = request_line.split(' ');
    let (Some(method), Some(target), Some(version), None) =
        (parts.next(), parts.next(), parts.next(), parts.next())
    else {
        return Err(ReadFail::Status(400, "malformed request line"));
    };
    if method.is_empty() || method.len() > 16 || !method.bytes().all(is_token) {
        return Err(ReadFail::Status(400, "malformed method"));
    }
    if target.len() > limits.max_target_bytes {
        return Err(ReadFail::Status(414, "the request target is too long"));
    }
    if !target.starts_with('/') || !target.bytes().all(|b| b.is_ascii_graphic()) {
        return Err(ReadFail::Status(400, "malformed request target"));
    }
    let http10 = match version {
        "HTTP/1.1" => false,
        "HTTP/1.0" => true,
        _ => {
            return Err(ReadFail::Status(
                400,
                "only HTTP/1.0 and HTTP/1.1 are served",
            ));
        }
    };
    let mut headers = Vec::new();
    for line in lines {
        let Some((name, value)) = line.split_once(':') else {
            return Err(ReadFail::Status(400, "malformed header line"));
        };
        if name.is_empty() || !name.bytes().all(is_token) {
            return Err(ReadFail::Status(400, "malformed header name"));
        }
        let value = value.trim_matches(|c| c == ' ' || c == '\t');
        if !value
            .bytes()
            .all(|b| b.is_ascii_graphic() || b == b' ' || b == b'\t')
        {
            return Err(ReadFail::Status(400, "malformed header value"));
        }
        if headers.len() >= 100 {
            return Err(ReadFail::Status(431, "too many headers"));
        }
        headers.push((name.to_ascii_lowercase(), value.to_string()));
    }
    Ok((method.to_string(), target.to_string(), http10, headers))
}

fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        408 => "Request Timeout",
        409 => "Conflict",
        411 => "Length Required",
        413 => "Content Too Large",
        414 => "URI Too Long",
        415 => "Unsupported Media Type",
        421 => "Misdirected Request",
        422 => "Unprocessable Content",
        431 => "Request Header Fields Too Large",
        500 => "Internal Server Error",
        503 => "Service Unavailable",
        _ => "Status",
    }
}

fn write_response(w: &mut impl Write, r: &Response, keep_alive: bool) -> io::Result<()> {
    let mut head = format!(
        "HTTP/1.1 {} {}\r\nContent-Type: {}\r\nContent-Length: {}\r\nConnection: {}\r\n\
         Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nX-Frame-Options: DENY\r\n\
         Referrer-Policy: no-referrer\r\n\
         Content-Security-Policy: default-src 'self'; img-src 'self' data:; connect-src 'self'; frame-ancestors 'none'\r\n",
        r.status,
        reason(r.status),
        r.content_type,
        r.body.len(),
        if keep_alive { "keep-alive" } else { "close" },
    );
    for (n, v) in &r.headers {
        head.push_str(n);
        head.push_str(": ");
        head.push_str(v);
        head.push_str("\r\n");
    }
    head.push_str("\r\n");
    w.write_all(head.as_bytes())?;
    w.write_all(&r.body)?;
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn peer() -> SocketAddr {
        "127.0.0.1:9".parse().unwrap()
    }

    fn read(bytes: &[u8]) -> Result<(Request, bool), ReadFail> {
        let mut carry = Vec::new();
        read_request(&mut &bytes[..], &mut carry, &Limits::default(), peer())
    }

    #[test]
    fn a_simple_get_parses() {
        let (r, keep) =
            read(b"GET /api/session?x=1 HTTP/1.1\r\nHost: 127.0.0.1:5\r\n\r\n").unwrap();
        assert_eq!(r.method, "GET");
        assert_eq!(r.path, "/api/session");
        assert_eq!(r.query.as_deref(), Some("x=1"));
        assert_eq!(r.header("host"), Some("127.0.0.1:5"));
        assert!(keep);
    }

    #[test]
    fn a_body_is_read_to_its_length_and_the_rest_is_kept() {
        let mut carry = Vec::new();
        let bytes = b"POST /a HTTP/1.1\r\nContent-Length: 3\r\n\r\nabcGET /b HTTP/1.0\r\n\r\n";
        let (r, _) = read_request(&mut &bytes[..], &mut carry, &Limits::default(), peer()).unwrap();
        assert_eq!(r.body, b"abc");
        let (r2, keep) =
            read_request(&mut &b""[..], &mut carry, &Limits::default(), peer()).unwrap();
        assert_eq!(r2.path, "/b");
        assert!(!keep, "HTTP/1.0 closes by default");
    }

    #[test]
    fn malformed_heads_get_4xx() {
        let cases: &[(&[u8], u16)] = &[
            (b"GARBAGE\r\n\r\n", 400),
            (b"GET / HTTP/2.0\r\n\r\n", 400),
            (b"GET relative HTTP/1.1\r\n\r\n", 400),
            (b"GET / HTTP/1.1\r\nNoColon\r\n\r\n", 400),
            (b"GET / HTTP/1.1\r\nX: caf\xc3\xa9\r\n\r\n", 400),
            (b"GET / HTTP/1.1\r\nX: \xff\r\n\r\n", 400),
            (b"G(T / HTTP/1.1\r\n\r\n", 400),
            (b"POST / HTTP/1.1\r\nContent-Length: -1\r\n\r\n", 400),
            (b"POST / HTTP/1.1\r\nContent-Length: 99999999\r\n\r\n", 413),
            (
                b"POST / HTTP/1.1\r\nContent-Length: 1\r\nContent-Length: 2\r\n\r\n",
                400,
            ),
            (
                b"POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n",
                411,
            ),
            (b"GET / HTTP/1.1\r\nHost: x\r\n", 400),
        ];
        for (bytes, status) in cases {
            match read(bytes) {
                Err(ReadFail::Status(s, _)) => {
                    assert_eq!(s, *status, "{}", String::from_utf8_lossy(bytes))
                }
                other => panic!("{}: {other:?}", String::from_utf8_lossy(bytes)),
            }
        }
    }

    #[test]
    fn oversized_heads_and_targets_are_refused() {
        let long_target = format!("GET /{} HTTP/1.1\r\n\r\n", "a".repeat(3000));
        assert_eq!(
            read(long_target.as_bytes()).unwrap_err(),
            ReadFail::Status(414, "the request target is too long")
        );
        let mut huge = b"GET / HTTP/1.1\r\nX: ".to_vec();
        huge.extend(std::iter::repeat_n(b'a', 100_000));
        assert!(matches!(read(&huge), Err(ReadFail::Status(431, _))));
    }
}
