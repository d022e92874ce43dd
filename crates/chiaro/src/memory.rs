//! The memory budget of a frame: one limit, and one count of the bytes a
//! frame holds, taken before each large allocation (the scene's meshes,
//! the frame's vertex, setup and image buffers, each shadow map face), so a
//! frame that would pass the limit is refused with an error saying what
//! took the memory, instead of being killed by the system half-way.
//!
//! The limit is the renderer's (`Renderer::set_memory_limit`), by default
//! the process's (`set_default_limit`, the command's `--memory-limit`),
//! by default three quarters of the machine's physical memory.

use crate::{Error, Result};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

/// The limit when the machine's memory cannot be read.
const FALLBACK_LIMIT: u64 = 8 << 30;

/// 0: three quarters of the machine's memory.
static DEFAULT_LIMIT: AtomicU64 = AtomicU64::new(0);

/// The limit new renderers start with.
pub fn default_limit() -> u64 {
    match DEFAULT_LIMIT.load(Ordering::Relaxed) {
        0 => machine_limit(),
        n => n,
    }
}

/// Sets the limit new renderers start with (`None`: three quarters of the
/// machine's physical memory again).
pub fn set_default_limit(bytes: Option<u64>) {
    DEFAULT_LIMIT.store(bytes.unwrap_or(0), Ordering::Relaxed);
}

/// Three quarters of the machine's physical memory (Linux: `MemTotal` of
/// /proc/meminfo), or 8 GiB where that cannot be read.
fn machine_limit() -> u64 {
    static LIMIT: OnceLock<u64> = OnceLock::new();
    *LIMIT.get_or_init(|| {
        let total = std::fs::read_to_string("/proc/meminfo").ok().and_then(|text| {
            let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
            let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
            Some(kib * 1024)
        });
        total.map_or(FALLBACK_LIMIT, |t| t / 4 * 3)
    })
}

/// What a frame's bytes are counted for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Use {
    /// The scene's meshes, and the frame's vertex and triangle setup buffers.
    Geometry,
    /// The image, its tiles and its passes.
    Image,
    /// Shadow map faces and the rays' BVH.
    Shadows,
}

/// The bytes a frame holds, by use, against a limit.
#[derive(Clone, Debug)]
pub struct Budget {
    limit: u64,
    used: [u64; 3],
}

impl Budget {
    /// An empty count against `limit` bytes.
    pub fn new(limit: u64) -> Budget {
        Budget { limit, used: [0; 3] }
    }

    /// All bytes counted so far.
    pub fn used(&self) -> u64 {
        self.used.iter().sum()
    }

    /// Counts `bytes` more for `what` (of use `kind`), or refuses them when
    /// the total would pass the limit, before they are allocated.
    pub fn take(&mut self, kind: Use, bytes: u64, what: impl FnOnce() -> String) -> Result<()> {
        let total = self.used().saturating_add(bytes);
        if total > self.limit {
            return Err(Error::invalid(format!(
                "the frame needs more memory than its limit of {}: {} for {} on top of {} (geometry {}, image {}, shadows {}); {}",
                show_bytes(self.limit),
                show_bytes(bytes),
                what(),
                show_bytes(self.used()),
                show_bytes(self.used[0]),
                show_bytes(self.used[1]),
                show_bytes(self.used[2]),
                advice(kind)
            )));
        }
        self.used[kind as usize] += bytes;
        Ok(())
    }

    /// Gives back `bytes` of `kind` taken before (a transient buffer freed).
    pub fn release(&mut self, kind: Use, bytes: u64) {
        let used = &mut self.used[kind as usize];
        *used = used.saturating_sub(bytes);
    }
}

/// What lowers the memory a use takes.
fn advice(kind: Use) -> &'static str {
    match kind {
        Use::Geometry => "use fewer or coarser meshes, or raise the limit (--memory-limit)",
        Use::Image => "render a smaller image or fewer passes, or raise the limit (--memory-limit)",
        Use::Shadows => {
            "lower shadows.resolution, use shadows.method = \"ray\", cast shadows from fewer lights, or raise the limit (--memory-limit)"
        }
    }
}

/// `bytes` in B, KiB, MiB or GiB, with one decimal.
pub fn show_bytes(bytes: u64) -> String {
    const UNITS: [&str; 4] = ["B", "KiB", "MiB", "GiB"];
    let mut value = bytes as f64;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < UNITS.len() {
        value /= 1024.0;
        unit += 1;
    }
    if unit == 0 {
        format!("{bytes} B")
    } else {
        format!("{value:.1} {}", UNITS[unit])
    }
}

/// Reads a size such as `512M`, `8G`, `1.5GiB` or `100000` (bytes): a
/// positive number, then an optional unit K, M, G or T (powers of 1024,
/// with or without `iB`/`B`).
pub fn parse_bytes(text: &str) -> std::result::Result<u64, String> {
    let t = text.trim();
    let split = t.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let scale: u64 = match unit.trim().to_ascii_uppercase().as_str() {
        "" | "B" => 1,
        "K" | "KB" | "KIB" => 1 << 10,
        "M" | "MB" | "MIB" => 1 << 20,
        "G" | "GB" | "GIB" => 1 << 30,
        "T" | "TB" | "TIB" => 1 << 40,
        _ => return Err(format!("unknown unit `{}`: expected K, M, G or T", unit.trim())),
    };
    let value: f64 = number.parse().map_err(|_| "expected a number of bytes, such as 512M or 8G".to_string())?;
    let bytes = value * scale as f64;
    if !(bytes >= 1.0 && bytes < u64::MAX as f64) {
        return Err("expected a size of at least one byte".to_string());
    }
    Ok(bytes as u64)
}

/// The bytes `n` values of `T` take.
pub fn bytes_of<T>(n: usize) -> u64 {
    (n as u64).saturating_mul(std::mem::size_of::<T>() as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_read_with_units_and_refuse_nonsense() {
        assert_eq!(parse_bytes("100000"), Ok(100_000));
        assert_eq!(parse_bytes("512M"), Ok(512 << 20));
        assert_eq!(parse_bytes("8G"), Ok(8 << 30));
        assert_eq!(parse_bytes("1.5GiB"), Ok(3 << 29));
        assert_eq!(parse_bytes("2 kb"), Ok(2048));
        for bad in ["", "G", "-1G", "0", "1X", "1e999", "nan"] {
            assert!(parse_bytes(bad).is_err(), "{bad:?} accepted");
        }
    }

    #[test]
    fn a_budget_counts_by_use_and_refuses_past_its_limit_saying_what() {
        let mut budget = Budget::new(1000);
        budget.take(Use::Geometry, 600, || "meshes".into()).unwrap();
        budget.take(Use::Image, 300, || "image".into()).unwrap();
        let err = budget.take(Use::Shadows, 200, || "light 2's map".into()).unwrap_err().to_string();
        assert!(err.contains("limit of 1000 B") && err.contains("200 B for light 2's map"), "{err}");
        assert!(err.contains("geometry 600 B, image 300 B, shadows 0 B") && err.contains("shadows.resolution"), "{err}");
        assert_eq!(budget.used(), 900, "a refused take counts nothing");
        budget.take(Use::Shadows, 100, || "light 3's map".into()).unwrap();
        budget.release(Use::Shadows, 60);
        assert_eq!(budget.used(), 940);
        assert_eq!(show_bytes(3 << 29), "1.5 GiB");
    }
}
