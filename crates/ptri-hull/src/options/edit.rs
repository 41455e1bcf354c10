//! A fork's edit planned on a version: the edited point set, scaled as a fresh build, and its lists.

use super::*;
use crate::kernel::{Center, orient};
#[allow(clippy::wildcard_imports)]
use crate::setup::validate;

/// The faces through which the rays from `c` through the points `qs` leave a closed hull, one per
/// point: walks across the faces (each step across an edge the ray is beyond, chosen at random
/// among them), each from the face the last one found, over the points in Morton order, so that
/// the walks are short; the first from `start`. A ray through an edge or a vertex meets several
/// faces: the smallest of them (smallest index first) is the one, whatever the walk. `faces` is the
/// number of faces; `third(a, b)` the third vertex of the face on edge `(a, b)`; `all()` every
/// face, for a walk that does not arrive (never, for a closed convex hull).
pub(crate) fn locate_all(
    qs: &[u32],
    pts: &[Point],
    c: &Center,
    start: [u32; 3],
    faces: usize,
    third: impl Fn(u32, u32) -> Option<u32>,
    all: impl Fn() -> Vec<[u32; 3]>,
) -> Result<Vec<[u32; 3]>, HullError> {
    let at = |i: u32| &pts[i as usize];
    let side = |f: [u32; 3], k: usize, q: &Point| c.orient(at(f[k]), at(f[(k + 1) % 3]), q);
    // the faces around `f` that the ray meets too (across edges it passes through), the smallest
    let tied = |f: [u32; 3], q: &Point| -> Result<[u32; 3], HullError> {
        if (0..3).all(|k| side(f, k, q) > 0) {
            return Ok(f);
        }
        let mut seen = vec![canon(f)];
        let mut todo = vec![f];
        while let Some(g) = todo.pop() {
            for k in 0..3 {
                if side(g, k, q) != 0 {
                    continue;
                }
                let (a, b) = (g[k], g[(k + 1) % 3]);
                let w = third(b, a).ok_or_else(|| HullError::Internal("open hull".into()))?;
                let h = [b, a, w];
                if !seen.contains(&canon(h)) && (0..3).all(|j| side(h, j, q) >= 0) {
                    seen.push(canon(h));
                    todo.push(h);
                }
            }
        }
        Ok(seen.into_iter().min().unwrap_or(canon(f)))
    };
    let walk = |mut f: [u32; 3], q: &Point| -> Result<[u32; 3], HullError> {
        let mut rng = SplitMix64::new(u64::from(f[0]) ^ 0x5eed);
        // the edge just crossed: the ray is on its inner side, no need to test it again
        let mut came = usize::MAX;
        for _ in 0..4 * faces + 16 {
            let mut bad = [0usize; 3];
            let mut nb = 0;
            for k in 0..3 {
                if k != came && side(f, k, q) < 0 {
                    bad[nb] = k;
                    nb += 1;
                }
            }
            if nb == 0 {
                return tied(f, q);
            }
            let k = bad[if nb == 1 { 0 } else { rng.below(nb) }];
            let (a, b) = (f[k], f[(k + 1) % 3]);
            let w = third(b, a).ok_or_else(|| HullError::Internal("open hull".into()))?;
            f = [b, a, w];
            came = 0;
        }
        let f = all()
            .into_iter()
            .find(|&f| (0..3).all(|k| side(f, k, q) >= 0))
            .ok_or_else(|| HullError::Internal("no face contains the ray".into()))?;
        tied(f, q)
    };
    let order = morton_order(&qs.iter().map(|&q| *at(q)).collect::<Vec<_>>());
    let mut out = vec![[0u32; 3]; qs.len()];
    let mut f = start;
    for j in order {
        f = walk(f, at(qs[j as usize]))?;
        out[j as usize] = f;
    }
    Ok(out)
}

/// The internal indices of the old points an edit names (removed or moved) that are neither
/// vertices (`is_vertex`) nor removed before: the points whose faces [`plan_edit`] needs.
pub(crate) fn named_points(base: &Frame, edit: &Edit, is_vertex: impl Fn(u32) -> bool) -> Vec<u32> {
    let mut out: Vec<u32> = edit
        .remove_points
        .iter()
        .chain(edit.move_points.iter().map(|(i, _)| i))
        .filter_map(|&i| base.perm.internal(i))
        .filter(|&i| !is_vertex(i) && base.removed.binary_search(&i).is_err())
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// [`EditPlan`] for `edit` applied to the points of `base` whose states are `states`.
pub(crate) fn plan_edit(
    base: &Frame,
    state_of: impl Fn(u32) -> PointState,
    edit: &Edit,
) -> Result<EditPlan, HullError> {
    let old_n = base.input_points.len();
    let perm = base.perm.extended(edit.add_points.len());
    // both numberings of the edited points; edit indices are input indices
    let mut input_points: Vec<Point> = base.input_points.to_vec();
    let mut points: Vec<Point> = base.points.to_vec();
    for &(i, p) in &edit.move_points {
        if (i as usize) < old_n {
            input_points[i as usize] = p;
            points[perm.to_internal[i as usize] as usize] = crate::kernel::scale_point(&p, base.scale);
        }
    }
    input_points.extend_from_slice(&edit.add_points);
    points.extend(edit.add_points.iter().map(|p| crate::kernel::scale_point(p, base.scale)));
    validate(&input_points)?;
    {
        // a point named twice (removed and moved, or moved twice) has no one meaning
        let mut named: Vec<u32> =
            edit.remove_points.iter().chain(edit.move_points.iter().map(|(i, _)| i)).copied().collect();
        named.sort_unstable();
        if let Some(w) = named.windows(2).find(|w| w[0] == w[1]) {
            return Err(HullError::NamedTwice(w[0] as usize));
        }
    }
    // the edited set scaled as a build of it would be: a power of two is exact and the exact
    // predicates do not see it, so the base's surface is the same in the new scale, and points
    // far beyond the base's range cannot overflow (nor far below it underflow) its products
    let scale = crate::kernel::scale_exponent(&input_points);
    let center = if scale == base.scale {
        base.center
    } else {
        for (j, q) in points.iter_mut().enumerate() {
            *q = crate::kernel::scale_point(&input_points[perm.to_input[j] as usize], scale);
        }
        base.center.scaled(scale - base.scale)
    };
    let internal = |i: u32| if (i as usize) < old_n { perm.internal(i) } else { None };
    let mut drop: Vec<(u32, [u32; 3])> = Vec::new();
    for &i in edit.remove_points.iter().chain(edit.move_points.iter().map(|(i, _)| i)) {
        match internal(i).map(|k| (k, state_of(k))) {
            Some((k, PointState::Pending(f))) => drop.push((k, f)),
            Some((_, s)) => return Err(HullError::NotPending { index: i as usize, state: s.name() }),
            None => return Err(HullError::NotPending { index: i as usize, state: "not a point" }),
        }
    }
    let insert: Vec<u32> = edit
        .move_points
        .iter()
        .filter_map(|(i, _)| internal(*i))
        .chain((old_n..points.len()).map(|i| i as u32))
        .collect();
    let mut removed: Vec<u32> = base.removed.to_vec();
    removed.extend(edit.remove_points.iter().filter_map(|&i| internal(i)));
    removed.sort_unstable();
    removed.dedup();
    let ext = crate::kernel::extent(points.iter().chain([&center.at]));
    let frame = Frame {
        points: points.into(),
        input_points: input_points.into(),
        perm: Arc::new(perm),
        removed: removed.into(),
        center,
        ext,
        scale,
    };
    Ok(EditPlan { frame, drop, insert })
}

/// The new point lists of the faces an edit changes, sorted by face (smallest vertex first), and
/// the number of inserted points found inside the hull. `drop`: pending points with their faces;
/// `located[j]`: the face `insert[j]`'s ray from the center leaves through; `face_points(f)` is
/// face `f`'s list now.
pub(crate) fn edited_lists(
    points: &[Point],
    drop: &[(u32, [u32; 3])],
    insert: &[u32],
    located: &[[u32; 3]],
    mut face_points: impl FnMut([u32; 3]) -> Vec<u32>,
) -> (Vec<FaceList>, u64) {
    let mut lists: HashMap<[u32; 3], Vec<u32>> = HashMap::new();
    for &(i, f) in drop {
        lists.entry(canon(f)).or_insert_with(|| face_points(f)).retain(|&q| q != i);
    }
    let mut discarded = 0;
    let at = |i: u32| &points[i as usize];
    for (&q, &f) in insert.iter().zip(located) {
        if orient(at(f[0]), at(f[1]), at(f[2]), at(q)) > 0 {
            lists.entry(canon(f)).or_insert_with(|| face_points(f)).push(q);
        } else {
            discarded += 1;
        }
    }
    let mut changed: Vec<_> = lists.into_iter().collect();
    changed.sort_unstable_by_key(|(f, _)| *f);
    (changed, discarded)
}
