//! Z-order (Morton) codes: bit spreading in two and three dimensions, and a point set's order,
//! so that points near each other in space get ids near each other (the persistent maps then
//! copy fewer nodes per version and walk warmer caches).

/// Spreads the low 16 bits of `x` to the even bits.
#[inline]
#[must_use]
pub fn spread2(x: u32) -> u32 {
    let mut x = x & 0xffff;
    x = (x | x << 8) & 0x00ff_00ff;
    x = (x | x << 4) & 0x0f0f_0f0f;
    x = (x | x << 2) & 0x3333_3333;
    (x | x << 1) & 0x5555_5555
}

/// The inverse of [`spread2`]: the even bits of `x`, packed.
#[inline]
#[must_use]
pub fn compact2(x: u32) -> u32 {
    let mut x = x & 0x5555_5555;
    x = (x | x >> 1) & 0x3333_3333;
    x = (x | x >> 2) & 0x0f0f_0f0f;
    x = (x | x >> 4) & 0x00ff_00ff;
    (x | x >> 8) & 0xffff
}

/// The 2D key of `(u, v)`, 16 bits each: `u` on the even bits, `v` on the odd ones.
#[inline]
#[must_use]
pub fn key2(u: u32, v: u32) -> u32 {
    spread2(u) | spread2(v) << 1
}

/// Spreads the low 21 bits of `x` to every third bit.
#[inline]
#[must_use]
pub fn spread3(x: u64) -> u64 {
    let mut x = x & 0x1f_ffff;
    x = (x | x << 32) & 0x1f_0000_0000_ffff;
    x = (x | x << 16) & 0x1f_0000_ff00_00ff;
    x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
    x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
    (x | x << 2) & 0x1249_2492_4924_9249
}

/// Input indices in Morton order of the points' bounding box (21 bits per axis; ties by index).
/// A counting sort on the keys' top bits (buckets of about two points), then a sort of each
/// bucket: the same order as sorting all `(key, index)` pairs, in about half the time.
#[must_use]
pub fn order3(pts: &[[f64; 3]]) -> Vec<u32> {
    let mut lo = [f64::MAX; 3];
    let mut hi = [f64::MIN; 3];
    for p in pts {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let scale: [f64; 3] = std::array::from_fn(|k| if hi[k] > lo[k] { 2_097_151.0 / (hi[k] - lo[k]) } else { 0.0 });
    let q = |p: &[f64; 3], k: usize| (((p[k] - lo[k]) * scale[k]).clamp(0.0, 2_097_151.0)) as u64;
    let keys: Vec<u64> = pts.iter().map(|p| spread3(q(p, 0)) | spread3(q(p, 1)) << 1 | spread3(q(p, 2)) << 2).collect();
    // the top `bits` of the 63-bit keys pick the bucket
    let bits = (usize::BITS - pts.len().leading_zeros()).saturating_sub(1).clamp(1, 22);
    let shift = 63 - bits;
    let mut start = vec![0u32; (1usize << bits) + 1];
    for &k in &keys {
        start[(k >> shift) as usize + 1] += 1;
    }
    for c in 0..1usize << bits {
        start[c + 1] += start[c];
    }
    let mut keyed = vec![(0u64, 0u32); pts.len()];
    let mut at = start.clone();
    for (i, &k) in keys.iter().enumerate() {
        let b = &mut at[(k >> shift) as usize];
        keyed[*b as usize] = (k, i as u32);
        *b += 1;
    }
    for w in start.windows(2) {
        let bucket = &mut keyed[w[0] as usize..w[1] as usize];
        if bucket.len() > 1 {
            bucket.sort_unstable();
        }
    }
    keyed.into_iter().map(|(_, i)| i).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_2d_key_round_trips() {
        for (u, v) in [(0, 0), (1, 0), (0, 1), (65535, 65535), (12345, 54321), (40000, 7)] {
            let k = key2(u, v);
            assert_eq!((compact2(k), compact2(k >> 1)), (u, v));
        }
        assert_eq!(key2(3, 0), 0b0101);
        assert_eq!(key2(0, 3), 0b1010);
    }

    /// The bucketed sort gives the order of a plain sort of `(key, index)` pairs.
    #[test]
    fn morton_order_is_the_sorted_order() {
        for (n, seed) in [(1, 1), (7, 2), (1000, 3), (100_000, 4)] {
            let mut rng = crate::SplitMix64::new(seed);
            let mut pts: Vec<[f64; 3]> = (0..n).map(|_| std::array::from_fn(|_| rng.signed_unit())).collect();
            pts.extend_from_within(..n / 3); // duplicates: equal keys, ties by index
            let fast = super::order3(&pts);
            // the old way
            let mut lo = [f64::MAX; 3];
            let mut hi = [f64::MIN; 3];
            for p in &pts {
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
            let scale: [f64; 3] =
                std::array::from_fn(|k| if hi[k] > lo[k] { 2_097_151.0 / (hi[k] - lo[k]) } else { 0.0 });
            let q = |p: &[f64; 3], k: usize| (((p[k] - lo[k]) * scale[k]).clamp(0.0, 2_097_151.0)) as u64;
            let mut keyed: Vec<(u64, u32)> = pts
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    (super::spread3(q(p, 0)) | super::spread3(q(p, 1)) << 1 | super::spread3(q(p, 2)) << 2, i as u32)
                })
                .collect();
            keyed.sort_unstable();
            assert_eq!(fast, keyed.into_iter().map(|(_, i)| i).collect::<Vec<_>>(), "n = {n}");
        }
    }
}
