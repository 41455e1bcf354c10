//! The module's allocator: dlmalloc over a memory source that grows the WebAssembly memory in large
//! steps, with a byte counter so a history can report what its build retained (`memoryBytes`).
//!
//! Why: each `memory.grow` costs about 0.3 ms in V8, and the standard library's allocator grows the
//! memory 64 KiB at a time, so a build that needs 500 MB spent seconds growing it. Growing by
//! `max(request, min(size / 2, 256 MiB), 16 MiB)` makes that a few dozen calls. The single-threaded
//! build needs no lock; the threaded one (`+atomics`) takes a spin lock around each call (a wait
//! would trap on a browser's main thread, and a call holds it for well under a microsecond).
#![allow(unsafe_code)]

use std::sync::atomic::{AtomicI64, Ordering};

static NET: AtomicI64 = AtomicI64::new(0);

/// Bytes currently allocated.
pub fn net() -> i64 {
    NET.load(Ordering::Relaxed)
}

#[cfg(target_arch = "wasm32")]
mod imp {
    use super::{NET, Ordering};
    use core::arch::wasm32::{memory_grow, memory_size};
    use dlmalloc::{Allocator, Dlmalloc};
    use std::alloc::{GlobalAlloc, Layout};

    const PAGE: usize = 65536;

    /// Memory from `memory.grow`, in large steps.
    pub struct Grow;

    // SAFETY: regions come from memory.grow, which hands out fresh, zeroed, never-reused pages.
    unsafe impl Allocator for Grow {
        fn alloc(&self, size: usize) -> (*mut u8, usize, u32) {
            let current = memory_size::<0>() * PAGE;
            let step = size.max((current / 2).min(256 << 20)).max(16 << 20);
            for bytes in [step, size] {
                let pages = bytes.div_ceil(PAGE);
                let prev = memory_grow::<0>(pages);
                if prev != usize::MAX {
                    return ((prev * PAGE) as *mut u8, pages * PAGE, 0);
                }
            }
            (core::ptr::null_mut(), 0, 0)
        }
        fn remap(&self, _ptr: *mut u8, _old: usize, _new: usize, _can_move: bool) -> *mut u8 {
            core::ptr::null_mut()
        }
        fn free_part(&self, _ptr: *mut u8, _old: usize, _new: usize) -> bool {
            false
        }
        fn free(&self, _ptr: *mut u8, _size: usize) -> bool {
            false
        }
        fn can_release_part(&self, _flags: u32) -> bool {
            false
        }
        fn allocates_zeros(&self) -> bool {
            true
        }
        fn page_size(&self) -> usize {
            PAGE
        }
    }

    static mut DL: Dlmalloc<Grow> = Dlmalloc::new_with_allocator(Grow);

    /// Held while a call is in dlmalloc (threaded build only).
    #[cfg(target_feature = "atomics")]
    static HELD: core::sync::atomic::AtomicBool = core::sync::atomic::AtomicBool::new(false);

    /// Runs `f` on the allocator, alone.
    #[inline]
    fn with<T>(f: impl FnOnce(&mut Dlmalloc<Grow>) -> T) -> T {
        #[cfg(target_feature = "atomics")]
        while HELD.compare_exchange_weak(false, true, Ordering::Acquire, Ordering::Relaxed).is_err() {
            core::hint::spin_loop();
        }
        // SAFETY: without atomics wasm32 has one thread; with them HELD is held: either way no
        // other call is in the allocator now.
        let r = f(unsafe { &mut *core::ptr::addr_of_mut!(DL) });
        #[cfg(target_feature = "atomics")]
        HELD.store(false, Ordering::Release);
        r
    }

    pub struct Global;

    // SAFETY: the one allocator is never entered twice at once (`with`); every call is forwarded to
    // dlmalloc with the caller's layout.
    unsafe impl GlobalAlloc for Global {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            NET.fetch_add(layout.size() as i64, Ordering::Relaxed);
            // SAFETY: dlmalloc's contract, with the caller's layout.
            with(|dl| unsafe { dl.malloc(layout.size(), layout.align()) })
        }
        unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
            NET.fetch_add(layout.size() as i64, Ordering::Relaxed);
            // SAFETY: as above.
            with(|dl| unsafe { dl.calloc(layout.size(), layout.align()) })
        }
        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            NET.fetch_sub(layout.size() as i64, Ordering::Relaxed);
            // SAFETY: ptr came from this allocator with this layout.
            with(|dl| unsafe { dl.free(ptr, layout.size(), layout.align()) })
        }
        unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
            NET.fetch_add(new_size as i64 - layout.size() as i64, Ordering::Relaxed);
            // SAFETY: ptr came from this allocator with this layout.
            with(|dl| unsafe { dl.realloc(ptr, layout.size(), layout.align(), new_size) })
        }
    }
}

#[cfg(target_arch = "wasm32")]
pub use imp::Global;
