//! A fork's edit planned on a version: the edited point set, scaled as a fresh build, and its lists.

#[allow(clippy::wildcard_imports)]
use super::*;

/// The face of `tris` (a closed hull, in map order) through which the ray from `c` through `q`
/// leaves: a walk from the first face, each step across an edge that the ray is beyond (chosen at
/// random among them), then a scan. `third(a, b)` is the third vertex of the face on edge `(a, b)`.
pub(crate) fn locate_in(
    tris: &[[u32; 3]],
    third: impl Fn(u32, u32) -> Option<u32>,
    pts: &[Point],
    c: &Point,
    q: &Point,
) -> Result<[u32; 3], HullError> {
    let at = |i: u32| &pts[i as usize];
    let mut f = *tris.first().ok_or_else(|| HullError::Internal("empty hull".into()))?;
    let mut rng = SplitMix64::new(u64::from(f[0]) ^ 0x5eed);
    for _ in 0..4 * tris.len() + 16 {
        let bad: Vec<usize> = (0..3).filter(|&k| orient(c, at(f[k]), at(f[(k + 1) % 3]), q) < 0).collect();
        if bad.is_empty() {
            return Ok(f);
        }
        let k = bad[rng.below(bad.len())];
        let (a, b) = (f[k], f[(k + 1) % 3]);
        let w = third(b, a).ok_or_else(|| HullError::Internal("open hull".into()))?;
        f = [b, a, w];
    }
    tris.iter()
        .copied()
        .find(|f| (0..3).all(|k| orient(c, at(f[k]), at(f[(k + 1) % 3]), q) >= 0))
        .ok_or_else(|| HullError::Internal("no face contains the ray".into()))
}

/// [`EditPlan`] for `edit` applied to the points of `base` whose states are `states`.
pub(crate) fn plan_edit(base: &Frame, states: Vec<PointState>, edit: &Edit) -> Result<EditPlan, HullError> {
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
        crate::kernel::scale_point(&base.center, scale - base.scale)
    };
    let internal = |i: u32| if (i as usize) < old_n { perm.internal(i) } else { None };
    let state_of = |i: u32| internal(i).and_then(|k| states.get(k as usize).copied());
    let mut drop: Vec<u32> = Vec::new();
    for &i in edit.remove_points.iter().chain(edit.move_points.iter().map(|(i, _)| i)) {
        match state_of(i) {
            Some(PointState::Pending(_)) => drop.extend(internal(i)),
            Some(s) => return Err(HullError::NotPending { index: i as usize, state: s.name() }),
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
    let ext = crate::kernel::extent(points.iter().chain([&center]));
    let frame = Frame {
        points: points.into(),
        input_points: input_points.into(),
        perm: Arc::new(perm),
        removed: removed.into(),
        center,
        ext,
        scale,
    };
    Ok(EditPlan { frame, states, drop, insert })
}

/// The new point lists of the faces an edit changes, sorted by face (smallest vertex first), and
/// the number of inserted points found inside the hull. `face_points(f)` is face `f`'s list now;
/// `locate(q)` the face `q`'s ray from the center leaves through.
pub(crate) fn edited_lists(
    points: &[Point],
    states: &[PointState],
    drop: &[u32],
    insert: &[u32],
    mut face_points: impl FnMut([u32; 3]) -> Vec<u32>,
    mut locate: impl FnMut(&Point) -> Result<[u32; 3], HullError>,
) -> Result<(Vec<FaceList>, u64), HullError> {
    let mut lists: HashMap<[u32; 3], Vec<u32>> = HashMap::new();
    for &i in drop {
        if let Some(PointState::Pending(f)) = states.get(i as usize).copied() {
            lists.entry(canon(f)).or_insert_with(|| face_points(f)).retain(|&q| q != i);
        }
    }
    let mut discarded = 0;
    let at = |i: u32| &points[i as usize];
    for &q in insert {
        let f = locate(at(q))?;
        if orient(at(f[0]), at(f[1]), at(f[2]), at(q)) > 0 {
            lists.entry(canon(f)).or_insert_with(|| face_points(f)).push(q);
        } else {
            discarded += 1;
        }
    }
    let mut changed: Vec<_> = lists.into_iter().collect();
    changed.sort_unstable_by_key(|(f, _)| *f);
    Ok((changed, discarded))
}
