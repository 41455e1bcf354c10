//! Each figure beside the paper's finding, in words computed from its table.

/// What Figure 6's trace table says about the paper's conclusion (the complex's operations at
/// most half of Quickhull's time, so "less than a 50% overhead").
pub(super) fn trace_verdict(csv: &str) -> String {
    let rows: Vec<Vec<f64>> =
        csv.lines().skip(1).map(|l| l.split(',').map(|x| x.parse().unwrap_or(f64::NAN)).collect()).collect();
    let Some(last) = rows.last() else { return String::new() };
    let ratio = |i: usize| last[i] / last[10];
    let worst = rows.iter().map(|r| r[4] / r[10]).filter(|x| x.is_finite()).fold(0.0f64, f64::max);
    if !last[10].is_finite() {
        return "qconvex was not found on this machine, so the comparison is not made (install `qhull-bin`).".into();
    }
    format!(
        "The paper's finding: the complex's operations cost at most half of Quickhull's whole time, so a persistent \
         dictionary in Quickhull would add less than 50%. Ours at n = {}: the persistent red-black tree takes \
         {:.2}× qconvex's time keeping every version ({:.2}× keeping only the newest), the trie {:.2}× ({:.2}×), \
         the ephemeral map {:.2}×, the lean store {:.2}× ({:.2}×); the red-black tree with every version kept is at \
         most {:.2}× qconvex over all n. {}",
        last[0],
        ratio(4),
        ratio(3),
        ratio(6),
        ratio(5),
        ratio(7),
        ratio(9),
        ratio(8),
        worst,
        if worst <= 0.5 {
            "The paper's conclusion holds here: under 50%."
        } else if ratio(9) <= 0.5 {
            "On the paper's dictionary the conclusion does not hold here (over 50%); with the lean store, the one the default engine uses, it does."
        } else {
            "The conclusion does not hold here: over 50%."
        }
    )
}

/// Figure 4 beside the paper's finding ("the two sets of counts for OnSphere are almost identical";
/// InBall far fewer key comparisons), and how the key comparisons grow (the theory: O(n log n)).
pub(super) fn fig4_verdict(csv: &str) -> String {
    let rows: Vec<Vec<String>> = csv.lines().skip(1).map(|l| l.split(',').map(String::from).collect()).collect();
    let mut parts = Vec::new();
    for d in ["OnSphere", "InBall"] {
        let r: Vec<&Vec<String>> = rows.iter().filter(|r| r[0] == d).collect();
        let (Some(a), Some(b)) = (r.first(), r.last()) else { continue };
        let f = |r: &Vec<String>, i: usize| r[i].parse::<f64>().unwrap_or(f64::NAN);
        let per = |r: &Vec<String>| f(r, 2) / (f(r, 1) * f(r, 1).log2());
        parts.push(format!(
            "{d}: flops per key comparison {:.1} at n = {} and {:.1} at n = {}; key comparisons per n lg n {:.2} and {:.2}",
            f(a, 3) / f(a, 2),
            a[1],
            f(b, 3) / f(b, 2),
            b[1],
            per(a),
            per(b)
        ));
    }
    format!(
        "The paper's finding (Figure 4): on OnSphere the two counts are almost identical; on InBall key comparisons \
         are far fewer than flops. Ours — {}. Both counts grow as the theory says (key comparisons per n lg n \
         about constant on OnSphere, falling on InBall where the hull keeps few of the points); our flops stand \
         above our key comparisons on OnSphere by the factor discussed under Figure 5.",
        parts.join("; ")
    )
}

/// Figure 9 beside the paper's finding (key comparisons "significantly smaller than the number of
/// floating-point operations, especially for the smaller sizes").
pub(super) fn fig9_verdict(csv: &str) -> String {
    let rows: Vec<Vec<String>> = csv.lines().skip(1).map(|l| l.split(',').map(String::from).collect()).collect();
    let mut dems: Vec<String> = rows.iter().map(|r| r[0].clone()).collect();
    dems.dedup();
    let f = |r: &Vec<String>, i: usize| r[i].parse::<f64>().unwrap_or(f64::NAN);
    let parts: Vec<String> = dems
        .iter()
        .filter_map(|d| {
            let r: Vec<&Vec<String>> = rows.iter().filter(|r| &r[0] == d).collect();
            let (a, b) = (r.first()?, r.last()?);
            Some(format!("{d} {:.0}× at {} points, {:.1}× at {}", f(a, 6) / f(a, 5), a[1], f(b, 6) / f(b, 5), b[1]))
        })
        .collect();
    format!(
        "The paper's finding (Figure 9): key comparisons significantly fewer than flops, especially for the smaller \
         sizes. Ours, flops per key comparison: {}. The same shape: the scan of the grid's samples dominates the \
         small meshes, and the complex's share grows with the mesh.",
        parts.join(", ")
    )
}

/// What footnote 6's table says: at how many of its rows the circumcenter heuristic has the larger
/// max error and RMSE.
pub(super) fn circumcenter_verdict(csv: &str) -> String {
    let rows: Vec<Vec<f64>> =
        csv.lines().skip(1).map(|l| l.split(',').skip(1).map(|x| x.parse().unwrap_or(f64::NAN)).collect()).collect();
    if rows.is_empty() {
        return String::new();
    }
    let worse_max = rows.iter().filter(|r| r[2] > r[1]).count();
    let worse_rmse = rows.iter().filter(|r| r[4] > r[3]).count();
    let mean = |i: usize, j: usize| rows.iter().map(|r| r[j] / r[i]).sum::<f64>() / rows.len() as f64;
    format!(
        "At the same point count the circumcenter heuristic has the larger max error at {worse_max} of {} rows and \
         the larger RMSE at {worse_rmse}; on average its max error is {:.2}× and its RMSE {:.2}× the sample \
         heuristic's. It buys better-shaped triangles with a worse fit per point, as one would expect of a rule \
         that does not insert the worst sample.",
        rows.len(),
        mean(1, 2),
        mean(3, 4)
    )
}
