//! Exact verification of a hull snapshot: real code, called from every test and fuzz target.
//!
//! [`check_snapshot`] checks, with exact predicates only:
//! 1. the complex is consistent, closed, a 2-manifold (each vertex's link one cycle), Euler
//!    characteristic 2;
//! 2. every face is positively oriented seen from the center, and every edge is locally convex
//!    (the neighbour's far vertex on or below the face's plane): with (1) the surface bounds a
//!    convex body;
//! 3. every input point that is not pending is on or below the face its ray from the center leaves
//!    through (so inside the body), and every pending point strictly above the face it waits on,
//!    its ray leaving through that face;
//! 4. every hull vertex is an extreme point (its star is neither flat nor a straight ridge).
//!
//! [`check_brute`] adds the quadratic test "every point on or below every face".

use crate::kernel::Center;
use crate::kernel::{orient, orient2};
use crate::setup::HullComplex;
use crate::{FaceStore, Point, PointState, Snapshot};
use ptri_complex::Vertex;
use ptri_complex::backend::Backend;

/// The first invariant a version breaks, by name (as rpds's `InvariantViolation`), so a test can
/// say which one broke; its `Display` is the line the CLI and the package print.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Violation {
    /// The complex itself is inconsistent (a triangle missing a rotation): the complex's words.
    Inconsistent(String),
    /// The surface has a boundary.
    NotClosed,
    /// The Euler characteristic is not 2.
    Euler(i64),
    /// A vertex's link stops.
    LinkBroken(u32),
    /// A vertex's link is more than one cycle.
    LinkNotOneCycle {
        /// The vertex.
        vertex: u32,
        /// The cycle's length from its first neighbour.
        cycle: usize,
        /// Its triangles.
        star: usize,
    },
    /// A face is not oriented outward (the center not strictly below it).
    FaceInward([u32; 3]),
    /// An edge has no twin.
    EdgeMissing(u32, u32),
    /// An edge is reflex: the neighbour's far vertex is above the face.
    Reflex {
        /// The edge.
        edge: (u32, u32),
        /// The face.
        face: [u32; 3],
    },
    /// A pending point is not strictly above the face it waits on.
    PendingNotAbove {
        /// The point (internal numbering).
        point: u32,
        /// Its face.
        face: [u32; 3],
    },
    /// A pending point's ray from the center does not leave through its face.
    PendingRayElsewhere {
        /// The point.
        point: u32,
        /// Its face.
        face: [u32; 3],
    },
    /// No face is left by a point's ray (a broken surface).
    NoExitFace(u32),
    /// A point the version calls inside is above a face.
    Outside {
        /// The point.
        point: u32,
        /// The face.
        face: [u32; 3],
    },
    /// A hull vertex is not an extreme point.
    NotExtreme(u32),
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Violation::Inconsistent(m) => f.write_str(m),
            Violation::NotClosed => f.write_str("the surface is not closed"),
            Violation::Euler(x) => write!(f, "Euler characteristic {x} != 2"),
            Violation::LinkBroken(v) => write!(f, "vertex {v}'s link is broken"),
            Violation::LinkNotOneCycle { vertex, cycle, star } => {
                write!(f, "vertex {vertex}'s link is not a single cycle ({cycle} of {star})")
            }
            Violation::FaceInward(face) => {
                write!(f, "face {face:?} is not oriented outward (center not strictly below)")
            }
            Violation::EdgeMissing(a, b) => write!(f, "edge ({a}, {b}) missing"),
            Violation::Reflex { edge: (a, b), face } => write!(f, "edge ({a}, {b}) of face {face:?} is reflex"),
            Violation::PendingNotAbove { point, face } => {
                write!(f, "pending point {point} is not strictly above its face {face:?}")
            }
            Violation::PendingRayElsewhere { point, face } => {
                write!(f, "pending point {point}'s ray does not leave through its face {face:?}")
            }
            Violation::NoExitFace(q) => write!(f, "no exit face for point {q}"),
            Violation::Outside { point, face } => write!(f, "point {point} is above face {face:?}: outside the hull"),
            Violation::NotExtreme(v) => write!(f, "hull vertex {v} is not an extreme point"),
        }
    }
}

impl std::error::Error for Violation {}

/// The line a caller that speaks in strings prints.
impl From<Violation> for String {
    fn from(v: Violation) -> String {
        v.to_string()
    }
}

/// A version to check: a [`Snapshot`] on any store (or a test's own case).
pub trait Checkable {
    /// The backend of its complex.
    type B: Backend;
    /// Its faces as the paper's complex (internal ids).
    fn hull_complex(&self) -> std::borrow::Cow<'_, HullComplex<Self::B>>;
    /// The points, internal numbering.
    fn internal_points(&self) -> &[Point];
    /// The center, in the coordinates of `internal_points`.
    fn center(&self) -> Center;
    /// Every point's state, internal numbering.
    fn internal_states(&self) -> Vec<PointState>;
    /// Its faces, each once (input indices; by default the complex's own ids).
    fn faces(&self) -> Vec<[u32; 3]> {
        faces(&self.hull_complex())
    }
    /// Its vertices' count.
    fn vertex_count(&self) -> usize {
        self.hull_complex().vertices().len()
    }
}

impl<S: FaceStore> Checkable for Snapshot<S> {
    type B = S::Backend;
    fn hull_complex(&self) -> std::borrow::Cow<'_, HullComplex<S::Backend>> {
        self.as_complex()
    }
    fn internal_points(&self) -> &[Point] {
        Snapshot::internal_points(self)
    }
    fn center(&self) -> Center {
        Snapshot::internal_center(self)
    }
    fn internal_states(&self) -> Vec<PointState> {
        Snapshot::internal_states(self)
    }
    fn faces(&self) -> Vec<[u32; 3]> {
        Snapshot::faces(self)
    }
    fn vertex_count(&self) -> usize {
        Snapshot::vertex_count(self)
    }
}

fn faces<B: Backend>(c: &HullComplex<B>) -> Vec<[u32; 3]> {
    c.simplices(2)
        .unwrap_or_default()
        .iter()
        .map(|s| {
            let v = s.vertices();
            [v[0].id(), v[1].id(), v[2].id()]
        })
        .collect()
}

/// Checks a snapshot as described in the module docs.
///
/// # Errors
/// The first [`Violation`].
pub fn check_snapshot<S: Checkable>(s: &S) -> Result<(), Violation> {
    let c = s.hull_complex();
    let c = &*c;
    let pts = s.internal_points();
    let cen = s.center();
    check_surface(c, pts, &cen)?;
    let fs = faces(c);
    let at = |i: u32| &pts[i as usize];
    // 3. points
    let states = s.internal_states();
    for (q, st) in states.iter().enumerate() {
        let q = q as u32;
        match st {
            PointState::Pending(f) => {
                if orient(at(f[0]), at(f[1]), at(f[2]), at(q)) <= 0 {
                    return Err(Violation::PendingNotAbove { point: q, face: *f });
                }
                if !(0..3).all(|k| cen.orient(at(f[k]), at(f[(k + 1) % 3]), at(q)) >= 0) {
                    return Err(Violation::PendingRayElsewhere { point: q, face: *f });
                }
            }
            PointState::OnHull | PointState::Removed => {}
            PointState::Discarded => {
                let f = exit_face(c, &fs, pts, &cen, at(q)).ok_or(Violation::NoExitFace(q))?;
                if orient(at(f[0]), at(f[1]), at(f[2]), at(q)) > 0 {
                    return Err(Violation::Outside { point: q, face: f });
                }
            }
        }
    }
    // 4. extreme points
    for v in c.vertices() {
        if !is_extreme(c, pts, v) {
            return Err(Violation::NotExtreme(v.id()));
        }
    }
    Ok(())
}

/// Checks (1) and (2) for any hull complex.
///
/// # Errors
/// The first [`Violation`].
pub fn check_surface<B: Backend>(c: &HullComplex<B>, pts: &[Point], cen: &Center) -> Result<(), Violation> {
    c.check_consistent().map_err(Violation::Inconsistent)?;
    if !c.is_closed() {
        return Err(Violation::NotClosed);
    }
    if c.euler_characteristic() != 2 {
        return Err(Violation::Euler(c.euler_characteristic()));
    }
    let at = |i: u32| &pts[i as usize];
    for v in c.vertices() {
        let star = c.grep(0, &ptri_complex::Simplex::vertex(v)).map_err(|e| Violation::Inconsistent(e.to_string()))?;
        // the link is one cycle: follow third -> second around v
        let first = star[0].vertices()[1];
        let mut w = first;
        let mut n = 0;
        loop {
            let (next, _) = c.find_edge(v, w).ok_or(Violation::LinkBroken(v.id()))?;
            w = next;
            n += 1;
            if w == first || n > star.len() {
                break;
            }
        }
        if n != star.len() {
            return Err(Violation::LinkNotOneCycle { vertex: v.id(), cycle: n, star: star.len() });
        }
    }
    for f in faces(c) {
        if cen.side_of(at(f[0]), at(f[1]), at(f[2])) >= 0 {
            return Err(Violation::FaceInward(f));
        }
        for k in 0..3 {
            let (a, b) = (f[k], f[(k + 1) % 3]);
            let (y, _) = c.find_edge(Vertex::from_id(b), Vertex::from_id(a)).ok_or(Violation::EdgeMissing(b, a))?;
            if orient(at(f[0]), at(f[1]), at(f[2]), at(y.id())) > 0 {
                return Err(Violation::Reflex { edge: (a, b), face: f });
            }
        }
    }
    Ok(())
}

/// The quadratic check: every input point on or below every face.
///
/// # Errors
/// The first point above a face ([`Violation::Outside`]).
pub fn check_brute<S: Checkable>(s: &S) -> Result<(), Violation> {
    let pts = s.internal_points();
    let at = |i: u32| &pts[i as usize];
    let states = s.internal_states();
    for f in faces(&s.hull_complex()) {
        for (q, st) in states.iter().enumerate() {
            if matches!(st, PointState::Pending(_) | PointState::Removed) {
                continue;
            }
            if orient(at(f[0]), at(f[1]), at(f[2]), &pts[q]) > 0 {
                return Err(Violation::Outside { point: q as u32, face: f });
            }
        }
    }
    Ok(())
}

fn exit_face<B: Backend>(
    c: &HullComplex<B>,
    fs: &[[u32; 3]],
    pts: &[Point],
    cen: &Center,
    q: &Point,
) -> Option<[u32; 3]> {
    let at = |i: u32| &pts[i as usize];
    let inside = |f: &[u32; 3]| (0..3).all(|k| cen.orient(at(f[k]), at(f[(k + 1) % 3]), q) >= 0);
    // walk first (fast), then scan
    let mut f = *fs.first()?;
    for step in 0..fs.len() + 8 {
        let k = (0..3).map(|j| (j + step) % 3).find(|&k| cen.orient(at(f[k]), at(f[(k + 1) % 3]), q) < 0);
        match k {
            None => return Some(f),
            Some(k) => {
                let (a, b) = (f[k], f[(k + 1) % 3]);
                let (w, _) = c.find_edge(Vertex::from_id(b), Vertex::from_id(a))?;
                f = [b, a, w.id()];
            }
        }
    }
    fs.iter().copied().find(|f| inside(f))
}

/// Whether hull vertex `v` is extreme: its star is not flat, and no two neighbours are collinear
/// with it on opposite sides (a straight ridge through it).
#[must_use]
pub fn is_extreme<B: Backend>(c: &HullComplex<B>, pts: &[Point], v: Vertex) -> bool {
    let at = |i: Vertex| &pts[i.id() as usize];
    let Ok(star) = c.grep(0, &ptri_complex::Simplex::vertex(v)) else {
        return false;
    };
    let nbrs: Vec<Vertex> = star.iter().map(|s| s.vertices()[1]).collect();
    let f0 = star[0].vertices();
    let flat = nbrs.iter().all(|&w| orient(at(f0[0]), at(f0[1]), at(f0[2]), at(w)) == 0);
    if flat {
        return false;
    }
    let pv = at(v);
    for (i, &a) in nbrs.iter().enumerate() {
        for &b in &nbrs[i + 1..] {
            let (pa, pb) = (at(a), at(b));
            let collinear = (0..3).all(|k| orient2(pa, pv, pb, k, (k + 1) % 3) == 0);
            let between = (0..3).all(|k| (pa[k] <= pv[k] && pv[k] <= pb[k]) || (pb[k] <= pv[k] && pv[k] <= pa[k]));
            if collinear && between {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::FaceData;
    use ptri_complex::Simplex;
    use ptri_complex::backend::Trie;

    /// A hand-made version: faces, points, center, states.
    struct Case {
        c: HullComplex<Trie>,
        pts: Vec<Point>,
        cen: Point,
        states: Vec<PointState>,
    }

    impl Checkable for Case {
        type B = Trie;
        fn hull_complex(&self) -> std::borrow::Cow<'_, HullComplex<Trie>> {
            std::borrow::Cow::Borrowed(&self.c)
        }
        fn internal_points(&self) -> &[Point] {
            &self.pts
        }
        fn center(&self) -> Center {
            Center::point(self.cen)
        }
        fn internal_states(&self) -> Vec<PointState> {
            self.states.clone()
        }
    }

    fn complex(faces: &[[u32; 3]]) -> HullComplex<Trie> {
        let mut c = HullComplex::<Trie>::empty();
        for (i, f) in faces.iter().enumerate() {
            let t = Simplex::triangle(Vertex::from_id(f[0]), Vertex::from_id(f[1]), Vertex::from_id(f[2])).unwrap();
            c.add_mut(&t, FaceData { id: i as u32, points: None }).unwrap();
        }
        c
    }

    /// The octahedron's faces, counter-clockwise from outside: vertices +x, -x, +y, -y, +z, -z.
    fn octahedron() -> (Vec<Point>, Vec<[u32; 3]>) {
        let pts = vec![
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
        ];
        let mut faces = Vec::new();
        for x in [0u32, 1] {
            for y in [2u32, 3] {
                for z in [4u32, 5] {
                    // outward when the product of the signs is positive
                    let odd = (x + y + z) % 2 == 1;
                    faces.push(if odd { [x, z, y] } else { [x, y, z] });
                }
            }
        }
        (pts, faces)
    }

    fn case(pts: Vec<Point>, faces: &[[u32; 3]], cen: Point) -> Case {
        let n = pts.len();
        let mut states = vec![PointState::OnHull; n];
        for (i, s) in states.iter_mut().enumerate() {
            if !faces.iter().any(|f| f.contains(&(i as u32))) {
                *s = PointState::Discarded;
            }
        }
        Case { c: complex(faces), pts, cen, states }
    }

    /// The check fails with the violation `want` names (its variant), saying `words`.
    fn fails(c: &Case, want: fn(&Violation) -> bool, words: &str) {
        let e = check_snapshot(c).expect_err(words);
        assert!(want(&e), "{e:?} is not the violation expected ({words})");
        assert!(e.to_string().contains(words), "'{e}' should say '{words}'");
    }

    #[test]
    fn the_hull_verifier_rejects_each_defect_it_exists_to_catch() {
        let (pts, faces) = octahedron();
        let good = case(pts.clone(), &faces, [0.0; 3]);
        check_snapshot(&good).unwrap();
        check_brute(&good).unwrap();
        // every face turned inward
        let inward: Vec<[u32; 3]> = faces.iter().map(|f| [f[0], f[2], f[1]]).collect();
        fails(&case(pts.clone(), &inward, [0.0; 3]), |v| matches!(v, Violation::FaceInward(_)), "not oriented outward");
        // an open surface
        fails(&case(pts.clone(), &faces[1..], [0.0; 3]), |v| *v == Violation::NotClosed, "not closed");
        // a reflex edge: +x pushed in past the square of its neighbours (a dent), the center
        // still inside
        let mut dented = pts.clone();
        dented[0] = [-0.2, 0.0, 0.0];
        fails(&case(dented, &faces, [-0.6, 0.0, 0.0]), |v| matches!(v, Violation::Reflex { .. }), "reflex");
        // a point outside that the version says is inside
        let mut outside = pts.clone();
        outside.push([2.0, 2.0, 2.0]);
        let c = case(outside, &faces, [0.0; 3]);
        fails(&c, |v| matches!(v, Violation::Outside { point: 6, .. }), "outside the hull");
        assert!(check_brute(&c).is_err());
        // a pending point on a face it is below, and one whose ray leaves through another face
        let f = faces[0]; // the +x +y +z face
        let below = |v: &Violation| matches!(v, Violation::PendingNotAbove { point: 6, .. });
        let elsewhere = |v: &Violation| matches!(v, Violation::PendingRayElsewhere { point: 6, .. });
        for (q, want, words) in [
            ([-0.5, -0.5, -0.5], below as fn(&Violation) -> bool, "not strictly above"),
            ([3.0, -0.01, 0.01], elsewhere, "ray does not leave"),
        ] {
            let mut p = pts.clone();
            p.push(q);
            let mut c = case(p, &faces, [0.0; 3]);
            c.states[6] = PointState::Pending(f);
            fails(&c, want, words);
        }
        // a vertex in the middle of a face: not an extreme point
        let mut flat = pts.clone();
        flat.push([0.25, 0.25, 0.5]); // on the face's plane x + y + z = 1, exactly
        let [a, b, c] = f;
        let mut split: Vec<[u32; 3]> = faces[1..].to_vec();
        split.extend([[a, b, 6], [b, c, 6], [c, a, 6]]);
        fails(&case(flat, &split, [0.0; 3]), |v| *v == Violation::NotExtreme(6), "not an extreme point");
    }
}
