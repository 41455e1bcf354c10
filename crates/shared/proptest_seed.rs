//! The property tests' configuration: a fixed seed unless `PROPTEST_RNG_SEED` names another, so a
//! failure on a clean clone replays from the seed it prints (`PROPTEST_RNG_SEED=<seed> cargo test
//! <name>`); failures are also saved beside the test (`*.proptest-regressions`) and replayed first.
//! Included by path (`#[path]`) from each crate's property tests.

use proptest::test_runner::{Config, RngSeed};

/// The seed used when `PROPTEST_RNG_SEED` is not set.
pub const DEFAULT_SEED: u64 = 20_261_217;

/// `cases` cases from the fixed (or the environment's) seed. Called inside the test, so the line
/// it prints is shown with a failure (cargo keeps a passing test's output to itself).
pub fn seeded(cases: u32) -> Config {
    let mut c = Config::with_cases(cases);
    let seed = std::env::var("PROPTEST_RNG_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(DEFAULT_SEED);
    c.rng_seed = RngSeed::Fixed(seed);
    eprintln!("proptest seed {seed} (replay: PROPTEST_RNG_SEED={seed}; another: set it)");
    c
}
