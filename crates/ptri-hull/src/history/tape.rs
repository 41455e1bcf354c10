//! The signs of a build's plane-side tests, as a tape: what a compact history file keeps in place
//! of the store. [`Record`] is the filtered kernel that writes every sign a step decides with on
//! the tape (it gives each test's exact sign); [`Replay`] decides each test by the next sign on
//! the tape, computing nothing. A build on [`Replay`] makes the same dictionary operations as
//! the build that was recorded, in the same order, and so the same store, word for word — with
//! no predicate evaluated.
//!
//! The tape lives in a thread-local (the kernel's functions take no `self`): one recording or one
//! replay per thread at a time ([`recording`], [`replaying`]).

use crate::Point;
use crate::kernel::{self, Center, Filtered, Kernel, Plane};
use std::cell::RefCell;

#[derive(Default)]
struct Tape {
    /// Recording: the signs so far.
    signs: Vec<i8>,
    /// Replaying: the packed signs ([`pack`]), the next bit, the bits there are, the code.
    bytes: Vec<u8>,
    bit: u64,
    bits: u64,
    ternary: bool,
    /// Replaying: signs read, and whether a read found the tape ended.
    read: u64,
    overrun: bool,
}

thread_local! {
    static TAPE: RefCell<Tape> = RefCell::new(Tape::default());
}

/// Packs signs: 1 bit each (`1`: +1, `0`: -1) when none is 0 (`ternary` false), else `1`: +1,
/// `01`: -1, `00`: 0. Bits from the low end of each byte.
#[must_use]
pub(crate) fn pack(signs: &[i8]) -> (bool, Vec<u8>) {
    let ternary = signs.contains(&0);
    let mut out = Vec::with_capacity(signs.len() / 8 + 1);
    let (mut acc, mut n) = (0u8, 0u32);
    let mut put = |b: bool| {
        acc |= u8::from(b) << n;
        n += 1;
        if n == 8 {
            out.push(acc);
            acc = 0;
            n = 0;
        }
    };
    for &s in signs {
        match (ternary, s) {
            (_, 1) => put(true),
            (false, _) => put(false),
            (true, -1) => {
                put(false);
                put(true);
            }
            (true, _) => {
                put(false);
                put(false);
            }
        }
    }
    if n > 0 {
        out.push(acc);
    }
    (ternary, out)
}

/// Starts recording on this thread (clearing any earlier tape).
pub(crate) fn recording() {
    TAPE.with(|t| *t.borrow_mut() = Tape::default());
}

/// The signs recorded on this thread since [`recording`] (the tape is left empty).
pub(crate) fn recorded() -> Vec<i8> {
    TAPE.with(|t| std::mem::take(&mut t.borrow_mut().signs))
}

/// Starts replaying packed signs ([`pack`]) on this thread.
pub(crate) fn replaying(ternary: bool, bytes: Vec<u8>) {
    TAPE.with(|t| {
        let bits = bytes.len() as u64 * 8;
        *t.borrow_mut() = Tape { bytes, bits, ternary, ..Tape::default() };
    });
}

/// Signs replayed on this thread, whether a read ran past the tape, and the bits left (at most 7
/// padding bits when every sign was read); the tape is cleared.
pub(crate) fn replayed() -> (u64, bool, u64) {
    TAPE.with(|t| {
        let t = std::mem::take(&mut *t.borrow_mut());
        (t.read, t.overrun, t.bits - t.bit.min(t.bits))
    })
}

#[inline]
fn note(s: i32) {
    TAPE.with(|t| t.borrow_mut().signs.push(s.signum() as i8));
}

impl Tape {
    #[inline]
    fn bit(&mut self) -> bool {
        if self.bit >= self.bits {
            self.overrun = true;
            return true;
        }
        let b = self.bytes[(self.bit >> 3) as usize] >> (self.bit & 7) & 1 == 1;
        self.bit += 1;
        b
    }
}

#[inline]
fn next() -> i32 {
    TAPE.with(|t| {
        let mut t = t.borrow_mut();
        let s = if t.bit() {
            1
        } else if !t.ternary || t.bit() {
            -1
        } else {
            0
        };
        t.read += 1;
        s
    })
}

/// The filtered kernel, writing every sign a step decides with on this thread's tape: tests the
/// filter cannot tell are left to the step's exact fallback ([`Kernel::note`] records them),
/// except [`side_once`](Kernel::side_once), which the step computes ahead of deciding whether it
/// needs it: it gives the exact sign there and then, so that each call is one sign on the tape.
#[derive(Copy, Clone, Debug, Default)]
pub(crate) struct Record;

impl Kernel for Record {
    type Plane = Plane;
    const NO_PLANE: Plane = Plane::ZERO;
    #[inline]
    fn plane(a: &Point, b: &Point, c: &Point, ext: &Point) -> Plane {
        Filtered::plane(a, b, c, ext)
    }
    #[inline]
    fn side(plane: &Plane, q: &Point) -> Option<i32> {
        let s = Filtered::side(plane, q);
        if let Some(s) = s {
            note(s);
        }
        s
    }
    #[inline]
    fn side_once(a: &Point, b: &Point, c: &Point, q: &Point) -> Option<i32> {
        let s = Filtered::side_once(a, b, c, q).unwrap_or_else(|| kernel::orient(a, b, c, q));
        note(s);
        Some(s)
    }
    #[inline]
    fn orient_perturbed(c: &Center, u: &Point, v: &Point, x: &Point) -> i32 {
        let s = Filtered::orient_perturbed(c, u, v, x);
        note(s);
        s
    }
    #[inline]
    fn note(sign: i32) {
        note(sign);
    }
}

/// The kernel of a compact file's replay: every test answered by the next sign on this thread's
/// tape; no plane made, no predicate evaluated.
#[derive(Copy, Clone, Debug, Default)]
pub(crate) struct Replay;

impl Kernel for Replay {
    type Plane = ();
    const NO_PLANE: () = ();
    const GEOMETRIC: bool = false;
    #[inline]
    fn plane(_: &Point, _: &Point, _: &Point, _: &Point) {}
    #[inline]
    fn side((): &(), _: &Point) -> Option<i32> {
        Some(next())
    }
    #[inline]
    fn side_once(_: &Point, _: &Point, _: &Point, _: &Point) -> Option<i32> {
        Some(next())
    }
    #[inline]
    fn orient_perturbed(_: &Center, _: &Point, _: &Point, _: &Point) -> i32 {
        next()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signs_come_back_in_either_code() {
        for signs in [vec![1i8, -1, -1, 1, 1, 1, -1, 1, -1], vec![1, 0, -1, 0, 1, -1, -1, 0, 1, 1]] {
            let (ternary, bytes) = pack(&signs);
            assert_eq!(ternary, signs.contains(&0));
            replaying(ternary, bytes);
            let back: Vec<i8> = signs.iter().map(|_| next() as i8).collect();
            let (read, overrun, left) = replayed();
            assert_eq!(back, signs);
            assert_eq!(read, signs.len() as u64);
            assert!(!overrun && left < 8);
        }
        // past the end: noticed
        replaying(false, vec![0b1]);
        for _ in 0..9 {
            next();
        }
        assert!(replayed().1);
    }
}
