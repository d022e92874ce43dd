//! How fast the importers read: the time of `import::load_mesh` alone for
//! each model given, and its throughput in MB/s of file (a mesh from
//! `bench/big_mesh.py`: binary STL and PLY of 10M triangles). Each file is
//! read a few times, after one read that warms the page cache.
//!
//!   cargo run --release -p chiaro --example load_time -- MODEL... [--runs 3]

use std::time::Instant;

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let runs = match args.iter().position(|a| a == "--runs") {
        Some(i) => {
            let n = args.get(i + 1).and_then(|n| n.parse().ok()).unwrap_or(3);
            args.drain(i..(i + 2).min(args.len()));
            n
        }
        None => 3,
    };
    for path in &args {
        let bytes = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0) as f64;
        let _warm = std::fs::read(path);
        let mut best = f64::INFINITY;
        let mut counts = (0, 0);
        for _ in 0..runs {
            let start = Instant::now();
            match chiaro::import::load_mesh(std::path::Path::new(path)) {
                Ok(mesh) => counts = (mesh.triangles.len(), mesh.positions.len()),
                Err(e) => {
                    eprintln!("{e}");
                    std::process::exit(1);
                }
            }
            best = best.min(start.elapsed().as_secs_f64());
        }
        let (triangles, vertices) = counts;
        println!(
            "{path}: {triangles} triangles, {vertices} vertices, {:.1} MB in {:.3} s (best of {runs}): {:.0} MB/s",
            bytes / 1e6,
            best,
            bytes / 1e6 / best
        );
    }
}
