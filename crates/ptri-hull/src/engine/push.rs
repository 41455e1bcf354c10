//! Phase 3 of the step: the lit faces in topological order, each pushing its points on, with
//! the planes each face tests against made once per face.

use super::{FaceRead, Lit, NONE, Scratch};
use crate::kernel::{self, Center, Kernel, orient, push_side_with};
use crate::setup::WorkCounts;
use crate::{HullError, Point};

/// How a lit face sends a point on (see `docs/bulldozer.md`), with its planes computed once. One lives
/// on the stack per lit face: its size is no cost, a box would be an allocation per face.
#[allow(clippy::large_enum_variant)]
enum Chooser<K: Kernel> {
    /// One edge leaves: every point takes it.
    One(usize),
    /// Edges k and k+1 leave, sharing vertex w; points on v[k]'s side of (c, p, w) take edge k.
    Two { k: usize, w: Point, plane: K::Plane, reference: i32 },
    /// The source face: sectors cut by the planes (c, p, x), (c, p, y), (c, p, z).
    Three { v: [Point; 3], planes: [K::Plane; 3], r_xy: i32, r_yx: i32, r_zx: i32 },
}

impl<K: Kernel> Chooser<K> {
    fn new(v: [&Point; 3], dir: [i8; 3], c: &Center, p: &Point, ext: &Point, t: &mut u64) -> Chooser<K> {
        let outs = [dir[0] > 0, dir[1] > 0, dir[2] > 0];
        match outs.iter().filter(|&&o| o).count() {
            1 => Chooser::One(outs.iter().position(|&o| o).unwrap_or(0)),
            2 => {
                let missing = outs.iter().position(|&o| !o).unwrap_or(0);
                let k = (missing + 1) % 3;
                let (x, w) = (v[k], v[(k + 1) % 3]);
                let plane = K::plane(&c.at, p, w, ext);
                Chooser::Two { k, w: *w, plane, reference: push_side_with::<K>(&plane, c, p, w, x, t) }
            }
            _ => {
                let planes =
                    [K::plane(&c.at, p, v[0], ext), K::plane(&c.at, p, v[1], ext), K::plane(&c.at, p, v[2], ext)];
                Chooser::Three {
                    v: [*v[0], *v[1], *v[2]],
                    r_xy: push_side_with::<K>(&planes[0], c, p, v[0], v[1], t),
                    r_yx: push_side_with::<K>(&planes[1], c, p, v[1], v[0], t),
                    r_zx: push_side_with::<K>(&planes[2], c, p, v[2], v[0], t),
                    planes,
                }
            }
        }
    }

    #[inline]
    fn edge(&self, c: &Center, p: &Point, q: &Point, t: &mut u64) -> usize {
        match self {
            Chooser::One(k) => *k,
            Chooser::Two { k, w, plane, reference } => {
                if push_side_with::<K>(plane, c, p, w, q, t) == *reference {
                    *k
                } else {
                    (k + 1) % 3
                }
            }
            Chooser::Three { v, planes, r_xy, r_yx, r_zx } => {
                if push_side_with::<K>(&planes[0], c, p, &v[0], q, t) == *r_xy {
                    if push_side_with::<K>(&planes[1], c, p, &v[1], q, t) == *r_yx { 0 } else { 1 }
                } else if push_side_with::<K>(&planes[2], c, p, &v[2], q, t) == *r_zx {
                    2
                } else {
                    1
                }
            }
        }
    }
}

/// The push of one lit face's points: each to the next lit face or to a tent face (or discarded).
struct Push<'a, K: Kernel, F> {
    lit: &'a mut [Lit<F>],
    i: usize,
    nbr: [u32; 3],
    tent_planes: [K::Plane; 3],
    pts: &'a [Point],
    p: u32,
    work: &'a mut WorkCounts,
    discarded: &'a mut u32,
    filtered: &'a mut u64,
}

impl<K: Kernel, F> Push<'_, K, F> {
    #[inline(always)]
    fn run(&mut self, own: &[u32], incoming: &[u32], choose: impl Fn(&Point, &mut u64) -> usize) {
        for list in [own, incoming] {
            for &q in list {
                if q == self.p {
                    continue;
                }
                let qq = &self.pts[q as usize];
                let k = choose(qq, self.filtered);
                let j = self.nbr[k];
                if j != NONE {
                    self.work.point_moves += 1;
                    self.lit[j as usize].incoming.push(q);
                    continue;
                }
                let above = match K::side(&self.tent_planes[k], qq) {
                    Some(sgn) => {
                        *self.filtered += 1;
                        sgn > 0
                    }
                    None => {
                        let v = self.lit[self.i].v;
                        let at = |x: u32| &self.pts[x as usize];
                        let o = orient(at(v[k]), at(v[(k + 1) % 3]), at(self.p), qq);
                        K::note(o);
                        o > 0
                    }
                };
                if above {
                    self.lit[self.i].tent[k].push(q);
                } else {
                    *self.discarded += 1;
                }
            }
        }
    }
}

/// Phase 3: the lit faces in topological order, each pushing its own and its incoming points to
/// the next lit face or to a tent face (or discarding them). Returns the work and the discards.
/// Kept out of line: measured against the step written as one function, OnSphere 1.5% faster and
/// InBall 2% slower at 2M points (2026-12-16), where inlining it was 3% slower on InBall.
#[inline(never)]
pub(super) fn push_points<S: FaceRead>(
    s: &S,
    pts: &[Point],
    c: &Center,
    ext: &Point,
    p: u32,
    n: usize,
    scratch: &mut Scratch<S>,
) -> Result<(WorkCounts, u32), HullError> {
    let pp = &pts[p as usize];
    let at = |i: u32| &pts[i as usize];
    let Scratch { lit, order, indeg, .. } = scratch;
    let lit = &mut lit[..n];
    order.clear();
    order.extend((0..n).filter(|&i| indeg[i] == 0));
    if order.len() != 1 {
        return Err(HullError::Internal(format!("{} sources in the lit DAG of step {p}", order.len())));
    }
    let mut work = WorkCounts::default();
    let mut discarded = 0u32;
    let mut filtered = 0u64;
    let mut head = 0;
    while head < order.len() {
        let i = order[head];
        head += 1;
        work.faces_visited += 1;
        let v = lit[i].v;
        let dir = lit[i].dir;
        let nbr = lit[i].nbr;
        let chooser = Chooser::<S::Kernel>::new([at(v[0]), at(v[1]), at(v[2])], dir, c, pp, ext, &mut filtered);
        let face = lit[i].face.clone();
        let own = s.points(&face);
        let incoming = std::mem::take(&mut lit[i].incoming);
        // the tent planes of this face's horizon edges, made once
        let tent_planes: [<S::Kernel as Kernel>::Plane; 3] = std::array::from_fn(|k| {
            if nbr[k] == NONE { S::Kernel::plane(at(v[k]), at(v[(k + 1) % 3]), pp, ext) } else { S::Kernel::NO_PLANE }
        });
        let mut ctx = Push::<S::Kernel, S::Face> {
            lit: &mut *lit,
            i,
            nbr,
            tent_planes,
            pts,
            p,
            work: &mut work,
            discarded: &mut discarded,
            filtered: &mut filtered,
        };
        match &chooser {
            Chooser::One(k) => ctx.run(own, &incoming, |_, _| *k),
            Chooser::Two { k, w, plane, reference } => ctx.run(own, &incoming, |q, t| {
                if push_side_with::<S::Kernel>(plane, c, pp, w, q, t) == *reference { *k } else { (k + 1) % 3 }
            }),
            three => ctx.run(own, &incoming, |q, t| three.edge(c, pp, q, t)),
        }
        lit[i].incoming = incoming;
        for k in 0..3 {
            let j = nbr[k];
            if dir[k] > 0 && j != NONE {
                indeg[j as usize] -= 1;
                if indeg[j as usize] == 0 {
                    order.push(j as usize);
                }
            }
        }
    }
    kernel::charge_tests(filtered);
    if order.len() != n {
        return Err(HullError::Internal(format!("the lit DAG of step {p} has a cycle")));
    }
    work.points_discarded = u64::from(discarded);
    Ok((work, discarded))
}
