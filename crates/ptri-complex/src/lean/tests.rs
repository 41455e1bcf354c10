//! The lean store: versions, forks, freezing, node compression, lists.

use super::*;

#[test]
fn pool_bytes_is_the_sum_of_its_chunks() {
    // chunks of 64: the first grows from 16, and a run that does not fit starts the next
    let mut p: Pool<u32, 6> = Pool::default();
    for n in [1u32, 3, 16, 50, 40, 30, 64, 7, 60, 2, 50, 64] {
        p.alloc(n);
        let sum: usize = p.chunks.iter().map(|c| c.len() * 4).sum();
        assert_eq!(p.bytes(), sum);
    }
    assert_eq!(p.chunks[0].len(), 32, "the first chunk left part-grown");
}

#[test]
fn versions_survive_changes_and_forks() {
    let mut s = Store::new();
    let mut v = Version::empty();
    let faces = [[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]];
    for (i, f) in faces.iter().enumerate() {
        s.add_triangle(&mut v, *f, i as u32);
    }
    s.freeze();
    let v1 = v;
    assert_eq!(s.find_edge(&v1, 1, 2), Some((0, 0)));
    // a change after the freeze leaves v1 alone
    let mut v2 = v1;
    s.update_data(&mut v2, [0, 1, 2], 99);
    assert_eq!(s.find_edge(&v1, 1, 2), Some((0, 0)));
    assert_eq!(s.find_edge(&v2, 2, 0), Some((1, 99)));
    // large ids grow the trie; the old versions keep their shape
    let mut v3 = v2;
    s.add_triangle(&mut v3, [5000, 70_000, 1 << 30], 7);
    assert_eq!(v3.vertices(), 7);
    assert_eq!(s.find_edge(&v3, 70_000, 1 << 30), Some((5000, 7)));
    assert_eq!(s.find_edge(&v2, 70_000, 1 << 30), None);
    // a fork shares, then diverges
    let mut f = s.fork();
    let mut w = v3;
    f.update_data(&mut w, [0, 1, 2], 5);
    assert_eq!(f.find_edge(&w, 0, 1), Some((2, 5)));
    assert_eq!(s.find_edge(&v3, 0, 1), Some((2, 99)));
    assert_eq!(f.find_edge(&v1, 0, 1), Some((2, 0)));
    let mut tris = Vec::new();
    s.for_each_triangle(&v1, &mut |t, d| tris.push((t, d)));
    assert_eq!(tris.len(), 4);
}

#[test]
fn working_versions_reuse_their_runs() {
    let mut s = Store::new();
    let mut v = Version::empty();
    s.set_list(&mut v, 3, &[1, 2, 0]);
    s.set_list(&mut v, 3, &[1, 2, 1]);
    let before = s.lists.pool.len();
    for i in 0..100 {
        s.set_list(&mut v, 3, &[1, 2, i]);
    }
    // each replaced run is given back and reused: no growth
    assert_eq!(s.lists.pool.len(), before);
    // after a freeze the kept run is not given back; the free one is reused
    s.freeze();
    let kept = v;
    s.set_list(&mut v, 3, &[1, 2, 5]);
    s.set_list(&mut v, 3, &[1, 2, 6]);
    assert_eq!(s.find_edge(&kept, 3, 1), Some((2, 99)));
    assert_eq!(s.find_edge(&v, 3, 1), Some((2, 6)));
    assert_eq!(s.lists.pool.len(), before + 4);
    // a big run lives on its own
    let big: Vec<u32> = (0..60_000).collect();
    s.set_list(&mut v, 4, &big);
    assert_eq!(s.list(&v, 4).len(), 60_000);
    s.set_list(&mut v, 4, &[]);
    assert_eq!(v.vertices(), 1);
}

#[test]
fn the_compressed_trie_matches_a_map_in_every_kept_version() {
    // random sets and removals over sparse and dense keys, a freeze now and then: every
    // kept version reads back as the map it was, and a fork's changes stay its own
    use std::collections::BTreeMap;
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut rnd = move |n: u64| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed % n
    };
    for round in 0..6 {
        let mut s = Store::new();
        let mut v = Version::empty();
        let mut model: BTreeMap<u32, u32> = BTreeMap::new();
        let mut kept: Vec<(Version, BTreeMap<u32, u32>)> = Vec::new();
        let span = [40u64, 5000, 1 << 20, 1 << 32][round % 4];
        for i in 0..3000u32 {
            let a = rnd(span) as u32;
            if rnd(4) == 0 {
                let old = s.set_run(&mut v, a, NIL);
                assert_eq!(old, model.remove(&a).unwrap_or(NIL));
            } else {
                let old = s.set_run(&mut v, a, i);
                assert_eq!(old, model.insert(a, i).unwrap_or(NIL));
            }
            assert_eq!(v.vertices(), model.len());
            if rnd(7) == 0 {
                s.freeze();
                kept.push((v, model.clone()));
            }
        }
        kept.push((v, model.clone()));
        let fork = s.fork();
        let mut fv = v;
        let mut f = fork;
        for k in 0..200u32 {
            f.set_run(&mut fv, rnd(span) as u32, 1_000_000 + k);
        }
        for (ver, m) in &kept {
            let mut seen = Vec::new();
            s.for_each_run(ver, &mut |a, r| seen.push((a, r)));
            let want: Vec<(u32, u32)> = m.iter().map(|(&a, &r)| (a, r)).collect();
            assert_eq!(seen, want);
            for _ in 0..50 {
                let a = rnd(span) as u32;
                assert_eq!(s.run(ver, a), m.get(&a).copied().unwrap_or(NIL));
                assert_eq!(f.run(ver, a), m.get(&a).copied().unwrap_or(NIL));
            }
        }
    }
}

/// A store whose chunks come from a supply made ahead holds what one that makes its own holds,
/// word for word, and takes the chunks (a pool takes one only for a new full-size chunk).
#[test]
fn a_store_fed_by_a_chunk_supply_is_the_store_that_makes_its_own() {
    let build = |supply: Option<Arc<ChunkSupply<u32>>>| {
        let mut s = Store::without_data();
        s.set_supply(supply.clone());
        let mut v = Version::empty();
        let mut kept = Vec::new();
        // a fan of triangles about vertex 0, each version kept: new nodes and runs every time
        for i in 1..6000u32 {
            s.add_triangle(&mut v, [0, i, i + 1], 0);
            if let Some(sp) = &supply {
                sp.top_up(2);
            }
            s.freeze();
            kept.push(v);
        }
        s.set_supply(None);
        let mut w = ptri_geom::file::Writer::new(ptri_geom::file::Kind::Hull, 0);
        s.write(&mut w);
        let lists: Vec<Vec<u32>> = kept.iter().step_by(997).map(|v| s.list(v, 0).to_vec()).collect();
        (w.finish(), lists, s.bytes())
    };
    let supply = ChunkSupply::new(Store::CHUNK_WORDS);
    let fed = build(Some(Arc::clone(&supply)));
    let own = build(None);
    assert!(fed == own, "the store fed by a supply differs");
    assert!(own.2 > 8 * Store::CHUNK_WORDS * 4, "too small to take chunks: {} bytes", own.2);
    // the chunks it took were made again: more than the two kept waiting
    assert!(supply.top_up(0) == 0 && supply.chunks.lock().unwrap().len() == 2);
    assert!(supply.made() > 2, "no chunk was taken from the supply");
}
