//! The persistent oriented pure 2-dimensional simplicial complex (the paper's `SIMPCOMP`, Figure 3).

use crate::backend::{Backend, Trie, VertexMap};
use crate::{ComplexError, Simplex, Vertex, counters};
use std::fmt;
use std::sync::Arc;

/// One association-list entry under apex `a`: the triangle `(a, second, third)` and its data.
#[derive(Clone)]
struct Entry<T> {
    second: Vertex,
    third: Vertex,
    data: T,
}

/// The association list of one apex: a few entries (the vertex degree, about 6 on average), shared
/// between versions. A change builds a new list (one allocation), so a lookup follows one pointer
/// from the map to the entries.
type List<T> = Arc<[Entry<T>]>;

fn pushed<T: Clone>(list: &List<T>, e: Entry<T>) -> List<T> {
    list.iter().cloned().chain(std::iter::once(e)).collect()
}

fn without<T: Clone>(list: &List<T>, pos: usize) -> List<T> {
    list.iter().enumerate().filter(|&(i, _)| i != pos).map(|(_, e)| e.clone()).collect()
}

/// A persistent oriented pure 2-dimensional simplicial complex with data `T` on each triangle.
///
/// Representation (as in the paper): a persistent map from an apex vertex to a small association
/// list `second vertex → (third vertex, data)`; each triangle `(a, b, c)` is stored under its three
/// rotations `a → (b, c)`, `b → (c, a)`, `c → (a, b)`, so [`find`](Complex::find) of any of its
/// oriented edges is one map lookup and a short scan. Data is stored with each rotation, so `T`
/// should be cheap to clone (wrap large data in an `Arc`).
///
/// Every operation leaves `self` untouched and returns a new complex; old versions share structure
/// with new ones and are never disturbed. The `*_mut` twins change a complex in place, copying
/// only what is shared with other versions. `Send + Sync`: versions can be read and extended from
/// many threads at once without locks.
///
/// Costs with a persistent backend, for a complex with `n` vertices (`d` is the degree of a vertex,
/// O(1) on average for a triangulated surface):
///
/// | operation | time | dictionary operations |
/// |---|---|---|
/// | [`clone`](Clone::clone), [`empty`](Complex::empty), [`is_empty`](Complex::is_empty), [`len`](Complex::len) | O(1) | 0 |
/// | [`find`](Complex::find), [`find_edge`](Complex::find_edge), [`data`](Complex::data) | O(log n + d) | 1 |
/// | [`add`](Complex::add) | O(log n + d) | 3 (one upsert per rotation) |
/// | [`rem`](Complex::rem), [`update`](Complex::update) | O(log n + d) | 4 (1 check, 3 updates) |
/// | [`grep`](Complex::grep) | O(log n + d) per simplex given | 1 or 2 |
/// | [`vertices`](Complex::vertices), [`simplices`](Complex::simplices) | O(n) | 0 |
///
/// With [`Ephemeral`](crate::backend::Ephemeral) the map operations are O(1) but `clone` is O(n).
///
/// ```
/// use ptri_complex::{Complex, Simplex, Vertex};
/// # fn main() -> Result<(), ptri_complex::ComplexError> {
/// let [a, b, c, d] = [0, 1, 2, 3].map(Vertex::from_id);
/// let t = Simplex::triangle(a, b, c)?;
/// let v1: Complex<&str> = Complex::empty().add(&t, "first")?;
/// let v2 = v1.add(&Simplex::triangle(a, c, d)?, "second")?;
/// assert_eq!(v1.len(), 1); // v1 is untouched
/// assert_eq!(v2.len(), 2);
/// assert_eq!(v2.find_edge(d, a), Some((c, &"second")));
/// # Ok(()) }
/// ```
pub struct Complex<T: Clone + Send + Sync, B: Backend = Trie> {
    map: B::Map<List<T>>,
    triangles: usize,
}

impl<T: Clone + Send + Sync, B: Backend> Clone for Complex<T, B> {
    fn clone(&self) -> Self {
        Complex { map: self.map.clone(), triangles: self.triangles }
    }
}

impl<T: Clone + Send + Sync, B: Backend> Default for Complex<T, B> {
    fn default() -> Self {
        Self::empty()
    }
}

impl<T: Clone + Send + Sync + fmt::Debug, B: Backend> fmt::Debug for Complex<T, B> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_map().entries(self.triangles_with_data()).finish()
    }
}

fn need_dim(s: &Simplex, d: usize) -> Result<(), ComplexError> {
    if s.dim() == d { Ok(()) } else { Err(ComplexError::WrongDimension { expected: d, found: s.dim() }) }
}

fn tri(s: &Simplex) -> [Vertex; 3] {
    let v = s.vertices();
    [v[0], v[1], v[2]]
}

/// One rotation to remove or add in [`Complex::replace_mut`].
struct RepOp<T> {
    v: Vertex,
    add: bool,
    seq: u32,
    second: Vertex,
    third: Vertex,
    which: u32,
    apex: bool,
    data: Option<T>,
}

enum Undo<T> {
    Added(Vertex),
    Removed(Entry<T>),
}

struct RepState<'r, T> {
    fail: Option<ComplexError>,
    empty: bool,
    visited: u64,
    removed: &'r mut [Option<T>],
    undo: &'r mut Vec<(Vertex, Undo<T>)>,
}

/// The rotations of a replacement as ops, sorted per vertex: removals first, then additions,
/// each in the order given (sorting small integer keys, then the ops by them, is cheaper than
/// sorting the ops).
fn rep_ops<T: Clone>(remove: &[Simplex], add: Vec<(Simplex, T)>) -> Result<Vec<RepOp<T>>, ComplexError> {
    let mut ops: Vec<RepOp<T>> = Vec::with_capacity(3 * (remove.len() + add.len()));
    for (which, t) in remove.iter().enumerate() {
        need_dim(t, 2)?;
        let [a, b, c] = tri(t);
        for (k, (x, y, z)) in [(a, b, c), (b, c, a), (c, a, b)].into_iter().enumerate() {
            let seq = ops.len() as u32;
            ops.push(RepOp {
                v: x,
                add: false,
                seq,
                second: y,
                third: z,
                which: which as u32,
                apex: k == 0,
                data: None,
            });
        }
    }
    for (t, data) in add {
        need_dim(&t, 2)?;
        let [a, b, c] = tri(&t);
        for (x, y, z) in [(a, b, c), (b, c, a), (c, a, b)] {
            let seq = ops.len() as u32;
            ops.push(RepOp {
                v: x,
                add: true,
                seq,
                second: y,
                third: z,
                which: 0,
                apex: false,
                data: Some(data.clone()),
            });
        }
    }
    let mut keys: Vec<u64> =
        ops.iter().map(|o| (u64::from(o.v.id()) << 32) | (u64::from(o.add) << 31) | u64::from(o.seq)).collect();
    keys.sort_unstable();
    let mut slots: Vec<Option<RepOp<T>>> = ops.into_iter().map(Some).collect();
    let ops: Vec<RepOp<T>> = keys.iter().filter_map(|k| slots[(k & 0x7fff_ffff) as usize].take()).collect();
    Ok(ops)
}

/// Checks one vertex's changes against its list without changing it.
fn rep_valid<T>(x: Vertex, l: &[Entry<T>], group: &[RepOp<T>], st: &mut RepState<'_, T>) -> bool {
    for (k, op) in group.iter().enumerate() {
        st.visited += l.len() as u64;
        let earlier = &group[..k];
        let gone = |s: Vertex| earlier.iter().any(|o| !o.add && o.second == s);
        if !op.add {
            if gone(op.second) || !l.iter().any(|e| e.second == op.second && e.third == op.third) {
                st.fail.get_or_insert(ComplexError::NotFound(Simplex::raw(&[x, op.second, op.third])));
                return false;
            }
        } else if let Some(e) = l.iter().find(|e| e.second == op.second && !gone(e.second)) {
            let by = Simplex::raw(&[x, op.second, e.third]);
            st.fail.get_or_insert(ComplexError::EdgeInUse { edge: (x, op.second), by });
            return false;
        } else if let Some(o) = earlier.iter().find(|o| o.add && o.second == op.second) {
            let by = Simplex::raw(&[x, o.second, o.third]);
            st.fail.get_or_insert(ComplexError::EdgeInUse { edge: (x, op.second), by });
            return false;
        }
    }
    true
}

/// Applies one vertex's (checked) changes to its list.
fn rep_apply<T: Clone>(x: Vertex, l: &mut Vec<Entry<T>>, group: &mut [RepOp<T>], st: &mut RepState<'_, T>) {
    l.reserve(group.iter().filter(|o| o.add).count());
    for op in group.iter_mut() {
        if op.add {
            if let Some(data) = op.data.take() {
                l.push(Entry { second: op.second, third: op.third, data });
                st.undo.push((x, Undo::Added(op.second)));
            }
        } else if let Some(p) = l.iter().position(|e| e.second == op.second && e.third == op.third) {
            let e = l.swap_remove(p);
            if op.apex {
                st.removed[op.which as usize] = Some(e.data.clone());
            }
            st.undo.push((x, Undo::Removed(e)));
        }
    }
}

impl<T: Clone + Send + Sync, B: Backend> Complex<T, B> {
    /// The paper's `SIMPCOMP.dim`: the dimension of the simplices the complex holds (a 2-complex,
    /// the specialisation the hull and the terrain use).
    pub const DIM: usize = 2;

    /// The empty complex.
    #[must_use]
    pub fn empty() -> Self {
        Complex { map: VertexMap::new(), triangles: 0 }
    }

    /// Whether there are no triangles.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.triangles == 0
    }

    /// The number of triangles.
    #[must_use]
    pub fn len(&self) -> usize {
        self.triangles
    }

    /// The number of vertices (of triangles).
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.map.len()
    }

    /// The backend's name.
    #[must_use]
    pub fn backend(&self) -> &'static str {
        B::NAME
    }

    /// Whether the two versions share their whole representation (and so are equal). For tests of
    /// structure sharing.
    #[must_use]
    pub fn ptr_eq(&self, other: &Self) -> bool {
        self.map.ptr_eq(&other.map)
    }

    /// The triangle on the left of the oriented edge `(a, b)`: its third vertex and data.
    #[must_use]
    pub fn find_edge(&self, a: Vertex, b: Vertex) -> Option<(Vertex, &T)> {
        let list = self.map.get(a)?;
        let mut visited = 0;
        let mut found = None;
        for e in list.iter() {
            visited += 1;
            if e.second == b {
                found = Some((e.third, &e.data));
                break;
            }
        }
        counters::compares(visited);
        found
    }

    /// The triangle that has the oriented edge `facet = (a, b)` on its boundary (with the induced
    /// orientation), as `(a, b, c)`, with its data.
    ///
    /// # Errors
    /// [`ComplexError::WrongDimension`] unless `facet` is an edge.
    pub fn find(&self, facet: &Simplex) -> Result<Option<(Simplex, &T)>, ComplexError> {
        need_dim(facet, 1)?;
        let (a, b) = (facet.vertices()[0], facet.vertices()[1]);
        Ok(self.find_edge(a, b).map(|(c, d)| (Simplex::raw(&[a, b, c]), d)))
    }

    /// The data of triangle `t` (in any of its rotations), or `None` if it is not in the complex.
    #[must_use]
    pub fn data(&self, t: &Simplex) -> Option<&T> {
        if t.dim() != 2 {
            return None;
        }
        let [a, b, c] = tri(t);
        match self.find_edge(a, b) {
            Some((x, d)) if x == c => Some(d),
            _ => None,
        }
    }

    /// Whether triangle `t` is in the complex.
    #[must_use]
    pub fn contains(&self, t: &Simplex) -> bool {
        self.data(t).is_some()
    }

    /// The vertices of the complex, ascending.
    #[must_use]
    pub fn vertices(&self) -> Vec<Vertex> {
        let mut out = Vec::with_capacity(self.map.len());
        self.map.for_each(&mut |v, _| out.push(v));
        out
    }

    /// Every `d`-simplex of the complex once: vertices (`d = 0`), edges (`d = 1`, as `(u, v)` with
    /// `u < v` where both orientations are present, else the one present) or triangles (`d = 2`,
    /// smallest vertex first).
    ///
    /// # Errors
    /// [`ComplexError::WrongDimension`] for `d > 2`.
    pub fn simplices(&self, d: usize) -> Result<Vec<Simplex>, ComplexError> {
        let mut out = Vec::new();
        match d {
            0 => self.map.for_each(&mut |v, _| out.push(Simplex::vertex(v))),
            1 => self.map.for_each(&mut |a, list| {
                for e in list.iter() {
                    if a < e.second || self.find_edge(e.second, a).is_none() {
                        out.push(Simplex::raw(&[a, e.second]));
                    }
                }
            }),
            2 => self.map.for_each(&mut |a, list| {
                for e in list.iter() {
                    if a < e.second && a < e.third {
                        out.push(Simplex::raw(&[a, e.second, e.third]));
                    }
                }
            }),
            _ => {
                return Err(ComplexError::WrongDimension { expected: 2, found: d });
            }
        }
        Ok(out)
    }

    /// Every triangle once (smallest vertex first) with its data.
    #[must_use]
    pub fn triangles_with_data(&self) -> Vec<(Simplex, &T)> {
        let mut out = Vec::with_capacity(self.triangles);
        self.map.for_each(&mut |a, list| {
            for e in list.iter() {
                if a < e.second && a < e.third {
                    out.push((Simplex::raw(&[a, e.second, e.third]), &e.data));
                }
            }
        });
        out
    }

    /// The paper's `grep` (Figure 3): given the dimension `d` of the simplex `s` (`d = s.dim()`),
    /// the top-dimensional simplices of the complex, its triangles, that have `s` as a face: for
    /// a vertex the triangles around it (rotated so it is the apex, in list order), for an edge
    /// `(u, v)` the one or two triangles on it in either orientation, for a triangle itself if
    /// present. [`find`](Self::find) is its specialisation to dimension `DIM - 1`, oriented.
    ///
    /// # Errors
    /// [`ComplexError::WrongDimension`] if `d` is not `s`'s dimension.
    pub fn grep(&self, d: usize, s: &Simplex) -> Result<Vec<Simplex>, ComplexError> {
        if d != s.dim() {
            return Err(ComplexError::WrongDimension { expected: s.dim(), found: d });
        }
        self.star(Self::DIM, s)
    }

    /// The `d`-simplices of the complex that contain the simplex `s` (its *star* in dimension `d`).
    /// For a vertex `v`: the triangles around it (`d = 2`, rotated so `v` is the apex, in list
    /// order) or the edges out of it (`d = 1`, as `(v, w)`, each neighbour once). For an edge
    /// `(u, v)`: the one or two triangles on it (`d = 2`; `(u, v, w)` first) or the edge itself if
    /// present in either orientation (`d = 1`). For a triangle: itself if present (`d = 2`).
    /// Empty if nothing matches.
    ///
    /// # Errors
    /// [`ComplexError::WrongDimension`] if `d > 2` or `d < s.dim()`.
    pub fn star(&self, d: usize, s: &Simplex) -> Result<Vec<Simplex>, ComplexError> {
        if d > 2 || d < s.dim() {
            return Err(ComplexError::WrongDimension { expected: d.min(2), found: s.dim() });
        }
        let mut out = Vec::new();
        match (s.dim(), d) {
            (0, 0) => {
                if self.map.get(s.apex()).is_some() {
                    out.push(*s);
                }
            }
            (0, _) => {
                let v = s.apex();
                if let Some(list) = self.map.get(v) {
                    counters::compares(list.len() as u64);
                    for e in list.iter() {
                        if d == 2 {
                            out.push(Simplex::raw(&[v, e.second, e.third]));
                        } else {
                            for w in [e.second, e.third] {
                                let edge = Simplex::raw(&[v, w]);
                                if !out.iter().any(|x: &Simplex| x.vertices() == edge.vertices()) {
                                    out.push(edge);
                                }
                            }
                        }
                    }
                }
            }
            (1, _) => {
                let (u, v) = (s.vertices()[0], s.vertices()[1]);
                let fwd = self.find_edge(u, v).map(|(w, _)| w);
                let back = self.find_edge(v, u).map(|(w, _)| w);
                if d == 1 {
                    if fwd.is_some() || back.is_some() {
                        out.push(*s);
                    }
                } else {
                    out.extend(fwd.map(|w| Simplex::raw(&[u, v, w])));
                    out.extend(back.map(|w| Simplex::raw(&[v, u, w])));
                }
            }
            _ => {
                if self.contains(s) {
                    out.push(*s);
                }
            }
        }
        Ok(out)
    }

    /// A new complex with triangle `t` added, carrying `data`.
    ///
    /// # Errors
    /// [`ComplexError::WrongDimension`] unless `t` is a triangle; [`ComplexError::EdgeInUse`] if
    /// one of its oriented edges already bounds a triangle (which includes `t` itself).
    pub fn add(&self, t: &Simplex, data: T) -> Result<Self, ComplexError> {
        let mut c = self.clone();
        c.add_mut(t, data)?;
        Ok(c)
    }

    /// [`add`](Self::add) in place.
    ///
    /// # Errors
    /// As [`add`](Self::add); `self` is unchanged on error.
    pub fn add_mut(&mut self, t: &Simplex, data: T) -> Result<(), ComplexError> {
        need_dim(t, 2)?;
        let [a, b, c] = tri(t);
        // One upsert per rotation (3 dictionary operations); a conflict found at the second or
        // third rotation undoes the ones before it, so an error leaves the value unchanged.
        let rotations = [(a, b, c), (b, c, a), (c, a, b)];
        for (i, &(x, y, z)) in rotations.iter().enumerate() {
            if let Err(e) = self.insert_rotation(x, y, z, data.clone()) {
                for &(u, v, _) in &rotations[..i] {
                    self.remove_rotation(u, v);
                }
                return Err(e);
            }
        }
        self.triangles += 1;
        Ok(())
    }

    /// Adds `(x, y, z)` under `x`, unless the oriented edge `(x, y)` is already in use.
    fn insert_rotation(&mut self, x: Vertex, y: Vertex, z: Vertex, data: T) -> Result<(), ComplexError> {
        let mut conflict = None;
        let e = Entry { second: y, third: z, data };
        self.map.upsert(
            x,
            e,
            |list, e| {
                let mut visited = 0;
                for f in list.iter() {
                    visited += 1;
                    if f.second == y {
                        conflict = Some(f.third);
                        break;
                    }
                }
                counters::compares(visited);
                if conflict.is_none() {
                    *list = pushed(list, e);
                }
            },
            |e| Arc::from([e]),
        );
        match conflict {
            None => Ok(()),
            Some(w) => Err(ComplexError::EdgeInUse { edge: (x, y), by: Simplex::raw(&[x, y, w]) }),
        }
    }

    /// A new complex with the triangles `remove` taken out and then `add` put in, as one
    /// operation, and the removed triangles' data (in the order given). This is the paper's
    /// bulldozer step on the complex (lit faces out, tent in): each vertex touched costs one
    /// dictionary operation, however many of its triangles change.
    ///
    /// # Errors
    /// [`ComplexError::WrongDimension`] for a non-triangle, [`ComplexError::NotFound`] if a
    /// triangle to remove is absent, [`ComplexError::EdgeInUse`] if an added triangle's oriented
    /// edge is still in use after the removals. Nothing changes on error.
    pub fn replace(&self, remove: &[Simplex], add: Vec<(Simplex, T)>) -> Result<(Self, Vec<T>), ComplexError> {
        let mut c = self.clone();
        let d = c.replace_mut(remove, add)?;
        Ok((c, d))
    }

    /// [`replace`](Self::replace) in place.
    ///
    /// # Errors
    /// As [`replace`](Self::replace); `self` is unchanged on error.
    pub fn replace_mut(&mut self, remove: &[Simplex], add: Vec<(Simplex, T)>) -> Result<Vec<T>, ComplexError> {
        let (n_rem, n_add) = (remove.len(), add.len());
        let mut ops = rep_ops(remove, add)?;
        let mut removed: Vec<Option<T>> = (0..n_rem).map(|_| None).collect();
        let mut undo: Vec<(Vertex, Undo<T>)> = Vec::with_capacity(ops.len());
        if let Err(e) = self.apply_groups(&mut ops, &mut removed, &mut undo) {
            self.undo(undo);
            return Err(e);
        }
        self.triangles = self.triangles + n_add - n_rem;
        removed.into_iter().map(|d| d.ok_or_else(|| ComplexError::NotFound(remove[0]))).collect()
    }

    /// Applies `ops` (sorted by vertex) one vertex at a time, one dictionary operation each,
    /// recording what each change undoes; stops at the first failure.
    fn apply_groups(
        &mut self,
        ops: &mut [RepOp<T>],
        removed: &mut [Option<T>],
        undo: &mut Vec<(Vertex, Undo<T>)>,
    ) -> Result<(), ComplexError> {
        let mut i = 0;
        while i < ops.len() {
            let x = ops[i].v;
            let mut j = i + 1;
            while j < ops.len() && ops[j].v == x {
                j += 1;
            }
            let mut st = RepState { fail: None, empty: false, visited: 0, removed, undo };
            self.map.upsert(
                x,
                (&mut ops[i..j], &mut st),
                |list, (group, st)| {
                    if rep_valid(x, list, group, st) {
                        let mut l = Vec::with_capacity(list.len() + group.len());
                        l.extend(list.iter().cloned());
                        rep_apply(x, &mut l, group, st);
                        *list = Arc::from(l);
                    }
                    st.empty = list.is_empty();
                },
                |(group, st)| {
                    let mut l = Vec::new();
                    if rep_valid(x, &l, group, st) {
                        rep_apply(x, &mut l, group, st);
                    }
                    st.empty = l.is_empty();
                    Arc::from(l)
                },
            );
            let RepState { fail, empty, visited, .. } = st;
            counters::compares(visited);
            if empty {
                self.map.remove_mut(x);
            }
            if let Some(e) = fail {
                return Err(e);
            }
            i = j;
        }
        Ok(())
    }

    /// Reverts a partial [`replace_mut`](Self::replace_mut), newest change first.
    fn undo(&mut self, undo: Vec<(Vertex, Undo<T>)>) {
        for (x, u) in undo.into_iter().rev() {
            match u {
                Undo::Added(second) => {
                    let mut now_empty = false;
                    self.map.upsert(
                        x,
                        &mut now_empty,
                        |list, now_empty| {
                            *list = list.iter().filter(|e| e.second != second).cloned().collect();
                            *now_empty = list.is_empty();
                        },
                        |now_empty| {
                            *now_empty = true;
                            Arc::from([])
                        },
                    );
                    if now_empty {
                        self.map.remove_mut(x);
                    }
                }
                Undo::Removed(e) => {
                    self.map.upsert(x, e, |list, e| *list = pushed(list, e), |e| Arc::from([e]));
                }
            }
        }
    }

    /// A new complex without triangle `t`, and `t`'s data.
    ///
    /// # Errors
    /// [`ComplexError::WrongDimension`] unless `t` is a triangle; [`ComplexError::NotFound`] if it
    /// is not in the complex.
    pub fn rem(&self, t: &Simplex) -> Result<(Self, T), ComplexError> {
        let mut c = self.clone();
        let d = c.rem_mut(t)?;
        Ok((c, d))
    }

    /// [`rem`](Self::rem) in place; returns the data.
    ///
    /// # Errors
    /// As [`rem`](Self::rem); `self` is unchanged on error.
    pub fn rem_mut(&mut self, t: &Simplex) -> Result<T, ComplexError> {
        self.check_present(t)?;
        let [a, b, c] = tri(t);
        let data = self.remove_rotation(a, b);
        self.remove_rotation(b, c);
        self.remove_rotation(c, a);
        self.triangles -= 1;
        data.ok_or(ComplexError::NotFound(*t))
    }

    fn check_present(&self, t: &Simplex) -> Result<(), ComplexError> {
        need_dim(t, 2)?;
        if self.contains(t) { Ok(()) } else { Err(ComplexError::NotFound(*t)) }
    }

    fn remove_rotation(&mut self, x: Vertex, y: Vertex) -> Option<T> {
        let list = self.map.get_mut(x)?;
        let pos = list.iter().position(|e| e.second == y)?;
        counters::compares(pos as u64 + 1);
        if list.len() == 1 {
            let data = list[0].data.clone();
            self.map.remove_mut(x);
            Some(data)
        } else {
            let data = list[pos].data.clone();
            *list = without(list, pos);
            Some(data)
        }
    }

    /// A new complex in which triangle `t` carries `data`.
    ///
    /// # Errors
    /// [`ComplexError::WrongDimension`] unless `t` is a triangle; [`ComplexError::NotFound`] if it
    /// is not in the complex.
    pub fn update(&self, t: &Simplex, data: T) -> Result<Self, ComplexError> {
        let mut c = self.clone();
        c.update_mut(t, data)?;
        Ok(c)
    }

    /// The paper's `update` (Figure 3): a new complex in which triangle `t` carries `f` of its
    /// data.
    ///
    /// # Errors
    /// As [`update`](Self::update).
    pub fn update_with(&self, t: &Simplex, f: impl FnOnce(&T) -> T) -> Result<Self, ComplexError> {
        self.check_present(t)?;
        let d = f(self.data(t).ok_or(ComplexError::NotFound(*t))?);
        self.update(t, d)
    }

    /// The paper's `update` of every simplex, as its prose applies it: the same triangles, each
    /// carrying `f` of its data (of any type). O(n log n); `self` is unchanged.
    ///
    /// # Errors
    /// None for a complex built by this API (each oriented edge bounds one triangle); the error of
    /// re-adding a triangle otherwise.
    pub fn map_data<U: Clone + Send + Sync>(&self, f: impl Fn(&T) -> U) -> Result<Complex<U, B>, ComplexError> {
        let mut out = Complex::<U, B>::empty();
        for (t, d) in self.triangles_with_data() {
            out.add_mut(&t, f(d))?;
        }
        Ok(out)
    }

    /// [`update`](Self::update) in place.
    ///
    /// # Errors
    /// As [`update`](Self::update); `self` is unchanged on error.
    pub fn update_mut(&mut self, t: &Simplex, data: T) -> Result<(), ComplexError> {
        self.check_present(t)?;
        let [a, b, c] = tri(t);
        for (x, y) in [(a, b), (b, c)] {
            self.set_rotation(x, y, data.clone());
        }
        self.set_rotation(c, a, data);
        Ok(())
    }

    fn set_rotation(&mut self, x: Vertex, y: Vertex, data: T) {
        if let Some(list) = self.map.get_mut(x)
            && let Some(pos) = list.iter().position(|e| e.second == y)
        {
            counters::compares(pos as u64 + 1);
            let mut l: Vec<Entry<T>> = list.to_vec();
            l[pos].data = data;
            *list = Arc::from(l);
        }
    }

    /// The union of two complexes: every triangle of either (where both have a triangle, `self`'s
    /// data is kept). Built from the larger one, so it costs O(m log n) for the smaller size `m`.
    ///
    /// # Errors
    /// [`ComplexError::EdgeInUse`] if a triangle of one uses an oriented edge of a different
    /// triangle of the other (the union would not be an oriented pure complex).
    pub fn union(&self, other: &Self) -> Result<Self, ComplexError> {
        let (big, small, keep_small) =
            if self.len() >= other.len() { (self, other, false) } else { (other, self, true) };
        let mut out = big.clone();
        for (t, d) in small.triangles_with_data() {
            match big.data(&t) {
                Some(_) if keep_small => {
                    out.update_mut(&t, d.clone())?;
                }
                Some(_) => {}
                None => out.add_mut(&t, d.clone())?,
            }
        }
        Ok(out)
    }

    /// Whether every oriented edge has its reverse (a closed surface, if also a manifold).
    #[must_use]
    pub fn is_closed(&self) -> bool {
        let mut closed = true;
        self.map.for_each(&mut |a, list| {
            for e in list.iter() {
                if self.find_edge(e.second, a).is_none() {
                    closed = false;
                }
            }
        });
        closed
    }

    /// `V - E + F` (2 for a closed surface of genus 0).
    #[must_use]
    pub fn euler_characteristic(&self) -> i64 {
        let v = self.map.len() as i64;
        let f = self.triangles as i64;
        let e = self.simplices(1).map(|e| e.len() as i64).unwrap_or(0);
        v - e + f
    }

    /// Checks the representation invariants: each triangle stored under exactly its three rotations,
    /// at most one triangle per oriented edge, no empty lists, and the triangle count. Returns a
    /// description of the first violation. Real code, called from every test.
    ///
    /// # Errors
    /// A message naming the first inconsistency found.
    pub fn check_consistent(&self) -> Result<(), String> {
        let mut problem = None;
        let mut rotations = 0usize;
        self.map.for_each(&mut |a, list| {
            if problem.is_some() {
                return;
            }
            if list.is_empty() {
                problem = Some(format!("empty association list under {a}"));
            }
            for (i, e) in list.iter().enumerate() {
                rotations += 1;
                if e.second == a || e.third == a || e.second == e.third {
                    problem = Some(format!("degenerate entry ({a}, {}, {})", e.second, e.third));
                }
                if list[..i].iter().any(|f| f.second == e.second) {
                    problem = Some(format!("oriented edge ({a}, {}) used twice", e.second));
                }
                let r1 = self.find_edge(e.second, e.third);
                let r2 = self.find_edge(e.third, a);
                if r1.map(|x| x.0) != Some(a) || r2.map(|x| x.0) != Some(e.second) {
                    problem = Some(format!("triangle ({a}, {}, {}) lacks a rotation", e.second, e.third));
                }
            }
        });
        if let Some(p) = problem {
            return Err(p);
        }
        if rotations != 3 * self.triangles {
            return Err(format!("{rotations} rotations stored for {} triangles", self.triangles));
        }
        Ok(())
    }
}
