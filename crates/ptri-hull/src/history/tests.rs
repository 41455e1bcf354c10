//! Net changes read off the store against the step records, and the cursor against snapshots.

use super::*;
use crate::Diff;
use crate::Distribution;
use ptri_complex::lean::NIL;
use std::num::NonZeroUsize;

fn history(pts: Vec<Point>, retention: Retention) -> History {
    let opts = BuildOptions { seed: 3, retention, ..BuildOptions::default() };
    match build(pts, &opts) {
        Ok(Hull::Polytope(h)) => h,
        _ => panic!("not a polytope"),
    }
}

/// A root, a fork with every kind of edit, a fork of that fork, a reseeded sibling, and a
/// history that keeps every 7th version (the others replayed).
fn family() -> Vec<History> {
    let root = history(Distribution::OnSphere.points(1500, 2), Retention::FULL);
    let k = 300;
    let pending: Vec<u32> = root.snapshot(k).unwrap().pending().iter().map(|&(q, _)| q).collect();
    let edit = Edit {
        add_points: vec![[0.2, 1.4, -0.3], [0.0, 0.0, 0.05], [-1.3, 0.1, 0.2]],
        remove_points: pending[..4].to_vec(),
        move_points: vec![(pending[10], [1.6, -0.2, 0.1])],
        ..Edit::default()
    };
    let fork = root.fork(k, &edit).unwrap();
    let grand = fork.fork(k + 200, &Edit { reseed: Some(11), ..Edit::default() }).unwrap();
    let sibling = root.fork(k, &Edit { reseed: Some(12), ..Edit::default() }).unwrap();
    let sparse = history(Distribution::OnSphere.points(800, 4), Retention::Every(NonZeroUsize::new(7).unwrap()));
    vec![root, fork, grand, sibling, sparse]
}

struct Rng(u64);
impl Rng {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 % n as u64) as usize
    }
}

#[test]
fn net_changes_from_the_store_equal_the_records_walked() {
    let mut rng = Rng(0x9e37_79b9);
    for h in family() {
        let n = h.len();
        let mut pairs = vec![(0, n - 1), (n - 1, 0), (n / 2, n / 2), (1, 2)];
        pairs.extend((0..60).map(|_| (rng.below(n), rng.below(n))));
        for (a, b) in pairs {
            let walked = Diff::between(a, b, |s| h.record(s)).unwrap();
            assert_eq!(h.diff(a, b).unwrap(), walked, "history {} diff({a}, {b})", h.id());
        }
    }
}

/// A renderer's buffers, patched.
#[derive(Default)]
struct Model {
    faces: Vec<[u32; 3]>,
    states: Vec<PointState>,
}

impl Model {
    fn apply(&mut self, p: &Patch) {
        if p.full {
            assert_eq!(p.faces.len(), p.face_count);
            self.faces = p.faces.clone();
        } else {
            self.faces.resize(p.face_count, [0; 3]);
            for (&s, &f) in p.slots.iter().zip(&p.faces) {
                self.faces[s as usize] = f;
            }
        }
        if p.points_full {
            assert!(p.points.is_empty());
            self.states = p.states.clone();
        } else {
            // an edited point set (a fork's) grows: its new points' states are in the patch
            assert!(p.point_count >= self.states.len());
            self.states.resize(p.point_count, PointState::Discarded);
            for &(i, s) in &p.points {
                self.states[i as usize] = s;
            }
        }
    }

    fn check(&self, s: &Snapshot, what: &str) {
        let mut got: Vec<[u32; 3]> = self.faces.iter().map(|&f| canon(f)).collect();
        got.sort_unstable();
        assert_eq!(got, s.faces(), "{what}: faces");
        let want: Vec<PointState> = s
            .point_states()
            .into_iter()
            .map(|st| match st {
                PointState::Pending(f) => PointState::Pending(canon(f)),
                st => st,
            })
            .collect();
        assert_eq!(self.states, want, "{what}: point states");
    }
}

#[test]
fn a_cursor_moved_anywhere_shows_the_snapshot() {
    let fam = family();
    let mut rng = Rng(77);
    let mut cursor = Cursor::new();
    let mut model = Model::default();
    let mut patched = 0;
    for i in 0..400 {
        // mostly small moves in one future, now and then a far jump or another future
        let h = &fam[if i % 9 == 0 { rng.below(fam.len()) } else { i / 9 % fam.len() }];
        let step = if i % 4 == 0 {
            rng.below(h.len())
        } else {
            cursor.shown().map_or(0, |s| s.step()).min(h.len() - 1).saturating_add(rng.below(9)).min(h.len() - 1)
        };
        let s = h.snapshot(step).unwrap();
        let p = cursor.show(&s);
        assert_eq!(p.step, step);
        if !p.full {
            patched += 1;
        }
        model.apply(&p);
        model.check(&s, &format!("move {i}: history {} step {step}", h.id()));
    }
    assert!(patched > 150, "only {patched} of 400 moves were patches");
    // from a parent's version to its fork's: the fork's points are the parent's edited, a patch
    let (root, fork) = (&fam[0], &fam[1]);
    let k = fork.parent().unwrap().1;
    let mut cursor = Cursor::new();
    let mut model = Model::default();
    model.apply(&cursor.show(&root.snapshot(k).unwrap()));
    for step in [k, k + 1, k + 40] {
        let s = fork.snapshot(step).unwrap();
        let p = cursor.show(&s);
        assert!(!p.new_points && !p.full, "fork step {step}: a patch");
        // the first time, the edit's points: one moved, three added, at their places
        let want: Vec<(u32, Point)> = if step == k {
            let n = root.points().len() as u32;
            let mut m: Vec<(u32, Point)> = s
                .points()
                .iter()
                .enumerate()
                .filter(|&(i, q)| (i as u32) < n && *q != root.points()[i])
                .map(|(i, q)| (i as u32, *q))
                .collect();
            m.extend((n..n + 3).map(|i| (i, s.points()[i as usize])));
            assert_eq!(m.len(), 4);
            m
        } else {
            Vec::new()
        };
        assert_eq!(p.moved, want, "fork step {step}");
        assert_eq!(p.point_count, s.points().len());
        model.apply(&p);
        model.check(&s, &format!("the fork at {step}"));
    }
    // from late in a parent (the points a fork removes long discarded there, inside) to late in
    // the fork: those points changed state with no face changing for them
    let root = history(Distribution::InBall.points(3000, 5), Retention::FULL);
    let k = 40;
    let pending: Vec<u32> = root.snapshot(k).unwrap().pending().iter().map(|&(q, _)| q).collect();
    let fork = root.fork(k, &Edit { remove_points: pending[..6].to_vec(), ..Edit::default() }).unwrap();
    let mut cursor = Cursor::new();
    let mut model = Model::default();
    for (h, step) in
        [(&root, root.len() - 1), (&fork, fork.len() - 1), (&root, root.len() - 2), (&fork, fork.len() - 3)]
    {
        let s = h.snapshot(step).unwrap();
        model.apply(&cursor.show(&s));
        model.check(&s, &format!("history {} at {step}, late", h.id()));
    }
}

#[test]
fn a_build_in_progress_shows_every_version_it_has_made() {
    let pts = Distribution::OnSphere.points(1200, 8);
    let opts = BuildOptions { seed: 5, ..BuildOptions::default() };
    let Ok(Started::Construction(mut c)) = start_build(pts.clone(), &opts) else { panic!() };
    let mut cursor = Cursor::new();
    let mut model = Model::default();
    let mut rng = Rng(5);
    let mut seen = Vec::new();
    while !c.is_done() {
        c.advance(97).unwrap();
        for _ in 0..3 {
            let step = if rng.below(2) == 0 { c.len() - 1 } else { rng.below(c.len()) };
            let s = c.snapshot(step).unwrap();
            let p = cursor.show(&s);
            model.apply(&p);
            seen.push((step, s, model.faces.len()));
        }
    }
    let h = c.finish().unwrap();
    for (step, s, _) in &seen {
        let want = h.snapshot(*step).unwrap();
        assert_eq!(s.faces(), want.faces(), "step {step}");
        assert_eq!(s.pending(), want.pending(), "step {step}");
    }
    // the finished history reads the versions the build in progress showed
    let last = h.snapshot(h.len() - 1).unwrap();
    let p = cursor.show(&last);
    assert!(!p.new_points && (p.full || !p.slots.is_empty() || p.faces.is_empty()));
    model.apply(&p);
    model.check(&last, "the finished build");
    assert!(seen.last().unwrap().1.changes_to(&last).is_some());
    // a fork's build in progress: its fork step (its own edited version), the steps before it (the
    // parent's) and its own steps, each with what the step that made it did
    for (step, edit) in [
        (h.len() - 1, Edit { add_points: Distribution::OnSphere.points(30, 2), ..Edit::default() }),
        (400, Edit { reseed: Some(9), ..Edit::default() }),
    ] {
        let mut c = h.fork_start(step, &edit).unwrap();
        c.advance(7).unwrap();
        for k in [0, 1, step - 1, step, c.len() - 1] {
            let s = c.snapshot(k).unwrap();
            assert_eq!(s.step(), k);
            assert_eq!(s.step_summary().is_some(), k > 0, "fork at {step}: version {k}");
            if k > 0 && k <= step {
                assert_eq!(s.record(), Some(h.record(k).unwrap()), "fork at {step}: version {k}");
            }
            model.apply(&cursor.show(&s));
            model.check(&s, &format!("fork at {step}, version {k}"));
        }
    }
}

#[test]
fn step_summaries_add_up() {
    let h = history(Distribution::InBall.points(2000, 6), Retention::FULL);
    let mut discarded = h.initial_discarded() as usize;

    for k in 1..h.len() {
        let s = h.snapshot(k).unwrap();
        let sum = s.step_summary().unwrap();
        let r = h.record(k).unwrap();
        assert_eq!(
            (sum.light, sum.lit, sum.tent, sum.horizon),
            (r.light, r.removed.len(), r.added.len(), r.horizon.len())
        );
        // the lit faces' points: the light, those moved to the tent, those found inside
        let before = h.snapshot(k - 1).unwrap();
        let lit_points: usize =
            r.removed.iter().map(|f| before.pending().iter().filter(|(_, g)| canon(*g) == canon(*f)).count()).sum();
        assert_eq!(lit_points, 1 + sum.reassigned + sum.discarded, "step {k}");
        // and the vertices inside the lit region leave the hull
        assert_eq!(before.vertex_count() + 1 - sum.buried, s.vertex_count(), "step {k}");
        discarded += sum.discarded + sum.buried;
    }
    assert!(h.snapshot(0).unwrap().step_summary().is_none());
    assert_eq!(discarded, h.last().point_states().iter().filter(|s| **s == PointState::Discarded).count());
}

#[test]
fn a_late_fork_finds_the_faces_with_points_from_the_records_as_a_scan_would() {
    let h = history(Distribution::OnSphere.points(3000, 9), Retention::FULL);
    let extra: Vec<Point> = Distribution::OnSphere.points(40, 10);
    for back in [0, 1, 2, 7, 30, 200] {
        let step = h.len() - 1 - back;
        let pending: Vec<u32> = h.snapshot(step).unwrap().pending().iter().map(|&(q, _)| q).take(2).collect();
        let edit = Edit { add_points: extra.clone(), remove_points: pending, ..Edit::default() };
        let c = h.fork_start(step, &edit).unwrap();
        let mut scan = Vec::new();
        c.surface.store.for_each_triangle(&c.ver, &mut |f, id| {
            let run = c.surface.face_run(id);
            if run != NIL {
                scan.push((id, f, id));
            }
        });
        assert_eq!(c.nonempty.entries, scan, "fork at {step}");
        let used_records = h.faces_with_points(step, &h.snapshot(step).unwrap(), &c.surface, &c.ver, &[]).is_some();
        assert_eq!(used_records, back * 16 <= h.snapshot(step).unwrap().face_count(), "fork at {step}");
        // and it builds to the hull of every point
        let f = c.finish().unwrap();
        assert!(f.last().is_complete());
        crate::verify::check_snapshot(&f.last()).unwrap();
    }
}
