//! The renderer as an engine: fallible frames, a thread budget of its own,
//! and a cancel flag that stops a frame early.

mod common;

use chiaro::Error;
use chiaro::Renderer;
use common::{demo, render_scene};
use std::time::{Duration, Instant};

#[test]
fn renderer_is_send_and_sync() {
    fn shareable<T: Send + Sync>() {}
    shareable::<Renderer>();
}

#[test]
fn thread_counts_out_of_range_are_refused() {
    let mut r = Renderer::new(&demo(&["image.width=64", "image.height=36"])).expect("loads");
    for n in [0, 1025, usize::MAX] {
        let e = r.set_threads(n).expect_err("refused").to_string();
        assert!(e.contains("threads") && !e.contains('\n'), "one line naming the setting: {e}");
    }
    r.set_threads(3).expect("three threads");
    assert_eq!(r.threads(), 3);
}

#[test]
fn one_and_two_threads_give_the_same_bits() {
    let scene = demo(&["image.width=320", "image.height=180", "shadows.resolution=512"]);
    let images: Vec<_> = [1, 2]
        .map(|n| {
            let mut r = Renderer::new(&scene).expect("loads");
            r.set_threads(n).expect("threads");
            r.render().expect("renders").0
        })
        .into();
    assert!(images[0] == images[1], "1 thread = 2 threads, bit for bit");
}

#[test]
fn two_renderers_of_one_thread_each_render_side_by_side() {
    let scenes = [
        demo(&["image.width=240", "image.height=135", "shadows.resolution=512"]),
        demo(&["image.width=200", "image.height=150", "shadows.resolution=512", "camera.eye=[-4.0, 3.0, 6.0]"]),
    ];
    let expected: Vec<_> = scenes.iter().map(render_scene).collect();
    let renderers: Vec<Renderer> = scenes
        .iter()
        .map(|s| {
            let mut r = Renderer::new(s).expect("loads");
            r.set_threads(1).expect("one thread");
            r
        })
        .collect();
    let images: Vec<_> = std::thread::scope(|scope| {
        let jobs: Vec<_> =
            renderers.iter().map(|r| scope.spawn(move || (0..3).map(|_| r.render().expect("renders").0).collect::<Vec<_>>())).collect();
        jobs.into_iter().map(|j| j.join().expect("no panic")).collect()
    });
    for (k, frames) in images.iter().enumerate() {
        assert!(frames.iter().all(|f| *f == expected[k]), "renderer {k}: every frame as rendered alone");
    }
}

#[test]
fn a_cancelled_renderer_refuses_frames_until_reset() {
    let r = Renderer::new(&demo(&["image.width=64", "image.height=36"])).expect("loads");
    let token = r.cancel_handle();
    token.cancel();
    assert!(matches!(r.render(), Err(Error::Cancelled)), "cancelled before the frame");
    assert_eq!(Error::Cancelled.to_string(), "rendering was cancelled");
    token.reset();
    assert!(r.render().is_ok(), "frames run again after reset");
}

#[test]
fn cancelling_from_another_thread_stops_a_big_frame_early() {
    let mut r = Renderer::new(&demo(&["image.width=4096", "image.height=4096", "image.samples=16"])).expect("loads");
    r.set_threads(2).expect("threads");
    let token = r.cancel_handle();
    let (result, stopped) = std::thread::scope(|scope| {
        let frame = scope.spawn(|| {
            let result = r.render();
            (result, Instant::now())
        });
        std::thread::sleep(Duration::from_millis(300));
        let asked = Instant::now();
        token.cancel();
        let (result, done) = frame.join().expect("no panic");
        (result, done.saturating_duration_since(asked))
    });
    assert!(matches!(result, Err(Error::Cancelled)), "the frame stops with Error::Cancelled");
    assert!(stopped < Duration::from_secs(3), "stopped {stopped:?} after the request");
}

#[test]
fn a_user_flag_cancels_too() {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;
    let mut r = Renderer::new(&demo(&["image.width=64", "image.height=36"])).expect("loads");
    let flag = Arc::new(AtomicBool::new(false));
    r.set_cancel_token(flag.clone().into());
    assert!(r.render().is_ok());
    flag.store(true, Ordering::Relaxed);
    assert!(matches!(r.render(), Err(Error::Cancelled)));
}

/// Every thread of rayon's global pool held until `release` is dropped (or
/// half a minute has passed).
fn hold_global_pool() -> std::sync::mpsc::Sender<()> {
    let (release, held) = std::sync::mpsc::channel::<()>();
    let held = std::sync::Arc::new(std::sync::Mutex::new(held));
    let (started, starts) = std::sync::mpsc::channel();
    for _ in 0..rayon::current_num_threads() {
        let (held, started) = (held.clone(), started.clone());
        rayon::spawn(move || {
            started.send(()).ok();
            let _ = held.lock().map(|h| h.recv_timeout(Duration::from_secs(30)));
        });
    }
    for _ in 0..rayon::current_num_threads() {
        starts.recv_timeout(Duration::from_secs(30)).expect("every global thread is held");
    }
    release
}

#[test]
fn a_renderer_with_threads_of_its_own_builds_changes_and_renders_while_the_global_pool_is_busy() {
    let scene = demo(&["image.width=160", "image.height=90", "shadows.resolution=256"]);
    let expected = render_scene(&scene);
    let release = hold_global_pool();
    let (done, result) = std::sync::mpsc::channel();
    let job = std::thread::spawn(move || {
        let mut r = Renderer::with_threads(&scene, 2).expect("loads");
        let mut moved = scene.clone();
        moved.objects[0].position += glam::Vec3::new(0.0, 0.5, 0.0);
        r.update(&moved).expect("changes");
        r.update(&scene).expect("changes back");
        done.send((r.threads(), r.render().expect("renders").0)).ok();
    });
    // Were any of this work on the global pool, it would wait for the held threads.
    let got = result.recv_timeout(Duration::from_secs(25));
    drop(release);
    job.join().expect("no panic");
    let (threads, image) = got.expect("built, changed and rendered without the global pool");
    assert_eq!(threads, 2);
    assert!(image == expected, "the same bits as on the global pool");
}
