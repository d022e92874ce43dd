//! A benchmark of the viewer's protocol (not a timed test): an in-process
//! server on 127.0.0.1, one client that drags (camera messages at 60 Hz
//! turning the eye about the target, for two seconds) on a 1280 × 720
//! canvas, acking each frame as it arrives. Prints frames per second while
//! orbiting, event-to-frame latency (median and 90th percentile: from
//! sending a change to the first frame that shows it) and the still's delay
//! after the last event, for the demo scene and a sphere of 100k triangles.
//!
//!   cargo run --release -p chiaro-view --example bench

use chiaro::scene::{demo_scene, parse_scene, SceneFormat};
use chiaro::CancelToken;
use chiaro_view::encode::split_frame;
use chiaro_view::{Options, Server};
use serde_json::json;
use std::net::TcpStream;
use std::path::Path;
use std::time::{Duration, Instant};
use tungstenite::client::IntoClientRequest;
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, WebSocket};

const DRAG: Duration = Duration::from_secs(2);
const EVENT_PERIOD: Duration = Duration::from_millis(16);
const RAD_PER_EVENT: f32 = 0.02;

/// A sphere of 2 × 316 × 158 ≈ 100k triangles, lit by two point lights.
const SPHERE_100K: &str = r#"
[image]
output = "srgb"
[camera]
eye = [0.0, 1.0, 4.0]
target = [0.0, 0.0, 0.0]
[[lights]]
type = "ambient"
intensity = [0.1, 0.1, 0.1]
[[lights]]
type = "point"
position = [3.0, 4.0, 5.0]
intensity = [0.8, 0.8, 0.8]
[[lights]]
type = "point"
position = [-4.0, 2.0, 3.0]
intensity = [0.3, 0.3, 0.3]
[materials.m]
color = [0.7, 0.3, 0.2]
ks = 0.5
[[objects]]
shape = "sphere"
segments = 316
material = "m"
[[objects]]
shape = "plane"
size = [8.0, 8.0]
position = [0.0, -1.0, 0.0]
"#;

type Client = WebSocket<MaybeTlsStream<TcpStream>>;

fn main() {
    let scenes: [(&str, Box<chiaro_view::Loader>); 2] = [
        ("demo scene", Box::new(|| demo_scene(&[]))),
        ("sphere 100k", Box::new(|| parse_scene(SPHERE_100K, SceneFormat::Toml, Path::new(""), "sphere 100k", &[]))),
    ];
    for (name, load) in scenes {
        let triangles = chiaro::Renderer::new(&load().unwrap()).unwrap().triangle_count();
        let stop = CancelToken::new();
        let options = Options { host: "127.0.0.1".into(), port: 0, save_dir: ".".into(), watch: Vec::new(), load };
        let server = Server::bind(options, stop.clone()).unwrap();
        let url = server.url();
        let thread = std::thread::spawn(move || server.run());
        let report = drag(&url);
        println!("{name} ({triangles} triangles), 1280 × 720: {report}");
        stop.cancel();
        thread.join().unwrap();
    }
}

/// One scripted drag; the figures as a line of text.
fn drag(url: &str) -> String {
    let mut ws = connect(url);
    send(&mut ws, json!({"type": "viewport", "width": 1280, "height": 720, "seq": 1}));
    wait_still(&mut ws, 1);
    let mut sent: Vec<Instant> = vec![Instant::now(); 2];
    let (mut latencies, mut moving) = (Vec::new(), 0u32);
    // Sums over the moving frames: render ms, encode ms, width.
    let mut server = [0.0f64; 3];
    let mut shown = 1u64;
    let (start, mut next_event) = (Instant::now(), Instant::now());
    let mut angle = 0.0f32;
    while start.elapsed() < DRAG {
        if Instant::now() >= next_event {
            angle += RAD_PER_EVENT;
            let seq = sent.len() as u64;
            send(&mut ws, json!({"type": "camera", "eye": [4.0 * angle.sin(), 1.0, 4.0 * angle.cos()], "seq": seq}));
            sent.push(Instant::now());
            next_event += EVENT_PERIOD;
        }
        if let Some((seq, still, header)) = read_frame(&mut ws, Duration::from_millis(1)) {
            if !still {
                moving += 1;
                let ms = |key: &str| header[key].as_f64().unwrap_or(0.0);
                server = [server[0] + ms("render_ms"), server[1] + ms("encode_ms"), server[2] + ms("width")];
            }
            if seq > shown {
                latencies.push(sent[seq as usize].elapsed().as_secs_f64() * 1e3);
                shown = seq;
            }
        }
    }
    let last = sent.len() as u64 - 1;
    let last_sent = sent[last as usize];
    let still_ms = wait_still(&mut ws, last).duration_since(last_sent).as_secs_f64() * 1e3;
    latencies.sort_by(f64::total_cmp);
    let pick = |q: f64| latencies.get(((latencies.len() as f64 - 1.0) * q) as usize).copied().unwrap_or(f64::NAN);
    format!(
        "{:.1} frames/s while orbiting, latency median {:.0} ms (90%: {:.0} ms), still {:.0} ms after the last event; \
         moving frames {:.0} px wide on average, rendered in {:.1} ms and encoded in {:.1} ms",
        moving as f64 / DRAG.as_secs_f64(),
        pick(0.5),
        pick(0.9),
        still_ms,
        server[2] / moving as f64,
        server[0] / moving as f64,
        server[1] / moving as f64,
    )
}

fn connect(url: &str) -> Client {
    let rest = url.strip_prefix("http://").unwrap();
    let (host, token) = rest.split_once('/').unwrap();
    let mut request = format!("ws://{host}/{}ws", token).into_client_request().unwrap();
    request.headers_mut().insert("Origin", format!("http://{host}").parse().unwrap());
    tungstenite::connect(request).unwrap().0
}

fn send(ws: &mut Client, v: serde_json::Value) {
    ws.send(Message::text(v.to_string())).unwrap();
}

/// A frame read within `wait` (and acked): its seq, whether it is the still, its header.
fn read_frame(ws: &mut Client, wait: Duration) -> Option<(u64, bool, serde_json::Value)> {
    if let MaybeTlsStream::Plain(s) = ws.get_ref() {
        s.set_read_timeout(Some(wait)).unwrap();
    }
    match ws.read() {
        Ok(Message::Binary(bytes)) => {
            let (header, _) = split_frame(&bytes).unwrap();
            send(ws, json!({"type": "ack", "frame": header["frame"]}));
            Some((header["seq"].as_u64().unwrap(), header["still"] == true, header))
        }
        Ok(_) => None,
        Err(tungstenite::Error::Io(e)) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut) => None,
        Err(e) => panic!("the connection failed: {e}"),
    }
}

/// Reads until the still showing `seq`; when it arrived.
fn wait_still(ws: &mut Client, seq: u64) -> Instant {
    loop {
        if let Some((s, true, _)) = read_frame(ws, Duration::from_secs(30)) {
            if s >= seq {
                return Instant::now();
            }
        }
    }
}
