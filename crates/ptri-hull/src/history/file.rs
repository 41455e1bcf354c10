//! Histories as files: [`History::save`] and [`History::load`].
//!
//! A hull file (kind [`Kind::Hull`], variant 0: the store itself) holds a family of histories —
//! a root build and futures forked from it, parents before children — each with its input
//! points exactly (as doubles, with the internal order and the power-of-two scale), its arenas
//! as the lean store holds them (the trie's nodes, the association lists, the face table, the
//! point lists: chunks a fork shares with its parent written once), its kept versions (16 bytes
//! each), its step records and counters. Reading runs no predicate and no geometry: it copies
//! words and checks that every version only reaches what the file holds; afterwards every
//! version is a root into the arenas, O(1) to reach, as in the history that was saved.

#[allow(clippy::wildcard_imports)]
use super::*;
use crate::options::Perm;
use ptri_complex::lean::{Pool, RunPool, Store, Version};
use ptri_geom::file::{FileError, Kind, Reader, Writer, malformed};

/// The variant word of a file holding the store itself.
const STORE: u32 = 0;

impl History<Lean> {
    /// This history (and the histories it was forked from) as a file: see the module's page.
    /// [`load`](History::load) gives it back, version for version.
    #[must_use]
    pub fn save(&self) -> Vec<u8> {
        History::save_all(std::slice::from_ref(self))
    }

    /// Several histories of one family (a fork tree: say, a root and its futures) as one file;
    /// what they share is written once. [`load_all`](History::load_all) gives them back in this
    /// order.
    #[must_use]
    pub fn save_all(histories: &[History<Lean>]) -> Vec<u8> {
        // every history named and its ancestors, parents first, each once
        let mut order: Vec<History<Lean>> = Vec::new();
        let mut index = std::collections::HashMap::new();
        fn visit(
            h: &History<Lean>,
            order: &mut Vec<History<Lean>>,
            index: &mut std::collections::HashMap<usize, usize>,
        ) {
            let key = Arc::as_ptr(&h.inner) as usize;
            if index.contains_key(&key) {
                return;
            }
            if let Some((p, _)) = h.parent() {
                visit(p, order, index);
            }
            index.insert(key, order.len());
            order.push(h.clone());
        }
        for h in histories {
            visit(h, &mut order, &mut index);
        }
        let mut w = Writer::new(Kind::Hull, STORE);
        w.len(order.len());
        for (i, h) in order.iter().enumerate() {
            let parent = h.parent().map(|(p, s)| (index[&(Arc::as_ptr(&p.inner) as usize)], s));
            write_one(&mut w, h, parent, &order[..i]);
        }
        w.len(histories.len());
        for h in histories {
            w.len(index[&(Arc::as_ptr(&h.inner) as usize)]);
        }
        w.finish()
    }

    /// The first history of a file written by [`save`](History::save) or
    /// [`save_all`](History::save_all).
    ///
    /// # Errors
    /// [`HullError::File`] naming what is wrong: truncated, not a history file, another format
    /// version or kind, a damaged byte (the checksum), a body that does not hold together.
    pub fn load(bytes: &[u8]) -> Result<History<Lean>, HullError> {
        let mut all = History::load_all(bytes)?;
        if all.is_empty() {
            return Err(malformed("no history in the file").into());
        }
        Ok(all.swap_remove(0))
    }

    /// Every history named by [`save_all`](History::save_all), in its order (their ancestors are
    /// reached through [`parent`](History::parent)).
    ///
    /// # Errors
    /// As [`load`](History::load).
    pub fn load_all(bytes: &[u8]) -> Result<Vec<History<Lean>>, HullError> {
        read_file(Reader::open(bytes, Kind::Hull)?)
    }

    /// [`load_all`](History::load_all) without checking the checksum: the fuzzer's way past it
    /// to the body's checks, which alone must keep every loaded history safe to read.
    ///
    /// # Errors
    /// As [`load`](History::load), but for the checksum.
    #[doc(hidden)]
    pub fn load_all_unchecked(bytes: &[u8]) -> Result<Vec<History<Lean>>, HullError> {
        read_file(Reader::open_unchecked(bytes, Kind::Hull)?)
    }
}

fn read_file(mut r: Reader<'_>) -> Result<Vec<History<Lean>>, HullError> {
    if r.variant == super::compact::COMPACT {
        return super::compact::read_compact(r);
    }
    if r.variant != STORE {
        return Err(malformed(format!(
            "variant {} (this ptri reads 0, the store itself, and 1, the compact file)",
            r.variant
        ))
        .into());
    }
    let n = r.len(64, "the histories")?;
    let mut all: Vec<History<Lean>> = Vec::with_capacity(n);
    for _ in 0..n {
        let h = read_one(&mut r, &all)?;
        all.push(h);
    }
    let k = r.len(4, "the histories named")?;
    let mut named = Vec::with_capacity(k);
    for _ in 0..k {
        let i = r.u32("a history named")? as usize;
        named.push(all.get(i).cloned().ok_or_else(|| malformed(format!("history {i} of {}", all.len())))?);
    }
    r.end()?;
    Ok(named)
}

fn write_points(w: &mut Writer, p: &[Point]) {
    w.f64s(p.as_flattened());
}

pub(super) fn read_points(r: &mut Reader<'_>, what: &str) -> Result<Arc<[Point]>, FileError> {
    let v = r.f64s(what)?;
    if !v.len().is_multiple_of(3) {
        return Err(malformed(format!("{what}: {} coordinates", v.len())));
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(malformed(format!("{what}: point {} is not finite", i / 3)));
    }
    Ok(v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
}

fn write_point(w: &mut Writer, p: &Point) {
    for x in p {
        w.f64(*x);
    }
}

pub(super) fn read_point(r: &mut Reader<'_>, what: &str) -> Result<Point, FileError> {
    let p = [r.f64(what)?, r.f64(what)?, r.f64(what)?];
    if p.iter().all(|x| x.is_finite()) { Ok(p) } else { Err(malformed(format!("{what} is not finite"))) }
}

/// Where a history's frame arrays come from: written here (0), or the same as history `j`'s
/// (`j + 1`), as a fork that keeps its parent's points shares them.
fn same_as<T: ?Sized>(earlier: &[History<Lean>], get: impl Fn(&Frame) -> &Arc<T>, mine: &Arc<T>) -> u32 {
    earlier.iter().position(|h| Arc::ptr_eq(get(&h.inner.o.frame), mine)).map_or(0, |j| j as u32 + 1)
}

fn write_one(w: &mut Writer, h: &History<Lean>, parent: Option<(usize, usize)>, earlier: &[History<Lean>]) {
    let inner = &*h.inner;
    let o = &inner.o;
    let f = &o.frame;
    match parent {
        Some((p, s)) => {
            w.len(p + 1);
            w.len(s);
        }
        None => {
            w.u32(0);
            w.u32(0);
        }
    }
    w.str(&o.edit_summary);
    // the frame
    let k = same_as(earlier, |f| &f.points, &f.points);
    w.u32(k);
    if k == 0 {
        write_points(w, &f.points);
    }
    let k = same_as(earlier, |f| &f.input_points, &f.input_points);
    w.u32(k);
    if k == 0 {
        write_points(w, &f.input_points);
    }
    let k = same_as(earlier, |f| &f.perm, &f.perm);
    w.u32(k);
    if k == 0 {
        w.u32s(&f.perm.to_input);
        w.u32s(&f.perm.to_internal);
    }
    w.u32s(&f.removed);
    write_point(w, &f.center.at);
    match &f.center.toward {
        Some(t) => {
            w.u32(1);
            for p in t {
                write_point(w, p);
            }
        }
        None => w.u32(0),
    }
    write_point(w, &f.ext);
    w.i32(f.scale);
    // the origin
    w.len(o.start);
    o.base.write(w);
    w.u32(u32::from(o.base_is_parents));
    w.u32(o.base_next_face);
    w.u64(o.seed);
    w.u64(match o.retention {
        Retention::None => 0,
        Retention::Every(k) => k.get() as u64,
    });
    w.u32(match o.light {
        Light::Random => 0,
        Light::Furthest => 1,
        Light::Priority => 2,
    });
    w.u64(o.initial_discarded);
    w.u32(u32::from(inner.complete));
    // the arenas
    let s = &*inner.surface;
    s.store.write(w);
    s.faces.write(w);
    s.points.write(w);
    // the steps
    w.len(inner.records.len());
    for r in &inner.records {
        for x in [r.light, r.first_face[0], r.first_face[1], r.first_face[2], r.first_face_id, r.discarded, r.off] {
            w.u32(x);
        }
        w.u32(r.horizon);
        w.u32(r.removed);
    }
    w.u32s(&inner.rec_buf);
    // the kept versions
    let kept = &inner.kept;
    w.u64(kept.every as u64);
    w.u64(kept.first as u64);
    w.len(kept.versions.len());
    for v in &kept.versions {
        v.write(w);
    }
    match &kept.last {
        Some((s, v)) => {
            w.u32(1);
            w.len(*s);
            v.write(w);
        }
        None => w.u32(0),
    }
    // the counters
    let st = &inner.stats;
    for x in [
        st.steps,
        st.plane_side_tests,
        st.flops,
        st.dict_ops,
        st.key_comparisons,
        st.faces_visited,
        st.points_discarded,
        st.point_moves,
        st.faces_created,
    ] {
        w.u64(x);
    }
    w.f64(st.build_ms);
    w.len(inner.per_step.len());
    for c in &inner.per_step {
        w.u64(c.plane_side_tests);
        w.u64(c.key_comparisons);
        w.u64(c.dict_ops);
    }
}

fn frame_part<T: ?Sized>(
    r: &mut Reader<'_>,
    earlier: &[History<Lean>],
    what: &str,
    get: impl Fn(&Frame) -> &Arc<T>,
    read: impl FnOnce(&mut Reader<'_>) -> Result<Arc<T>, FileError>,
) -> Result<Arc<T>, FileError> {
    match r.u32(what)? {
        0 => read(r),
        j => earlier
            .get(j as usize - 1)
            .map(|h| Arc::clone(get(&h.inner.o.frame)))
            .ok_or_else(|| malformed(format!("{what} of history {} of {}", j - 1, earlier.len()))),
    }
}

#[allow(clippy::too_many_lines)]
fn read_one(r: &mut Reader<'_>, earlier: &[History<Lean>]) -> Result<History<Lean>, HullError> {
    let parent = match r.u32("a parent")? {
        0 => {
            r.u32("a fork step")?;
            None
        }
        p => {
            let s = r.u32("a fork step")? as usize;
            let h = earlier
                .get(p as usize - 1)
                .ok_or_else(|| malformed(format!("parent {} of {} histories before it", p - 1, earlier.len())))?;
            if s >= h.len() {
                return Err(malformed(format!("a fork at step {s} of a parent of {} versions", h.len())).into());
            }
            Some((h.clone(), s))
        }
    };
    let edit_summary = r.str("an edit summary")?;
    let points = frame_part(r, earlier, "the points", |f| &f.points, |r| read_points(r, "the points"))?;
    let input_points =
        frame_part(r, earlier, "the input points", |f| &f.input_points, |r| read_points(r, "the input points"))?;
    let perm = frame_part(
        r,
        earlier,
        "the point order",
        |f| &f.perm,
        |r| Ok(Arc::new(Perm { to_input: r.u32s("the point order")?, to_internal: r.u32s("the point order")? })),
    )?;
    let (n, ni) = (points.len(), input_points.len());
    if n > u32::MAX as usize - 1 || ni > u32::MAX as usize - 1 {
        return Err(malformed("more points than 32-bit indices name").into());
    }
    // internal and input numbering: one permutation and its inverse
    if n != ni
        || perm.to_input.len() != n
        || perm.to_internal.len() != n
        || perm.to_input.iter().enumerate().any(|(i, &j)| perm.to_internal.get(j as usize) != Some(&(i as u32)))
    {
        return Err(malformed(format!("a point order that does not fit {n} points ({ni} input points)")).into());
    }
    let removed: Arc<[u32]> = Arc::from(r.u32s("the removed points")?);
    if removed.windows(2).any(|w| w[0] >= w[1]) || removed.last().is_some_and(|&i| i as usize >= n) {
        return Err(malformed("the removed points are not sorted internal indices").into());
    }
    let at = read_point(r, "the center")?;
    let toward = match r.u32("the center's kind")? {
        0 => None,
        1 => Some([read_point(r, "the center")?, read_point(r, "the center")?, read_point(r, "the center")?]),
        k => return Err(malformed(format!("center kind {k}")).into()),
    };
    let ext = read_point(r, "the extent")?;
    let scale = r.i32("the scale")?;
    if scale.unsigned_abs() > 2200 {
        return Err(malformed(format!("a scale of 2^{scale}")).into());
    }
    let frame = Frame { points, input_points, perm, removed, center: Center { at, toward }, ext, scale };
    let start = r.u32("the start")? as usize;
    if start != parent.as_ref().map_or(0, |(_, s)| *s) {
        return Err(malformed(format!("a history starting at step {start}, not at its fork step")).into());
    }
    let base = Version::read(r)?;
    let base_is_parents = r.u32("a flag")? == 1;
    let base_next_face = r.u32("a face id")?;
    let seed = r.u64("the seed")?;
    let retention = match r.u64("the retention")? {
        0 => Retention::None,
        k => Retention::Every(
            std::num::NonZeroUsize::new(usize::try_from(k).map_err(|_| malformed("retention"))?)
                .unwrap_or(std::num::NonZeroUsize::MIN),
        ),
    };
    let light = match r.u32("the light")? {
        0 => Light::Random,
        1 => Light::Furthest,
        2 => Light::Priority,
        k => return Err(malformed(format!("light rule {k}")).into()),
    };
    let initial_discarded = r.u64("a count")?;
    let complete = r.u32("a flag")? == 1;
    let store = Store::read(r)?;
    let faces = Pool::<u32, 12>::read(r, "the face table")?;
    let pts = RunPool::read(r, "the point lists")?;
    if store.stride() != 3 {
        return Err(malformed("a hull's lists carry face ids").into());
    }
    // every face's point list lies in the arena and names points
    for id in 0..faces.len() {
        let run = faces.get(id);
        let list = pts.checked(run).ok_or_else(|| malformed(format!("face {id}'s point list")))?;
        if list.iter().any(|&q| q as usize >= n) {
            return Err(malformed(format!("face {id}'s points")).into());
        }
    }
    let surface = Lean { store, faces, points: pts, kernel: std::marker::PhantomData };
    let nrec = r.len(36, "the steps")?;
    let mut records = Vec::with_capacity(nrec);
    for _ in 0..nrec {
        let mut x = [0u32; 9];
        for v in &mut x {
            *v = r.u32("a step")?;
        }
        records.push(engine::LeanRecord {
            light: x[0],
            first_face: [x[1], x[2], x[3]],
            first_face_id: x[4],
            discarded: x[5],
            off: x[6],
            horizon: x[7],
            removed: x[8],
        });
    }
    let rec_buf = r.u32s("the steps' vertices")?;
    let vertex = |v: u32| (v as usize) < n;
    if rec_buf.iter().any(|&v| !vertex(v)) {
        return Err(malformed("a step names a vertex beyond the points").into());
    }
    for (i, x) in records.iter().enumerate() {
        let end = u64::from(x.off) + u64::from(x.horizon) + 3 * u64::from(x.removed);
        if end > rec_buf.len() as u64
            || x.horizon < 3
            || u64::from(x.first_face_id) + u64::from(x.horizon) >= u64::from(u32::MAX)
            || !vertex(x.light)
            || !x.first_face.iter().all(|&v| vertex(v))
        {
            return Err(malformed(format!("step {} of the history", start + i + 1)).into());
        }
    }
    let every = usize::try_from(r.u64("the kept versions")?).map_err(|_| malformed("kept versions"))?;
    let first = usize::try_from(r.u64("the kept versions")?).unwrap_or(usize::MAX);
    let nkept = r.len(16, "the kept versions")?;
    let mut versions = Vec::with_capacity(nkept);
    for _ in 0..nkept {
        versions.push(Version::read(r)?);
    }
    let last = match r.u32("a flag")? {
        0 => None,
        _ => Some((r.u32("a step")? as usize, Version::read(r)?)),
    };
    let len = start + records.len() + 1;
    let expect_every = match retention {
        Retention::None => 0,
        Retention::Every(k) => k.get(),
    };
    let kept = Kept::<Version>::new(retention, start);
    // exactly the versions the build kept: every `every`-th step's from `first`, and the last
    // step's where it is not one of them (so a kept step never replays)
    let count = if every > 0 && first < len { (len - 1 - first) / every + 1 } else { 0 };
    let last_kept = every > 0 && len > first && (len - 1).is_multiple_of(every);
    if every != expect_every
        || first != kept.first
        || versions.len() != count
        || last.as_ref().is_some_and(|(s, _)| *s != len - 1 || last_kept || records.is_empty())
        || (last.is_none() && !last_kept && !records.is_empty())
    {
        return Err(malformed("the kept versions do not fit the history's steps").into());
    }
    let kept = Kept { every, first, versions, last };
    // every version reachable from the file only reaches what the file holds
    let ids = surface.faces.len();
    let data_ok = |d: u32| d < ids;
    let mut seen = surface.store.seen();
    for v in std::iter::once(&base).chain(&kept.versions).chain(kept.last.as_ref().map(|(_, v)| v)) {
        surface.store.check_version(v, n as u32, &|x| (x as usize) < n, &data_ok, &mut seen)?;
    }
    let mut c = [0u64; 9];
    for x in &mut c {
        *x = r.u64("a counter")?;
    }
    let stats = HullStats {
        steps: c[0],
        plane_side_tests: c[1],
        flops: c[2],
        dict_ops: c[3],
        key_comparisons: c[4],
        faces_visited: c[5],
        points_discarded: c[6],
        point_moves: c[7],
        faces_created: c[8],
        build_ms: r.f64("the build time")?,
    };
    let nper = r.len(24, "the step counters")?;
    let mut per_step = Vec::with_capacity(nper);
    for _ in 0..nper {
        per_step.push(StepCounters {
            plane_side_tests: r.u64("a counter")?,
            key_comparisons: r.u64("a counter")?,
            dict_ops: r.u64("a counter")?,
        });
    }
    let lineage = match &parent {
        Some((p, _)) => Lineage::child(&p.inner.o.lineage),
        None => Lineage::root(),
    };
    Ok(History {
        inner: Arc::new(Inner {
            id: NEXT_FUTURE_ID.fetch_add(1, Ordering::Relaxed),
            o: Origin {
                lineage,
                parent,
                edit_summary,
                frame,
                start,
                base,
                base_is_parents,
                base_next_face,
                seed,
                retention,
                light,
                initial_discarded,
            },
            complete,
            surface: Arc::new(surface),
            records,
            rec_buf,
            kept,
            stats,
            per_step,
        }),
    })
}
