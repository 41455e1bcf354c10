use crate::kernel::filter_check;
use crate::{BuildOptions, Distribution, Hull, Point, Retention, build};

/// Every answer the plane filter gives is checked against exact `orient3d` (in test builds
/// `Plane::side` asserts it on every call): over the five distributions, scaled inputs and
/// degenerate families (grids, cube surfaces, duplicates, cocircular and nearly flat sets).
#[test]
fn the_plane_filter_agrees_with_exact_orient_on_every_call() {
    let mut inputs: Vec<Vec<Point>> = Distribution::ALL.iter().map(|d| d.points(3000, 7)).collect();
    inputs.push(crate::dist::lattice(7));
    let mut cube = Vec::new();
    for i in 0..=6 {
        for j in 0..=6 {
            let (a, b) = (f64::from(i), f64::from(j));
            cube.extend([[a, b, 0.0], [a, b, 6.0], [a, 0.0, b], [a, 6.0, b], [0.0, a, b], [6.0, a, b]]);
        }
    }
    inputs.push(cube);
    let mut dup = Distribution::OnSphere.points(400, 3);
    dup.extend_from_within(..);
    inputs.push(dup);
    // nearly flat: a disk with heights of 1e-12, and points near a sphere's surface (1 ulp)
    inputs.push(Distribution::InBall.points(2000, 5).into_iter().map(|p| [p[0], p[1], p[2] * 1e-12]).collect());
    inputs.push(
        Distribution::OnSphere
            .points(2000, 6)
            .into_iter()
            .flat_map(|p| [p, p.map(|x| x * (1.0 + f64::EPSILON))])
            .collect(),
    );
    for scale in [1e-9, 1e9] {
        inputs.push(Distribution::InBall.points(1000, 8).into_iter().map(|p| p.map(|x| x * scale)).collect());
    }
    let before = filter_check::checked();
    for pts in inputs {
        let r =
            build(pts, &BuildOptions { seed: 3, retention: Retention::every(5).unwrap(), ..BuildOptions::default() })
                .unwrap();
        let Hull::Polytope(h) = r else { continue };
        // and the replayed versions go through the filter too
        let _ = h.snapshot(h.len() / 2).unwrap();
    }
    let checked = filter_check::checked() - before;
    assert!(checked > 1_000_000, "only {checked} filter answers checked");
}
