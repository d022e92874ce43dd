//! One open view: a WebSocket and a `Renderer` kept for its whole life.
//! The page's changes are applied to the view's state as they arrive
//! (coalesced: only the latest state counts, nothing queues); frames are
//! rendered from it one at a time, each sent only after the page acked the
//! one before: reduced size and 1 sample while changes come, then, once
//! `STILL_DELAY` passed without one, the full-size anti-aliased still.
//! The still is rendered ahead, from `STILL_START` after the last change,
//! and held until it is due; a change arriving meanwhile cancels it (or
//! drops it, when done), so it never shows a state that was left. Renders
//! run on a scoped thread while this one keeps reading the socket.

use crate::encode::{encode, frame_message, split_view};
use crate::protocol::{self, ClientMessage};
use crate::save;
use crate::state::{ViewState, DEFAULT_PREVIEW_SCALE};
use crate::Shared;
use chiaro::scene::{Scene, Shape, TextureSpec};
use chiaro::{PassSet, Renderer, RgbImage};
use serde_json::{json, Value};
use std::net::TcpStream;
use std::path::PathBuf;
use std::time::{Duration, Instant, SystemTime};
use tungstenite::protocol::{Role, WebSocketConfig};
use tungstenite::{Message, WebSocket};

/// Quiet time after the last change before the still frame is shown.
pub const STILL_DELAY: Duration = Duration::from_millis(150);
/// Quiet time after the last change before the still starts rendering:
/// longer than the gaps between a drag's events, so a drag seldom starts
/// one, and much shorter than `STILL_DELAY`, so the still's render
/// overlaps the wait instead of following it.
const STILL_START: Duration = Duration::from_millis(40);
/// A frame the page has not acked by then no longer holds the next one back.
const ACK_TIMEOUT: Duration = Duration::from_secs(2);
/// A blocked write (a page that stopped reading) ends the view after this.
pub const WRITE_TIMEOUT: Duration = Duration::from_secs(10);
/// How often the scene's files are looked at for changes.
const WATCH_PERIOD: Duration = Duration::from_millis(500);
/// How long one wait for a message lasts when nothing else is due.
const IDLE_WAIT: Duration = Duration::from_millis(100);
/// Wait while a frame renders, between looks at the socket.
const RENDER_POLL: Duration = Duration::from_millis(2);
/// Messages larger than the limit are still read (and answered with an
/// error) up to this size; larger ones end the connection.
const MAX_READ_BYTES: usize = 16 << 20;
/// Picks, saves and reloads waiting for the renderer at most.
const MAX_REQUESTS: usize = 16;
/// Moving frames aim at this render time: their size follows it.
const MOVING_FRAME_MS: f64 = 25.0;
/// The smallest fraction of the canvas a moving frame is rendered at.
const MIN_MOVING_SCALE: f32 = 0.2;

type Socket = WebSocket<TcpStream>;

/// The WebSocket over `stream`, whose handshake is done; `rest` was read past it.
pub fn websocket(stream: TcpStream, rest: Vec<u8>) -> Socket {
    let config = WebSocketConfig::default().max_message_size(Some(MAX_READ_BYTES)).max_frame_size(Some(MAX_READ_BYTES));
    WebSocket::from_partially_read(stream, rest, Role::Server, Some(config))
}

/// The connection is gone (or the server shuts down).
struct Closed;

struct Session<'a> {
    ws: Socket,
    shared: &'a Shared,
    state: ViewState,
    /// Compare: the changes of the right half.
    compare: Option<Vec<ClientMessage>>,
    /// Changed since the last frame.
    dirty: bool,
    /// When the last change came, while its still is owed (None: sent).
    still_owed: Option<Instant>,
    /// A still rendered ahead, waiting to be due: its header and image.
    held: Option<(Value, Vec<u8>)>,
    /// The frame sent and not yet acked, and when.
    in_flight: Option<(u64, Instant)>,
    frames: u64,
    /// The page's number of the latest change applied.
    seq: u64,
    /// The fraction of the canvas the next moving frame is rendered at.
    moving_scale: f32,
    /// Picks, saves, reloads: done between frames.
    requests: Vec<ClientMessage>,
    triangles: Vec<usize>,
    watch: Vec<(PathBuf, Option<SystemTime>)>,
    watched_at: Instant,
}

/// Serves one view until the page closes it or the server shuts down.
pub fn run(mut ws: Socket, shared: &Shared) {
    let opened = (shared.options.load)().map_err(|e| e.to_string()).and_then(|scene| {
        let renderer = Renderer::new(&ViewState::new(scene.clone()).frame_scene(None)).map_err(|e| e.to_string())?;
        Ok((scene, renderer))
    });
    let (scene, mut renderer) = match opened {
        Ok(pair) => pair,
        Err(e) => {
            let _ = ws.send(Message::text(json!({"type": "error", "message": e}).to_string()));
            let _ = ws.close(None);
            return;
        }
    };
    let mut session = Session::new(ws, shared, scene, &renderer);
    let _ = session.serve(&mut renderer);
    let _ = session.ws.close(None);
    let _ = session.ws.flush();
}

impl<'a> Session<'a> {
    fn new(ws: Socket, shared: &'a Shared, scene: Scene, renderer: &Renderer) -> Session<'a> {
        let mut state = ViewState::new(scene);
        state.scene.camera = renderer.fitted_camera(&state.scene.camera);
        let watch = watched_files(&shared.options.watch, &state.scene);
        let triangles = (0..state.scene.objects.len()).map(|i| renderer.drawn(i).map_or(0, |d| d.mesh.triangles.len())).collect();
        Session {
            ws,
            shared,
            state,
            compare: None,
            dirty: false,
            // Due at once: the first still is shown as soon as it is rendered.
            still_owed: Some(Instant::now().checked_sub(STILL_DELAY).unwrap_or_else(Instant::now)),
            held: None,
            in_flight: None,
            frames: 0,
            seq: 0,
            moving_scale: DEFAULT_PREVIEW_SCALE,
            requests: Vec::new(),
            triangles,
            watch,
            watched_at: Instant::now(),
        }
    }

    fn serve(&mut self, renderer: &mut Renderer) -> Result<(), Closed> {
        self.send_state(renderer)?;
        loop {
            if self.shared.shutdown.is_cancelled() {
                return Err(Closed);
            }
            self.look_at_files();
            let wait = self.wait_time();
            self.receive(wait, renderer)?;
            for request in std::mem::take(&mut self.requests) {
                self.answer(request, renderer)?;
            }
            if self.in_flight.is_some_and(|(_, sent)| sent.elapsed() > ACK_TIMEOUT) {
                self.in_flight = None;
            }
            if self.in_flight.is_none() {
                if self.dirty {
                    self.frame(renderer, false)?;
                } else if self.held.is_some() {
                    if self.still_since(STILL_DELAY) {
                        self.send_held()?;
                    }
                } else if self.still_since(STILL_START) {
                    self.frame(renderer, true)?;
                }
            }
        }
    }

    /// The still is owed and no change came for `quiet`.
    fn still_since(&self, quiet: Duration) -> bool {
        self.still_owed.is_some_and(|changed| changed.elapsed() >= quiet)
    }

    /// How long to wait for a message before something else is due.
    fn wait_time(&self) -> Duration {
        if !self.requests.is_empty() || (self.in_flight.is_none() && self.dirty) {
            return Duration::from_millis(1);
        }
        let quiet = if self.held.is_some() { STILL_DELAY } else { STILL_START };
        match (self.in_flight, self.still_owed) {
            (None, Some(changed)) => (changed + quiet).saturating_duration_since(Instant::now()).clamp(Duration::from_millis(1), IDLE_WAIT),
            _ => IDLE_WAIT,
        }
    }

    /// Reads the messages that arrive within `wait`, then those already there.
    fn receive(&mut self, wait: Duration, renderer: &Renderer) -> Result<(), Closed> {
        let mut wait = wait;
        loop {
            self.ws.get_mut().set_read_timeout(Some(wait)).map_err(|_| Closed)?;
            match self.ws.read() {
                Ok(Message::Text(text)) => self.handle(text.as_str(), renderer)?,
                Ok(Message::Binary(_)) => self.error("binary messages are not understood: send JSON text")?,
                Ok(Message::Close(_)) => return Err(Closed),
                Ok(_) => {}
                Err(tungstenite::Error::Io(e)) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut) => {
                    return Ok(())
                }
                Err(_) => return Err(Closed),
            }
            wait = Duration::from_millis(1);
        }
    }

    /// One message: a change applied to the state, an ack, or a request kept for later.
    fn handle(&mut self, text: &str, renderer: &Renderer) -> Result<(), Closed> {
        let (message, seq) = match protocol::parse(text) {
            Ok(m) => m,
            Err((e, 0)) => return self.error(&e),
            Err((e, seq)) => return self.rejected(seq, &e),
        };
        if protocol::is_change(&message) {
            if let Err(e) = protocol::apply(&mut self.state, &message) {
                return self.rejected(seq, &e);
            }
            self.changed(seq);
            return Ok(());
        }
        match message {
            ClientMessage::Ack { frame } => {
                if self.in_flight.is_some_and(|(f, _)| f == frame) {
                    self.in_flight = None;
                }
                Ok(())
            }
            ClientMessage::Fit { view } => self.fit(view.as_deref(), renderer, seq),
            ClientMessage::Compare { on, right } => self.set_compare(on, &right, seq),
            request if self.requests.len() < MAX_REQUESTS => {
                self.requests.push(request);
                Ok(())
            }
            _ => self.error("too many picks, saves or reloads waiting: try again"),
        }
    }

    fn changed(&mut self, seq: u64) {
        self.seq = self.seq.max(seq);
        self.dirty = true;
        self.still_owed = Some(Instant::now());
        self.held = None;
    }

    /// The camera framing everything (from a standard view's direction), sent back to the page.
    fn fit(&mut self, view: Option<&str>, renderer: &Renderer, seq: u64) -> Result<(), Closed> {
        let mut camera = match view {
            Some(name) => match protocol::standard_view(&self.state.scene.camera, name) {
                Ok(c) => c,
                Err(e) => return self.rejected(seq, &e),
            },
            None => self.state.scene.camera.clone(),
        };
        camera.fit = true;
        self.state.scene.camera = renderer.fitted_camera(&camera);
        self.changed(seq);
        self.send_json(json!({"type": "camera", "camera": protocol::camera_json(&self.state.scene.camera)}))
    }

    fn set_compare(&mut self, on: bool, right: &[Value], seq: u64) -> Result<(), Closed> {
        if !on {
            self.compare = None;
            self.changed(seq);
            return Ok(());
        }
        let mut changes = Vec::new();
        let mut check = self.state.clone();
        for value in right {
            let parsed = protocol::parse(&value.to_string()).map_err(|(e, _)| e).and_then(|(m, _)| {
                if !protocol::is_change(&m) {
                    return Err("compare: the right half takes change messages only".to_string());
                }
                protocol::apply(&mut check, &m).map(|()| m)
            });
            match parsed {
                Ok(m) => changes.push(m),
                Err(e) => return self.rejected(seq, &format!("compare: {e}")),
            }
        }
        self.compare = Some(changes);
        self.changed(seq);
        Ok(())
    }

    /// Renders a frame of the current state: a moving one is sent, a still
    /// is held until it is due (`send_held`).
    fn frame(&mut self, renderer: &mut Renderer, still: bool) -> Result<(), Closed> {
        let (seq, start) = (self.seq, Instant::now());
        self.dirty = false;
        let Some((image, samples)) = self.render_view(renderer, still)? else {
            if still && !self.dirty {
                self.still_owed = None; // failed (the error was sent): not tried again until a change
            }
            return Ok(()); // cancelled by a newer change: its frame comes next
        };
        if still && self.dirty {
            return Ok(()); // a change came while it rendered, too late to cancel it: stale, not encoded
        }
        let render_ms = start.elapsed().as_secs_f64() * 1e3;
        if !still {
            self.adapt_moving_scale(render_ms);
        }
        let encoded = match encode(&image, !still) {
            Ok(bytes) => bytes,
            Err(e) => return self.error(&e),
        };
        let header = json!({
            "type": "frame", "still": still, "width": image.width, "height": image.height,
            "format": if still { "png" } else { "jpeg" }, "samples": samples, "seq": seq,
            "render_ms": render_ms, "encode_ms": start.elapsed().as_secs_f64() * 1e3 - render_ms,
            "compare": self.compare.is_some(),
        });
        if still {
            self.held = Some((header, encoded));
            return Ok(());
        }
        self.send_frame(header, &encoded)
    }

    /// Sends the held still (it is due, and no change came since it was rendered).
    fn send_held(&mut self) -> Result<(), Closed> {
        let Some((header, encoded)) = self.held.take() else {
            return Ok(());
        };
        self.still_owed = None;
        self.send_frame(header, &encoded)
    }

    /// Sends a frame under the next number; it is in flight until acked.
    fn send_frame(&mut self, mut header: Value, encoded: &[u8]) -> Result<(), Closed> {
        self.frames += 1;
        header["frame"] = json!(self.frames);
        self.ws.send(Message::binary(frame_message(&header, encoded))).map_err(|_| Closed)?;
        self.in_flight = Some((self.frames, Instant::now()));
        Ok(())
    }

    /// The next moving frame's size from this one's time: pixels ∝ time,
    /// so the side scales by √(MOVING_FRAME_MS / render_ms).
    fn adapt_moving_scale(&mut self, render_ms: f64) {
        let factor = (MOVING_FRAME_MS / render_ms.max(1.0)).sqrt().clamp(0.5, 1.25) as f32;
        self.moving_scale = (self.moving_scale * factor).clamp(MIN_MOVING_SCALE, self.state.preview_scale);
    }

    /// The frame's image (both halves in compare) and its samples; None when cancelled.
    fn render_view(&mut self, renderer: &mut Renderer, still: bool) -> Result<Option<(RgbImage, u32)>, Closed> {
        let left = self.state.clone();
        let Some(image) = self.render_state(renderer, &left, still)? else {
            return Ok(None);
        };
        let samples = left.frame_scene(self.moving(still)).image.samples;
        let Some(right) = self.right_state() else {
            return Ok(Some((image, samples)));
        };
        Ok(self.render_state(renderer, &right, still)?.map(|other| (split_view(&image, &other), samples)))
    }

    /// Compare: the right half's state, the left's with the compare changes.
    fn right_state(&self) -> Option<ViewState> {
        let mut right = self.state.clone();
        for change in self.compare.as_ref()? {
            // Checked when compare was set; a later change may make one fail: it is then left out.
            let _ = protocol::apply(&mut right, change);
        }
        Some(right)
    }

    /// The still image as the view shows it: both halves in compare.
    fn still_image(&self, renderer: &mut Renderer) -> Result<RgbImage, String> {
        let render = |renderer: &mut Renderer, state: &ViewState| {
            sync(renderer, &state.frame_scene(None), &state.visible)?;
            renderer.render().map(|(image, _)| image).map_err(|e| e.to_string())
        };
        let left = render(renderer, &self.state)?;
        match self.right_state() {
            Some(right) => Ok(split_view(&left, &render(renderer, &right)?)),
            None => Ok(left),
        }
    }

    /// `state` rendered as a still or a moving frame, reading messages
    /// meanwhile; None when a change (or shutdown) cancelled it.
    fn render_state(&mut self, renderer: &mut Renderer, state: &ViewState, still: bool) -> Result<Option<RgbImage>, Closed> {
        if let Err(e) = sync(renderer, &state.frame_scene(self.moving(still)), &state.visible) {
            self.error(&e)?;
            return Ok(None);
        }
        let cancel = renderer.cancel_handle();
        let renderer: &Renderer = renderer;
        let result = std::thread::scope(|scope| {
            let job = scope.spawn(|| renderer.render());
            let mut closed = false;
            while !job.is_finished() {
                if !closed && self.receive(RENDER_POLL, renderer).is_err() {
                    closed = true;
                }
                if closed || self.shared.shutdown.is_cancelled() || (still && self.dirty) {
                    cancel.cancel();
                }
            }
            let result = job.join();
            (closed, result)
        });
        cancel.reset();
        match result {
            (true, _) => Err(Closed),
            (false, Ok(Ok((image, _)))) => Ok(Some(image)),
            (false, Ok(Err(chiaro::Error::Cancelled))) => Ok(None),
            (false, Ok(Err(e))) => self.error(&e.to_string()).map(|()| None),
            (false, Err(_)) => self.error("the renderer failed on this frame").map(|()| None),
        }
    }

    /// The moving scale of a frame (None: a still).
    fn moving(&self, still: bool) -> Option<f32> {
        (!still).then_some(self.moving_scale)
    }

    /// A pick, save or reload, done between frames.
    fn answer(&mut self, request: ClientMessage, renderer: &mut Renderer) -> Result<(), Closed> {
        let reply = match request {
            ClientMessage::Pick { x, y } => self.pick(renderer, x, y),
            ClientMessage::Save { what, name } => self.save(renderer, &what, &name),
            ClientMessage::Reload {} => self.reload(renderer),
            _ => Ok(Value::Null),
        };
        match reply {
            Ok(Value::Null) => Ok(()),
            Ok(value) => self.send_json(value),
            Err(e) => self.error(&e),
        }
    }

    /// What is seen at canvas pixel (x, y): from the id pass of a one-sample full-size frame.
    fn pick(&mut self, renderer: &mut Renderer, x: f32, y: f32) -> Result<Value, String> {
        let mut scene = self.state.frame_scene(None);
        scene.image.samples = 1;
        let (w, h) = (scene.image.width, scene.image.height);
        if !(x >= 0.0 && y >= 0.0 && x < w as f32 && y < h as f32) {
            return Err(format!("pick ({x}, {y}) is outside the {w} × {h} canvas"));
        }
        sync(renderer, &scene, &self.state.visible)?;
        let passes = PassSet { ids: true, ..PassSet::NONE };
        let (_, extra, _) = renderer.render_with_passes(passes).map_err(|e| e.to_string())?;
        let id = extra.ids.as_ref().map(|ids| ids[y as usize * w as usize + x as usize]);
        let object = id.filter(|id| id.object != u32::MAX).map(|id| id.object as usize);
        let s = &self.state.scene;
        Ok(match object {
            None => json!({"type": "pick", "x": x, "y": y, "object": null}),
            Some(i) => json!({
                "type": "pick", "x": x, "y": y, "object": i, "label": protocol::object_label(s, i),
                "material": s.objects[i].material, "triangle": id.map(|id| id.triangle),
                "triangles": renderer.drawn(i).map_or(0, |d| d.mesh.triangles.len()),
            }),
        })
    }

    /// The still as PNG (a line view also as SVG), or the state as a scene TOML, in the save folder.
    fn save(&mut self, renderer: &mut Renderer, what: &str, name: &str) -> Result<Value, String> {
        let dir = &self.shared.options.save_dir;
        let path = match what {
            "scene" => {
                let path = save::target(dir, name, &["toml"])?;
                save::write_atomically(&path, self.state.saved_scene().to_toml_relative_to(dir).as_bytes())?;
                path
            }
            "image" => {
                let path = save::target(dir, name, &["png", "svg"])?;
                if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg")) {
                    // The line drawing of the left half's state (in compare too).
                    sync(renderer, &self.state.frame_scene(None), &self.state.visible)?;
                    let (drawing, _) = renderer.render_drawing().map_err(|e| e.to_string())?;
                    chiaro::output::write_svg(&drawing, &path).map_err(|e| e.to_string())?;
                } else {
                    chiaro::output::write_png(&self.still_image(renderer)?, &path).map_err(|e| e.to_string())?;
                }
                path
            }
            other => return Err(format!("save what = \"{other}\": expected image or scene")),
        };
        let bytes = std::fs::metadata(&path).map_or(0, |m| m.len());
        Ok(json!({"type": "saved", "what": what, "name": name, "bytes": bytes}))
    }

    /// The scene read again from its files (every mesh built again); camera,
    /// canvas and (same objects) visibility kept.
    fn reload(&mut self, renderer: &mut Renderer) -> Result<Value, String> {
        let scene = (self.shared.options.load)().map_err(|e| format!("reload: {e}"))?;
        let mut state = ViewState::new(scene);
        let old = &self.state;
        state.scene.camera = old.scene.camera.clone();
        (state.scene.image.width, state.scene.image.height) = (old.scene.image.width, old.scene.image.height);
        state.preview_scale = old.preview_scale;
        if state.visible.len() == old.visible.len() {
            state.visible.clone_from(&old.visible);
        }
        // Built again: a model file may have changed under the same name.
        *renderer = Renderer::new(&state.frame_scene(None)).map_err(|e| format!("reload: {e}"))?;
        sync(renderer, &state.frame_scene(None), &state.visible).map_err(|e| format!("reload: {e}"))?;
        self.watch = watched_files(&self.shared.options.watch, &state.scene);
        self.state = state;
        self.compare = None;
        self.triangles = (0..self.state.scene.objects.len()).map(|i| renderer.drawn(i).map_or(0, |d| d.mesh.triangles.len())).collect();
        self.send_state(renderer).map_err(|_| "closed".to_string())?;
        self.changed(self.seq);
        Ok(json!({"type": "reloaded", "origin": self.state.scene.origin}))
    }

    /// A reload when a watched file changed since last looked at.
    fn look_at_files(&mut self) {
        if self.watched_at.elapsed() < WATCH_PERIOD {
            return;
        }
        self.watched_at = Instant::now();
        let mut changed = false;
        for (path, seen) in &mut self.watch {
            let now = modified(path);
            changed |= now != *seen;
            *seen = now;
        }
        if changed && self.requests.len() < MAX_REQUESTS {
            self.requests.push(ClientMessage::Reload {});
        }
    }

    fn send_state(&mut self, renderer: &Renderer) -> Result<(), Closed> {
        for (i, count) in self.triangles.iter_mut().enumerate() {
            if let Some(d) = renderer.drawn(i) {
                *count = d.mesh.triangles.len();
            }
        }
        let bounds = renderer.bounds().map(|b| (b.min, b.max));
        self.send_json(protocol::state_json(&self.state, &self.triangles, bounds))
    }

    fn error(&mut self, message: &str) -> Result<(), Closed> {
        self.send_json(json!({"type": "error", "message": message}))
    }

    /// Change `seq` was refused: the error names it, and the next frame
    /// carries its number all the same (showing the state as it was), so
    /// every numbered change is answered by a frame.
    fn rejected(&mut self, seq: u64, message: &str) -> Result<(), Closed> {
        self.changed(seq);
        self.send_json(json!({"type": "error", "message": message, "seq": seq}))
    }

    fn send_json(&mut self, value: Value) -> Result<(), Closed> {
        self.ws.send(Message::text(value.to_string())).map_err(|_| Closed)
    }
}

/// The renderer made to show `scene` with `visible`'s objects: live updates only.
fn sync(renderer: &mut Renderer, scene: &Scene, visible: &[bool]) -> Result<(), String> {
    renderer.update(scene).map_err(|e| e.to_string())?;
    for (i, &shown) in visible.iter().enumerate() {
        if renderer.is_visible(i) != shown {
            renderer.set_object_visible(i, shown).map_err(|e| e.to_string())?;
        }
    }
    Ok(())
}

/// `extra` and the files `scene` reads (models, patches, textures), with their times now.
fn watched_files(extra: &[PathBuf], scene: &Scene) -> Vec<(PathBuf, Option<SystemTime>)> {
    let mut files: Vec<PathBuf> = extra.to_vec();
    for object in &scene.objects {
        if let Shape::Mesh { file } | Shape::Bezier { file, .. } = &object.shape {
            files.push(file.clone());
        }
    }
    for material in scene.materials.values() {
        if let Some(TextureSpec::File(file)) = &material.texture {
            files.push(file.clone());
        }
        files.extend(material.bump.iter().chain(&material.normal_map).cloned());
    }
    files.sort();
    files.dedup();
    files
        .into_iter()
        .map(|f| {
            let time = modified(&f);
            (f, time)
        })
        .collect()
}

fn modified(path: &std::path::Path) -> Option<SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}
