//! Exact scaling by powers of two, shared by the hull (coordinates) and the terrain (heights):
//! multiplying by `2^k` rounds nothing unless the result overflows or goes subnormal, and the exact
//! predicates' signs, and every choice made from compared magnitudes, are invariant under it.

/// `e` with `m = f 2^e`, `f` in `[1, 2)`, for a positive finite `m` (subnormals included).
#[must_use]
pub fn exponent(m: f64) -> i32 {
    let bits = m.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 {
        // no implicit bit: the exponent from the leading zeros of the fraction
        -1022 - ((bits & ((1 << 52) - 1)).leading_zeros() as i32 - 12) - 1
    } else {
        biased - 1023
    }
}

/// The `k` that puts the largest magnitude `m` (≥ 0) in `[1, 2)` when it lies outside
/// `[2^-safe, 2^safe]`, else 0 (no scaling).
#[must_use]
pub fn exponent_to_fit(m: f64, safe: i32) -> i32 {
    if m == 0.0 || (scale(1.0, -safe)..=scale(1.0, safe)).contains(&m) { 0 } else { -exponent(m) }
}

/// [`exponent_to_fit`] for a set whose smallest nonzero magnitude is `lo` and largest `hi`,
/// limited so that scaling by `2^k` is exact for every value of the set: nothing goes subnormal
/// that was normal (or loses bits that it had), nothing overflows.
#[must_use]
pub fn exact_exponent_to_fit(lo: f64, hi: f64, safe: i32) -> i32 {
    let k = exponent_to_fit(hi, safe);
    if k < 0 && lo.is_finite() && lo > 0.0 {
        // the smallest stays at or above 2^-1022 (a subnormal one: not scaled down at all)
        k.max((-1022 - exponent(lo)).min(0))
    } else {
        k
    }
}

/// `x * 2^k`, exactly when the result is normal (in two steps where `2^k` itself is not a double).
#[inline]
#[must_use]
pub fn scale(x: f64, k: i32) -> f64 {
    let pow = |k: i32| f64::from_bits(((1023 + k) as u64) << 52);
    if k == 0 {
        x
    } else if (-1022..=1023).contains(&k) {
        x * pow(k)
    } else {
        let h = k / 2;
        x * pow(h) * pow(k - h)
    }
}

#[cfg(test)]
mod test {
    #[test]
    fn exponents_and_scales_are_exact() {
        for (m, e) in [(1.0, 0), (1.5, 0), (2.0, 1), (0.75, -1), (f64::MAX, 1023), (f64::MIN_POSITIVE, -1022)] {
            assert_eq!(super::exponent(m), e, "{m}");
        }
        assert_eq!(super::exponent(f64::from_bits(1)), -1074);
        assert_eq!(super::scale(f64::from_bits(1), 1074), 1.0);
        assert_eq!(super::exponent_to_fit(2f64.powi(500), 100), -500);
        assert_eq!(super::exponent_to_fit(7.0, 100), 0);
        // 1e300 beside 1e-300: down only as far as 1e-300 stays normal
        let k = super::exact_exponent_to_fit(1e-300, 1e300, 100);
        assert_eq!(k, -1022 - super::exponent(1e-300));
        assert_eq!(super::scale(super::scale(1e-300, k), -k), 1e-300);
        assert_eq!(super::exact_exponent_to_fit(f64::from_bits(1), 1e300, 100), 0);
        assert_eq!(super::exact_exponent_to_fit(f64::from_bits(1), 1e-300, 100), 1 + 996);
    }
}
