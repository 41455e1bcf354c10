//! Persistence on larger surfaces: a closed surface grown by thousands of stellar subdivisions and
//! edge flips, every version kept and re-read after all later operations, including operations run
//! on other threads from shared versions.

use ptri_complex::backend::{BTree, Backend, Ephemeral, RbTree, Trie};
use ptri_complex::{Complex, ComplexError, Simplex, Vertex};
use std::collections::BTreeSet;
use std::sync::Arc;

fn v(i: u32) -> Vertex {
    Vertex::from_id(i)
}

/// ptri's seeded generator, so runs are reproducible.
type Rng = ptri_geom::SplitMix64;

fn octahedron<B: Backend>(ids: &[u32; 6]) -> Complex<u64, B> {
    let t = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
    let mut c = Complex::empty();
    for (i, [a, b, d]) in t.into_iter().enumerate() {
        c = c.add(&Simplex::triangle(v(ids[a]), v(ids[b]), v(ids[d])).unwrap(), i as u64).unwrap();
    }
    c
}

type Snapshot = BTreeSet<(Vec<u32>, u64)>;

fn snapshot<B: Backend>(c: &Complex<u64, B>) -> Snapshot {
    c.triangles_with_data().into_iter().map(|(s, &d)| (s.vertices().iter().map(|x| x.id()).collect(), d)).collect()
}

/// One random edit of a closed surface: a stellar subdivision (new vertex `next`) or an edge flip.
fn edit<B: Backend>(c: &Complex<u64, B>, rng: &mut Rng, next: &mut u32) -> Complex<u64, B> {
    let tris = c.simplices(2).unwrap();
    let t = tris[rng.below(tris.len())];
    let [a, b, d] = [t.vertices()[0], t.vertices()[1], t.vertices()[2]];
    let tag = rng.next_u64();
    if rng.below(3) == 0 {
        // flip edge (a, b) if the result stays a simplicial complex
        let (e, _) = c.find_edge(b, a).unwrap();
        if c.find_edge(d, e).is_none() && c.find_edge(e, d).is_none() {
            let (c2, _) = c.rem(&t).unwrap();
            let (c2, _) = c2.rem(&Simplex::triangle(b, a, e).unwrap()).unwrap();
            let c2 = c2.add(&Simplex::triangle(d, a, e).unwrap(), tag).unwrap();
            return c2.add(&Simplex::triangle(e, b, d).unwrap(), tag).unwrap();
        }
    }
    let m = v(*next);
    *next += 1;
    let (mut c2, _) = c.rem(&t).unwrap();
    for (x, y) in [(a, b), (b, d), (d, a)] {
        c2 = c2.add(&Simplex::triangle(x, y, m).unwrap(), tag).unwrap();
    }
    c2
}

fn closed_surface<B: Backend>(c: &Complex<u64, B>) {
    c.check_consistent().unwrap();
    assert!(c.is_closed());
    assert_eq!(c.euler_characteristic(), 2);
}

fn every_version_survives<B: Backend>(steps: usize) {
    let mut rng = Rng::new(7);
    let mut next = 6;
    let mut versions = vec![octahedron::<B>(&[0, 1, 2, 3, 4, 5])];
    let mut snaps = vec![snapshot(&versions[0])];
    for i in 0..steps {
        // branch from an older version now and then: multiple futures
        let base = if i % 10 == 9 { rng.below(versions.len()) } else { versions.len() - 1 };
        let c = edit(&versions[base], &mut rng, &mut next);
        snaps.push(snapshot(&c));
        versions.push(c);
    }
    for (i, (c, s)) in versions.iter().zip(&snaps).enumerate() {
        assert_eq!(&snapshot(c), s, "version {i} changed");
        if i % 97 == 0 {
            closed_surface(c);
        }
    }
    closed_surface(versions.last().unwrap());
}

fn threads_extend_shared_versions<B: Backend>() {
    let mut rng = Rng::new(11);
    let mut next = 6;
    let mut base = octahedron::<B>(&[0, 1, 2, 3, 4, 5]);
    for _ in 0..500 {
        base = edit(&base, &mut rng, &mut next);
    }
    let base = Arc::new(base);
    let before = snapshot(&base);
    let handles: Vec<_> = (0..4u64)
        .map(|k| {
            let base = Arc::clone(&base);
            std::thread::spawn(move || {
                let mut rng = Rng::new(100 + k);
                let mut next = 1_000_000 * (k as u32 + 1);
                let mut c = (*base).clone();
                let mut mid = Vec::new();
                for i in 0..400 {
                    c = edit(&c, &mut rng, &mut next);
                    if i % 50 == 0 {
                        mid.push((c.clone(), snapshot(&c)));
                    }
                }
                for (m, s) in &mid {
                    assert_eq!(&snapshot(m), s);
                }
                closed_surface(&c);
                c.len()
            })
        })
        .collect();
    // the main thread keeps reading the shared version while the others extend it
    for _ in 0..20 {
        assert_eq!(snapshot(&base), before);
    }
    for h in handles {
        let n = h.join().unwrap();
        assert!(n > base.len());
    }
    assert_eq!(snapshot(&base), before);
    closed_surface(&base);
}

fn sparse_and_huge_ids<B: Backend>() {
    let ids = [u32::MAX, u32::MAX - 1, 0, 1 << 31, 17, 65_536];
    let c = octahedron::<B>(&ids);
    closed_surface(&c);
    let mut want: Vec<u32> = ids.to_vec();
    want.sort_unstable();
    assert_eq!(c.vertices().iter().map(|x| x.id()).collect::<Vec<_>>(), want);
    // remove everything again, in another order, and come back to empty
    let mut e = c.clone();
    for t in c.simplices(2).unwrap().into_iter().rev() {
        e = e.rem(&t).unwrap().0;
        e.check_consistent().unwrap();
    }
    assert!(e.is_empty() && e.vertices().is_empty());
    closed_surface(&c);
}

fn structure_is_shared<B: Backend>() {
    let c = octahedron::<B>(&[0, 1, 2, 3, 4, 5]);
    let d = c.clone();
    if B::PERSISTENT {
        assert!(c.ptr_eq(&d), "clone shares the root");
    }
    let t = c.simplices(2).unwrap()[0];
    // every triangle's datum before the update, read out and copied
    let before: Vec<(Simplex, u64)> = c.triangles_with_data().into_iter().map(|(s, &d)| (s, d)).collect();
    let was = before.iter().find(|x| x.0 == t).unwrap().1;
    assert_ne!(was, 99);
    let e = c.update(&t, 99).unwrap();
    assert!(!e.ptr_eq(&c));
    // the old version still reads its own value, under each of the triangle's three rotations
    assert_eq!(c.data(&t), Some(&was));
    for r in [t.vertices()[1], t.vertices()[2]] {
        let rest: Vec<_> = t.vertices().iter().copied().cycle().skip_while(|&x| x != r).take(3).collect();
        let rot = Simplex::triangle(rest[0], rest[1], rest[2]).unwrap();
        assert_eq!(c.data(&rot), Some(&was));
        assert_eq!(e.data(&rot), Some(&99));
    }
    assert_eq!(e.data(&t), Some(&99));
    // and every other triangle is the same in both
    for (s, d) in &before {
        assert_eq!(c.data(s), Some(d));
        if *s != t {
            assert_eq!(e.data(s), Some(d));
        }
    }
}

macro_rules! suite {
    ($($name:ident => $b:ty),* $(,)?) => {$(
        mod $name {
            use super::*;
            #[test]
            fn every_version_survives_later_edits() { every_version_survives::<$b>(1500); }
            #[test]
            fn threads_extend_shared_versions_without_disturbing_them() { threads_extend_shared_versions::<$b>(); }
            #[test]
            fn sparse_and_huge_vertex_ids() { sparse_and_huge_ids::<$b>(); }
            #[test]
            fn clones_share_structure() { structure_is_shared::<$b>(); }
        }
    )*};
}

suite!(rbtree => RbTree, btree => BTree, trie => Trie, ephemeral => Ephemeral);

#[test]
fn counters_count_dictionary_operations_and_comparisons() {
    use ptri_complex::counters;
    if !counters::ENABLED {
        return;
    }
    let c = octahedron::<RbTree>(&[0, 1, 2, 3, 4, 5]);
    let (found, n) = counters::measure(|| c.find_edge(v(0), v(2)));
    assert_eq!(found.map(|x| x.0), Some(v(4)));
    assert_eq!(n.dict_ops, 1);
    assert!(n.key_comparisons >= 2, "at least one tree node and one list entry: {n:?}");
    let (_, n) = counters::measure(|| c.add(&Simplex::triangle(v(7), v(8), v(9)).unwrap(), 0).unwrap());
    assert_eq!(n.dict_ops, 3, "one upsert per rotation");
    // other threads' work is not counted here
    let before = counters::read();
    std::thread::spawn(move || c.find_edge(v(1), v(2)).is_some()).join().unwrap();
    assert_eq!(counters::read(), before);
}

#[test]
fn union_of_two_complexes() {
    let a = octahedron::<Trie>(&[0, 1, 2, 3, 4, 5]);
    let b = octahedron::<Trie>(&[10, 11, 12, 13, 14, 15]);
    let u = a.union(&b).unwrap();
    u.check_consistent().unwrap();
    assert_eq!(u.len(), 16);
    assert_eq!(u.euler_characteristic(), 4, "two spheres");
    assert_eq!((a.len(), b.len()), (8, 8), "operands untouched");
    // overlapping: a triangle in both is kept once, with the left operand's data
    let a2 = a.update(&Simplex::triangle(v(0), v(2), v(4)).unwrap(), 77).unwrap();
    let both = a2.union(&a).unwrap();
    assert_eq!(both.len(), 8);
    assert_eq!(both.data(&Simplex::triangle(v(0), v(2), v(4)).unwrap()), Some(&77));
    assert_eq!(a.union(&a2).unwrap().data(&Simplex::triangle(v(0), v(2), v(4)).unwrap()), Some(&0));
    // a conflicting triangle (same oriented edge, different third vertex) is an error
    let c: Complex<u64, Trie> = Complex::empty().add(&Simplex::triangle(v(0), v(2), v(9)).unwrap(), 1).unwrap();
    assert!(matches!(a.union(&c), Err(ComplexError::EdgeInUse { .. })));
}
