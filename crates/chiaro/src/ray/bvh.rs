//! BVH build: a binary tree over the triangles, split by the surface area
//! heuristic evaluated on bins of the triangle box centres (Wald 2007, "On
//! fast Construction of SAH-based Bounding Volume Hierarchies"), stored
//! flattened depth first. Halves of large nodes are built in parallel and
//! joined in a fixed order, so the tree is the same for any thread count.

use glam::{DVec3, Vec3};
use rayon::prelude::*;

/// Most triangles in one leaf.
const MAX_LEAF: usize = 4;
/// Nodes are shallower than this: the traversal stack holds this many entries.
pub(super) const MAX_DEPTH: usize = 64;
/// From this depth on, nodes split at the object median, which halves them:
/// a leaf is then at most SAH_DEPTH + log2(2³² / MAX_LEAF) = 62 deep.
const SAH_DEPTH: usize = 32;
/// Bins per axis for the SAH.
const BINS: usize = 16;
/// The cost of visiting a node, relative to testing one triangle.
const TRAVERSAL_COST: f32 = 1.0;
/// Nodes of at least this many triangles build their two halves in parallel.
const PARALLEL_MIN: usize = 16 * 1024;

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Aabb {
    pub lo: Vec3,
    pub hi: Vec3,
}

impl Aabb {
    const EMPTY: Aabb = Aabb { lo: Vec3::INFINITY, hi: Vec3::NEG_INFINITY };

    fn of(v: &[Vec3; 3]) -> Aabb {
        Aabb { lo: v[0].min(v[1]).min(v[2]), hi: v[0].max(v[1]).max(v[2]) }
    }

    fn grow(self, o: Aabb) -> Aabb {
        Aabb { lo: self.lo.min(o.lo), hi: self.hi.max(o.hi) }
    }

    fn grow_point(self, p: Vec3) -> Aabb {
        Aabb { lo: self.lo.min(p), hi: self.hi.max(p) }
    }

    /// Half the surface area: xy + yz + zx of the extent (0 when empty).
    fn half_area(self) -> f32 {
        let e = (self.hi - self.lo).max(Vec3::ZERO);
        e.x * e.y + e.y * e.z + e.z * e.x
    }
}

/// One node of the flattened tree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Node {
    pub bounds: Aabb,
    /// A leaf's first triangle; an inner node's second child (the first
    /// child is the next node).
    pub index: u32,
    /// A leaf's triangle count; 0 for an inner node.
    pub count: u32,
}

/// A triangle as the traversal reads it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Tri {
    pub v: [Vec3; 3],
    /// In [0, 1): 0 is opaque.
    pub transmittance: f32,
}

/// World-space triangles that cast shadows, and their BVH.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Occluders {
    pub(super) nodes: Vec<Node>,
    /// In leaf order.
    pub(super) tris: Vec<Tri>,
}

impl Occluders {
    /// `tris`: world-space triangles; `transmittance[t]` = 1 − K of the
    /// triangle's material (0 for opaque), clamped to [0, 1], NaN as 0.
    /// Triangles that can never block are dropped: zero area, a corner not
    /// finite, or transmittance 1. Panics when the lengths differ.
    pub fn build(tris: Vec<[Vec3; 3]>, transmittance: Vec<f32>) -> Occluders {
        assert_eq!(tris.len(), transmittance.len(), "Occluders::build: one transmittance per triangle");
        let kept: Vec<Tri> =
            tris.into_par_iter().zip(transmittance).filter_map(|(v, t)| blocking(v, t)).collect();
        if kept.is_empty() {
            return Occluders::default();
        }
        let bounds: Vec<Aabb> = kept.par_iter().map(|t| Aabb::of(&t.v)).collect();
        // Twice the box centres: only their order matters.
        let centers: Vec<Vec3> = bounds.par_iter().map(|b| b.lo + b.hi).collect();
        let mut order: Vec<u32> = (0..kept.len() as u32).collect();
        let builder = Builder { bounds: &bounds, centers: &centers };
        let mut nodes = Vec::with_capacity(kept.len());
        builder.subtree(&mut order, 0, 0, &mut nodes);
        let tris = order.par_iter().map(|&i| kept[i as usize]).collect();
        Occluders { nodes, tris }
    }

    /// The number of triangles kept.
    pub fn len(&self) -> usize {
        self.tris.len()
    }

    pub fn is_empty(&self) -> bool {
        self.tris.is_empty()
    }
}

/// The triangle as stored, or None when it never blocks light: its edge
/// cross product (b − a) × (c − a), taken in f64, is zero, a corner is not
/// finite, or its transmittance is 1.
fn blocking(v: [Vec3; 3], transmittance: f32) -> Option<Tri> {
    let transmittance = if transmittance >= 0.0 { transmittance.min(1.0) } else { 0.0 };
    let [a, b, c] = v.map(|p| p.as_dvec3());
    let finite = v.iter().all(|p| p.is_finite());
    let keep = transmittance < 1.0 && finite && (b - a).cross(c - a) != DVec3::ZERO;
    keep.then_some(Tri { v, transmittance })
}

/// Per-triangle boxes and (doubled) box centres, indexed by `order` entries.
struct Builder<'a> {
    bounds: &'a [Aabb],
    centers: &'a [Vec3],
}

/// Bin k of an axis holds the centres c with ⌊(c − lo) · scale⌋ = k, where
/// scale = BINS / extent (the last bin also takes c = hi).
#[derive(Clone, Copy)]
struct Binning {
    lo: f32,
    scale: f32,
}

impl Binning {
    /// None when the centres do not spread along the axis.
    fn new(lo: f32, hi: f32) -> Option<Binning> {
        (hi > lo).then(|| Binning { lo, scale: BINS as f32 / (hi - lo) })
    }

    fn bin(&self, c: f32) -> usize {
        (((c - self.lo) * self.scale) as usize).min(BINS - 1)
    }
}

#[derive(Clone, Copy)]
struct Bin {
    bounds: Aabb,
    count: u32,
}

impl Bin {
    const EMPTY: Bin = Bin { bounds: Aabb::EMPTY, count: 0 };

    fn merge(self, o: Bin) -> Bin {
        Bin { bounds: self.bounds.grow(o.bounds), count: self.count + o.count }
    }

    /// A(bin) · N(bin), the SAH weight of one side.
    fn weight(self) -> f32 {
        self.bounds.half_area() * self.count as f32
    }
}

/// Centres in bins below `bin` along `axis` go to the first child.
#[derive(Clone, Copy)]
struct Split {
    axis: usize,
    bin: usize,
    binning: Binning,
    cost: f32,
}

impl Builder<'_> {
    /// Appends the subtree over `order` to `out`, depth first; `order`
    /// starts at `first` in the final triangle order.
    fn subtree(&self, order: &mut [u32], first: usize, depth: usize, out: &mut Vec<Node>) {
        let (bounds, centers) = self.extent(order);
        let n = order.len();
        let at = out.len();
        out.push(Node { bounds, index: first as u32, count: n as u32 });
        let Some(mid) = self.split(order, bounds, centers, depth) else { return };
        let (left, right) = order.split_at_mut(mid);
        let second = if n >= PARALLEL_MIN {
            let (l, r) = rayon::join(
                || self.detached(left, first, depth + 1),
                || self.detached(right, first + mid, depth + 1),
            );
            append_shifted(out, l);
            let second = out.len();
            append_shifted(out, r);
            second
        } else {
            self.subtree(left, first, depth + 1, out);
            let second = out.len();
            self.subtree(right, first + mid, depth + 1, out);
            second
        };
        out[at].index = second as u32;
        out[at].count = 0;
    }

    /// The subtree over `order` as a list of its own (child indices from 0).
    fn detached(&self, order: &mut [u32], first: usize, depth: usize) -> Vec<Node> {
        let mut nodes = Vec::with_capacity(order.len());
        self.subtree(order, first, depth, &mut nodes);
        nodes
    }

    /// Bounds of the triangles and of their centres.
    fn extent(&self, order: &[u32]) -> (Aabb, Aabb) {
        order.iter().fold((Aabb::EMPTY, Aabb::EMPTY), |(b, c), &i| {
            (b.grow(self.bounds[i as usize]), c.grow_point(self.centers[i as usize]))
        })
    }

    /// Partitions `order` for the node's children and returns the size of
    /// the first, or None for a leaf. SAH cost of a split:
    /// C_trav + (A_l·N_l + A_r·N_r) / A; of a leaf: N. Nodes too big for a
    /// leaf that the SAH cannot split split at the object median.
    fn split(&self, order: &mut [u32], bounds: Aabb, centers: Aabb, depth: usize) -> Option<usize> {
        let n = order.len();
        let sah = if depth < SAH_DEPTH && n > 1 { self.best_split(order, bounds, centers) } else { None };
        match sah {
            Some(s) if n > MAX_LEAF || s.cost < n as f32 => {
                Some(partition(order, |i| s.binning.bin(self.centers[i as usize][s.axis]) < s.bin))
            }
            _ if n > MAX_LEAF => Some(self.median(order, centers)),
            _ => None,
        }
    }

    /// The cheapest SAH split over the bins of the three axes; None when the
    /// centres all fall in one bin on every axis.
    fn best_split(&self, order: &[u32], bounds: Aabb, centers: Aabb) -> Option<Split> {
        let binnings: [Option<Binning>; 3] = std::array::from_fn(|a| Binning::new(centers.lo[a], centers.hi[a]));
        let bins = self.fill_bins(order, &binnings);
        let inv_area = 1.0 / bounds.half_area();
        (0..3)
            .filter_map(|axis| {
                let binning = binnings[axis]?;
                let (bin, weight) = best_on_axis(&bins[axis])?;
                Some(Split { axis, bin, binning, cost: TRAVERSAL_COST + weight * inv_area })
            })
            .min_by(|a, b| a.cost.total_cmp(&b.cost))
    }

    fn fill_bins(&self, order: &[u32], binnings: &[Option<Binning>; 3]) -> [[Bin; BINS]; 3] {
        let mut bins = [[Bin::EMPTY; BINS]; 3];
        for &i in order {
            let (bounds, center) = (self.bounds[i as usize], self.centers[i as usize]);
            for (axis, binning) in binnings.iter().enumerate() {
                if let Some(binning) = binning {
                    let bin = &mut bins[axis][binning.bin(center[axis])];
                    *bin = bin.merge(Bin { bounds, count: 1 });
                }
            }
        }
        bins
    }

    /// Splits at the object median of the centres along their widest axis,
    /// ties broken by index so that the halves are unique.
    fn median(&self, order: &mut [u32], centers: Aabb) -> usize {
        let e = centers.hi - centers.lo;
        let axis = if e.x >= e.y && e.x >= e.z { 0 } else if e.y >= e.z { 1 } else { 2 };
        let key = |i: &u32| self.centers[*i as usize][axis];
        let mid = order.len() / 2;
        order.select_nth_unstable_by(mid, |a, b| key(a).total_cmp(&key(b)).then(a.cmp(b)));
        mid
    }
}

/// The best boundary k (bins below k go left) of one axis: the least
/// A_l·N_l + A_r·N_r with both sides non-empty, and that sum.
fn best_on_axis(bins: &[Bin; BINS]) -> Option<(usize, f32)> {
    let mut right = [Bin::EMPTY; BINS];
    let mut acc = Bin::EMPTY;
    for k in (1..BINS).rev() {
        acc = acc.merge(bins[k]);
        right[k] = acc;
    }
    let mut left = Bin::EMPTY;
    let mut best: Option<(usize, f32)> = None;
    for k in 1..BINS {
        left = left.merge(bins[k - 1]);
        if left.count == 0 || right[k].count == 0 {
            continue;
        }
        let weight = left.weight() + right[k].weight();
        if best.is_none_or(|(_, w)| weight < w) {
            best = Some((k, weight));
        }
    }
    best
}

/// Moves the entries for which `left` holds to the front; returns how many.
fn partition(order: &mut [u32], left: impl Fn(u32) -> bool) -> usize {
    let (mut i, mut j) = (0, order.len());
    while i < j {
        if left(order[i]) {
            i += 1;
        } else {
            j -= 1;
            order.swap(i, j);
        }
    }
    i
}

/// Appends a detached subtree, moving its inner nodes' child indices to
/// where it lands.
fn append_shifted(out: &mut Vec<Node>, sub: Vec<Node>) {
    let base = out.len() as u32;
    out.extend(sub.into_iter().map(|n| if n.count == 0 { Node { index: n.index + base, ..n } } else { n }));
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Random triangles from a xorshift stream: corners within `size` of a
    /// point in the cube [0, 10]³.
    fn random_tris(n: usize, size: f32, seed: u64) -> Vec<[Vec3; 3]> {
        let mut s = seed;
        let mut r = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 40) as f32 / (1u64 << 24) as f32
        };
        let mut v = |scale: f32| Vec3::new(r(), r(), r()) * scale;
        (0..n)
            .map(|_| {
                let c = v(10.0);
                [c + v(size), c + v(size), c + v(size)]
            })
            .collect()
    }

    /// Checks every node's box holds its children or triangles, every
    /// triangle is in one leaf of at most MAX_LEAF, and returns the depth.
    fn check_node(o: &Occluders, at: usize, seen: &mut [u32]) -> usize {
        let node = o.nodes[at];
        let inside = |b: Aabb| b.lo.cmpge(node.bounds.lo).all() && b.hi.cmple(node.bounds.hi).all();
        if node.count > 0 {
            assert!(node.count as usize <= MAX_LEAF);
            for t in node.index..node.index + node.count {
                assert!(inside(Aabb::of(&o.tris[t as usize].v)));
                seen[t as usize] += 1;
            }
            return 0;
        }
        let (a, b) = (at + 1, node.index as usize);
        assert!(inside(o.nodes[a].bounds) && inside(o.nodes[b].bounds));
        1 + check_node(o, a, seen).max(check_node(o, b, seen))
    }

    #[test]
    fn tree_covers_every_triangle_once_in_small_leaves() {
        let tris = random_tris(50_000, 0.3, 7);
        let o = Occluders::build(tris, vec![0.0; 50_000]);
        assert_eq!(o.len(), 50_000);
        let mut seen = vec![0u32; o.len()];
        let depth = check_node(&o, 0, &mut seen);
        assert!(seen.iter().all(|&s| s == 1));
        assert!(depth < MAX_DEPTH, "depth {depth}");
    }

    #[test]
    fn coincident_triangles_split_at_the_median_within_the_depth_limit() {
        let one = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let o = Occluders::build(vec![one; 10_000], vec![0.5; 10_000]);
        let mut seen = vec![0u32; o.len()];
        let depth = check_node(&o, 0, &mut seen);
        assert!(seen.iter().all(|&s| s == 1));
        assert!(depth <= 12, "depth {depth}");
    }

    #[test]
    fn never_blocking_triangles_are_dropped() {
        let good = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let collinear = [Vec3::ZERO, Vec3::splat(1.0), Vec3::splat(2.0)];
        let point = [Vec3::ONE; 3];
        let infinite = [Vec3::ZERO, Vec3::X, Vec3::new(0.0, f32::INFINITY, 0.0)];
        let tris = vec![good, collinear, point, infinite, good, good, good];
        let o = Occluders::build(tris, vec![0.0, 0.0, 0.0, 0.0, 1.0, 2.0, f32::NAN]);
        assert_eq!(o.len(), 2, "only the opaque and the NaN (as opaque) triangle are kept");
        assert!(o.tris.iter().all(|t| t.transmittance == 0.0));
        assert!(Occluders::build(Vec::new(), Vec::new()).is_empty());
    }

    #[test]
    fn sah_prefers_the_gap_between_two_clusters() {
        let mut tris = random_tris(64, 0.1, 3);
        tris.extend(random_tris(64, 0.1, 4).iter().map(|t| t.map(|v| v + Vec3::X * 100.0)));
        let o = Occluders::build(tris, vec![0.0; 128]);
        let (a, b) = (o.nodes[1].bounds, o.nodes[o.nodes[0].index as usize].bounds);
        assert!(a.hi.x < 50.0 && b.lo.x > 50.0 || b.hi.x < 50.0 && a.lo.x > 50.0);
    }
}
