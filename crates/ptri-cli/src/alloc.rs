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

/// Sets the allocator up for builds: freed memory is kept for reuse instead of being purged back
/// to the OS after 10 ms and faulted in again (and, with transparent huge pages, zeroed again 2 MiB
/// at a time) by the next allocation. A build frees and reallocates list runs, chunks and vectors
/// all the time; the measured cost of the purges was 1,198 huge-page faults in an OnSphere 512K
/// build without history, against 302 with purging off. The memory is still freed for reuse in
/// the process and given back at exit.
pub fn configure() {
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
