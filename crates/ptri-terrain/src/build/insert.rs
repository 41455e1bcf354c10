//! The two Delaunay steps of an insertion, written once over where the triangles live
//! ([`Tin`]): which predicate comes next and what it decides is here; how a triangle is found or
//! written is the store's.

use super::store::Tin;
use crate::kernel::TinStats;
use crate::model::{Geo, Method};

/// The buffers of one insertion, kept between insertions.
pub(crate) struct Scratch<T> {
    check: Vec<T>,
    lit: Vec<T>,
    todo: Vec<(T, usize)>,
    fan: Vec<(u32, u32, Option<T>)>,
}

impl<T> Default for Scratch<T> {
    fn default() -> Self {
        Scratch { check: Vec::new(), lit: Vec::new(), todo: Vec::new(), fan: Vec::new() }
    }
}

/// Inserts `p`, which lies in (or on an edge of) triangle `t0`, by `method`.
pub(crate) fn insert<S: Tin>(
    s: &mut S,
    g: &Geo,
    st: &mut TinStats,
    buf: &mut Scratch<S::Tri>,
    method: Method,
    p: u32,
    t0: S::Tri,
) {
    match method {
        Method::Flip => flip_in(s, g, st, buf, p, t0),
        Method::Lift => lift(s, g, st, buf, p, t0),
    }
}

/// Splits the triangle (or the edge) that holds `p`, then flips the edges opposite `p` while
/// they fail the exact `incircle` test (Lawson), newest first.
fn flip_in<S: Tin>(s: &mut S, g: &Geo, st: &mut TinStats, buf: &mut Scratch<S::Tri>, p: u32, t0: S::Tri) {
    let check = &mut buf.check;
    check.clear();
    let t = s.corners(t0);
    let o: [i64; 3] = std::array::from_fn(|k| g.orient_sign(t[k], t[(k + 1) % 3], p, st));
    match (0..3).find(|&k| o[k] == 0) {
        Some(k) => {
            let (near, far) = s.split_edge(g, st, t0, k, p);
            check.extend(near);
            check.extend(far.into_iter().flatten());
        }
        None => check.extend(s.split_triangle(g, st, t0, p)),
    }
    while let Some(a) = check.pop() {
        // triangle (u, v, p), unless a flip took it; is the corner across (u, v) inside its circle?
        let Some((b, j)) = s.across(a, 0) else { continue };
        if !s.holds(a, p) {
            continue;
        }
        let [u, v, _] = s.corners(a);
        let q = s.corners(b)[(j + 2) % 3];
        if g.incircle_sign(u, v, p, q, st) > 0 {
            st.flips += 1;
            check.extend(s.flip(g, st, a, b, j));
        }
    }
}

/// The paper's step on the lifted samples: the triangles whose circumcircle strictly holds `p`
/// (lit: lifted `orient3d` is `incircle`), found from `t0` across their edges, each triangle's
/// edges taken from the one it was reached by, are replaced by the fan from `p` to the cavity's
/// boundary; a border edge of the grid that `p` lies on is split (no triangle on it).
fn lift<S: Tin>(s: &mut S, g: &Geo, st: &mut TinStats, buf: &mut Scratch<S::Tri>, p: u32, t0: S::Tri) {
    let (lit, todo, fan) = (&mut buf.lit, &mut buf.todo, &mut buf.fan);
    lit.clear();
    todo.clear();
    fan.clear();
    lit.push(t0);
    todo.push((t0, 0));
    while let Some((f, first)) = todo.pop() {
        for j in 0..3 {
            let k = (first + j) % 3;
            let c = s.corners(f);
            let (u, v) = (c[k], c[(k + 1) % 3]);
            let Some((n, e)) = s.across(f, k) else {
                // the grid's border: split where p lies on it
                if g.orient_sign(u, v, p, st) != 0 {
                    fan.push((u, v, None));
                }
                continue;
            };
            if lit.contains(&n) {
                continue;
            }
            let q = s.corners(n)[(e + 2) % 3];
            if g.incircle_sign(v, u, q, p, st) > 0 {
                lit.push(n);
                todo.push((n, e));
            } else {
                fan.push((u, v, Some(n)));
            }
        }
    }
    s.fill(g, st, p, lit, fan);
}
