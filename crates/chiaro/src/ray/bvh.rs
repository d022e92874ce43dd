//! BVH build: a binary tree over the triangles, split by the surface area
//! heuristic evaluated on bins of the triangle box centres (Wald 2007, "On
//! fast Construction of SAH-based Bounding Volume Hierarchies"), stored
//! flattened depth first. Halves of large nodes are built in parallel and
//! joined in a fixed order, so the tree is the same for any thread count.

use glam::{DVec3, Vec3, Vec3A};
use rayon::prelude::*;

/// Most triangles in one leaf.
const MAX_LEAF: usize = 4;
/// Nodes are shallower than this: the traversal stack holds this many entries.
pub(super) const MAX_DEPTH: usize = 64;
/// From this depth on, nodes split at the object median, which halves them:
/// a leaf is then at most SAH_DEPTH + log2(2³² / MAX_LEAF) = 62 deep.
const SAH_DEPTH: usize = 32;
/// Bins per axis for the SAH: at most this many, and at most one per
/// triangle (more would cost more than they find).
const BINS: usize = 16;
/// The cost of visiting a node, relative to testing one triangle.
const TRAVERSAL_COST: f32 = 1.0;
/// Nodes of at least this many triangles build their two halves in parallel.
const PARALLEL_MIN: usize = 64 * 1024;

/// An axis-aligned box (SIMD lanes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Aabb {
    pub lo: Vec3A,
    pub hi: Vec3A,
}

impl Aabb {
    const EMPTY: Aabb = Aabb { lo: Vec3A::INFINITY, hi: Vec3A::NEG_INFINITY };

    fn of(v: &[Vec3; 3]) -> Aabb {
        let [a, b, c] = v.map(Vec3A::from);
        Aabb { lo: a.min(b).min(c), hi: a.max(b).max(c) }
    }

    fn grow(self, o: Aabb) -> Aabb {
        Aabb { lo: self.lo.min(o.lo), hi: self.hi.max(o.hi) }
    }

    fn grow_point(self, p: Vec3A) -> Aabb {
        Aabb { lo: self.lo.min(p), hi: self.hi.max(p) }
    }

    /// Half the surface area: xy + yz + zx of the extent (0 when empty).
    fn half_area(self) -> f32 {
        let e = (self.hi - self.lo).max(Vec3A::ZERO);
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
    /// The most bytes building the BVH of `triangles` triangles takes: the
    /// input corners and transmittances, the triangles in leaf order, and
    /// at most one node per triangle.
    pub fn bytes_for(triangles: usize) -> u64 {
        crate::memory::bytes_of::<([Vec3; 3], f32)>(triangles) + crate::memory::bytes_of::<(Tri, Node)>(triangles)
    }

    /// `tris`: world-space triangles; `transmittance[t]` = 1 − K of the
    /// triangle's material (0 for opaque), clamped to [0, 1], NaN as 0.
    /// Triangles that can never block are dropped: zero area, a corner not
    /// finite, or transmittance 1. Panics when the lengths differ.
    pub fn build(tris: Vec<[Vec3; 3]>, transmittance: Vec<f32>) -> Occluders {
        assert_eq!(tris.len(), transmittance.len(), "Occluders::build: one transmittance per triangle");
        let mut prims: Vec<Prim> = (0..tris.len())
            .into_par_iter()
            .filter(|&i| blocking(&tris[i], transmittance[i]).is_some())
            .map(|i| Prim { bounds: Aabb::of(&tris[i]), index: i as u32 })
            .collect();
        if prims.is_empty() {
            return Occluders::default();
        }
        let mut nodes = Vec::with_capacity(2 * prims.len() - 1);
        let root = extent(&prims);
        Builder::new().subtree(&mut prims, root, 0, 0, &mut nodes);
        let tris = prims.par_iter().filter_map(|p| blocking(&tris[p.index as usize], transmittance[p.index as usize])).collect();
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
fn blocking(v: &[Vec3; 3], transmittance: f32) -> Option<Tri> {
    let transmittance = if transmittance >= 0.0 { transmittance.min(1.0) } else { 0.0 };
    let [a, b, c] = v.map(|p| p.as_dvec3());
    let finite = v.iter().all(|p| p.is_finite());
    let keep = transmittance < 1.0 && finite && (b - a).cross(c - a) != DVec3::ZERO;
    keep.then_some(Tri { v: *v, transmittance })
}

/// A triangle during the build: its box and its index in the input. The
/// build reorders these records themselves, so each pass reads memory in
/// order.
#[derive(Clone, Copy)]
struct Prim {
    bounds: Aabb,
    index: u32,
}

impl Prim {
    /// Twice the box centre: only the order of centres matters.
    fn center(&self) -> Vec3A {
        self.bounds.lo + self.bounds.hi
    }
}

/// Bin k of axis a holds the centres c with ⌊(c_a − lo_a) · scale_a⌋ = k
/// (up to the rounding in `bins`), scale = count / extent (0 where the
/// extent is 0: one bin; the last bin also takes c = hi).
#[derive(Clone, Copy)]
struct Binning {
    lo: Vec3A,
    scale: Vec3A,
    count: usize,
}

impl Binning {
    fn new(centers: Aabb, count: usize) -> Binning {
        let extent = centers.hi - centers.lo;
        let scale = Vec3A::select(extent.cmpgt(Vec3A::ZERO), count as f32 / extent, Vec3A::ZERO);
        Binning { lo: centers.lo, scale, count }
    }

    /// The bin on each axis, in SIMD lanes up to the last step: with
    /// x = (c − lo) · scale clamped to [0, count − 1], the bin is x − ½
    /// rounded to nearest, read from the low mantissa bits of
    /// (x − ½) + 1.5·2²³ (⌊x⌋ but at exact integers, where it may be one
    /// less: any fixed monotone map will do).
    fn bins(&self, c: Vec3A) -> [usize; 3] {
        const ROUND: f32 = 12_582_912.0;
        let x = ((c - self.lo) * self.scale).clamp(Vec3A::ZERO, Vec3A::splat((self.count - 1) as f32));
        ((x - 0.5) + ROUND).to_array().map(|r| (r.to_bits() - ROUND.to_bits()) as usize)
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
    binning: Binning,
    axis: usize,
    bin: usize,
    cost: f32,
}

/// The triangles' bounds and their centres' bounds, of a node.
type Extent = (Aabb, Aabb);

/// The build of one subtree, with its own bins (each node uses the first
/// min(N, BINS) of each axis).
struct Builder {
    bins: [[Bin; BINS]; 3],
}

impl Builder {
    fn new() -> Builder {
        Builder { bins: [[Bin::EMPTY; BINS]; 3] }
    }

    /// Appends the subtree over `prims`, of extent `ext`, to `out`, depth
    /// first; `prims` starts at `first` in the final triangle order.
    fn subtree(&mut self, prims: &mut [Prim], ext: Extent, first: usize, depth: usize, out: &mut Vec<Node>) {
        let n = prims.len();
        let at = out.len();
        out.push(Node { bounds: ext.0, index: first as u32, count: n as u32 });
        let Some((mid, [left_ext, right_ext])) = self.split(prims, ext, depth) else { return };
        let (left, right) = prims.split_at_mut(mid);
        let second = if n >= PARALLEL_MIN {
            let (l, r) = rayon::join(|| detached(left, left_ext, first, depth + 1), || detached(right, right_ext, first + mid, depth + 1));
            append_shifted(out, l);
            let second = out.len();
            append_shifted(out, r);
            second
        } else {
            self.subtree(left, left_ext, first, depth + 1, out);
            let second = out.len();
            self.subtree(right, right_ext, first + mid, depth + 1, out);
            second
        };
        out[at].index = second as u32;
        out[at].count = 0;
    }

    /// Partitions `prims` for the node's children and returns the size of
    /// the first and the children's extents, or None for a leaf. SAH cost of
    /// a split: C_trav + (A_l·N_l + A_r·N_r) / A; of a leaf: N. Nodes too big
    /// for a leaf that the SAH cannot split split at the object median.
    fn split(&mut self, prims: &mut [Prim], ext: Extent, depth: usize) -> Option<(usize, [Extent; 2])> {
        let n = prims.len();
        let sah = if depth < SAH_DEPTH && n > 1 { self.best_split(prims, ext) } else { None };
        match sah {
            Some(s) if n > MAX_LEAF || s.cost < n as f32 => {
                let bins = &self.bins[s.axis][..s.binning.count];
                let side = |range: &[Bin]| range.iter().fold(Aabb::EMPTY, |b, bin| b.grow(bin.bounds));
                let bounds = [side(&bins[..s.bin]), side(&bins[s.bin..])];
                let (mid, centers) = partition(prims, |c| s.binning.bins(c)[s.axis] < s.bin);
                Some((mid, [(bounds[0], centers[0]), (bounds[1], centers[1])]))
            }
            _ if n > MAX_LEAF => {
                let mid = median(prims, ext.1);
                Some((mid, [extent(&prims[..mid]), extent(&prims[mid..])]))
            }
            _ => None,
        }
    }

    /// The cheapest SAH split over the bins of the three axes; None when
    /// the centres all fall in one bin on every axis.
    fn best_split(&mut self, prims: &[Prim], ext: Extent) -> Option<Split> {
        let count = prims.len().min(BINS);
        let binning = Binning::new(ext.1, count);
        self.fill_bins(prims, binning);
        let inv_area = 1.0 / ext.0.half_area();
        (0..3)
            .filter_map(|axis| {
                let (bin, weight) = best_on_axis(&self.bins[axis][..count])?;
                Some(Split { binning, axis, bin, cost: TRAVERSAL_COST + weight * inv_area })
            })
            .min_by(|a, b| a.cost.total_cmp(&b.cost))
    }

    fn fill_bins(&mut self, prims: &[Prim], binning: Binning) {
        for axis in &mut self.bins {
            axis[..binning.count].fill(Bin::EMPTY);
        }
        for p in prims {
            for (axis, k) in binning.bins(p.center()).into_iter().enumerate() {
                self.bins[axis][k] = self.bins[axis][k].merge(Bin { bounds: p.bounds, count: 1 });
            }
        }
    }
}

/// The subtree over `prims` as a list of its own (child indices from 0).
fn detached(prims: &mut [Prim], ext: Extent, first: usize, depth: usize) -> Vec<Node> {
    let mut nodes = Vec::with_capacity(2 * prims.len() - 1);
    Builder::new().subtree(prims, ext, first, depth, &mut nodes);
    nodes
}

fn extent(prims: &[Prim]) -> Extent {
    prims.iter().fold((Aabb::EMPTY, Aabb::EMPTY), |(b, c), p| (b.grow(p.bounds), c.grow_point(p.center())))
}

/// Splits at the object median of the centres along their widest axis,
/// ties broken by input index so that the halves are unique.
fn median(prims: &mut [Prim], centers: Aabb) -> usize {
    let e = centers.hi - centers.lo;
    let axis = if e.x >= e.y && e.x >= e.z {
        0
    } else if e.y >= e.z {
        1
    } else {
        2
    };
    let mid = prims.len() / 2;
    prims.select_nth_unstable_by(mid, |a, b| a.center()[axis].total_cmp(&b.center()[axis]).then(a.index.cmp(&b.index)));
    mid
}

/// The best boundary k (bins below k go left) of one axis: the least
/// A_l·N_l + A_r·N_r with both sides non-empty, and that sum.
fn best_on_axis(bins: &[Bin]) -> Option<(usize, f32)> {
    let (mut right_weight, mut right_count) = ([0.0f32; BINS], [0u32; BINS]);
    let mut acc = Bin::EMPTY;
    for k in (1..bins.len()).rev() {
        acc = acc.merge(bins[k]);
        (right_weight[k], right_count[k]) = (acc.weight(), acc.count);
    }
    let mut left = Bin::EMPTY;
    let mut best: Option<(usize, f32)> = None;
    for k in 1..bins.len() {
        left = left.merge(bins[k - 1]);
        if left.count == 0 || right_count[k] == 0 {
            continue;
        }
        let weight = left.weight() + right_weight[k];
        if best.is_none_or(|(_, w)| weight < w) {
            best = Some((k, weight));
        }
    }
    best
}

/// Moves the triangles whose centre `left` accepts to the front; returns
/// how many, and the bounds of the centres of each part.
fn partition(prims: &mut [Prim], left: impl Fn(Vec3A) -> bool) -> (usize, [Aabb; 2]) {
    let mut centers = [Aabb::EMPTY; 2];
    let (mut i, mut j) = (0, prims.len());
    while i < j {
        let c = prims[i].center();
        if left(c) {
            centers[0] = centers[0].grow_point(c);
            i += 1;
        } else {
            centers[1] = centers[1].grow_point(c);
            j -= 1;
            prims.swap(i, j);
        }
    }
    (i, centers)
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
