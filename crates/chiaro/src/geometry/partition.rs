//! A parallel radix partition of n keyed items into hash buckets, for the
//! welds: the input is cut into parts of `PART_ITEMS`, each part (in
//! parallel) counts its items per bucket and places them by a counting
//! sort; bucket b is then part 0's run of b, part 1's, …: every bucket
//! holds its items in input order, without one serial pass over all n.

use rayon::prelude::*;

/// Items per part: a part's keys and buckets stay in cache while it is placed.
const PART_ITEMS: usize = 1 << 16;

/// Items partitioned into `1 << bits` buckets by the top bits of their hash.
pub(crate) struct Partition<K> {
    bits: u32,
    parts: Vec<Part<K>>,
}

/// One part: its items (key, index) grouped by bucket; bucket b is
/// `entries[offsets[b]..offsets[b + 1]]`.
struct Part<K> {
    offsets: Vec<u32>,
    entries: Vec<(K, u32)>,
}

/// Items 0..n with keys `key(i)`, in about n / `bucket_size` buckets (at
/// most `1 << max_bits`) by the top bits of `hash(key)`.
pub(crate) fn partition<K, F, H>(n: usize, bucket_size: usize, max_bits: u32, key: F, hash: H) -> Partition<K>
where
    K: Copy + Default + Send + Sync,
    F: Fn(usize) -> K + Sync,
    H: Fn(&K) -> u64 + Sync,
{
    let bits = (n / bucket_size.max(1)).max(1).next_power_of_two().trailing_zeros().min(max_bits);
    let bucket_of = |k: &K| hash(k).checked_shr(64 - bits).unwrap_or(0) as usize;
    let starts: Vec<usize> = (0..n).step_by(PART_ITEMS).collect();
    let parts = starts
        .into_par_iter()
        .map(|start| {
            let end = (start + PART_ITEMS).min(n);
            let keyed: Vec<(K, u32)> = (start..end)
                .map(|i| {
                    let k = key(i);
                    (k, bucket_of(&k) as u32)
                })
                .collect();
            let mut offsets = vec![0u32; (1 << bits) + 1];
            for &(_, b) in &keyed {
                offsets[b as usize + 1] += 1;
            }
            for b in 1..offsets.len() {
                offsets[b] += offsets[b - 1];
            }
            let mut cursor = offsets.clone();
            let mut entries = vec![(K::default(), 0u32); keyed.len()];
            for (i, &(k, b)) in (start..end).zip(&keyed) {
                let slot = &mut cursor[b as usize];
                entries[*slot as usize] = (k, i as u32);
                *slot += 1;
            }
            Part { offsets, entries }
        })
        .collect();
    Partition { bits, parts }
}

impl<K: Sync> Partition<K> {
    /// Bucket count.
    pub fn buckets(&self) -> usize {
        1 << self.bits
    }

    /// Bucket b's items (key, index), in input order.
    pub fn bucket(&self, b: usize) -> impl Iterator<Item = &(K, u32)> + '_ {
        self.parts.iter().flat_map(move |p| &p.entries[p.offsets[b] as usize..p.offsets[b + 1] as usize])
    }

    /// Bucket b's item count.
    pub fn bucket_len(&self, b: usize) -> usize {
        self.parts.iter().map(|p| (p.offsets[b + 1] - p.offsets[b]) as usize).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_item_is_in_the_bucket_of_its_hash_once_and_in_input_order() {
        let n = 3 * PART_ITEMS + 17;
        let key = |i: usize| (i as u64 * 2_654_435_761) % 1000;
        let hash = |k: &u64| k.wrapping_mul(0x9e37_79b9_7f4a_7c15);
        let p = partition(n, 64, 6, key, hash);
        assert_eq!(p.buckets(), 64);
        let mut seen = vec![false; n];
        for b in 0..p.buckets() {
            let items: Vec<_> = p.bucket(b).collect();
            assert_eq!(items.len(), p.bucket_len(b));
            assert!(items.windows(2).all(|w| w[0].1 < w[1].1), "bucket {b} is not in input order");
            for &&(k, i) in &items {
                assert_eq!(k, key(i as usize));
                assert_eq!((hash(&k) >> 58) as usize, b);
                assert!(!std::mem::replace(&mut seen[i as usize], true));
            }
        }
        assert!(seen.iter().all(|&s| s));
    }

    #[test]
    fn a_few_items_make_one_bucket() {
        let p = partition(5, 4096, 10, |i| i as u32, |&k| u64::from(k));
        assert_eq!(p.buckets(), 1);
        assert_eq!(p.bucket(0).map(|e| e.1).collect::<Vec<_>>(), vec![0, 1, 2, 3, 4]);
        let empty = partition(0, 4096, 10, |i| i as u32, |&k| u64::from(k));
        assert_eq!(empty.bucket(0).count(), 0);
    }
}
