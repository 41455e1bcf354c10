//! The paper's construction of n-complexes (a 1-complex, then one dimension up at a time), held
//! to a model of oriented simplices for n = 1, 2, 3, every version kept and re-checked; the
//! constructed 2-complex against the directly implemented one; a tetrahedral 3-complex.

use proptest::prelude::*;
#[path = "../../shared/proptest_seed.rs"]
mod proptest_seed;
use ptri_complex::backend::Trie;
use ptri_complex::ncomplex::{NComplex2, NComplex3, OneComplex, SimpComp};
use ptri_complex::{Complex, Simplex, Vertex};
use std::collections::BTreeMap;

fn v(i: u32) -> Vertex {
    Vertex::from_id(i)
}

/// The orderings of `s` with the same orientation (even permutations of it).
fn even_orders(s: &[u32]) -> Vec<Vec<u32>> {
    fn perms(s: &[u32]) -> Vec<(Vec<u32>, bool)> {
        if s.len() <= 1 {
            return vec![(s.to_vec(), true)];
        }
        let mut out = Vec::new();
        for i in 0..s.len() {
            let mut rest = s.to_vec();
            let x = rest.remove(i);
            for (mut p, even) in perms(&rest) {
                p.insert(0, x);
                out.push((p, even == (i % 2 == 0)));
            }
        }
        out
    }
    perms(s).into_iter().filter(|(_, e)| *e).map(|(p, _)| p).collect()
}

/// Oriented simplices with data, and the oriented facets they use.
#[derive(Clone, Default, Debug)]
struct Model {
    /// canonical (smallest-first even ordering) -> data
    simplices: BTreeMap<Vec<u32>, i32>,
    /// oriented facet (first n vertices of an even ordering) -> its simplex's canonical form
    facets: BTreeMap<Vec<u32>, Vec<u32>>,
}

fn canonical(s: &[u32]) -> Vec<u32> {
    even_orders(s).into_iter().min().unwrap_or_default()
}

impl Model {
    fn add(&self, s: &[u32], d: i32, n: usize) -> Option<Model> {
        let orders = even_orders(s);
        if orders.iter().any(|o| self.facets.contains_key(&o[..n])) {
            return None;
        }
        let mut m = self.clone();
        let c = canonical(s);
        for o in orders {
            m.facets.insert(o[..n].to_vec(), c.clone());
        }
        m.simplices.insert(c, d);
        Some(m)
    }
    fn rem(&self, s: &[u32], n: usize) -> Option<(Model, i32)> {
        let c = canonical(s);
        let d = *self.simplices.get(&c)?;
        let mut m = self.clone();
        m.simplices.remove(&c);
        for o in even_orders(s) {
            m.facets.remove(&o[..n]);
        }
        Some((m, d))
    }
}

#[derive(Clone, Debug)]
enum Op {
    Add(Vec<u32>, i32),
    Rem(Vec<u32>),
    Update(Vec<u32>, i32),
}

fn simplex(n: usize) -> impl Strategy<Value = Vec<u32>> {
    // few vertices, so that facets collide often
    prop::collection::vec(0u32..6, n + 1).prop_filter("distinct", |s| {
        let mut t = s.clone();
        t.sort_unstable();
        t.dedup();
        t.len() == s.len()
    })
}

fn ops(n: usize) -> impl Strategy<Value = Vec<Op>> {
    prop::collection::vec(
        prop_oneof![
            4 => (simplex(n), any::<i32>()).prop_map(|(s, d)| Op::Add(s, d)),
            2 => simplex(n).prop_map(Op::Rem),
            1 => (simplex(n), any::<i32>()).prop_map(|(s, d)| Op::Update(s, d)),
        ],
        1..40,
    )
}

fn ids(s: &[Vertex]) -> Vec<u32> {
    s.iter().map(|x| x.id()).collect()
}

/// Checks a version against its model completely: the simplices, every ordering's data and
/// every facet's find.
fn check<C: SimpComp<Data = i32>>(c: &C, m: &Model, n: usize) {
    let got: BTreeMap<Vec<u32>, i32> = c.simplices().into_iter().map(|(s, &d)| (canonical(&ids(&s)), d)).collect();
    assert_eq!(got, m.simplices);
    assert_eq!(c.is_empty(), m.simplices.is_empty());
    for (s, &d) in &m.simplices {
        for o in even_orders(s) {
            let o: Vec<Vertex> = o.into_iter().map(v).collect();
            assert_eq!(c.data(&o), Some(&d), "{o:?}");
        }
    }
    // every facet over six vertices
    let all: Vec<Vec<u32>> = (0..6u32.pow(n as u32))
        .map(|k| (0..n).map(|j| (k / 6u32.pow(j as u32)) % 6).collect::<Vec<u32>>())
        .filter(|f| {
            let mut t = f.clone();
            t.sort_unstable();
            t.dedup();
            t.len() == n
        })
        .collect();
    for f in all {
        let fv: Vec<Vertex> = f.iter().map(|&x| v(x)).collect();
        let got = c.find(&fv).map(|(t, &d)| (ids(&t), d));
        let want = m.facets.get(&f).map(|t| {
            let w = *t.iter().find(|x| !f.contains(x)).unwrap();
            let mut s = f.clone();
            s.push(w);
            (s, m.simplices[t])
        });
        assert_eq!(got, want, "find {f:?}");
    }
}

fn run<C: SimpComp<Data = i32>>(ops: Vec<Op>) {
    let n = C::DIM;
    let mut versions: Vec<(C, Model)> = vec![(C::empty(), Model::default())];
    for op in ops {
        let (c, m) = versions.last().cloned().unwrap();
        let vs = |s: &[u32]| s.iter().map(|&x| v(x)).collect::<Vec<_>>();
        match op {
            Op::Add(s, d) => match (c.add(&vs(&s), d), m.add(&s, d, n)) {
                (Ok(c2), Some(m2)) => versions.push((c2, m2)),
                (Err(_), None) => {}
                (r, w) => panic!("add {s:?}: complex ok {} vs model ok {}", r.is_ok(), w.is_some()),
            },
            Op::Rem(s) => match (c.rem(&vs(&s)), m.rem(&s, n)) {
                (Ok((c2, d1)), Some((m2, d2))) => {
                    assert_eq!(d1, d2);
                    versions.push((c2, m2));
                }
                (Err(_), None) => {}
                (r, w) => panic!("rem {s:?}: complex ok {} vs model ok {}", r.is_ok(), w.is_some()),
            },
            Op::Update(s, d) => match (c.update(&vs(&s), |x| x.wrapping_add(d)), m.rem(&s, n)) {
                (Ok(c2), Some((m2, old))) => {
                    let m3 = m2.add(&s, old.wrapping_add(d), n).unwrap();
                    versions.push((c2, m3));
                }
                (Err(_), None) => {}
                (r, w) => panic!("update {s:?}: complex ok {} vs model ok {}", r.is_ok(), w.is_some()),
            },
        }
        let (c, m) = versions.last().unwrap();
        check(c, m, n);
    }
    // every version as it was
    for (c, m) in &versions {
        check(c, m, n);
    }
}

proptest! {
    #![proptest_config(proptest_seed::seeded(64))]
    #[test]
    fn the_one_complex_matches_the_model(o in ops(1)) { run::<OneComplex<i32>>(o); }
    #[test]
    fn the_constructed_two_complex_matches_the_model(o in ops(2)) { run::<NComplex2<i32>>(o); }
    #[test]
    fn the_three_complex_matches_the_model(o in ops(3)) { run::<NComplex3<i32>>(o); }
    #[test]
    fn the_constructed_and_the_direct_two_complex_agree(o in ops(2)) {
        let mut a = NComplex2::<i32>::empty();
        let mut b = Complex::<i32, Trie>::empty();
        for op in o {
            if let Op::Add(s, d) = op {
                let t = Simplex::triangle(v(s[0]), v(s[1]), v(s[2])).unwrap();
                let vs: Vec<Vertex> = s.iter().map(|&x| v(x)).collect();
                match (a.add(&vs, d), b.add(&t, d)) {
                    (Ok(a2), Ok(b2)) => { a = a2; b = b2; }
                    (Err(_), Err(_)) => {}
                    (x, y) => panic!("add {s:?}: constructed ok {} vs direct ok {}", x.is_ok(), y.is_ok()),
                }
            }
        }
        let mut x: Vec<Vec<u32>> = a.simplices().into_iter().map(|(t, _)| canonical(&ids(&t))).collect();
        let mut y: Vec<Vec<u32>> = b.triangles_with_data().into_iter().map(|(t, _)| canonical(&ids(t.vertices()))).collect();
        x.sort();
        y.sort();
        prop_assert_eq!(x, y);
        // and the paper's grep of each vertex: the same triangles
        for i in 0..6 {
            let mut g1: Vec<Vec<u32>> = a.grep(&[v(i)]).iter().map(|t| canonical(&ids(t))).collect();
            let mut g2: Vec<Vec<u32>> = b.grep(0, &Simplex::vertex(v(i))).unwrap().iter().map(|t| canonical(&ids(t.vertices()))).collect();
            g1.sort();
            g2.sort();
            prop_assert_eq!(g1, g2);
        }
    }
}

/// A cube cut into the six tetrahedra of its Kuhn triangulation, each turned positively: a
/// consistently oriented 3-complex (no oriented facet used twice), six interior triangles seen
/// from both sides, twelve boundary triangles from one, and `grep` giving each vertex's and
/// edge's tetrahedra.
#[test]
fn a_tetrahedral_three_complex() {
    // corner k of the cube: bit 0 = x, bit 1 = y, bit 2 = z
    let pos = |k: u32| [f64::from(k & 1), f64::from(k >> 1 & 1), f64::from(k >> 2 & 1)];
    let vol = |t: &[u32]| {
        let [a, b, c, d] = [pos(t[0]), pos(t[1]), pos(t[2]), pos(t[3])];
        let (u, w, x) = (
            [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
            [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
            [d[0] - a[0], d[1] - a[1], d[2] - a[2]],
        );
        u[0] * (w[1] * x[2] - w[2] * x[1]) - u[1] * (w[0] * x[2] - w[2] * x[0]) + u[2] * (w[0] * x[1] - w[1] * x[0])
    };
    let mut c = NComplex3::<u32>::empty();
    let mut tets = Vec::new();
    for p in [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]] {
        let mut t = vec![0u32];
        let mut k = 0;
        for axis in p {
            k |= 1 << axis;
            t.push(k);
        }
        if vol(&t) < 0.0 {
            t.swap(2, 3);
        }
        assert!(vol(&t) > 0.0);
        let tv: Vec<Vertex> = t.iter().map(|&x| v(x)).collect();
        c = c.add(&tv, tets.len() as u32).expect("a consistently oriented tetrahedron");
        tets.push(t);
    }
    assert_eq!(c.simplices().len(), 6);
    let (mut interior, mut boundary) = (0, 0);
    for t in &tets {
        for o in even_orders(t) {
            let f: Vec<Vertex> = o[..3].iter().map(|&x| v(x)).collect();
            assert!(c.find(&f).is_some(), "a tetrahedron's own facet {f:?}");
            let back: Vec<Vertex> = vec![f[0], f[2], f[1]];
            if c.find(&back).is_some() { interior += 1 } else { boundary += 1 }
        }
    }
    // each face in 3 rotations: 6 interior faces x 2 sides and 12 boundary faces, x 3
    assert_eq!((interior, boundary), (36, 36));
    assert_eq!(c.grep(&[v(0)]).len(), 6);
    assert_eq!(c.grep(&[v(0), v(7)]).len(), 6);
    assert_eq!(c.grep(&[v(0), v(1)]).len(), 2);
    assert_eq!(c.grep(&[v(1), v(2)]).len(), 0);
    // a tetrahedron turned the other way uses an oriented facet already in use
    let mut flipped = tets[0].clone();
    flipped.swap(2, 3);
    let fv: Vec<Vertex> = flipped.iter().map(|&x| v(x)).collect();
    assert!(c.rem(&fv).is_err(), "the other orientation is not in the complex");
    // removing one leaves five, and the earlier version is untouched
    let tv: Vec<Vertex> = tets[0].iter().map(|&x| v(x)).collect();
    let (c5, d) = c.rem(&tv).unwrap();
    assert_eq!((d, c5.simplices().len(), c.simplices().len()), (0, 5, 6));
}
