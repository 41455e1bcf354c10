//! The internal (Morton) numbering.

/// The bucketed sort gives the order of a plain sort of `(key, index)` pairs.
#[test]
fn morton_order_is_the_sorted_order() {
    for (n, seed) in [(1, 1), (7, 2), (1000, 3), (100_000, 4)] {
        let mut pts = crate::Distribution::InBall.points(n, seed);
        pts.extend_from_within(..n / 3); // duplicates: equal keys, ties by index
        let lo = [-1.0f64; 3];
        let _ = lo;
        let fast = super::morton_order(&pts);
        // the old way
        let mut lo = [f64::MAX; 3];
        let mut hi = [f64::MIN; 3];
        for p in &pts {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let scale: [f64; 3] = std::array::from_fn(|k| if hi[k] > lo[k] { 2_097_151.0 / (hi[k] - lo[k]) } else { 0.0 });
        let q = |p: &crate::Point, k: usize| (((p[k] - lo[k]) * scale[k]).clamp(0.0, 2_097_151.0)) as u64;
        let mut keyed: Vec<(u64, u32)> = pts
            .iter()
            .enumerate()
            .map(|(i, p)| {
                (super::spread(q(p, 0)) | super::spread(q(p, 1)) << 1 | super::spread(q(p, 2)) << 2, i as u32)
            })
            .collect();
        keyed.sort_unstable();
        assert_eq!(fast, keyed.into_iter().map(|(_, i)| i).collect::<Vec<_>>(), "n = {n}");
    }
}

/// One grammar for the history option, the one every edge passes through.
#[test]
fn the_history_grammar() {
    use crate::Retention;
    assert_eq!("full".parse::<Retention>(), Ok(Retention::FULL));
    assert_eq!("none".parse::<Retention>(), Ok(Retention::None));
    assert_eq!("every:16".parse::<Retention>(), Retention::every(16));
    for bad in [
        "every:0",
        "every:+5",
        "every:05",
        "every:",
        "every:x",
        "every:-1",
        "every: 5",
        "every:99999999999999999999999",
        "Full",
        "",
    ] {
        let e = bad.parse::<Retention>().unwrap_err();
        assert!(e.to_string().contains(&format!("history '{bad}'")), "{bad}: {e}");
        assert!(e.word, "{bad}: a word the option does not take");
    }
    assert!(Retention::every(0).is_err());
}
