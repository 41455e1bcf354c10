//! Oriented simplices (the paper's `SIMPLEX` signature, Figure 2).
//!
//! A `d`-simplex is `d + 1` distinct vertices, *apex first*. Two orderings denote the same oriented
//! simplex when they differ by an even permutation; [`Simplex`]'s `Eq`, `Ord` and `Hash` compare
//! oriented simplices (so `(a, b, c) == (b, c, a)` but `(a, b, c) != (a, c, b)`), while
//! [`vertices`](Simplex::vertices) keeps the order it was built with.
//!
//! ```text
//!        c                 faces((a,b,c)) = (b,c), (c,a), (a,b)    (the boundary, counter-clockwise)
//!       / \                orders((a,b,c)) = (a,b,c), (b,c,a), (c,a,b)
//!      /   \               flip((a,b,c))   = (a,c,b)
//!     a-----b              down((a,b,c))   = (a, (b,c))   join(a, (b,c)) = (a,b,c)
//! ```

use crate::Vertex;
use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};

/// What went wrong in a complex or simplex operation. Nothing is ever changed by a call that
/// returns an error.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ComplexError {
    /// A simplex was given the same vertex twice.
    RepeatedVertex(Vertex),
    /// A simplex needs between 1 and `MAX_DIM + 1` vertices; this many were given.
    BadVertexCount(usize),
    /// The operation needs a simplex of dimension `expected` and was given one of dimension `found`.
    WrongDimension {
        /// The dimension the operation works on.
        expected: usize,
        /// The dimension of the simplex given.
        found: usize,
    },
    /// `add` of a triangle one of whose oriented edges already belongs to another triangle (in an
    /// oriented manifold each oriented edge bounds at most one triangle).
    EdgeInUse {
        /// The oriented edge, as given by the new triangle.
        edge: (Vertex, Vertex),
        /// The triangle already using it.
        by: Simplex,
    },
    /// `rem`, `update` or `data` of a simplex that is not in the complex.
    NotFound(Simplex),
}

impl fmt::Display for ComplexError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ComplexError::RepeatedVertex(v) => write!(f, "vertex {v} appears twice in a simplex"),
            ComplexError::BadVertexCount(n) => {
                write!(f, "a simplex needs 1 to {} vertices, got {n}", crate::MAX_DIM + 1)
            }
            ComplexError::WrongDimension { expected, found } => {
                write!(f, "expected a simplex of dimension {expected}, got dimension {found}")
            }
            ComplexError::EdgeInUse { edge, by } => {
                write!(f, "oriented edge ({}, {}) is already used by triangle {by}", edge.0, edge.1)
            }
            ComplexError::NotFound(s) => write!(f, "simplex {s} is not in the complex"),
        }
    }
}

impl std::error::Error for ComplexError {}

/// The largest dimension a [`Simplex`] can have (a tetrahedron). The complex itself is 2-dimensional.
pub const MAX_DIM: usize = 3;

/// An oriented simplex of dimension 0 to [`MAX_DIM`]. `Copy`, no allocation.
#[derive(Copy, Clone)]
pub struct Simplex {
    len: u8,
    v: [Vertex; MAX_DIM + 1],
}

const PAD: Vertex = Vertex::from_id(0);

impl Simplex {
    /// The simplex with these vertices, apex first.
    ///
    /// # Errors
    /// [`ComplexError::BadVertexCount`] for 0 or more than `MAX_DIM + 1` vertices,
    /// [`ComplexError::RepeatedVertex`] if a vertex repeats.
    #[allow(clippy::self_named_constructors)] // the paper's name
    pub fn simplex(vertices: &[Vertex]) -> Result<Simplex, ComplexError> {
        let n = vertices.len();
        if n == 0 || n > MAX_DIM + 1 {
            return Err(ComplexError::BadVertexCount(n));
        }
        for (i, &a) in vertices.iter().enumerate() {
            if vertices[..i].contains(&a) {
                return Err(ComplexError::RepeatedVertex(a));
            }
        }
        let mut v = [PAD; MAX_DIM + 1];
        v[..n].copy_from_slice(vertices);
        Ok(Simplex { len: n as u8, v })
    }

    /// The vertex `a` as a 0-simplex.
    #[must_use]
    pub fn vertex(a: Vertex) -> Simplex {
        Simplex { len: 1, v: [a, PAD, PAD, PAD] }
    }

    /// The oriented edge `(a, b)`.
    ///
    /// # Errors
    /// [`ComplexError::RepeatedVertex`] if `a == b`.
    pub fn edge(a: Vertex, b: Vertex) -> Result<Simplex, ComplexError> {
        Simplex::simplex(&[a, b])
    }

    /// The oriented triangle `(a, b, c)`.
    ///
    /// # Errors
    /// [`ComplexError::RepeatedVertex`] if two of the vertices are equal.
    pub fn triangle(a: Vertex, b: Vertex, c: Vertex) -> Result<Simplex, ComplexError> {
        Simplex::simplex(&[a, b, c])
    }

    /// The oriented triangle of three vertex ids (the door for callers that number vertices
    /// with plain `u32`s: the hull's points, the terrain's samples).
    ///
    /// # Errors
    /// [`ComplexError::RepeatedVertex`] if two ids are equal.
    pub fn from_ids(ids: [u32; 3]) -> Result<Simplex, ComplexError> {
        Simplex::triangle(Vertex::from_id(ids[0]), Vertex::from_id(ids[1]), Vertex::from_id(ids[2]))
    }

    /// A triangle's three vertex ids, in its order (`None` for another dimension).
    #[must_use]
    pub fn ids(&self) -> Option<[u32; 3]> {
        (self.len == 3).then(|| [self.v[0].id(), self.v[1].id(), self.v[2].id()])
    }

    /// Unchecked constructor for callers that already know the vertices are distinct.
    pub(crate) fn raw(vertices: &[Vertex]) -> Simplex {
        debug_assert!(Simplex::simplex(vertices).is_ok());
        let mut v = [PAD; MAX_DIM + 1];
        v[..vertices.len()].copy_from_slice(vertices);
        Simplex { len: vertices.len() as u8, v }
    }

    /// The dimension: the number of vertices minus one.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.len as usize - 1
    }

    /// The vertices, apex first, in the order this simplex was built with.
    #[must_use]
    pub fn vertices(&self) -> &[Vertex] {
        &self.v[..self.len as usize]
    }

    /// The apex (first vertex).
    #[must_use]
    pub fn apex(&self) -> Vertex {
        self.v[0]
    }

    /// Whether `v` is one of the vertices.
    #[must_use]
    pub fn contains(&self, v: Vertex) -> bool {
        self.vertices().contains(&v)
    }

    /// Splits off the apex: `(v0, (v1, .., vd))`, the inverse of [`join`](Self::join).
    /// `None` for a 0-simplex (the empty simplex is not represented).
    #[must_use]
    pub fn down(&self) -> Option<(Vertex, Simplex)> {
        if self.len <= 1 {
            return None;
        }
        Some((self.v[0], Simplex::raw(&self.vertices()[1..])))
    }

    /// The simplex with apex `v` over `facet`: `(v, f0, .., fk)`.
    ///
    /// # Errors
    /// [`ComplexError::RepeatedVertex`] if `v` is in `facet`, [`ComplexError::BadVertexCount`] if
    /// the result would exceed [`MAX_DIM`].
    pub fn join(v: Vertex, facet: &Simplex) -> Result<Simplex, ComplexError> {
        let n = facet.len as usize;
        if n > MAX_DIM {
            return Err(ComplexError::BadVertexCount(n + 1));
        }
        if facet.contains(v) {
            return Err(ComplexError::RepeatedVertex(v));
        }
        let mut out = [PAD; MAX_DIM + 1];
        out[0] = v;
        out[1..=n].copy_from_slice(facet.vertices());
        Ok(Simplex { len: n as u8 + 1, v: out })
    }

    /// The `d + 1` orderings of this oriented simplex that put each vertex first in turn, in vertex
    /// order, all with the same orientation (for a triangle: its three rotations). An edge has no
    /// even permutation that moves its apex, so its second order is the reversed edge.
    pub fn orders(&self) -> impl Iterator<Item = Simplex> + '_ {
        let n = self.len as usize;
        (0..n).map(move |i| {
            let mut out = [PAD; MAX_DIM + 1];
            for (j, slot) in out[..n].iter_mut().enumerate() {
                *slot = self.v[(i + j) % n];
            }
            // A rotation by i of n items has sign (-1)^(i (n - 1)); fix odd ones by a swap of the
            // last two (which never moves the apex).
            if n >= 3 && (i * (n - 1)) % 2 == 1 {
                out.swap(n - 2, n - 1);
            }
            Simplex { len: n as u8, v: out }
        })
    }

    /// The boundary facets with their induced orientation: the facet opposite each vertex, in vertex
    /// order. For a triangle `(a, b, c)`: `(b, c), (c, a), (a, b)`. Empty for a 0-simplex.
    pub fn faces(&self) -> impl Iterator<Item = Simplex> + '_ {
        self.orders().filter_map(|o| o.down().map(|(_, f)| f))
    }

    /// The same vertices with the opposite orientation (the last two swapped; a 0-simplex is its
    /// own flip).
    #[must_use]
    pub fn flip(&self) -> Simplex {
        let mut out = *self;
        let n = self.len as usize;
        if n >= 2 {
            out.v.swap(n - 2, n - 1);
        }
        out
    }

    /// The canonical ordering of this oriented simplex: smallest vertex first, then ascending,
    /// except that an odd orientation swaps the last two.
    #[must_use]
    pub fn canonical(&self) -> Simplex {
        let n = self.len as usize;
        let mut out = *self;
        // insertion sort counting transpositions
        let mut odd = false;
        for i in 1..n {
            let mut j = i;
            while j > 0 && out.v[j - 1] > out.v[j] {
                out.v.swap(j - 1, j);
                odd = !odd;
                j -= 1;
            }
        }
        if odd && n >= 2 {
            out.v.swap(n - 2, n - 1);
        }
        out
    }

    /// A total order on oriented simplices: by dimension, then by canonical vertex sequence.
    /// `Equal` exactly when the two denote the same oriented simplex.
    #[must_use]
    pub fn compare(&self, other: &Simplex) -> Ordering {
        self.len.cmp(&other.len).then_with(|| self.canonical().vertices().cmp(other.canonical().vertices()))
    }

    /// Whether `other` has the same vertex set (either orientation).
    #[must_use]
    pub fn same_vertices(&self, other: &Simplex) -> bool {
        self.len == other.len && self.vertices().iter().all(|&v| other.contains(v))
    }
}

impl PartialEq for Simplex {
    fn eq(&self, other: &Self) -> bool {
        self.compare(other) == Ordering::Equal
    }
}

impl Eq for Simplex {}

impl PartialOrd for Simplex {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Simplex {
    fn cmp(&self, other: &Self) -> Ordering {
        self.compare(other)
    }
}

impl Hash for Simplex {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.canonical().vertices().hash(state);
    }
}

impl fmt::Debug for Simplex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl fmt::Display for Simplex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "(")?;
        for (i, v) in self.vertices().iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{v}")?;
        }
        write!(f, ")")
    }
}

#[cfg(test)]
mod test {
    use super::*;

    fn v(i: u32) -> Vertex {
        Vertex::from_id(i)
    }

    #[test]
    fn rotations_are_equal_reflections_are_not() {
        let t = Simplex::triangle(v(1), v(2), v(3)).unwrap();
        for o in t.orders() {
            assert_eq!(o, t);
        }
        assert_ne!(t.flip(), t);
        assert_eq!(t.orders().map(|o| o.apex()).collect::<Vec<_>>(), [v(1), v(2), v(3)]);
    }

    #[test]
    fn faces_of_a_triangle_are_its_ccw_edges() {
        let t = Simplex::triangle(v(1), v(2), v(3)).unwrap();
        let f: Vec<Vec<Vertex>> = t.faces().map(|e| e.vertices().to_vec()).collect();
        assert_eq!(f, vec![vec![v(2), v(3)], vec![v(3), v(1)], vec![v(1), v(2)]]);
    }

    #[test]
    fn orders_of_a_tetrahedron_keep_orientation() {
        let t = Simplex::simplex(&[v(0), v(1), v(2), v(3)]).unwrap();
        let apexes: Vec<Vertex> = t.orders().map(|o| o.apex()).collect();
        assert_eq!(apexes, [v(0), v(1), v(2), v(3)]);
        for o in t.orders() {
            assert_eq!(o, t, "{o} should equal {t}");
            assert_ne!(o.flip(), t);
        }
        // boundary of a tetrahedron: every edge is used once in each direction
        let mut edges = Vec::new();
        for f in t.faces() {
            for e in f.faces() {
                edges.push((e.vertices()[0], e.vertices()[1]));
            }
        }
        for &(a, b) in &edges {
            assert!(edges.contains(&(b, a)), "edge ({a},{b}) has no twin");
        }
    }

    #[test]
    fn down_and_join_are_inverse() {
        let t = Simplex::triangle(v(4), v(7), v(5)).unwrap();
        let (a, f) = t.down().unwrap();
        let back = Simplex::join(a, &f).unwrap();
        assert_eq!(back.vertices(), t.vertices());
        assert!(Simplex::vertex(v(1)).down().is_none());
        assert_eq!(Simplex::join(v(7), &f), Err(ComplexError::RepeatedVertex(v(7))));
    }

    #[test]
    fn bad_simplices_are_errors() {
        assert_eq!(Simplex::simplex(&[]), Err(ComplexError::BadVertexCount(0)));
        assert_eq!(Simplex::simplex(&[v(0), v(1), v(2), v(3), v(4)]), Err(ComplexError::BadVertexCount(5)));
        assert_eq!(Simplex::triangle(v(0), v(1), v(0)), Err(ComplexError::RepeatedVertex(v(0))));
    }

    #[test]
    fn compare_is_a_total_order_on_oriented_simplices() {
        let a = Simplex::triangle(v(3), v(1), v(2)).unwrap();
        let b = Simplex::triangle(v(1), v(2), v(3)).unwrap();
        let c = Simplex::triangle(v(1), v(3), v(2)).unwrap();
        assert_eq!(a.compare(&b), Ordering::Equal);
        assert_ne!(b.compare(&c), Ordering::Equal);
        assert_eq!(b.compare(&c), c.compare(&b).reverse());
        assert_eq!(a.canonical().vertices(), [v(1), v(2), v(3)]);
        assert_eq!(c.canonical().vertices(), [v(1), v(3), v(2)]);
        let e = Simplex::edge(v(1), v(2)).unwrap();
        assert_eq!(e.compare(&b), Ordering::Less);
    }

    #[test]
    fn the_u32_door() {
        let t = Simplex::from_ids([4, 9, 2]).unwrap();
        assert_eq!(t.ids(), Some([4, 9, 2]));
        assert_eq!(t, Simplex::triangle(v(4), v(9), v(2)).unwrap());
        assert!(Simplex::from_ids([4, 9, 4]).is_err());
        assert_eq!(Simplex::edge(v(1), v(2)).unwrap().ids(), None);
    }
}
