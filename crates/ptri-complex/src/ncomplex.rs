//! Complexes of any dimension, built as the paper builds them (Section 2): a 1-complex directly,
//! and an n-complex from an (n − 1)-complex by a "bootstrapping functor" — a persistent
//! red-black map from each vertex to the (n − 1)-complex of the simplices it is the apex of (its
//! link, each face carrying the n-simplex's data).
//!
//! An oriented n-simplex `[v0, …, vn]` is stored under each of its vertices as apex, in the order
//! of the same orientation (an even permutation with that vertex first); the rest goes into the
//! apex's link, which stores it the same way. A triangle is so stored under its three rotations
//! (the paper's 2-complex), a tetrahedron under its 12 even orderings. Each oriented facet is the
//! face of at most one simplex of the same orientation (a 1-complex maps a vertex to at most one
//! edge out of it), so [`SimpComp::find`] is a lookup.
//!
//! [`Complex`](crate::Complex) is the 2-complex implemented directly, as the paper does "for
//! reasons of efficiency"; [`NComplex2`] is the same complex from the construction, and the tests
//! hold the two to the same model.

use crate::{ComplexError, Vertex};
use rpds::RedBlackTreeMapSync;

/// The paper's `SIMPCOMP` for complexes of dimension [`DIM`](SimpComp::DIM): the simplices it
/// holds have `DIM + 1` vertices. Every operation returns a new complex; none changes `self`.
pub trait SimpComp: Clone + Sized {
    /// The data on each top simplex.
    type Data: Clone;
    /// The dimension of the complex (the paper's `dim`).
    const DIM: usize;
    /// The empty complex.
    fn empty() -> Self;
    /// Whether it has no simplex.
    fn is_empty(&self) -> bool;
    /// The complex with the oriented simplex `s` added, carrying `data`.
    ///
    /// # Errors
    /// A wrong vertex count, a repeated vertex, or an oriented facet of `s` already bounding a
    /// simplex of the same orientation.
    fn add(&self, s: &[Vertex], data: Self::Data) -> Result<Self, ComplexError>;
    /// The complex without `s` (in any ordering of its orientation), and `s`'s data.
    ///
    /// # Errors
    /// A wrong vertex count, or `s` not in the complex.
    fn rem(&self, s: &[Vertex]) -> Result<(Self, Self::Data), ComplexError>;
    /// The data of `s` (in any ordering of its orientation), `None` if absent.
    fn data(&self, s: &[Vertex]) -> Option<&Self::Data>;
    /// The simplex having the oriented facet `f` (`DIM` vertices) as a face with the induced
    /// orientation: `f` followed by its last vertex, and its data.
    fn find(&self, f: &[Vertex]) -> Option<(Vec<Vertex>, &Self::Data)>;
    /// Every simplex once (smallest vertex first, in its orientation), with its data.
    fn simplices(&self) -> Vec<(Vec<Vertex>, &Self::Data)>;
    /// The paper's `grep`: the top simplices having the simplex with vertices `s` (of any
    /// dimension up to `DIM`) as a face.
    fn grep(&self, s: &[Vertex]) -> Vec<Vec<Vertex>> {
        if s.is_empty() {
            return Vec::new();
        }
        self.simplices().into_iter().map(|(t, _)| t).filter(|t| s.iter().all(|v| t.contains(v))).collect()
    }
    /// The paper's `update`: `s` carrying `f` of its data.
    ///
    /// # Errors
    /// As [`rem`](SimpComp::rem).
    fn update(&self, s: &[Vertex], f: impl FnOnce(&Self::Data) -> Self::Data) -> Result<Self, ComplexError> {
        let (c, d) = self.rem(s)?;
        c.add(s, f(&d))
    }
}

/// `s` as a [`Simplex`](crate::Simplex) for an error (its first four vertices).
fn simplex_of(s: &[Vertex]) -> crate::Simplex {
    crate::Simplex::raw(&s[..s.len().min(crate::MAX_DIM + 1)])
}

fn check(s: &[Vertex], n: usize) -> Result<(), ComplexError> {
    if s.len() != n + 1 {
        return Err(ComplexError::WrongDimension { expected: n, found: s.len().saturating_sub(1) });
    }
    for (i, v) in s.iter().enumerate() {
        if s[..i].contains(v) {
            return Err(ComplexError::RepeatedVertex(*v));
        }
    }
    Ok(())
}

/// The ordering of `s` with `s[i]` first and the same orientation (`s.len() ≥ 3`, or `i = 0`).
fn order(s: &[Vertex], i: usize) -> Vec<Vertex> {
    let mut o: Vec<Vertex> = Vec::with_capacity(s.len());
    o.push(s[i]);
    o.extend(s[..i].iter().chain(&s[i + 1..]));
    // moving s[i] to the front is i transpositions: fix an odd count with one more
    if i % 2 == 1 {
        let n = o.len();
        o.swap(n - 2, n - 1);
    }
    o
}

/// The 1-complex, implemented directly: each vertex is the tail of at most one oriented edge.
#[derive(Clone, Debug)]
pub struct OneComplex<T: Clone> {
    map: RedBlackTreeMapSync<Vertex, (Vertex, T)>,
}

impl<T: Clone + Send + Sync> SimpComp for OneComplex<T> {
    type Data = T;
    const DIM: usize = 1;

    fn empty() -> Self {
        OneComplex { map: RedBlackTreeMapSync::new_sync() }
    }
    fn is_empty(&self) -> bool {
        self.map.is_empty()
    }
    fn add(&self, s: &[Vertex], data: T) -> Result<Self, ComplexError> {
        check(s, 1)?;
        if let Some((w, _)) = self.map.get(&s[0]) {
            return Err(ComplexError::EdgeInUse { edge: (s[0], s[1]), by: simplex_of(&[s[0], *w]) });
        }
        Ok(OneComplex { map: self.map.insert(s[0], (s[1], data)) })
    }
    fn rem(&self, s: &[Vertex]) -> Result<(Self, T), ComplexError> {
        check(s, 1)?;
        match self.map.get(&s[0]) {
            Some((w, d)) if *w == s[1] => Ok((OneComplex { map: self.map.remove(&s[0]) }, d.clone())),
            _ => Err(ComplexError::NotFound(simplex_of(s))),
        }
    }
    fn data(&self, s: &[Vertex]) -> Option<&T> {
        if s.len() != 2 {
            return None;
        }
        self.map.get(&s[0]).filter(|(w, _)| *w == s[1]).map(|(_, d)| d)
    }
    fn find(&self, f: &[Vertex]) -> Option<(Vec<Vertex>, &T)> {
        let [a] = f else { return None };
        self.map.get(a).map(|(w, d)| (vec![*a, *w], d))
    }
    fn simplices(&self) -> Vec<(Vec<Vertex>, &T)> {
        self.map.iter().map(|(a, (w, d))| (vec![*a, *w], d)).collect()
    }
}

/// The bootstrapping functor: the complex one dimension up from `C`, as a persistent map from
/// each vertex to the `C` of the simplices it is the apex of.
#[derive(Clone, Debug)]
pub struct Up<C: SimpComp> {
    map: RedBlackTreeMapSync<Vertex, C>,
}

impl<C: SimpComp + Send + Sync> SimpComp for Up<C> {
    type Data = C::Data;
    const DIM: usize = C::DIM + 1;

    fn empty() -> Self {
        Up { map: RedBlackTreeMapSync::new_sync() }
    }
    fn is_empty(&self) -> bool {
        self.map.is_empty()
    }
    fn add(&self, s: &[Vertex], data: C::Data) -> Result<Self, ComplexError> {
        check(s, Self::DIM)?;
        let mut map = self.map.clone();
        for i in 0..s.len() {
            let o = order(s, i);
            let link = map.get(&o[0]).cloned().unwrap_or_else(C::empty);
            map.insert_mut(o[0], link.add(&o[1..], data.clone())?);
        }
        Ok(Up { map })
    }
    fn rem(&self, s: &[Vertex]) -> Result<(Self, C::Data), ComplexError> {
        check(s, Self::DIM)?;
        let mut map = self.map.clone();
        let mut out = None;
        for i in 0..s.len() {
            let o = order(s, i);
            let link = map.get(&o[0]).ok_or(ComplexError::NotFound(simplex_of(s)))?;
            let (l, d) = link.rem(&o[1..])?;
            out = Some(d);
            if l.is_empty() {
                map.remove_mut(&o[0]);
            } else {
                map.insert_mut(o[0], l);
            }
        }
        let d = out.ok_or(ComplexError::NotFound(simplex_of(s)))?;
        Ok((Up { map }, d))
    }
    fn data(&self, s: &[Vertex]) -> Option<&C::Data> {
        let (a, rest) = s.split_first()?;
        self.map.get(a)?.data(rest)
    }
    fn find(&self, f: &[Vertex]) -> Option<(Vec<Vertex>, &C::Data)> {
        let (a, rest) = f.split_first()?;
        let (mut t, d) = self.map.get(a)?.find(rest)?;
        t.insert(0, *a);
        Some((t, d))
    }
    fn simplices(&self) -> Vec<(Vec<Vertex>, &C::Data)> {
        let mut out = Vec::new();
        for (a, link) in &self.map {
            for (r, d) in link.simplices() {
                // each simplex once: under its smallest vertex, whose link lists it once
                if r.iter().all(|v| a < v) {
                    let mut t = Vec::with_capacity(r.len() + 1);
                    t.push(*a);
                    t.extend(r);
                    out.push((t, d));
                }
            }
        }
        out
    }
}

/// The 2-complex from the construction (the paper's optimised 2-complex is
/// [`Complex`](crate::Complex)).
pub type NComplex2<T> = Up<OneComplex<T>>;
/// The 3-complex: tetrahedra.
pub type NComplex3<T> = Up<Up<OneComplex<T>>>;
