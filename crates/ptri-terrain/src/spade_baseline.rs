//! The same greedy insertion on spade's ephemeral `DelaunayTriangulation`: the Delaunay oracle of
//! the tests and the baseline for what persistence costs.

use crate::grid::Grid;
use crate::model::{Geo, Limits, TinStats};
use spade::handles::FixedVertexHandle;
use spade::{DelaunayTriangulation, Point2, PositionInTriangulation, Triangulation};
use std::collections::{BinaryHeap, HashMap};
use std::sync::Arc;

/// The result of a spade build.
#[derive(Clone, Debug)]
pub struct SpadeResult {
    /// Points inserted (corners included).
    pub points: usize,
    /// Final triangles.
    pub triangles: usize,
    /// Final max error.
    pub max_error: f64,
    /// Final triangles, as sorted sample-index triples.
    pub faces: Vec<[u32; 3]>,
    /// Scan-conversion counters (spade's own work is not counted).
    pub stats: TinStats,
    /// Build time in ms.
    pub build_ms: f64,
}

#[derive(PartialEq)]
struct Cand(f64, u32, [u32; 3]);
impl Eq for Cand {}
impl PartialOrd for Cand {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cand {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0).then_with(|| o.1.cmp(&self.1)).then_with(|| o.2.cmp(&self.2))
    }
}

fn sorted(mut t: [u32; 3]) -> [u32; 3] {
    t.sort_unstable();
    t
}

/// The state of a spade build: the triangulation, each vertex's sample, each face's worst
/// sample, and the candidates (stale ones dropped as they surface).
struct Greedy {
    geo: Geo,
    dt: DelaunayTriangulation<Point2<f64>>,
    sample_of: HashMap<FixedVertexHandle, u32>,
    faces: HashMap<[u32; 3], (u32, f64)>,
    heap: BinaryHeap<Cand>,
    stats: TinStats,
}

impl Greedy {
    fn point(&self, i: u32) -> Point2<f64> {
        let (u, v) = self.geo.uv(i);
        Point2::new(u as f64, v as f64)
    }

    fn samples(
        &self,
        f: spade::handles::FaceHandle<'_, spade::handles::InnerTag, Point2<f64>, (), (), ()>,
    ) -> [u32; 3] {
        f.vertices().map(|v| self.sample_of[&v.fix()])
    }

    fn insert(&mut self, i: u32) -> Option<FixedVertexHandle> {
        let hnd = self.dt.insert(self.point(i)).ok();
        if let Some(hnd) = hnd {
            self.sample_of.insert(hnd, i);
        }
        hnd
    }

    /// Scans every face (`around` = `None`) or the faces around vertex `around`.
    fn rescan(&mut self, around: Option<FixedVertexHandle>) {
        let list: Vec<[u32; 3]> = match around {
            None => self.dt.inner_faces().map(|f| self.samples(f)).collect(),
            Some(v) => {
                self.dt.vertex(v).out_edges().filter_map(|e| e.face().as_inner()).map(|f| self.samples(f)).collect()
            }
        };
        for t in list {
            let info = self.geo.scan(t, &mut self.stats);
            let key = sorted(t);
            self.faces.insert(key, (info.cand, info.err));
            if info.cand != u32::MAX {
                self.heap.push(Cand(info.err, info.cand, key));
            }
        }
    }

    /// The top candidate whose face still exists.
    fn pop_alive(&mut self) -> Option<Cand> {
        loop {
            let c = self.heap.pop()?;
            let alive = match self.dt.locate(self.point(c.1)) {
                PositionInTriangulation::OnFace(f) => sorted(self.samples(self.dt.face(f))) == c.2,
                PositionInTriangulation::OnEdge(e) => {
                    let e = self.dt.directed_edge(e);
                    [e.face(), e.rev().face()]
                        .iter()
                        .filter_map(|f| f.as_inner())
                        .any(|f| sorted(self.samples(f)) == c.2)
                }
                _ => false,
            };
            if alive {
                return Some(c);
            }
        }
    }
}

/// Greedy insertion with spade until `limits`.
#[must_use]
pub fn build(grid: Arc<Grid>, limits: Limits) -> SpadeResult {
    let started = crate::model::clock();
    let geo = Geo::new(grid);
    let (w, h) = (geo.grid.width as i64, geo.grid.height as i64);
    if w < 2 || h < 2 {
        let stats = TinStats::default();
        return SpadeResult {
            points: (w * h) as usize,
            triangles: 0,
            max_error: 0.0,
            faces: Vec::new(),
            stats,
            build_ms: 0.0,
        };
    }
    let corners = [geo.index(0, 0), geo.index(w - 1, 0), geo.index(w - 1, h - 1), geo.index(0, h - 1)];
    let mut g = Greedy {
        geo,
        dt: DelaunayTriangulation::new(),
        sample_of: HashMap::new(),
        faces: HashMap::new(),
        heap: BinaryHeap::new(),
        stats: TinStats::default(),
    };
    for c in corners {
        g.insert(c);
    }
    g.rescan(None);
    let mut points = 4;
    let max_error = loop {
        let Some(c) = g.pop_alive() else { break 0.0 };
        if c.0 <= limits.max_error || points >= limits.max_points || g.dt.num_inner_faces() + 2 > limits.max_triangles {
            break c.0;
        }
        g.faces.remove(&c.2);
        let v = g.insert(c.1);
        points += 1;
        g.rescan(v);
    };
    let mut out: Vec<[u32; 3]> = g.dt.inner_faces().map(|f| sorted(g.samples(f))).collect();
    out.sort_unstable();
    let stats = g.stats;
    SpadeResult { points, triangles: out.len(), max_error, faces: out, stats, build_ms: crate::model::since(started) }
}
