//! Property tests of every backend against a naive model (a map holding all three rotations of
//! every triangle), over random sequences of operations that may start from any earlier version
//! (multiple futures), with every version re-checked at the end (persistence).

use proptest::prelude::*;
#[path = "../../shared/proptest_seed.rs"]
mod proptest_seed;
use ptri_complex::backend::{BTree, Backend, Ephemeral, RbTree, Trie};
use ptri_complex::{Complex, ComplexError, Simplex, Vertex};
use std::collections::{BTreeMap, BTreeSet};

const NV: u32 = 7;

fn v(i: u32) -> Vertex {
    Vertex::from_id(i)
}

/// The naive model: oriented edge (a, b) -> (third vertex, data), for all three rotations.
#[derive(Clone, Default, Debug)]
struct Model {
    edges: BTreeMap<(u32, u32), (u32, i32)>,
}

impl Model {
    fn add(&self, [a, b, c]: [u32; 3], d: i32) -> Result<Model, ComplexError> {
        for (x, y) in [(a, b), (b, c), (c, a)] {
            if let Some(&(z, _)) = self.edges.get(&(x, y)) {
                return Err(ComplexError::EdgeInUse {
                    edge: (v(x), v(y)),
                    by: Simplex::triangle(v(x), v(y), v(z)).unwrap(),
                });
            }
        }
        let mut m = self.clone();
        m.edges.insert((a, b), (c, d));
        m.edges.insert((b, c), (a, d));
        m.edges.insert((c, a), (b, d));
        Ok(m)
    }
    fn has(&self, [a, b, c]: [u32; 3]) -> bool {
        self.edges.get(&(a, b)).map(|x| x.0) == Some(c)
    }
    fn rem(&self, t: [u32; 3]) -> Result<(Model, i32), ComplexError> {
        let [a, b, c] = t;
        if !self.has(t) {
            return Err(ComplexError::NotFound(tri(t)));
        }
        let mut m = self.clone();
        let d = m.edges.remove(&(a, b)).unwrap().1;
        m.edges.remove(&(b, c));
        m.edges.remove(&(c, a));
        Ok((m, d))
    }
    fn update(&self, t: [u32; 3], d: i32) -> Result<Model, ComplexError> {
        let [a, b, c] = t;
        if !self.has(t) {
            return Err(ComplexError::NotFound(tri(t)));
        }
        let mut m = self.clone();
        m.edges.insert((a, b), (c, d));
        m.edges.insert((b, c), (a, d));
        m.edges.insert((c, a), (b, d));
        Ok(m)
    }
    fn triangles(&self) -> BTreeSet<(Simplex, i32)> {
        self.edges.iter().map(|(&(a, b), &(c, d))| (tri([a, b, c]), d)).collect()
    }
    fn vertices(&self) -> BTreeSet<u32> {
        self.edges.keys().map(|k| k.0).collect()
    }
}

fn tri([a, b, c]: [u32; 3]) -> Simplex {
    Simplex::triangle(v(a), v(b), v(c)).unwrap()
}

#[derive(Clone, Debug)]
enum Op {
    Add([u32; 3], i32),
    Rem([u32; 3]),
    Update([u32; 3], i32),
    Find(u32, u32),
    GrepVertex(u32, usize),
    GrepEdge(u32, u32, usize),
    AddEdge(u32, u32),
    Replace(Vec<[u32; 3]>, Vec<([u32; 3], i32)>),
}

fn distinct3() -> impl Strategy<Value = [u32; 3]> {
    (0..NV, 0..NV, 0..NV)
        .prop_filter("distinct", |(a, b, c)| a != b && b != c && a != c)
        .prop_map(|(a, b, c)| [a, b, c])
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        4 => (distinct3(), any::<i32>()).prop_map(|(t, d)| Op::Add(t, d)),
        2 => distinct3().prop_map(Op::Rem),
        1 => (distinct3(), any::<i32>()).prop_map(|(t, d)| Op::Update(t, d)),
        2 => (0..NV, 0..NV).prop_map(|(a, b)| Op::Find(a, b)),
        1 => (0..NV, 0..3usize).prop_map(|(a, d)| Op::GrepVertex(a, d)),
        1 => (0..NV, 0..NV, 1..3usize).prop_map(|(a, b, d)| Op::GrepEdge(a, b, d)),
        1 => (0..NV, 0..NV).prop_map(|(a, b)| Op::AddEdge(a, b)),
        3 => (prop::collection::vec(distinct3(), 0..4), prop::collection::vec((distinct3(), any::<i32>()), 0..5))
            .prop_map(|(r, a)| Op::Replace(r, a)),
    ]
}

/// Checks one version against its model completely.
fn check_version<B: Backend>(c: &Complex<i32, B>, m: &Model) {
    c.check_consistent().unwrap();
    let got: BTreeSet<(Simplex, i32)> = c.triangles_with_data().into_iter().map(|(s, &d)| (s, d)).collect();
    assert_eq!(got, m.triangles());
    assert_eq!(c.len(), m.triangles().len());
    assert_eq!(c.is_empty(), m.edges.is_empty());
    let verts: BTreeSet<u32> = c.vertices().into_iter().map(Vertex::id).collect();
    assert_eq!(verts, m.vertices());
    assert_eq!(c.simplices(2).unwrap().len(), c.len());
    for a in 0..NV {
        for b in 0..NV {
            let want = m.edges.get(&(a, b)).map(|&(z, d)| (v(z), d));
            assert_eq!(c.find_edge(v(a), v(b)).map(|(z, &d)| (z, d)), want, "find ({a},{b})");
        }
    }
}

fn grep_vertex_model(m: &Model, a: u32, d: usize) -> BTreeSet<Vec<u32>> {
    match d {
        0 => m.vertices().into_iter().filter(|&x| x == a).map(|x| vec![x]).collect(),
        1 => m
            .edges
            .iter()
            .flat_map(|(&(x, y), &(z, _))| [(x, y), (x, z)])
            .filter(|&(x, _)| x == a)
            .map(|(x, y)| vec![x, y])
            .collect(),
        _ => m.edges.iter().filter(|(k, _)| k.0 == a).map(|(&(x, y), &(z, _))| vec![x, y, z]).collect(),
    }
}

fn as_sets(s: Vec<Simplex>) -> BTreeSet<Vec<u32>> {
    s.into_iter().map(|s| s.vertices().iter().map(|v| v.id()).collect()).collect()
}

fn run_ops<B: Backend>(ops: Vec<(usize, Op)>) {
    let mut versions: Vec<(Complex<i32, B>, Model)> = vec![(Complex::empty(), Model::default())];
    for (pick, op) in ops {
        let (c, m) = versions[pick % versions.len()].clone();
        match op {
            Op::Add(t, d) => match (c.add(&tri(t), d), m.add(t, d)) {
                (Ok(c2), Ok(m2)) => versions.push((c2, m2)),
                (Err(e1), Err(e2)) => assert_eq!(e1, e2),
                (r1, r2) => panic!("add {t:?}: complex {:?} vs model {:?}", r1.map(|_| ()), r2.map(|_| ())),
            },
            Op::Rem(t) => match (c.rem(&tri(t)), m.rem(t)) {
                (Ok((c2, d1)), Ok((m2, d2))) => {
                    assert_eq!(d1, d2);
                    versions.push((c2, m2));
                }
                (Err(e1), Err(e2)) => assert_eq!(e1, e2),
                (r1, r2) => panic!("rem {t:?}: complex {:?} vs model {:?}", r1.map(|_| ()), r2.map(|_| ())),
            },
            Op::Update(t, d) => match (c.update(&tri(t), d), m.update(t, d)) {
                (Ok(c2), Ok(m2)) => {
                    // the paper's update, a function of the data: the same complex
                    let c3 = c.update_with(&tri(t), |_| d).unwrap();
                    assert_eq!(c3.triangles_with_data(), c2.triangles_with_data());
                    assert_eq!(
                        c.update_with(&tri(t), |x| x.wrapping_add(1)).unwrap().data(&tri(t)),
                        c.data(&tri(t)).map(|x| x.wrapping_add(1)).as_ref()
                    );
                    // and of every triangle: each one's data mapped, the triangles the same, the
                    // complex mapped from unchanged
                    let before = c.triangles_with_data().into_iter().map(|(s, &x)| (s, x)).collect::<Vec<_>>();
                    let mapped = c.map_data(|x| i64::from(*x) * 2).unwrap();
                    let want: Vec<(Simplex, i64)> = before.iter().map(|&(s, x)| (s, i64::from(x) * 2)).collect();
                    assert_eq!(
                        mapped.triangles_with_data().into_iter().map(|(s, &x)| (s, x)).collect::<Vec<_>>(),
                        want
                    );
                    assert_eq!(c.triangles_with_data().into_iter().map(|(s, &x)| (s, x)).collect::<Vec<_>>(), before);
                    versions.push((c2, m2));
                }
                (Err(e1), Err(e2)) => assert_eq!(e1, e2),
                (r1, r2) => panic!("update {t:?}: complex {:?} vs model {:?}", r1.map(|_| ()), r2.map(|_| ())),
            },
            Op::Find(a, b) => {
                let got = Simplex::edge(v(a), v(b)).map(|e| c.find(&e).unwrap().map(|(s, &d)| (s, d)));
                let want = if a == b {
                    Err(ComplexError::RepeatedVertex(v(a)))
                } else {
                    Ok(m.edges.get(&(a, b)).map(|&(z, d)| (tri([a, b, z]), d)))
                };
                assert_eq!(got, want);
            }
            Op::GrepVertex(a, d) => {
                let s = Simplex::vertex(v(a));
                assert_eq!(as_sets(c.star(d, &s).unwrap()), grep_vertex_model(&m, a, d));
                // the paper's grep: the dimension of the simplex given, the triangles around it
                assert_eq!(as_sets(c.grep(0, &s).unwrap()), grep_vertex_model(&m, a, 2));
                assert!(c.grep(1, &s).is_err(), "grep's dimension is the given simplex's");
            }
            Op::GrepEdge(a, b, d) => {
                if a == b {
                    continue;
                }
                let e = Simplex::edge(v(a), v(b)).unwrap();
                let got = as_sets(c.star(d, &e).unwrap());
                let fwd = m.edges.get(&(a, b)).map(|x| x.0);
                let back = m.edges.get(&(b, a)).map(|x| x.0);
                let want: BTreeSet<Vec<u32>> = if d == 1 {
                    if fwd.is_some() || back.is_some() { [vec![a, b]].into() } else { BTreeSet::new() }
                } else {
                    fwd.map(|z| vec![a, b, z]).into_iter().chain(back.map(|z| vec![b, a, z])).collect()
                };
                assert_eq!(got, want);
                assert!(c.star(0, &e).is_err(), "a star below the simplex's dimension is an error");
                // the paper's grep of an edge: the triangles on it, either way round
                let tris: BTreeSet<Vec<u32>> =
                    fwd.map(|z| vec![a, b, z]).into_iter().chain(back.map(|z| vec![b, a, z])).collect();
                assert_eq!(as_sets(c.grep(1, &e).unwrap()), tris);
                // and find, its specialisation to dimension DIM - 1, the oriented one
                assert_eq!(c.find(&e).unwrap().map(|(t, _)| t), fwd.map(|z| tri([a, b, z])));
                assert_eq!(Complex::<i32, B>::DIM, 2);
            }
            Op::Replace(rem, add) => {
                let mut m2 = Ok(m.clone());
                let mut data = Vec::new();
                for &t in &rem {
                    m2 = m2.and_then(|m: Model| m.rem(t)).map(|(m, d)| {
                        data.push(d);
                        m
                    });
                }
                for &(t, d) in &add {
                    m2 = m2.and_then(|m: Model| m.add(t, d));
                }
                let rem_s: Vec<Simplex> = rem.iter().map(|&t| tri(t)).collect();
                let add_s: Vec<(Simplex, i32)> = add.iter().map(|&(t, d)| (tri(t), d)).collect();
                match (c.replace(&rem_s, add_s), m2) {
                    (Ok((c2, d)), Ok(m2)) => {
                        assert_eq!(d, data);
                        versions.push((c2, m2));
                    }
                    (Err(_), Err(_)) => {}
                    (r1, r2) => panic!("replace: complex {:?} vs model {:?}", r1.map(|_| ()), r2.map(|_| ())),
                }
                // on error or not, the version it started from is unchanged
                check_version(&c, &m);
            }
            Op::AddEdge(a, b) => {
                if a == b {
                    assert_eq!(Simplex::edge(v(a), v(b)).unwrap_err(), ComplexError::RepeatedVertex(v(a)));
                } else {
                    let e = Simplex::edge(v(a), v(b)).unwrap();
                    assert_eq!(c.add(&e, 0).unwrap_err(), ComplexError::WrongDimension { expected: 2, found: 1 });
                    let wrong = ComplexError::WrongDimension { expected: 2, found: 1 };
                    assert_eq!(c.rem(&e).unwrap_err(), wrong);
                    assert_eq!(c.update(&e, 0).unwrap_err(), wrong);
                    assert_eq!(c.data(&e), None);
                    let third = (0..NV).find(|&x| x != a && x != b).unwrap();
                    assert_eq!(
                        c.find(&tri([a, b, third])).unwrap_err(),
                        ComplexError::WrongDimension { expected: 1, found: 2 }
                    );
                }
            }
        }
    }
    // Persistence: every version still reads back exactly as its model, after all later operations.
    for (c, m) in &versions {
        check_version(c, m);
    }
}

/// The `_mut` twins agree with the persistent operations and leave shared versions alone.
fn run_mut_twins<B: Backend>(ops: Vec<(usize, Op)>) {
    let mut c: Complex<i32, B> = Complex::empty();
    let mut m = Model::default();
    let mut kept = vec![(c.clone(), m.clone())];
    for (_, op) in ops {
        match op {
            Op::Add(t, d) => {
                let r = c.add_mut(&tri(t), d);
                match m.add(t, d) {
                    Ok(m2) => {
                        r.unwrap();
                        m = m2;
                    }
                    Err(e) => assert_eq!(r.unwrap_err(), e),
                }
            }
            Op::Rem(t) => {
                let r = c.rem_mut(&tri(t));
                match m.rem(t) {
                    Ok((m2, d)) => {
                        assert_eq!(r.unwrap(), d);
                        m = m2;
                    }
                    Err(e) => assert_eq!(r.unwrap_err(), e),
                }
            }
            Op::Update(t, d) => {
                let r = c.update_mut(&tri(t), d);
                match m.update(t, d) {
                    Ok(m2) => {
                        r.unwrap();
                        m = m2;
                    }
                    Err(e) => assert_eq!(r.unwrap_err(), e),
                }
            }
            Op::Replace(rem, add) => {
                let mut m2 = Ok(m.clone());
                for &t in &rem {
                    m2 = m2.and_then(|m: Model| m.rem(t)).map(|(m, _)| m);
                }
                for &(t, d) in &add {
                    m2 = m2.and_then(|m: Model| m.add(t, d));
                }
                let rem_s: Vec<Simplex> = rem.iter().map(|&t| tri(t)).collect();
                let add_s: Vec<(Simplex, i32)> = add.iter().map(|&(t, d)| (tri(t), d)).collect();
                let r = c.replace_mut(&rem_s, add_s);
                match m2 {
                    Ok(m2) => {
                        r.unwrap();
                        m = m2;
                    }
                    Err(_) => assert!(r.is_err()),
                }
                check_version(&c, &m);
            }
            _ => kept.push((c.clone(), m.clone())),
        }
    }
    check_version(&c, &m);
    for (c, m) in &kept {
        check_version(c, m);
    }
}

macro_rules! suite {
    ($($name:ident => $b:ty),* $(,)?) => {$(
        mod $name {
            use super::*;
            proptest! {
                #![proptest_config(crate::proptest_seed::seeded(200))]
                #[test]
                fn matches_the_model_in_every_version(ops in prop::collection::vec((any::<usize>(), op()), 1..80)) {
                    run_ops::<$b>(ops);
                }
                #[test]
                fn mut_twins_match_the_model(ops in prop::collection::vec((any::<usize>(), op()), 1..80)) {
                    run_mut_twins::<$b>(ops);
                }
            }
        }
    )*};
}

suite!(rbtree => RbTree, btree => BTree, trie => Trie, ephemeral => Ephemeral);
