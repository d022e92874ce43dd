//! `chiaro view`: an interactive viewer in the browser that renders on the
//! server with chiaro. `Server::bind` opens the port and makes the token;
//! `Server::run` accepts connections until shut down: each one is a page or
//! asset request (`http`, `assets`) or a view, a WebSocket with one
//! `Renderer` of its own for its whole life (`session`), changed by the
//! page's messages (`protocol`, `state`) and sending frames (`encode`).
//! The protocol is described in docs/viewer.md.

mod assets;
pub mod encode;
mod http;
pub mod protocol;
mod save;
mod session;
pub mod state;

pub use session::STILL_DELAY;

use chiaro::scene::Scene;
use chiaro::CancelToken;
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// The most views open at once; more are refused with 503.
pub const MAX_VIEWS: usize = 32;
/// How long a request's head may take to arrive.
const REQUEST_TIMEOUT: Duration = Duration::from_secs(5);
/// How often the accept loop looks at the shutdown flag.
const ACCEPT_POLL: Duration = Duration::from_millis(20);

/// Reads the scene (again, when its files change).
pub type Loader = dyn Fn() -> chiaro::Result<Scene> + Send + Sync;

/// What a server shows and where it may write.
pub struct Options {
    /// Address to bind: 127.0.0.1 unless the user asks otherwise.
    pub host: String,
    /// 0: any free port.
    pub port: u16,
    /// The only folder saves go to.
    pub save_dir: PathBuf,
    /// The scene (or model) file and whatever else a reload should follow;
    /// the scene's own models and textures are added.
    pub watch: Vec<PathBuf>,
    pub load: Box<Loader>,
}

/// What every view shares.
pub(crate) struct Shared {
    pub options: Options,
    pub shutdown: CancelToken,
    /// Views open now.
    pub views: Arc<AtomicUsize>,
}

/// A bound server, not yet accepting.
pub struct Server {
    listener: TcpListener,
    token: String,
    shared: Arc<Shared>,
}

impl Server {
    /// Binds `options.host:options.port` and makes a random token; the scene
    /// is read once here so that a bad one fails before a URL is printed.
    pub fn bind(options: Options, shutdown: CancelToken) -> chiaro::Result<Server> {
        (options.load)()?;
        let address = format!("{}:{}", options.host, options.port);
        let listener = TcpListener::bind(&address).map_err(|e| chiaro::Error::invalid(format!("cannot listen on {address}: {e}")))?;
        listener.set_nonblocking(true).map_err(|e| chiaro::Error::invalid(format!("cannot listen on {address}: {e}")))?;
        let token = new_token()?;
        Ok(Server { listener, token, shared: Arc::new(Shared { options, shutdown, views: Arc::default() }) })
    }

    pub fn local_addr(&self) -> SocketAddr {
        self.listener.local_addr().expect("a bound listener has an address")
    }

    /// A counter of the views open, kept up to date while the server runs.
    pub fn open_views(&self) -> Arc<AtomicUsize> {
        self.shared.views.clone()
    }

    /// The URL of the page, token included.
    pub fn url(&self) -> String {
        let addr = self.local_addr();
        let host = if addr.ip().is_unspecified() { "127.0.0.1".to_string() } else { addr.ip().to_string() };
        let host = if host.contains(':') { format!("[{host}]") } else { host };
        format!("http://{host}:{}/{}/", addr.port(), self.token)
    }

    /// Serves until the shutdown flag is set, then waits for every view to close.
    pub fn run(self) {
        let mut threads = Vec::new();
        while !self.shared.shutdown.is_cancelled() {
            match self.listener.accept() {
                Ok((stream, _)) => {
                    let (shared, token) = (self.shared.clone(), self.token.clone());
                    threads.push(std::thread::spawn(move || connection(stream, &shared, &token)));
                    threads.retain(|t| !t.is_finished());
                }
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => std::thread::sleep(ACCEPT_POLL),
                Err(_) => std::thread::sleep(ACCEPT_POLL),
            }
        }
        for t in threads {
            let _ = t.join();
        }
    }
}

/// One connection: a request answered, or a view served to its end.
fn connection(mut stream: TcpStream, shared: &Shared, token: &str) {
    let _ = stream.set_nonblocking(false);
    let _ = stream.set_read_timeout(Some(REQUEST_TIMEOUT));
    let _ = stream.set_write_timeout(Some(session::WRITE_TIMEOUT));
    let _ = stream.set_nodelay(true);
    let Ok(http::Route::WebSocket(rest)) = http::serve(&mut stream, token) else {
        return;
    };
    if shared.views.fetch_add(1, Ordering::SeqCst) >= MAX_VIEWS {
        shared.views.fetch_sub(1, Ordering::SeqCst);
        let mut ws = session::websocket(stream, rest);
        let _ = ws.close(None);
        return;
    }
    session::run(session::websocket(stream, rest), shared);
    shared.views.fetch_sub(1, Ordering::SeqCst);
}

/// 128 random bits from the operating system, as hex.
fn new_token() -> chiaro::Result<String> {
    let mut bytes = [0u8; 16];
    getrandom::fill(&mut bytes).map_err(|e| chiaro::Error::invalid(format!("cannot make a random token: {e}")))?;
    Ok(bytes.iter().map(|b| format!("{b:02x}")).collect())
}
