//! The viewer's server over real TCP on 127.0.0.1 (port 0): the token and
//! Origin checks, each message kind, bad and oversized messages answered
//! with errors on a connection that stays usable, disconnects mid-frame,
//! eight clients at once, and the save round trip (the saved TOML rendered
//! by a fresh `Renderer` equals the still PNG the viewer sent).

use chiaro::scene::{parse_scene, Scene, SceneFormat};
use chiaro::CancelToken;
use chiaro_view::encode::split_frame;
use chiaro_view::{Options, Server, STILL_DELAY};
use serde_json::{json, Value};
use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::time::{Duration, Instant};
use tungstenite::client::IntoClientRequest;
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, WebSocket};

const SCENE: &str = r#"
[image]
width = 160
height = 120
output = "srgb"

[camera]
eye = [0.0, 1.0, 5.0]
target = [0.0, 0.0, 0.0]
fov = 35.0

[[lights]]
type = "ambient"
intensity = [0.1, 0.1, 0.1]

[[lights]]
type = "point"
position = [3.0, 4.0, 5.0]
intensity = [0.9, 0.9, 0.9]

[materials.red]
color = [0.8, 0.2, 0.1]
ks = 0.5
shininess = 40.0

[[objects]]
shape = "sphere"
radius = 1.0
segments = 24
material = "red"

[[objects]]
shape = "box"
size = [0.5, 0.5, 0.5]
position = [1.6, 0.0, 0.0]
"#;

type Client = WebSocket<MaybeTlsStream<TcpStream>>;

struct Running {
    url: String,
    views: std::sync::Arc<std::sync::atomic::AtomicUsize>,
    stop: CancelToken,
    thread: Option<std::thread::JoinHandle<()>>,
    _dir: tempfile::TempDir,
    dir: std::path::PathBuf,
}

impl Drop for Running {
    fn drop(&mut self) {
        self.stop.cancel();
        if let Some(t) = self.thread.take() {
            t.join().unwrap();
        }
    }
}

fn scene() -> Scene {
    parse_scene(SCENE, SceneFormat::Toml, Path::new(""), "test scene", &[]).unwrap()
}

fn start() -> Running {
    let dir = tempfile::tempdir().unwrap();
    let options = Options {
        host: "127.0.0.1".into(),
        port: 0,
        save_dir: dir.path().to_path_buf(),
        watch: Vec::new(),
        load: Box::new(|| Ok(scene())),
    };
    let stop = CancelToken::new();
    let server = Server::bind(options, stop.clone()).unwrap();
    let (url, views) = (server.url(), server.open_views());
    let thread = std::thread::spawn(move || server.run());
    Running { url, views, stop, thread: Some(thread), dir: dir.path().to_path_buf(), _dir: dir }
}

/// host:port and the token of a server URL.
fn parts(url: &str) -> (String, String) {
    let rest = url.strip_prefix("http://").unwrap();
    let (host, token) = rest.split_once('/').unwrap();
    (host.to_string(), token.trim_end_matches('/').to_string())
}

fn open_with(url: &str, token: &str, origin: Option<&str>) -> Result<Client, tungstenite::Error> {
    let (host, _) = parts(url);
    let mut request = format!("ws://{host}/{token}/ws").into_client_request().unwrap();
    if let Some(origin) = origin {
        request.headers_mut().insert("Origin", origin.parse().unwrap());
    }
    let (ws, _) = tungstenite::connect(request)?;
    Ok(ws)
}

fn open(running: &Running) -> Client {
    let (host, token) = parts(&running.url);
    let ws = open_with(&running.url, &token, Some(&format!("http://{host}"))).unwrap();
    set_timeout(&ws, Duration::from_secs(30));
    ws
}

/// How long a read on `ws` waits at most.
fn set_timeout(ws: &Client, wait: Duration) {
    if let MaybeTlsStream::Plain(s) = ws.get_ref() {
        s.set_read_timeout(Some(wait)).unwrap();
    }
}

/// The next message: JSON text, or a frame's header and image bytes.
enum Reply {
    Json(Value),
    Frame(Value, Vec<u8>),
}

fn next(ws: &mut Client) -> Reply {
    loop {
        match ws.read().unwrap() {
            Message::Text(t) => return Reply::Json(serde_json::from_str(t.as_str()).unwrap()),
            Message::Binary(b) => {
                let (header, image) = split_frame(&b).unwrap();
                return Reply::Frame(header, image.to_vec());
            }
            _ => {}
        }
    }
}

/// Reads until a JSON message of `kind`, acking frames on the way.
fn until_json(ws: &mut Client, kind: &str) -> Value {
    loop {
        match next(ws) {
            Reply::Json(v) if v["type"] == kind => return v,
            Reply::Json(_) => {}
            Reply::Frame(h, _) => send(ws, json!({"type": "ack", "frame": h["frame"]})),
        }
    }
}

/// Reads until a still frame whose `seq` is at least `seq`, acking frames on the way.
fn until_still(ws: &mut Client, seq: u64) -> (Value, Vec<u8>) {
    loop {
        if let Reply::Frame(h, image) = next(ws) {
            send(ws, json!({"type": "ack", "frame": h["frame"]}));
            if h["still"] == true && h["seq"].as_u64().unwrap() >= seq {
                return (h, image);
            }
        }
    }
}

fn send(ws: &mut Client, v: Value) {
    ws.send(Message::text(v.to_string())).unwrap();
}

fn decode(png: &[u8]) -> image::RgbImage {
    image::load_from_memory(png).unwrap().to_rgb8()
}

fn http_status(url: &str, path: &str) -> String {
    let (host, _) = parts(url);
    let mut s = TcpStream::connect(&host).unwrap();
    write!(s, "GET {path} HTTP/1.1\r\nHost: {host}\r\n\r\n").unwrap();
    let mut text = String::new();
    s.read_to_string(&mut text).unwrap();
    text.lines().next().unwrap_or("").to_string()
}

#[test]
fn every_request_needs_the_token_and_only_embedded_assets_are_served() {
    let running = start();
    let (_, token) = parts(&running.url);
    assert!(http_status(&running.url, &format!("/{token}/")).contains("200"));
    assert!(http_status(&running.url, &format!("/{token}/app.js")).contains("200"));
    assert!(http_status(&running.url, &format!("/{token}")).contains("308"), "to the page's folder");
    assert!(http_status(&running.url, "/").contains("403"));
    assert!(http_status(&running.url, "/app.js").contains("403"));
    assert!(http_status(&running.url, "/0000/app.js").contains("403"));
    assert!(http_status(&running.url, &format!("/{token}/../Cargo.toml")).contains("404"));
    assert!(http_status(&running.url, &format!("/{token}//etc/passwd")).contains("404"));
    assert!(http_status(&running.url, &format!("/{token}/%2e%2e/Cargo.toml")).contains("404"));
}

#[test]
fn the_handshake_needs_the_token_and_the_servers_own_origin() {
    let running = start();
    let (host, token) = parts(&running.url);
    let own = format!("http://{host}");
    let refused = |r: Result<Client, tungstenite::Error>| match r {
        Err(tungstenite::Error::Http(response)) => response.status().as_u16(),
        Err(e) => panic!("expected an HTTP refusal, got {e}"),
        Ok(_) => panic!("the handshake was accepted"),
    };
    assert_eq!(refused(open_with(&running.url, "wrong", Some(&own))), 403);
    assert_eq!(refused(open_with(&running.url, &token, Some("http://evil.example"))), 403);
    assert_eq!(refused(open_with(&running.url, &token, Some("http://localhost:1"))), 403);
    assert_eq!(refused(open_with(&running.url, &token, None)), 403);
    let mut ws = open_with(&running.url, &token, Some(&own)).unwrap();
    let state = until_json(&mut ws, "state");
    assert_eq!(state["objects"].as_array().unwrap().len(), 2);
}

#[test]
fn the_first_frames_are_a_still_png_of_the_scene() {
    let running = start();
    let mut ws = open(&running);
    let state = until_json(&mut ws, "state");
    assert_eq!(state["materials"][0]["name"], "red");
    assert!(state["objects"][0]["triangles"].as_u64().unwrap() > 100);
    let (header, png) = until_still(&mut ws, 0);
    assert_eq!((header["width"].as_u64(), header["height"].as_u64()), (Some(160), Some(120)));
    assert_eq!(header["format"], "png");
    assert_eq!(header["samples"], 4);
    let mut reference = scene();
    reference.image.samples = 4;
    let (expected, _) = chiaro::Renderer::new(&reference).unwrap().render().unwrap();
    assert_eq!(decode(&png).into_raw(), expected.pixels, "the still is chiaro's render of the scene");
}

#[test]
fn a_change_gives_a_reduced_jpeg_then_the_full_still() {
    let running = start();
    let mut ws = open(&running);
    until_still(&mut ws, 0);
    send(&mut ws, json!({"type": "viewport", "width": 200, "height": 100, "seq": 1}));
    let mut moving = None;
    let (still, _) = loop {
        if let Reply::Frame(h, img) = next(&mut ws) {
            send(&mut ws, json!({"type": "ack", "frame": h["frame"]}));
            if h["still"] == false && moving.is_none() {
                moving = Some((h.clone(), img));
            } else if h["still"] == true && h["seq"] == 1 {
                break (h, img);
            }
        }
    };
    let (moving, jpeg) = moving.expect("a moving frame came before the still");
    assert_eq!(moving["format"], "jpeg");
    assert_eq!((moving["width"].as_u64(), moving["height"].as_u64(), moving["samples"].as_u64()), (Some(100), Some(50), Some(1)));
    assert_eq!(&jpeg[..2], &[0xff, 0xd8], "JPEG bytes");
    assert_eq!((still["width"].as_u64(), still["height"].as_u64()), (Some(200), Some(100)));
}

/// The mean brightness of a still after `change` (seq 1) was sent.
fn still_after(change: Value) -> f64 {
    let running = start();
    let mut ws = open(&running);
    until_still(&mut ws, 0);
    let mut change = change;
    change["seq"] = json!(1);
    send(&mut ws, change);
    let (_, png) = until_still(&mut ws, 1);
    let img = decode(&png);
    img.as_raw().iter().map(|&b| b as f64).sum::<f64>() / img.as_raw().len() as f64
}

#[test]
fn each_change_message_changes_the_picture() {
    let base = still_after(json!({"type": "render", "xray": false}));
    let kinds = [
        json!({"type": "camera", "eye": [0.0, 1.0, 9.0]}),
        json!({"type": "lights", "lights": [{"kind": "ambient", "intensity": [0.5, 0.5, 0.5]}]}),
        json!({"type": "material", "name": "red", "color": [0.1, 0.9, 0.1], "ks": 0.0}),
        json!({"type": "render", "shading": "flat", "terms": [true, true, false]}),
        json!({"type": "render", "style": "wireframe", "edges": ["all"]}),
        json!({"type": "object", "index": 0, "visible": false}),
        json!({"type": "object", "index": 1, "position": [-1.5, 0.5, 0.0], "scale": [2.0, 2.0, 2.0]}),
        json!({"type": "sections", "sections": [{"point": [0.0, 0.0, 0.0], "normal": [0.0, 0.0, 1.0], "cap": true}]}),
        json!({"type": "shadows", "method": "ray"}),
    ];
    for change in kinds {
        let after = still_after(change.clone());
        if change["type"] != "shadows" {
            assert!((after - base).abs() > 0.05, "{change} left the picture as it was ({base} → {after})");
        }
    }
}

#[test]
fn bad_messages_get_errors_and_the_connection_stays_usable() {
    let running = start();
    let mut ws = open(&running);
    until_still(&mut ws, 0);
    let bad = [
        "not json".to_string(),
        json!({"type": "teleport"}).to_string(),
        json!({"type": "material", "name": "red", "ka": -1.0}).to_string(),
        json!({"type": "material", "name": "nope", "ka": 0.5}).to_string(),
        json!({"type": "viewport", "width": 100000, "height": 10}).to_string(),
        json!({"type": "object", "index": 7, "visible": false}).to_string(),
        json!({"type": "lights", "lights": [{"kind": "point", "intensity": [1, 1, 1]}]}).to_string(),
        json!({"type": "render", "shading": "toon"}).to_string(),
        json!({"type": "camera", "fov": 500.0}).to_string(),
        json!({"type": "pick", "x": -5, "y": 3}).to_string(),
        json!({"type": "save", "what": "scene", "name": "../escape.toml"}).to_string(),
        json!({"type": "save", "what": "scene", "name": "/tmp/abs.toml"}).to_string(),
        json!({"type": "save", "what": "image", "name": "x.exe"}).to_string(),
        format!("{{\"type\": \"camera\", \"pad\": \"{}\"}}", "x".repeat(1_100_000)),
    ];
    for text in &bad {
        ws.send(Message::text(text.clone())).unwrap();
        let error = until_json(&mut ws, "error");
        assert!(!error["message"].as_str().unwrap().is_empty());
    }
    assert!(!running.dir.join("escape.toml").exists() && !running.dir.parent().unwrap().join("escape.toml").exists());
    send(&mut ws, json!({"type": "material", "name": "red", "ka": 0.9, "seq": 5}));
    let (header, _) = until_still(&mut ws, 5);
    assert_eq!(header["seq"], 5, "the connection still works after the errors");
}

#[test]
fn a_refused_change_is_answered_by_its_error_and_a_frame() {
    let running = start();
    let mut ws = open(&running);
    let (_, before) = until_still(&mut ws, 0);
    for (seq, change) in [
        (1, json!({"type": "material", "name": "red", "ka": -1.0, "seq": 1})),
        (2, json!({"type": "camera", "fov": "wide", "seq": 2})),
        (3, json!({"type": "fit", "view": "sideways", "seq": 3})),
    ] {
        send(&mut ws, change);
        let error = until_json(&mut ws, "error");
        assert_eq!(error["seq"], seq, "{error}");
        let (header, png) = until_still(&mut ws, seq);
        assert_eq!(header["seq"], seq);
        assert!(decode(&png) == decode(&before), "a refused change leaves the picture as it was");
    }
}

#[test]
fn fit_and_standard_views_send_the_camera_back() {
    let running = start();
    let mut ws = open(&running);
    until_still(&mut ws, 0);
    send(&mut ws, json!({"type": "fit", "view": "top", "seq": 1}));
    let camera = until_json(&mut ws, "camera")["camera"].clone();
    let (eye, target) = (&camera["eye"], &camera["target"]);
    assert!(eye[1].as_f64().unwrap() > target[1].as_f64().unwrap() + 1.0, "from the top: {camera}");
    assert!((eye[0].as_f64().unwrap() - target[0].as_f64().unwrap()).abs() < 1e-3);
    until_still(&mut ws, 1);
}

#[test]
fn a_pick_names_the_object_under_the_pixel() {
    let running = start();
    let mut ws = open(&running);
    until_still(&mut ws, 0);
    send(&mut ws, json!({"type": "pick", "x": 80, "y": 60}));
    let pick = until_json(&mut ws, "pick");
    assert_eq!(pick["object"], 0, "{pick}");
    assert_eq!(pick["material"], "red");
    assert_eq!(pick["label"], "0: sphere");
    assert!(pick["triangles"].as_u64().unwrap() > 100);
    send(&mut ws, json!({"type": "pick", "x": 2, "y": 2}));
    assert_eq!(until_json(&mut ws, "pick")["object"], Value::Null);
    // A pick changes nothing on screen: no frame follows it.
    set_timeout(&ws, Duration::from_millis(600));
    assert!(matches!(ws.read(), Err(tungstenite::Error::Io(_))), "no frame after a pick");
}

#[test]
fn compare_shows_two_settings_side_by_side() {
    let running = start();
    let mut ws = open(&running);
    until_still(&mut ws, 0);
    let green = json!({"type": "material", "name": "red", "color": [0.1, 0.8, 0.1]});
    send(&mut ws, json!({"type": "compare", "on": true, "right": [green], "seq": 1}));
    let (header, png) = until_still(&mut ws, 1);
    assert_eq!(header["compare"], true);
    let img = decode(&png);
    // Red minus green summed over a patch of the sphere left and right of the split (x = 80).
    let redness = |x0: u32, x1: u32| {
        let mut sum = 0i64;
        for y in 50..70 {
            for x in x0..x1 {
                let [r, g, _] = img.get_pixel(x, y).0;
                sum += r as i64 - g as i64;
            }
        }
        sum
    };
    assert!(redness(62, 78) > 0 && redness(82, 98) < 0, "left red, right green: {} {}", redness(62, 78), redness(82, 98));
    // Saving the image saves what the view shows: both halves.
    send(&mut ws, json!({"type": "save", "what": "image", "name": "compare.png"}));
    until_json(&mut ws, "saved");
    let saved = image::open(running.dir.join("compare.png")).unwrap().to_rgb8();
    assert!(saved == img, "the saved PNG is the split still the viewer sent");
    send(&mut ws, json!({"type": "compare", "on": false, "seq": 2}));
    let (header, png) = until_still(&mut ws, 2);
    assert_eq!(header["compare"], false);
    let img = decode(&png);
    assert!(img.get_pixel(90, 60).0[0] > img.get_pixel(90, 60).0[1], "red again on the right");
}

#[test]
fn the_saved_scene_renders_to_the_still_the_viewer_sent() {
    let running = start();
    let mut ws = open(&running);
    until_still(&mut ws, 0);
    let changes = [
        json!({"type": "viewport", "width": 180, "height": 120, "seq": 1}),
        json!({"type": "camera", "eye": [2.0, 2.0, 4.0], "seq": 2}),
        json!({"type": "material", "name": "red", "ks": 0.9, "shininess": 90.0, "seq": 3}),
        json!({"type": "object", "index": 1, "visible": false, "seq": 4}),
        json!({"type": "object", "index": 0, "shading": "gouraud", "seq": 5}),
        json!({"type": "sections", "sections": [{"point": [0.0, 0.2, 0.0], "normal": [0.0, 1.0, 0.0], "hatch": true}], "seq": 6}),
        json!({"type": "lights", "lights": [{"kind": "ambient", "intensity": [0.1, 0.1, 0.1]}, {"kind": "directional", "direction": [-1.0, -1.0, -1.0], "intensity": [0.8, 0.8, 0.8], "shadows": true}], "seq": 7}),
    ];
    for c in changes {
        send(&mut ws, c);
    }
    let (_, png) = until_still(&mut ws, 7);
    send(&mut ws, json!({"type": "save", "what": "scene", "name": "saved view.toml"}));
    assert_eq!(until_json(&mut ws, "saved")["name"], "saved view.toml");
    send(&mut ws, json!({"type": "save", "what": "image", "name": "saved.png"}));
    until_json(&mut ws, "saved");
    let path = running.dir.join("saved view.toml");
    let saved = chiaro::load_scene(&path, &[]).unwrap();
    assert_eq!(saved.objects.len(), 1, "the hidden box is left out");
    let (image, _) = chiaro::Renderer::new(&saved).unwrap().render().unwrap();
    assert_eq!((image.width, image.height), (180, 120));
    assert_eq!(decode(&png).into_raw(), image.pixels, "the saved scene renders to the still");
    let written = image::open(running.dir.join("saved.png")).unwrap().to_rgb8();
    assert_eq!(written.into_raw(), image.pixels, "the saved image is the still");
}

#[test]
fn a_disconnect_mid_frame_frees_the_view() {
    let running = start();
    for _ in 0..3 {
        let mut ws = open(&running);
        until_json(&mut ws, "state");
        send(&mut ws, json!({"type": "viewport", "width": 1600, "height": 1200, "seq": 1}));
        std::thread::sleep(Duration::from_millis(30));
        drop(ws); // mid-frame: the still of 1600 × 1200 × 4 samples is rendering
    }
    let open_views = || running.views.load(std::sync::atomic::Ordering::SeqCst);
    let freed = Instant::now();
    while open_views() > 0 && freed.elapsed() < Duration::from_secs(5) {
        std::thread::sleep(Duration::from_millis(10));
    }
    assert_eq!(open_views(), 0, "every view closed mid-frame was freed");
    let mut ws = open(&running);
    until_still(&mut ws, 0);
    let start = Instant::now();
    running.stop.cancel();
    // The server ends every view and its accept loop promptly.
    let mut running = running;
    running.thread.take().unwrap().join().unwrap();
    assert!(start.elapsed() < Duration::from_secs(5));
}

#[test]
fn eight_clients_at_once_each_get_their_own_view() {
    let running = start();
    let threads: Vec<_> = (0..8)
        .map(|k| {
            let mut ws = open(&running);
            std::thread::spawn(move || {
                until_still(&mut ws, 0);
                let width = 100 + 10 * k as u64;
                send(&mut ws, json!({"type": "viewport", "width": width, "height": 80, "seq": 1}));
                for step in 0..5 {
                    send(&mut ws, json!({"type": "camera", "eye": [step as f32 * 0.3, 1.0, 5.0], "seq": 2 + step}));
                    std::thread::sleep(Duration::from_millis(15));
                }
                let (header, _) = until_still(&mut ws, 6);
                assert_eq!(header["width"].as_u64(), Some(width));
            })
        })
        .collect();
    for t in threads {
        t.join().unwrap();
    }
}

#[test]
fn a_changed_scene_file_is_read_again() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.toml");
    let obj = dir.path().join("part.obj");
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let with_part = format!("{SCENE}\n[[objects]]\nshape = \"mesh\"\nfile = \"part.obj\"\nposition = [-2.0, 0.0, 0.0]\n");
    std::fs::write(&path, &with_part).unwrap();
    let file = path.clone();
    let options = Options {
        host: "127.0.0.1".into(),
        port: 0,
        save_dir: dir.path().to_path_buf(),
        watch: vec![path.clone()],
        load: Box::new(move || chiaro::load_scene(&file, &[])),
    };
    let stop = CancelToken::new();
    let server = Server::bind(options, stop.clone()).unwrap();
    let (url, views) = (server.url(), server.open_views());
    let thread = std::thread::spawn(move || server.run());
    let running = Running { url, views, stop, thread: Some(thread), dir: dir.path().to_path_buf(), _dir: tempfile::tempdir().unwrap() };
    let mut ws = open(&running);
    until_still(&mut ws, 0);
    std::thread::sleep(Duration::from_millis(1100)); // a file time that surely differs
    std::fs::write(&path, with_part.replace("color = [0.8, 0.2, 0.1]", "color = [0.1, 0.2, 0.8]")).unwrap();
    let state = until_json(&mut ws, "state");
    assert_eq!(state["materials"][0]["color"][2].as_f64().map(|b| (b * 10.0).round()), Some(8.0));
    assert_eq!(state["objects"][2]["triangles"], 1);
    until_json(&mut ws, "reloaded");
    // The model changes under the same name: its mesh is read again.
    std::thread::sleep(Duration::from_millis(1100));
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n").unwrap();
    assert_eq!(until_json(&mut ws, "state")["objects"][2]["triangles"], 2);
    until_json(&mut ws, "reloaded");
    // And when the page asks.
    send(&mut ws, json!({"type": "reload"}));
    until_json(&mut ws, "state");
    until_json(&mut ws, "reloaded");
    let (_, png) = until_still(&mut ws, 0);
    let centre = decode(&png).get_pixel(80, 60).0;
    assert!(centre[2] > centre[0], "the sphere is blue now: {centre:?}");
}

#[test]
fn a_line_view_is_saved_as_svg() {
    let running = start();
    let mut ws = open(&running);
    until_still(&mut ws, 0);
    send(&mut ws, json!({"type": "render", "style": "hidden-line", "edges": ["feature", "silhouette"], "hidden": "dashed", "seq": 1}));
    until_still(&mut ws, 1);
    send(&mut ws, json!({"type": "save", "what": "image", "name": "drawing.svg"}));
    assert_eq!(until_json(&mut ws, "saved")["name"], "drawing.svg");
    let svg = std::fs::read_to_string(running.dir.join("drawing.svg")).unwrap();
    assert!(
        svg.starts_with("<?xml")
            && svg.contains("<svg")
            && svg.matches("<path").count() + svg.matches("<line").count() + svg.matches("<polyline").count() > 0,
        "{}",
        &svg[..svg.len().min(400)]
    );
    send(&mut ws, json!({"type": "render", "style": "shaded", "seq": 2}));
    until_still(&mut ws, 2);
    send(&mut ws, json!({"type": "save", "what": "image", "name": "shaded.svg"}));
    assert!(until_json(&mut ws, "error")["message"].as_str().unwrap().contains("line view"));
}

#[test]
fn a_change_during_a_still_gets_a_still_of_its_own() {
    let running = start();
    for round in 0..12 {
        let mut ws = open(&running);
        set_timeout(&ws, Duration::from_secs(5));
        // The first still renders as soon as the view opens; the change lands while it does.
        std::thread::sleep(Duration::from_millis(round));
        send(&mut ws, json!({"type": "camera", "eye": [0.5, 1.0, 5.0], "seq": 1}));
        let (header, _) = until_still(&mut ws, 1);
        assert_eq!(header["seq"], 1);
    }
}

/// The frame headers that arrive within `period`, each acked.
fn frames_for(ws: &mut Client, period: Duration) -> Vec<(Value, Instant)> {
    let end = Instant::now() + period;
    let mut frames = Vec::new();
    while let Some(left) = end.checked_duration_since(Instant::now()).filter(|d| !d.is_zero()) {
        set_timeout(ws, left);
        match ws.read() {
            Ok(Message::Binary(b)) => {
                let (header, _) = split_frame(&b).unwrap();
                send(ws, json!({"type": "ack", "frame": header["frame"]}));
                frames.push((header, Instant::now()));
            }
            Ok(_) => {}
            Err(tungstenite::Error::Io(e)) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut) => {}
            Err(e) => panic!("{e}"),
        }
    }
    frames
}

#[test]
fn a_still_is_shown_only_once_its_state_has_been_still_for_the_delay() {
    let running = start();
    let mut ws = open(&running);
    until_still(&mut ws, 0);
    // Changes 100 ms apart: the still of each is rendered ahead, and must
    // not be shown before STILL_DELAY, by when the next change has left it.
    let mut sent = Vec::new();
    let mut frames = Vec::new();
    for seq in 1..=3u64 {
        send(&mut ws, json!({"type": "camera", "eye": [0.4 * seq as f32, 1.0, 5.0], "seq": seq}));
        sent.push(Instant::now());
        if seq < 3 {
            frames.extend(frames_for(&mut ws, Duration::from_millis(100)));
        }
    }
    set_timeout(&ws, Duration::from_secs(30));
    let (last, _) = until_still(&mut ws, 3);
    frames.push((last, Instant::now()));
    for (header, at) in frames.iter().filter(|(h, _)| h["still"] == true) {
        let seq = header["seq"].as_u64().unwrap() as usize;
        let quiet = at.duration_since(sent[seq - 1]);
        assert!(quiet >= STILL_DELAY, "the still of change {seq} came {quiet:?} after it");
    }
}
