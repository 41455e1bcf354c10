//! A wall clock where the platform has one, for the build times every crate reports.
//! `std::time::Instant` panics on wasm32-unknown-unknown; there the clock reads 0 and the
//! JavaScript caller times the build.

/// A started clock.
#[derive(Clone, Copy, Debug)]
pub struct Clock(#[cfg(not(all(target_arch = "wasm32", target_os = "unknown")))] std::time::Instant);

impl Clock {
    /// Starts a clock.
    #[must_use]
    pub fn now() -> Clock {
        #[cfg(not(all(target_arch = "wasm32", target_os = "unknown")))]
        return Clock(std::time::Instant::now());
        #[cfg(all(target_arch = "wasm32", target_os = "unknown"))]
        return Clock();
    }

    /// Milliseconds since it started (0 where there is no clock).
    #[must_use]
    pub fn ms(self) -> f64 {
        #[cfg(not(all(target_arch = "wasm32", target_os = "unknown")))]
        return self.0.elapsed().as_secs_f64() * 1e3;
        #[cfg(all(target_arch = "wasm32", target_os = "unknown"))]
        return 0.0;
    }
}
