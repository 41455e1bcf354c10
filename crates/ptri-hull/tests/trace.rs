//! The Figure 6 trace: recorded from a reference build, replayed alone on each dictionary.

use ptri_complex::backend::{Ephemeral, RbTree, Trie};
use ptri_complex::counters;
use ptri_hull::reference::{self, Hull};
use ptri_hull::trace::Trace;
use ptri_hull::{BuildOptions, Distribution, Retention, canon};

fn history(d: Distribution, n: usize) -> reference::History<RbTree> {
    let opts = BuildOptions { seed: 7, retention: Retention::None, ..BuildOptions::default() };
    match reference::build::<RbTree>(d.points(n, 7), &opts).unwrap() {
        Hull::Polytope(h) => h,
        Hull::Degenerate(_) => panic!("degenerate"),
    }
}

fn faces_of<T: Clone + Send + Sync, B: ptri_complex::backend::Backend>(
    c: &ptri_complex::Complex<T, B>,
) -> Vec<[u32; 3]> {
    sorted(
        c.simplices(2)
            .unwrap()
            .iter()
            .map(|s| {
                let v = s.vertices();
                [v[0].id(), v[1].id(), v[2].id()]
            })
            .collect(),
    )
}

fn sorted(mut f: Vec<[u32; 3]>) -> Vec<[u32; 3]> {
    for x in &mut f {
        *x = canon(*x);
    }
    f.sort_unstable();
    f
}

#[test]
fn a_replay_on_the_red_black_tree_makes_the_builds_key_comparisons_and_ends_at_its_hull() {
    for d in [Distribution::OnSphere, Distribution::InBall, Distribution::BordHeavy] {
        let h = history(d, 3000);
        let trace = Trace::of(&h).unwrap();
        assert_eq!(trace.steps.len(), h.len() - 1);
        let (c, n) = counters::measure(|| trace.replay::<RbTree>(false).unwrap());
        let (complex, counts) = c;
        assert_eq!(counts.finds, counts.found, "{d:?}: every lookup finds a face");
        let hull = faces_of(h.last().complex());
        let got = faces_of(&complex);
        assert_eq!(got, hull, "{d:?}: the replay ends at the hull");
        if counters::ENABLED {
            // the build's counts include the first tetrahedron's four additions, as the replay's do
            assert_eq!(n.key_comparisons, h.stats().key_comparisons, "{d:?}: key comparisons");
            assert_eq!(n.dict_ops, h.stats().dict_ops, "{d:?}: dictionary operations");
        }
    }
}

#[test]
fn every_backend_and_the_lean_store_replay_to_the_same_hull_with_or_without_history() {
    let h = history(Distribution::OnSphere, 2000);
    let trace = Trace::of(&h).unwrap();
    let hull = faces_of(h.last().complex());
    for keep in [false, true] {
        assert_eq!(faces_of(&trace.replay::<Trie>(keep).unwrap().0), hull);
        assert_eq!(faces_of(&trace.replay::<Ephemeral>(keep).unwrap().0), hull);
        let (store, v, n) = trace.replay_lean(keep);
        assert_eq!(n.finds, n.found);
        let mut got = Vec::new();
        store.for_each_triangle(&v, &mut |t, _| got.push(t));
        assert_eq!(sorted(got), hull, "lean, keep = {keep}");
    }
}

#[test]
fn a_trace_that_does_not_fit_is_an_error_not_a_panic() {
    let h = history(Distribution::OnSphere, 200);
    let mut trace = Trace::of(&h).unwrap();
    trace.steps[3].removed[0] = [1_000_000, 1_000_001, 1_000_002];
    assert!(trace.replay::<RbTree>(false).is_err());
}
