//! The CLI's global allocator: mimalloc, with a byte counter that costs one relaxed load per call
//! unless a measurement is running (`--stats` turns it on for the build).
#![allow(unsafe_code)]

use mimalloc::MiMalloc;
use std::alloc::{GlobalAlloc, Layout};
use std::sync::atomic::{AtomicBool, AtomicI64, Ordering};

pub struct Counting;

// mimalloc's options (`mi_option_e` in its mimalloc.h, the same index in v2 and v3; the -sys crate
// names only some of them)
const MI_OPTION_PURGE_DELAY: i32 = 15;
unsafe extern "C" {
    fn mi_option_set(option: i32, value: std::ffi::c_long);
}

/// Sets the allocator up for builds, in code rather than by environment variables:
/// - **No transparent huge pages.** On these VMs a huge-page fault zeroes 2 MiB at a time and
///   costs far more than the 4 KiB faults it replaces: an OnSphere 512K build with full history
///   took 5.4-5.8 s with THP and 3.6-3.7 s without, a fuji.png terrain build 2.0 s against
///   1.2 s (same runs). mimalloc is built with `no_thp` (no `madvise(MADV_HUGEPAGE)`), and the
///   process opts out of THP (`PR_SET_THP_DISABLE`) where the system default is `always`.
/// - **No purging.** Freed memory is kept for reuse instead of being given back to the OS after
///   10 ms and faulted in again by the next allocation (1,161-1,849 faults in an OnSphere 512K
///   build without history, against ~275 with purging off). It is still reused in the process
///   and given back at exit.
pub fn configure() {
    #[cfg(target_os = "linux")]
    // SAFETY: prctl with an integer option and integer arguments touches no memory of ours
    unsafe {
        libc::prctl(libc::PR_SET_THP_DISABLE, 1, 0, 0, 0);
    }
    // SAFETY: a plain option setter of the linked allocator, called before any thread starts
    unsafe { mi_option_set(MI_OPTION_PURGE_DELAY, -1) };
}

static ON: AtomicBool = AtomicBool::new(false);
static NET: AtomicI64 = AtomicI64::new(0);

// SAFETY: every call is forwarded unchanged to mimalloc; the counter does not touch memory.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if ON.load(Ordering::Relaxed) {
            NET.fetch_add(layout.size() as i64, Ordering::Relaxed);
        }
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { MiMalloc.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        if ON.load(Ordering::Relaxed) {
            NET.fetch_sub(layout.size() as i64, Ordering::Relaxed);
        }
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { MiMalloc.dealloc(ptr, layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if ON.load(Ordering::Relaxed) {
            NET.fetch_add(layout.size() as i64, Ordering::Relaxed);
        }
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { MiMalloc.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if ON.load(Ordering::Relaxed) {
            NET.fetch_add(new_size as i64 - layout.size() as i64, Ordering::Relaxed);
        }
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { MiMalloc.realloc(ptr, layout, new_size) }
    }
}

/// Runs `f` and returns the bytes it allocated and did not free (what it retains), when `count`.
pub fn retained<R>(count: bool, f: impl FnOnce() -> R) -> (R, i64) {
    if !count {
        return (f(), 0);
    }
    let before = NET.load(Ordering::Relaxed);
    ON.store(true, Ordering::Relaxed);
    let r = f();
    ON.store(false, Ordering::Relaxed);
    (r, NET.load(Ordering::Relaxed) - before)
}
