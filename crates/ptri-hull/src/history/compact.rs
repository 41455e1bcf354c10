//! The compact history file (variant 1): [`History::save_compact`], read back by
//! [`History::load`] as the full variant is.
//!
//! Where the full variant (variant 0) holds the store itself, the compact one holds what the
//! build was given and what it decided: the input points (exactly, as doubles), the center and
//! the first tetrahedron with its point lists, the build's options, and the sign of every
//! plane-side test its steps decided with, one bit each ([`tape`](super::tape)); then the
//! counters. Reading it replays the build's dictionary work — the same lookups, list writes and
//! freezes, in the same order, so the same store word for word and every version kept as the
//! build kept it — with each test answered from the tape: no predicate is evaluated, but the
//! store is rebuilt, so reopening costs about what the build's dictionary work costs, where
//! reading the full variant only copies words. Saving it runs the build's tests once more
//! (they are not kept in memory) and checks that it made the very same steps.
//!
//! It holds one root build (a future's first version comes from an edit of its parent's, which
//! the full variant holds) whose light source is chosen at random or by priority (the furthest
//! point is found by arithmetic on the points, which the replay would have to repeat).

use super::tape::{self, Record, Replay};
#[allow(clippy::wildcard_imports)]
use super::*;
use crate::kernel::Filtered;
use crate::options::{Perm, morton_order};
use ptri_geom::file::{FileError, Kind, Reader, Varints, Writer, malformed, put_varint};

/// The variant word of a compact file.
pub(super) const COMPACT: u32 = 1;

fn zigzag(d: i64) -> u64 {
    ((d << 1) ^ (d >> 63)) as u64
}

fn unzigzag(v: u64) -> i64 {
    (v >> 1) as i64 ^ -((v & 1) as i64)
}

/// A list of point indices as varints: its length, then each index's difference from the one
/// before (zigzagged), so that an ascending list takes a byte or two a point.
fn write_list(w: &mut Writer, l: &[u32]) {
    let mut out = Vec::with_capacity(l.len() + 4);
    put_varint(&mut out, l.len() as u64);
    let mut prev = 0i64;
    for &x in l {
        put_varint(&mut out, zigzag(i64::from(x) - prev));
        prev = i64::from(x);
    }
    w.bytes(&out);
}

fn read_list(r: &mut Reader<'_>, n: usize, what: &str) -> Result<Vec<u32>, FileError> {
    let bytes = r.bytes(what)?;
    let mut v = Varints::new(bytes);
    let len = v.next(what)?;
    if len > bytes.len() as u64 {
        return Err(malformed(format!("{what}: {len} points in {} bytes", bytes.len())));
    }
    let mut out = Vec::with_capacity(len as usize);
    let mut prev = 0i64;
    for _ in 0..len {
        let x = prev.checked_add(unzigzag(v.next(what)?)).filter(|&x| (0..n as i64).contains(&x));
        let x = x.ok_or_else(|| malformed(format!("{what} names a point beyond the {n} points")))?;
        out.push(x as u32);
        prev = x;
    }
    if !v.is_done() {
        return Err(malformed(format!("{what}: bytes after its last point")));
    }
    Ok(out)
}

fn light_word(l: Light) -> u32 {
    match l {
        Light::Random => 0,
        Light::Furthest => 1,
        Light::Priority => 2,
    }
}

impl History<Lean> {
    /// This history as a compact file (see the module's page): the input, the build's options
    /// and one bit per plane-side test, ~50 bytes a version where [`save`](History::save) takes
    /// ~1.4 KB; [`load`](History::load) replays it into the same history, version for version,
    /// with no predicate evaluated. Saving runs the build's tests again (as long as a build
    /// without the versions).
    ///
    /// # Errors
    /// [`HullError::NoCompact`] for a future (it has a parent), a build whose light source is
    /// the furthest point, or one this ptri's set-up does not make from its points (it could not
    /// be replayed); [`HullError::Internal`] if the tests, made again, led elsewhere (a bug).
    pub fn save_compact(&self) -> Result<Vec<u8>, HullError> {
        let inner = &*self.inner;
        let o = &inner.o;
        if let Some((_, s)) = &o.parent {
            return Err(HullError::NoCompact(format!(
                "it is a future (forked at step {s}), and the compact file holds a root build"
            )));
        }
        if o.light == Light::Furthest {
            return Err(HullError::NoCompact(
                "its light source is the furthest point, which the replay would have to compute".into(),
            ));
        }
        let Ok(set_up) = set_up(Arc::clone(&o.frame.input_points))? else {
            return Err(HullError::Internal("a saved hull's points are lower-dimensional".into()));
        };
        let same_frame = {
            let (a, b) = (&set_up.frame, &o.frame);
            let bits = |p: &[Point]| p.iter().flat_map(|q| q.map(f64::to_bits)).collect::<Vec<_>>();
            a.perm.to_input == b.perm.to_input
                && bits(&a.points) == bits(&b.points)
                && bits(&[a.center.at, a.ext]) == bits(&[b.center.at, b.ext])
                && a.center.toward.map(|t| bits(&t)) == b.center.toward.map(|t| bits(&t))
                && b.removed.is_empty()
        };
        if !same_frame || o.base.triangles() != 4 {
            return Err(HullError::NoCompact("it does not start from this ptri's set-up of its points".into()));
        }
        let steps = inner.records.len();
        let faces = set_up.faces;
        let lists = set_up.lists.clone();
        let discarded = set_up.discarded;
        // the build once more, its tests on the tape (keeping no versions: they change no sign)
        tape::recording();
        let again = set_up
            .construction::<Lean<Record>>(o.seed, Retention::None, o.light)
            .and_then(|mut c| c.advance(steps + usize::from(inner.complete)).map(|_| c));
        let signs = tape::recorded();
        let again = again?;
        if again.records.len() != steps || again.rec_buf != inner.rec_buf || again.done != inner.complete {
            return Err(HullError::Internal(format!(
                "the build made again took {} steps, not the history's {steps}",
                again.records.len()
            )));
        }
        drop(again);
        let mut w = Writer::new(Kind::Hull, COMPACT);
        w.f64s(o.frame.input_points.as_flattened());
        w.i32(o.frame.scale);
        for p in [o.frame.center.at, o.frame.ext] {
            for x in p {
                w.f64(x);
            }
        }
        match &o.frame.center.toward {
            Some(t) => {
                w.u32(1);
                for x in t.as_flattened() {
                    w.f64(*x);
                }
            }
            None => w.u32(0),
        }
        for f in faces {
            for v in f {
                w.u32(v);
            }
        }
        for l in &lists {
            write_list(&mut w, l);
        }
        w.u64(discarded);
        w.u64(o.seed);
        w.retention(o.retention);
        w.u32(light_word(o.light));
        w.len(steps);
        w.u32(u32::from(inner.complete));
        let (ternary, packed) = tape::pack(&signs);
        w.u64(signs.len() as u64);
        w.u32(u32::from(ternary));
        w.bytes(&packed);
        // the tests per step (the replay makes none to count)
        let mut tests = Vec::with_capacity(steps * 2);
        let mut before = 0;
        for c in &inner.per_step {
            put_varint(&mut tests, c.plane_side_tests.wrapping_sub(before));
            before = c.plane_side_tests;
        }
        w.bytes(&tests);
        let st = &inner.stats;
        for x in [st.plane_side_tests, st.flops, st.dict_ops, st.key_comparisons] {
            w.u64(x);
        }
        w.f64(st.build_ms);
        Ok(w.finish())
    }
}

/// Reads a compact file's body (after its header) into its one history.
#[allow(clippy::too_many_lines)]
pub(super) fn read_compact(mut r: Reader<'_>) -> Result<Vec<History<Lean>>, HullError> {
    let input = super::file::read_points(&mut r, "the points")?;
    let n = input.len();
    if n > u32::MAX as usize - 1 {
        return Err(malformed("more points than 32-bit indices name").into());
    }
    if n < 4 {
        return Err(malformed(format!("a hull of {n} points")).into());
    }
    let scale = r.i32("the scale")?;
    let (k, scaled) = scaled_input(&input);
    if k != scale {
        return Err(malformed(format!("a scale of 2^{scale}, where the points give 2^{k}")).into());
    }
    // the internal order is the points' Morton order: computed, not stored
    let to_input = morton_order(&scaled);
    let mut to_internal = vec![0u32; n];
    for (i, &j) in to_input.iter().enumerate() {
        to_internal[j as usize] = i as u32;
    }
    let points: Arc<[Point]> = to_input.iter().map(|&j| scaled[j as usize]).collect();
    let at = super::file::read_point(&mut r, "the center")?;
    let ext = super::file::read_point(&mut r, "the extent")?;
    let toward = match r.u32("the center's kind")? {
        0 => None,
        1 => Some([
            super::file::read_point(&mut r, "the center")?,
            super::file::read_point(&mut r, "the center")?,
            super::file::read_point(&mut r, "the center")?,
        ]),
        k => return Err(malformed(format!("center kind {k}")).into()),
    };
    let mut faces = [[0u32; 3]; 4];
    for f in &mut faces {
        for v in f.iter_mut() {
            *v = r.u32("the first tetrahedron")?;
        }
    }
    // four faces on four vertices, each edge once each way: a tetrahedron
    let mut edges: Vec<(u32, u32)> = faces.iter().flat_map(|f| (0..3).map(move |k| (f[k], f[(k + 1) % 3]))).collect();
    edges.sort_unstable();
    let mut vs: Vec<u32> = faces.as_flattened().to_vec();
    vs.sort_unstable();
    vs.dedup();
    if vs.len() != 4
        || vs[3] as usize >= n
        || edges.windows(2).any(|e| e[0] == e[1])
        || edges.iter().any(|&(a, b)| a == b || edges.binary_search(&(b, a)).is_err())
    {
        return Err(malformed(format!("the first tetrahedron {faces:?}")).into());
    }
    let mut lists: [Vec<u32>; 4] = Default::default();
    for l in &mut lists {
        *l = read_list(&mut r, n, "a point list of the first tetrahedron")?;
    }
    let discarded = r.u64("a count")?;
    if discarded > n as u64 {
        return Err(malformed(format!("{discarded} points discarded of {n}")).into());
    }
    let seed = r.u64("the seed")?;
    let retention = r.retention()?;
    let light = match r.u32("the light")? {
        0 => Light::Random,
        2 => Light::Priority,
        k => return Err(malformed(format!("light rule {k} in a compact file")).into()),
    };
    let steps = r.u32("the steps")? as usize;
    if steps > n {
        return Err(malformed(format!("{steps} steps over {n} points")).into());
    }
    let complete = match r.u32("a flag")? {
        0 => false,
        1 => true,
        k => return Err(malformed(format!("a flag of {k}")).into()),
    };
    let count = r.u64("the signs")?;
    let ternary = match r.u32("the signs' code")? {
        0 => false,
        1 => true,
        k => return Err(malformed(format!("sign code {k}")).into()),
    };
    let packed = r.bytes("the signs")?;
    let bits = packed.len() as u64 * 8;
    if count > bits || bits > (if ternary { 2 } else { 1 }) * count + 7 {
        return Err(malformed(format!("{count} signs in {} bytes", packed.len())).into());
    }
    let tests = r.bytes("the tests per step")?;
    let mut per_tests = Vec::with_capacity(steps);
    let mut v = Varints::new(tests);
    for _ in 0..steps {
        per_tests.push(v.next("the tests per step")?);
    }
    if !v.is_done() {
        return Err(malformed("the tests per step: bytes after the last step").into());
    }
    let [plane_side_tests, flops, dict_ops, key_comparisons] = r.u64_array::<4>("a counter")?;
    let build_ms = r.f64("the build time")?;
    r.end()?;

    let frame = Frame {
        points,
        input_points: input,
        perm: Arc::new(Perm { to_input, to_internal }),
        removed: Arc::from([]),
        center: Center { at, toward },
        ext,
        scale,
    };
    let init = HullStats { points_discarded: discarded, faces_created: 4, ..HullStats::default() };
    let set_up = SetUp { frame, faces, lists, discarded, init };
    // the replay: the build's dictionary work, each test's sign from the tape
    tape::replaying(ternary, packed.to_vec());
    let built = set_up
        .construction::<Lean<Replay>>(seed, retention, light)
        .and_then(|mut c| c.advance(steps + usize::from(complete)).map(|taken| (taken, c)));
    let (read, overrun, left) = tape::replayed();
    // (an inconsistency here is the file's, not a bug: its signs need not be geometry's)
    let (taken, mut c) = built.map_err(|e| match e {
        HullError::Internal(why) => malformed(format!("the steps do not replay: {why}")),
        e => malformed(format!("the steps do not replay: {e}")),
    })?;
    if taken != steps || c.done != complete {
        return Err(malformed(format!("the signs replay {taken} steps, not the file's {steps}")).into());
    }
    if overrun || read != count || left >= 8 {
        return Err(malformed(format!("the steps read {read} of {count} signs")).into());
    }
    // the counters the replay cannot make (it makes no test)
    let mut sum = 0u64;
    for (s, t) in c.per_step.iter_mut().zip(&per_tests) {
        sum = sum.saturating_add(*t);
        s.plane_side_tests = sum;
    }
    c.stats.plane_side_tests = plane_side_tests;
    c.stats.flops = flops;
    c.stats.dict_ops = dict_ops;
    c.stats.key_comparisons = key_comparisons;
    c.stats.build_ms = build_ms;
    let h = if complete { c.into_history() } else { c.finish_here() };
    Ok(vec![with_filtered(h)?])
}

/// A replayed history as the library's own (the same arenas, read by the filtered kernel).
fn with_filtered(h: History<Lean<Replay>>) -> Result<History<Lean>, HullError> {
    let lost = || HullError::Internal("a replayed history is shared".into());
    let inner = Arc::try_unwrap(h.inner).map_err(|_| lost())?;
    let surface = Arc::try_unwrap(inner.surface).map_err(|_| lost())?.with_kernel::<Filtered>();
    // a root (the compact file holds no future): no parent to carry over
    let o = inner.o;
    let o = Origin {
        lineage: o.lineage,
        parent: None,
        edit_summary: o.edit_summary,
        frame: o.frame,
        start: o.start,
        base: o.base,
        base_is_parents: o.base_is_parents,
        base_next_face: o.base_next_face,
        seed: o.seed,
        retention: o.retention,
        light: o.light,
        initial_discarded: o.initial_discarded,
    };
    let Inner { id, complete, records, rec_buf, kept, stats, per_step, .. } = inner;
    Ok(History {
        inner: Arc::new(Inner { id, o, complete, surface: Arc::new(surface), records, rec_buf, kept, stats, per_step }),
    })
}
