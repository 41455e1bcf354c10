//! A Delaunay history as a file ([`ptri_geom::file`], kind [`Kind::Delaunay`], variant 0: the
//! store itself): a family of futures (a root and its forks, parents first), each with its points
//! exactly (input and scaled), its insertion order, its steps and kept versions (roots into the
//! lean store's arenas, a chunk a fork shares written once). Reading runs no predicate: it copies
//! words and checks that every version only reaches what the file holds.

use super::*;
use ptri_geom::file::{FileError, Kind, Reader, Writer, malformed};

const STORE: u32 = 0;

fn write_points(w: &mut Writer, p: &[Point]) {
    w.f64s(p.as_flattened());
}

fn read_points(r: &mut Reader<'_>, what: &str) -> Result<Arc<[Point]>, FileError> {
    let v = r.f64s(what)?;
    if !v.len().is_multiple_of(2) || v.iter().any(|x| !x.is_finite()) {
        return Err(malformed(format!("{what}: not finite pairs")));
    }
    Ok(v.chunks_exact(2).map(|c| [c[0], c[1]]).collect())
}

impl Delaunay {
    /// This history (with the futures it was forked from) as a file; [`load`](Delaunay::load)
    /// gives it back, version for version.
    #[must_use]
    pub fn save(&self) -> Vec<u8> {
        Delaunay::save_all(std::slice::from_ref(self))
    }

    /// Several futures of one family as one file (what they share written once), read back in
    /// this order by [`load_all`](Delaunay::load_all).
    #[must_use]
    pub fn save_all(futures: &[Delaunay]) -> Vec<u8> {
        let mut order: Vec<Delaunay> = Vec::new();
        fn visit(d: &Delaunay, order: &mut Vec<Delaunay>) {
            if order.iter().any(|o| Arc::ptr_eq(&o.inner, &d.inner)) {
                return;
            }
            if let Some((p, _)) = d.parent() {
                visit(p, order);
            }
            order.push(d.clone());
        }
        for d in futures {
            visit(d, &mut order);
        }
        let index = |d: &Delaunay| order.iter().position(|o| Arc::ptr_eq(&o.inner, &d.inner)).unwrap_or(0);
        let mut w = Writer::new(Kind::Delaunay, STORE);
        w.len(order.len());
        for d in &order {
            let i = &*d.inner;
            match &i.parent {
                Some((p, s)) => {
                    w.len(index(p) + 1);
                    w.len(*s);
                }
                None => {
                    w.u32(0);
                    w.u32(0);
                }
            }
            w.len(i.start);
            i.base.write(&mut w);
            write_points(&mut w, &i.points);
            write_points(&mut w, &i.internal);
            w.u32s(&i.first);
            w.u32s(&i.order);
            w.len(i.steps.len());
            for s in &i.steps {
                w.u32(s.point);
                w.u32(s.pos);
                match &s.version {
                    Some(v) => {
                        w.u32(1);
                        v.write(&mut w);
                    }
                    None => w.u32(0),
                }
            }
            w.len(i.duplicates.len());
            for &(a, b) in &i.duplicates {
                w.u32(a);
                w.u32(b);
            }
            w.u32s(&i.dropped);
            i.store.write(&mut w);
            w.retention(i.retention);
            let st = &i.stats;
            for x in
                [st.orient_tests, st.incircle_tests, st.walk_steps, st.faces_removed, st.faces_added, st.duplicates]
            {
                w.u64(x);
            }
            w.f64(st.build_ms);
        }
        w.len(futures.len());
        for d in futures {
            w.len(index(d));
        }
        w.finish()
    }

    /// The first future of a file written by [`save`](Delaunay::save) or
    /// [`save_all`](Delaunay::save_all).
    ///
    /// # Errors
    /// [`DelaunayError::File`] naming what is wrong with the file.
    pub fn load(bytes: &[u8]) -> Result<Delaunay, DelaunayError> {
        let mut all = Delaunay::load_all(bytes)?;
        if all.is_empty() {
            return Err(malformed("no history in the file").into());
        }
        Ok(all.swap_remove(0))
    }

    /// Every future a file names, in its order.
    ///
    /// # Errors
    /// As [`load`](Delaunay::load).
    pub fn load_all(bytes: &[u8]) -> Result<Vec<Delaunay>, DelaunayError> {
        read_file(Reader::open(bytes, Kind::Delaunay)?)
    }

    /// [`load_all`](Delaunay::load_all) past the checksum (the fuzzer's way to the body's checks).
    ///
    /// # Errors
    /// As [`load`](Delaunay::load), but for the checksum.
    #[doc(hidden)]
    pub fn load_all_unchecked(bytes: &[u8]) -> Result<Vec<Delaunay>, DelaunayError> {
        read_file(Reader::open_unchecked(bytes, Kind::Delaunay)?)
    }
}

fn read_file(mut r: Reader<'_>) -> Result<Vec<Delaunay>, DelaunayError> {
    if r.variant != STORE {
        return Err(malformed(format!("variant {} (this ptri reads 0, the store itself)", r.variant)).into());
    }
    let n = r.len(64, "the futures")?;
    let mut all: Vec<Delaunay> = Vec::with_capacity(n);
    for _ in 0..n {
        let d = read_one(&mut r, &all)?;
        all.push(d);
    }
    let k = r.len(4, "the futures named")?;
    let mut named = Vec::with_capacity(k);
    for _ in 0..k {
        let i = r.u32("a future named")? as usize;
        named.push(all.get(i).cloned().ok_or_else(|| malformed(format!("future {i} of {}", all.len())))?);
    }
    r.end()?;
    Ok(named)
}

fn read_one(r: &mut Reader<'_>, earlier: &[Delaunay]) -> Result<Delaunay, DelaunayError> {
    let parent = match r.u32("a parent")? {
        0 => {
            r.u32("a fork step")?;
            None
        }
        p => {
            let s = r.u32("a fork step")? as usize;
            let d = earlier.get(p as usize - 1).ok_or_else(|| malformed(format!("parent {}", p - 1)))?;
            if s >= d.len() {
                return Err(malformed(format!("a fork at step {s} of a parent of {} versions", d.len())).into());
            }
            Some((d.clone(), s))
        }
    };
    let start = r.u32("the start")? as usize;
    if start != parent.as_ref().map_or(0, |(_, s)| *s) {
        return Err(malformed("a future that does not start at its fork step").into());
    }
    let base = Version::read(r)?;
    let points = read_points(r, "the points")?;
    let internal = read_points(r, "the scaled points")?;
    let n = points.len();
    if internal.len() != n || n >= (u32::MAX - 2) as usize {
        return Err(malformed("the scaled points do not match the points").into());
    }
    let point = |i: u32| (i as usize) < n;
    let first: [u32; 3] = r.u32s("the first triangle")?.try_into().map_err(|_| malformed("the first triangle"))?;
    let order = r.u32s("the insertion order")?;
    let ns = r.len(12, "the steps")?;
    let mut steps = Vec::with_capacity(ns);
    for _ in 0..ns {
        let (p, pos) = (r.u32("a step")?, r.u32("a step")?);
        let version = match r.u32("a flag")? {
            0 => None,
            _ => Some(Version::read(r)?),
        };
        steps.push(Step { point: p, pos, version });
    }
    let nd = r.len(8, "the duplicates")?;
    let mut duplicates = Vec::with_capacity(nd);
    for _ in 0..nd {
        duplicates.push((r.u32("a duplicate")?, r.u32("a duplicate")?));
    }
    let dropped = r.u32s("the dropped points")?;
    let store = Store::read(r)?;
    let retention = r.retention()?;
    let c: [u64; 6] = r.u64_array("the counters")?;
    let stats = DelaunayStats {
        orient_tests: c[0],
        incircle_tests: c[1],
        walk_steps: c[2],
        faces_removed: c[3],
        faces_added: c[4],
        duplicates: c[5],
        build_ms: r.f64("the build time")?,
    };
    // every index names a point; the steps walk the order forward; every version reaches only
    // what the file holds (vertex i + 1 is point i, 0 the point at infinity)
    let ok = first.iter().all(|&i| point(i))
        && order.iter().all(|&i| point(i))
        && dropped.iter().all(|&i| point(i))
        && duplicates.iter().all(|&(a, b)| point(a) && point(b))
        && steps.iter().all(|s| point(s.point) && (s.pos as usize) < order.len())
        && steps.windows(2).all(|w| w[0].pos < w[1].pos)
        && store.stride() == 2;
    if !ok {
        return Err(malformed("an index that names no point, or steps out of order").into());
    }
    let vertex_ok = |x: u32| (x as usize) <= n;
    let mut seen = store.seen();
    store.check_version(&base, n as u32 + 1, &vertex_ok, &|_| true, &mut seen)?;
    for v in steps.iter().filter_map(|s| s.version.as_ref()) {
        store.check_version(v, n as u32 + 1, &vertex_ok, &|_| true, &mut seen)?;
    }
    Ok(Delaunay {
        inner: Arc::new(Inner {
            parent,
            start,
            base,
            points,
            internal,
            first,
            order,
            steps,
            duplicates,
            dropped,
            store,
            retention,
            stats,
        }),
    })
}
