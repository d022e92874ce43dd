//! Ray casting for exact shadows, independent of the raster pipeline.
//!
//! Consumes world-space triangles, each with a transmittance (1 − K of its
//! material: 0 for opaque), and produces, per query, the fraction of light
//! that passes along a segment or toward a direction.
//!
//! - `bvh`: [`Occluders::build`], a binned-SAH bounding volume hierarchy
//!   (2-wide, flattened depth first, leaves of at most four triangles), built
//!   in parallel yet identical for any thread count.
//! - `traverse`: [`Occluders::transmittance`] and
//!   [`Occluders::transmittance_dir`], any-hit queries with the watertight
//!   ray/triangle test; both faces of a triangle block.
//! - `offset`: where a shadow ray starts: [`offset_origin`] (no
//!   self-intersection) and [`terminator_point`] (no shadow terminator).
//! - `soft`: sample points on spherical lights and directions in the cone of
//!   directional lights, for soft shadows: [`light_disk_samples`],
//!   [`light_cone_samples`].

mod bvh;
mod offset;
mod soft;
mod traverse;

pub use bvh::Occluders;
pub use offset::{offset_origin, terminator_point};
pub use soft::{light_cone_samples, light_disk_samples};
