//! A terrain history as a file ([`ptri_geom::file`], kind [`Kind::Terrain`], variant 0: the
//! store itself): the grid exactly (its heights as doubles, NODATA as NaN), the vertices off
//! the grid, each version's figures and inserted point, the lean record's arenas and each
//! version's root. Reading runs no predicate and no scan: it copies words, rebuilds the
//! build's scaled heights from the grid (an exact power of two, as the build did), and checks
//! that every version only reaches what the file holds.

use super::{Ids, LeanVersions};
use crate::build::{Figures, Rules, Terrain};
use crate::grid::Grid;
use crate::model::{Geo, Insert, Method, NONE, Summary, TinStats};
use ptri_complex::lean::{Store as LeanRecord, Version};
use ptri_geom::file::{FileError, Kind, Reader, Writer, malformed};
use std::sync::Arc;

const STORE: u32 = 0;

impl Terrain {
    /// Every version of this terrain as a history file; [`load`](Terrain::load) gives it back.
    #[must_use]
    pub fn save(&self) -> Vec<u8> {
        let mut w = Writer::new(Kind::Terrain, STORE);
        let g = &self.summary.geo;
        let grid = &g.grid;
        w.u64(grid.width as u64);
        w.u64(grid.height as u64);
        w.f64(grid.cell_size);
        w.f64s(&grid.heights);
        w.f64s(g.extra.as_flattened());
        w.u32(match self.rules.method {
            Method::Flip => 0,
            Method::Lift => 1,
        });
        w.u32(match self.rules.insert {
            Insert::Sample => 0,
            Insert::Circumcenter => 1,
        });
        w.u64(self.base as u64);
        let s = self.summary.stats;
        for x in [
            s.orient_tests,
            s.incircle_tests,
            s.samples_scanned,
            s.flops,
            s.dict_ops,
            s.key_comparisons,
            s.flips,
            s.circumcenters,
        ] {
            w.u64(x);
        }
        w.f64(self.summary.build_ms());
        w.len(self.figures.len());
        for f in &self.figures {
            w.f64(f.max_error);
            w.f64(f.rmse);
            w.u64(f.flops);
        }
        w.u32s(&self.inserted);
        let r = &self.record;
        r.store.write(&mut w);
        w.len(r.versions.len());
        for v in &r.versions {
            v.write(&mut w);
        }
        w.len(r.keys.len());
        for &k in &r.keys {
            w.u64(k);
        }
        w.finish()
    }

    /// A terrain history written by [`save`](Terrain::save), every version as it was.
    ///
    /// # Errors
    /// What is wrong with the file: truncated, not a history file, another format version or
    /// kind, a damaged byte (the checksum), a body that does not hold together.
    pub fn load(bytes: &[u8]) -> Result<Terrain, FileError> {
        read(Reader::open(bytes, Kind::Terrain)?)
    }

    /// [`load`](Terrain::load) past the checksum (the fuzzer's way to the body's checks).
    ///
    /// # Errors
    /// As [`load`](Terrain::load), but for the checksum.
    #[doc(hidden)]
    pub fn load_unchecked(bytes: &[u8]) -> Result<Terrain, FileError> {
        read(Reader::open_unchecked(bytes, Kind::Terrain)?)
    }
}

fn read(mut r: Reader<'_>) -> Result<Terrain, FileError> {
    if r.variant != STORE {
        return Err(malformed(format!("variant {} (this ptri reads 0, the store itself)", r.variant)));
    }
    let width = usize::try_from(r.u64("the grid's width")?).map_err(|_| malformed("the grid's width"))?;
    let height = usize::try_from(r.u64("the grid's height")?).map_err(|_| malformed("the grid's height"))?;
    let cell_size = r.f64("the cell size")?;
    let heights = r.f64s("the heights")?;
    if width.checked_mul(height) != Some(heights.len()) || heights.len() >= u32::MAX as usize / 2 {
        return Err(malformed(format!("a {width} × {height} grid of {} heights", heights.len())));
    }
    if !(cell_size.is_finite() && cell_size > 0.0) || heights.iter().any(|h| h.is_infinite()) {
        return Err(malformed("a cell size or a height that is not finite"));
    }
    let extra = r.f64s("the vertices off the grid")?;
    if !extra.len().is_multiple_of(3) || extra.iter().any(|x| !x.is_finite()) {
        return Err(malformed("the vertices off the grid"));
    }
    let method = match r.u32("the method")? {
        0 => Method::Flip,
        1 => Method::Lift,
        k => return Err(malformed(format!("method {k}"))),
    };
    let insert = match r.u32("the insertion rule")? {
        0 => Insert::Sample,
        1 => Insert::Circumcenter,
        k => return Err(malformed(format!("insertion rule {k}"))),
    };
    if insert == Insert::Circumcenter && method != Method::Lift {
        return Err(malformed("circumcenters inserted by flips"));
    }
    let base = usize::try_from(r.u64("the base")?).map_err(|_| malformed("the base"))?;
    let c: [u64; 8] = r.u64_array("the counters")?;
    let stats = TinStats {
        orient_tests: c[0],
        incircle_tests: c[1],
        samples_scanned: c[2],
        flops: c[3],
        dict_ops: c[4],
        key_comparisons: c[5],
        flips: c[6],
        circumcenters: c[7],
    };
    let build_ms = r.f64("the build time")?;
    let nf = r.len(24, "the versions' figures")?;
    let mut figures = Vec::with_capacity(nf);
    for _ in 0..nf {
        figures.push(Figures { max_error: r.f64("a figure")?, rmse: r.f64("a figure")?, flops: r.u64("a figure")? });
    }
    let inserted = r.u32s("the inserted points")?;
    let store = LeanRecord::read(&mut r)?;
    let nv = r.len(16, "the versions")?;
    let mut versions = Vec::with_capacity(nv);
    for _ in 0..nv {
        versions.push(Version::read(&mut r)?);
    }
    let nk = r.len(8, "the key counts")?;
    let mut keys = Vec::with_capacity(nk);
    for _ in 0..nk {
        keys.push(r.u64("a key count")?);
    }
    r.end()?;
    if nv == 0 || nf != nv || inserted.len() != nv || nk != nv {
        return Err(malformed(format!("{nv} versions with {nf} figures, {} points, {nk} counts", inserted.len())));
    }
    let samples = heights.len();
    let vertices = samples + extra.len() / 3;
    if base > vertices || inserted[1..].iter().any(|&p| p as usize >= vertices) || inserted[0] != NONE {
        return Err(malformed("an inserted point that is not a vertex"));
    }
    let grid = Arc::new(Grid { width, height, cell_size, heights });
    let mut geo = Geo::for_build(grid);
    geo.extra = extra.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let ids = Ids::of(&geo, insert);
    if store.stride() != 2 {
        return Err(malformed("a terrain's lists carry no data"));
    }
    // a key names a vertex (its sample's Morton code, or its index) and only one
    let vertex_ok = |k: u32| {
        let s = ids.sample(k);
        (s as usize) < vertices && ids.key(s) == k
    };
    let mut seen = store.seen();
    for v in &versions {
        store.check_version(v, vertices as u32, &vertex_ok, &|_| true, &mut seen)?;
    }
    let summary = Summary::new(Arc::new(geo), base, figures.iter().map(|f| f.max_error), stats, build_ms);
    Ok(Terrain {
        summary,
        record: LeanVersions { store, versions, keys, ids },
        figures,
        inserted,
        base,
        rules: Rules { method, insert },
    })
}
