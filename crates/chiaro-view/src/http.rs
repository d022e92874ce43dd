//! The HTTP side of the server: one request per connection, read with
//! `httparse`; the token checked on every path (`/TOKEN/...`); the embedded
//! page served (nothing else, so no path reaches the file system); the
//! WebSocket handshake (`/TOKEN/ws`) checked for its Origin and answered.

use crate::assets;
use std::io::{Read, Write};
use std::net::TcpStream;
use tungstenite::handshake::derive_accept_key;

/// The most bytes of request head read before the request is refused.
const MAX_HEAD_BYTES: usize = 16 * 1024;
const MAX_HEADERS: usize = 64;

/// A request as far as the server cares.
pub struct Request {
    pub path: String,
    headers: Vec<(String, String)>,
    /// Bytes read past the head (a WebSocket client's first frames).
    pub rest: Vec<u8>,
}

impl Request {
    fn header(&self, name: &str) -> Option<&str> {
        self.headers.iter().find(|(n, _)| n.eq_ignore_ascii_case(name)).map(|(_, v)| v.as_str())
    }
}

/// What to do with a request.
pub enum Route {
    /// Answered (page, 403, 404 ...): close the connection.
    Done,
    /// A WebSocket handshake accepted: the stream speaks WebSocket now.
    WebSocket(Vec<u8>),
}

/// Reads one request from `stream` and answers it, unless it opens a view.
pub fn serve(stream: &mut TcpStream, token: &str) -> std::io::Result<Route> {
    let Some(request) = read_request(stream)? else {
        respond(stream, "400 Bad Request", "text/plain", b"bad request\n")?;
        return Ok(Route::Done);
    };
    let prefix = format!("/{token}/");
    let path = request.path.split('?').next().unwrap_or("");
    if path == prefix.trim_end_matches('/') {
        let head = format!("HTTP/1.1 308 Permanent Redirect\r\nLocation: {prefix}\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
        stream.write_all(head.as_bytes())?;
        return Ok(Route::Done);
    }
    let Some(rest) = path.strip_prefix(&prefix) else {
        respond(stream, "403 Forbidden", "text/plain", b"forbidden: the URL needs the token chiaro view printed\n")?;
        return Ok(Route::Done);
    };
    if rest == "ws" {
        return handshake(stream, request);
    }
    match assets::find(rest) {
        Some((body, kind)) => respond(stream, "200 OK", kind, body)?,
        None => respond(stream, "404 Not Found", "text/plain", b"not found\n")?,
    }
    Ok(Route::Done)
}

/// The request head: method GET, path, headers; None when it is not one.
fn read_request(stream: &mut TcpStream) -> std::io::Result<Option<Request>> {
    let mut buffer = Vec::with_capacity(1024);
    let mut chunk = [0u8; 4096];
    loop {
        let n = stream.read(&mut chunk)?;
        if n == 0 {
            return Ok(None);
        }
        buffer.extend_from_slice(&chunk[..n]);
        let mut headers = [httparse::EMPTY_HEADER; MAX_HEADERS];
        let mut parsed = httparse::Request::new(&mut headers);
        match parsed.parse(&buffer) {
            Ok(httparse::Status::Complete(len)) => {
                if parsed.method != Some("GET") {
                    return Ok(None);
                }
                let headers = parsed.headers.iter().map(|h| (h.name.to_string(), String::from_utf8_lossy(h.value).into_owned())).collect();
                let path = parsed.path.unwrap_or("").to_string();
                return Ok(Some(Request { path, headers, rest: buffer[len..].to_vec() }));
            }
            Ok(httparse::Status::Partial) if buffer.len() < MAX_HEAD_BYTES => {}
            _ => return Ok(None),
        }
    }
}

/// Answers a WebSocket handshake: 101 for the page's own origin, 403 otherwise.
fn handshake(stream: &mut TcpStream, request: Request) -> std::io::Result<Route> {
    let upgrade = request.header("upgrade").is_some_and(|u| u.eq_ignore_ascii_case("websocket"));
    let (Some(key), true) = (request.header("sec-websocket-key"), upgrade) else {
        respond(stream, "400 Bad Request", "text/plain", b"expected a WebSocket handshake\n")?;
        return Ok(Route::Done);
    };
    if !same_origin(request.header("origin"), request.header("host")) {
        respond(stream, "403 Forbidden", "text/plain", b"forbidden: WebSocket from another origin\n")?;
        return Ok(Route::Done);
    }
    let accept = derive_accept_key(key.as_bytes());
    let head =
        format!("HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Accept: {accept}\r\n\r\n");
    stream.write_all(head.as_bytes())?;
    Ok(Route::WebSocket(request.rest))
}

/// The page's own origin: `http://` and the Host the browser connected to,
/// that host being an IP address or localhost (a DNS name could be rebound
/// to this machine by another site).
pub fn same_origin(origin: Option<&str>, host: Option<&str>) -> bool {
    let (Some(origin), Some(host)) = (origin, host) else {
        return false;
    };
    let name = match host.rsplit_once(':') {
        Some((name, port)) if port.chars().all(|c| c.is_ascii_digit()) => name,
        _ => host,
    };
    let literal = name.trim_start_matches('[').trim_end_matches(']');
    let local = literal.eq_ignore_ascii_case("localhost") || literal.parse::<std::net::IpAddr>().is_ok();
    local && origin == format!("http://{host}")
}

fn respond(stream: &mut TcpStream, status: &str, kind: &str, body: &[u8]) -> std::io::Result<()> {
    let head = format!(
        "HTTP/1.1 {status}\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nCache-Control: no-store\r\n\
         X-Content-Type-Options: nosniff\r\nReferrer-Policy: no-referrer\r\n\
         Content-Security-Policy: default-src 'self'; img-src 'self' blob: data:; connect-src 'self'\r\n\
         Connection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes())?;
    stream.write_all(body)?;
    stream.flush()
}
