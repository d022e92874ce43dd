//! `chiaro view`: the scene (or a model in its studio, or the demo) in the
//! browser, rendered here by chiaro (`chiaro_view`); serves until Ctrl-C.

use crate::stop::{self, Stop};
use crate::SceneArgs;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Clone, Debug)]
pub struct ViewArgs {
    /// The port to listen on (0: any free one).
    #[arg(long, default_value_t = 0)]
    port: u16,
    /// The address to listen on; anything but 127.0.0.1 lets other machines connect.
    #[arg(long, default_value = "127.0.0.1")]
    host: String,
    /// The folder the page's saves go to (default: the scene's, or the current one for the demo).
    #[arg(long)]
    save_dir: Option<PathBuf>,
}

pub fn view(scene: SceneArgs, args: &ViewArgs) -> Result<(), Stop> {
    if let Some(n) = scene.threads {
        // Every view renders on rayon's global pool: --threads sizes it.
        rayon::ThreadPoolBuilder::new()
            .num_threads(n as usize)
            .build_global()
            .map_err(|e| chiaro::Error::invalid(format!("cannot start {n} threads: {e}")))?;
    }
    let file = scene.scene.clone();
    let save_dir = match (&args.save_dir, &file) {
        (Some(dir), _) => dir.clone(),
        (None, Some(path)) => path.parent().map(PathBuf::from).filter(|p| !p.as_os_str().is_empty()).unwrap_or_else(|| ".".into()),
        (None, None) => PathBuf::from("."),
    };
    if !save_dir.is_dir() {
        return Err(chiaro::Error::file(&save_dir, "--save-dir must be an existing folder").into());
    }
    if !["127.0.0.1", "localhost", "::1"].contains(&args.host.as_str()) {
        eprintln!("chiaro: warning: listening on {}: other machines can connect (they still need the token)", args.host);
    }
    let load = move || {
        let mut fresh = scene.clone();
        fresh.source = fresh.read_source()?;
        fresh.load()
    };
    let options = chiaro_view::Options {
        host: args.host.clone(),
        port: args.port,
        save_dir,
        watch: file.into_iter().collect(),
        load: Box::new(load),
    };
    let server = chiaro_view::Server::bind(options, stop::token().clone())?;
    stop::say(format_args!("chiaro view: open {}\n(Ctrl-C stops)\n", server.url()))?;
    server.run();
    stop::say(format_args!("chiaro view: stopped\n"))
}
