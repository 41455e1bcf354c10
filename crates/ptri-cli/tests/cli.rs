//! The `ptri` command line as a user runs it: formats, errors, and agreement with qconvex.

use std::collections::BTreeSet;
use std::io::Write;
use std::process::{Command, Output, Stdio};

fn ptri(args: &[&str], stdin: Option<&str>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_ptri"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    if let Some(s) = stdin {
        let _ = c.stdin.take().unwrap().write_all(s.as_bytes()); // it may exit before reading
    } else {
        drop(c.stdin.take());
    }
    c.wait_with_output().unwrap()
}

fn text(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn err(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

fn triangles(s: &str) -> (usize, Vec<[u32; 3]>) {
    let mut l = s.lines();
    let n: usize = l.next().unwrap().trim().parse().unwrap();
    let t = l
        .map(|x| {
            let v: Vec<u32> = x.split_whitespace().map(|t| t.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    (n, t)
}

fn canon(mut f: [u32; 3]) -> [u32; 3] {
    let m = (0..3).min_by_key(|&k| f[k]).unwrap();
    f.rotate_left(m);
    f
}

#[test]
fn points_print_in_rbox_format_and_read_back() {
    let o = ptri(&["points", "--dist", "on-sphere", "-n", "5", "--seed", "3"], None);
    assert!(o.status.success());
    let t = text(&o);
    let lines: Vec<&str> = t.lines().collect();
    assert_eq!(lines[0], "3");
    assert_eq!(lines[1], "5");
    assert_eq!(lines.len(), 7);
    let again = ptri(&["points", "--dist", "on-sphere", "-n", "5", "--seed", "3"], None);
    assert_eq!(text(&again), t, "reproducible");
    // the same bits as the library
    let p = ptri_hull::Distribution::OnSphere.points(5, 3);
    for (line, q) in lines[2..].iter().zip(&p) {
        let v: Vec<f64> = line.split_whitespace().map(|x| x.parse().unwrap()).collect();
        assert_eq!(
            v.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            q.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
    }
}

#[test]
fn hull_matches_qconvex_facets() {
    let pts = text(&ptri(&["points", "--dist", "in-ball", "-n", "3000", "--seed", "2"], None));
    let ours = ptri(&["hull", "--input", "-", "--format", "qhull-i", "--stats"], Some(&pts));
    assert!(ours.status.success(), "{}", err(&ours));
    let (n, faces) = triangles(&text(&ours));
    assert_eq!(n, faces.len());
    let stats: serde_json::Value = serde_json::from_str(err(&ours).trim()).unwrap();
    for k in [
        "n",
        "hull_vertices",
        "faces",
        "plane_side_tests",
        "flops",
        "dict_ops",
        "key_comparisons",
        "faces_visited",
        "points_discarded",
        "retained_bytes",
        "hull_ms",
    ] {
        assert!(stats.get(k).is_some(), "--stats lacks {k}");
    }
    assert_eq!(stats["n"], 3000);
    assert_eq!(stats["faces"].as_u64().unwrap() as usize, n);
    // no counter is a constant 0: the lean record counts the trie nodes and list entries its
    // lookups visit, at least one of each per dictionary operation
    let (keys, ops) = (stats["key_comparisons"].as_u64().unwrap(), stats["dict_ops"].as_u64().unwrap());
    assert!(keys >= ops && keys < 40 * ops, "{keys} key comparisons for {ops} dictionary operations");
    // the hull's vertices are the points its faces name; a full history holds bytes
    let named: BTreeSet<u32> = faces.iter().flatten().copied().collect();
    assert_eq!(stats["hull_vertices"].as_u64().unwrap() as usize, named.len());
    assert!(stats["retained_bytes"].as_u64().unwrap() > 0);
    let q = Command::new("qconvex").args(["Qt", "i"]).stdin(Stdio::piped()).stdout(Stdio::piped()).spawn();
    let Ok(mut q) = q else {
        // a missing peer fails the suite unless the run says it may skip (`npm test` installs it)
        assert!(
            std::env::var("PTRI_ALLOW_SKIP").as_deref() == Ok("1"),
            "qconvex is not installed (Debian: qhull-bin); PTRI_ALLOW_SKIP=1 skips this comparison"
        );
        eprintln!("skipped: qconvex is not installed (PTRI_ALLOW_SKIP=1)");
        return;
    };
    q.stdin.take().unwrap().write_all(pts.as_bytes()).unwrap();
    let qo = q.wait_with_output().unwrap();
    let (_, qf) = triangles(&String::from_utf8(qo.stdout).unwrap());
    // qconvex lists them clockwise seen from outside; ours are counter-clockwise
    let ours: BTreeSet<[u32; 3]> = faces.into_iter().map(canon).collect();
    let theirs: BTreeSet<[u32; 3]> = qf.into_iter().map(|f| canon([f[0], f[2], f[1]])).collect();
    assert_eq!(ours, theirs);
}

#[test]
fn formats_and_lower_dimensional_output() {
    let cube = "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n0.5 0.5 0.5\n";
    let off = text(&ptri(&["hull", "--format", "off"], Some(cube)));
    assert!(off.starts_with("OFF\n8 12 0\n"), "{off}");
    let j: serde_json::Value = serde_json::from_str(&text(&ptri(&["hull", "--format", "json"], Some(cube)))).unwrap();
    assert_eq!(j["dimension"], 3);
    assert_eq!(j["faces"].as_array().unwrap().len(), 12);
    let square = "3\n5\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 0\n";
    let o = ptri(&["hull", "--format", "json"], Some(square));
    assert!(o.status.success());
    let j: serde_json::Value = serde_json::from_str(&text(&o)).unwrap();
    assert_eq!(j["dimension"], 2);
    assert_eq!(j["kind"], "polygon");
    assert_eq!(j["vertices"].as_array().unwrap().len(), 4);
    let none = ptri(&["hull", "--format", "none", "--dist", "on-sphere", "-n", "100"], None);
    assert!(none.status.success() && text(&none).is_empty());
    // the same hull for every backend, history and light: the same faces, as sets
    let faces_of =
        |o: &std::process::Output| -> BTreeSet<[u32; 3]> { triangles(&text(o)).1.into_iter().map(canon).collect() };
    let far = ptri(&["hull", "--dist", "in-ball", "-n", "3000", "--light", "furthest", "--history", "every:3"], None);
    assert!(far.status.success(), "{}", err(&far));
    assert_eq!(faces_of(&far), faces_of(&ptri(&["hull", "--dist", "in-ball", "-n", "3000"], None)));
    // the furthest light on the reference engine: honoured (its step count is the lean engine's)
    let steps = |o: &std::process::Output| -> u64 {
        let line = err(o).lines().last().unwrap_or("{}").to_string();
        serde_json::from_str::<serde_json::Value>(&line).unwrap()["steps"].as_u64().unwrap()
    };
    let far_lean = ptri(&["hull", "--dist", "in-ball", "-n", "3000", "--light", "furthest", "--stats"], None);
    let far_ref = ptri(
        &["hull", "--dist", "in-ball", "-n", "3000", "--light", "furthest", "--backend", "rbtree", "--stats"],
        None,
    );
    let random_ref = ptri(&["hull", "--dist", "in-ball", "-n", "3000", "--backend", "rbtree", "--stats"], None);
    assert!(far_ref.status.success(), "{}", err(&far_ref));
    assert_eq!(faces_of(&far_ref), faces_of(&far));
    assert_eq!(steps(&far_ref), steps(&far_lean));
    assert_ne!(steps(&far_ref), steps(&random_ref), "the furthest light takes other steps than the random one");
    let lean = faces_of(&ptri(&["hull", "--dist", "bord-heavy", "-n", "500"], None));
    assert!(lean.len() > 100);
    for b in ["lean", "rbtree", "btree", "trie", "ephemeral"] {
        for h in ["full", "none", "every:7"] {
            let o = ptri(&["hull", "--dist", "bord-heavy", "-n", "500", "--backend", b, "--history", h], None);
            assert!(o.status.success(), "{b} {h}: {}", err(&o));
            assert_eq!(faces_of(&o), lean, "{b} {h}");
        }
    }
}

#[test]
fn bad_input_exits_2_with_one_line_naming_where() {
    let cases: &[(&[&str], Option<&str>, &str)] = &[
        (&["hull"], Some("1 2 3\n4 5 x\n"), "line 2"),
        (&["hull"], Some("3\n3\n1 2 3\n"), "line 4"),
        (&["hull"], Some("1 2 3\n1 nan 3\n"), "line 2"),
        (&["hull"], Some("2\n1\n1 2\n"), "dimension 2"),
        (&["hull", "--input", "/nonexistent/file"], None, "/nonexistent/file"),
        (&["hull", "--backend", "splay"], Some("0 0 0\n"), "--backend 'splay'"),
        (&["hull", "--history", "every:0"], Some("0 0 0\n"), "--history"),
        (&["hull", "--light", "nearest"], Some("0 0 0\n"), "--light 'nearest'"),
        (
            &["terrain", "--synthetic", "30", "--insert", "circumcenter", "--method", "flip"],
            None,
            "--method 'flip': expected 'lift' with insert 'circumcenter'",
        ),
        (
            &["terrain", "--synthetic", "30", "--method", "lift", "--backend", "spade"],
            None,
            "the spade baseline inserts by its own flips",
        ),
        (
            &["delaunay", "--dist", "uniform", "-n", "20000", "--max-bytes", "100000"],
            None,
            "--max-bytes: out of memory budget",
        ),
        (&["points", "--dist", "cube", "-n", "3"], None, "unknown distribution 'cube'"),
        (
            &["hull", "--dist", "on-sphere", "-n", "20000", "--max-bytes", "4000000"],
            None,
            "out of memory budget: the build stopped after",
        ),
        (&["hull", "--max-bytes", "100", "--backend", "rbtree"], Some("0 0 0\n"), "only the lean store"),
        (
            &["terrain", "--synthetic", "300", "--max-error", "0.01", "--max-bytes", "2000000"],
            None,
            "out of memory budget: the terrain build stopped after",
        ),
        (
            &["terrain", "--synthetic", "30", "--max-bytes", "100", "--backend", "spade"],
            None,
            "only the persistent backend",
        ),
        (&["hull"], Some("1e400 0 0\n0 1 0\n0 0 1\n1 1 1\n"), "line 1"),
        (&["terrain", "--synthetic", "30", "--threads", "0"], None, "--threads 0: expected at least 1"),
        (
            &["terrain", "--synthetic", "30", "--threads", "2", "--backend", "spade"],
            None,
            "only the persistent backend records",
        ),
    ];
    for (args, stdin, want) in cases {
        let o = ptri(args, *stdin);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", err(&o));
        let e = err(&o);
        assert_eq!(e.trim().lines().count(), 1, "one line: {e}");
        assert!(e.contains(want), "{args:?}: '{e}' should mention '{want}'");
        assert!(!e.contains("panicked"));
    }
}

#[test]
fn terrain_threads_1_and_2_write_the_same_versions() {
    // one thread records in line, two record apart: every version the same, so the same file for
    // each version written
    let asc = concat!(env!("CARGO_MANIFEST_DIR"), "/../ptri-terrain/tests/data/jacksboro.asc");
    let dir = std::env::temp_dir().join(format!("ptri-terrain-threads-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for points in ["50", "3000", "20000"] {
        let mut files = Vec::new();
        for t in ["1", "2"] {
            let out = dir.join(format!("t{t}-{points}.obj"));
            let o = ptri(
                &["terrain", "--input", asc, "--max-points", points, "--threads", t, "--out", out.to_str().unwrap()],
                None,
            );
            assert!(o.status.success(), "{}", err(&o));
            files.push(std::fs::read(&out).unwrap());
        }
        assert!(files[0].len() > 100);
        assert!(files[0] == files[1], "--threads 1 and 2 differ at {points} points");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn terrain_writes_meshes_and_reports_figures() {
    let asc = concat!(env!("CARGO_MANIFEST_DIR"), "/../ptri-terrain/tests/data/jacksboro.asc");
    let png = concat!(env!("CARGO_MANIFEST_DIR"), "/../ptri-terrain/tests/data/bay.png");
    let dir = std::env::temp_dir().join(format!("ptri-terrain-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for ext in ["obj", "stl", "ply", "glb"] {
        let out = dir.join(format!("t.{ext}"));
        let o = ptri(
            &[
                "terrain",
                "--input",
                asc,
                "--max-error",
                "20",
                "--out",
                out.to_str().unwrap(),
                "--skirt",
                "--base",
                "--stats",
            ],
            None,
        );
        assert!(o.status.success(), "{ext}: {}", err(&o));
        let bytes = std::fs::read(&out).unwrap();
        let s: serde_json::Value = serde_json::from_str(err(&o).trim()).unwrap();
        assert!(s["max_error"].as_f64().unwrap() <= 20.0);
        for k in [
            "width",
            "height",
            "points",
            "triangles",
            "max_error",
            "rmse",
            "flops",
            "key_comparisons",
            "dict_ops",
            "build_ms",
        ] {
            assert!(s.get(k).is_some(), "--stats lacks {k}");
        }
        match ext {
            "glb" => assert_eq!(&bytes[..4], b"glTF"),
            "stl" => {
                let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
                assert_eq!(bytes.len(), 84 + 50 * n);
                // with skirts and a base: a closed solid, every edge used once each way
                let f = |o: usize| f32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
                let tris: Vec<[[f32; 3]; 3]> = (0..n)
                    .map(|t| std::array::from_fn(|v| std::array::from_fn(|k| f(84 + 50 * t + 12 + 12 * v + 4 * k))))
                    .collect();
                closed_and_outward(&tris);
            }
            "obj" => {
                let text = String::from_utf8_lossy(&bytes);
                let v: Vec<[f32; 3]> = text
                    .lines()
                    .filter_map(|l| l.strip_prefix("v "))
                    .map(|l| {
                        let c: Vec<f32> = l.split_whitespace().map(|x| x.parse::<f64>().unwrap() as f32).collect();
                        [c[0], c[1], c[2]]
                    })
                    .collect();
                let tris: Vec<[[f32; 3]; 3]> = text
                    .lines()
                    .filter_map(|l| l.strip_prefix("f "))
                    .map(|l| {
                        let i: Vec<usize> = l.split_whitespace().map(|x| x.parse::<usize>().unwrap() - 1).collect();
                        [v[i[0]], v[i[1]], v[i[2]]]
                    })
                    .collect();
                closed_and_outward(&tris);
            }
            _ => assert!(bytes.starts_with(b"ply\n")),
        }
    }
    // the figures are the mesh's: without skirts or base, the OBJ has the points and triangles
    // --stats reports, a triangulation of the rectangle (T = 2n - b - 2), and one version per point
    let out = dir.join("plain.obj");
    let o = ptri(&["terrain", "--input", asc, "--max-error", "20", "--out", out.to_str().unwrap(), "--stats"], None);
    assert!(o.status.success(), "{}", err(&o));
    let s: serde_json::Value = serde_json::from_str(err(&o).trim()).unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    let nv = text.lines().filter(|l| l.starts_with("v ")).count();
    let nf = text.lines().filter(|l| l.starts_with("f ")).count();
    assert_eq!(s["points"].as_u64().unwrap() as usize, nv);
    assert_eq!(s["triangles"].as_u64().unwrap() as usize, nf);
    assert_eq!(s["versions"].as_u64().unwrap() as usize, nv - 3);
    let (w, h) = (s["width"].as_u64().unwrap(), s["height"].as_u64().unwrap());
    assert_eq!((w, h), (403, 344));
    let (me, rmse) = (s["max_error"].as_f64().unwrap(), s["rmse"].as_f64().unwrap());
    assert!(me <= 20.0 && me > 10.0 && rmse > 0.0 && rmse < me, "max error {me}, rmse {rmse}");
    assert!(s["flops"].as_u64().unwrap() > 0 && s["samples_scanned"].as_u64().unwrap() >= w * h - nv as u64);
    let a = ptri(&["terrain", "--input", png, "--max-error", "1", "--stats"], None);
    let b = ptri(&["terrain", "--input", png, "--max-error", "1", "--stats", "--backend", "spade"], None);
    let pa: serde_json::Value = serde_json::from_str(err(&a).trim()).unwrap();
    let pb: serde_json::Value = serde_json::from_str(err(&b).trim()).unwrap();
    let (na, nb) = (pa["points"].as_f64().unwrap(), pb["points"].as_f64().unwrap());
    assert!((na - nb).abs() / na < 0.03, "persistent {na} vs spade {nb} points");
    for (args, want) in [
        (vec!["terrain", "--input", "/nonexistent.asc"], "/nonexistent.asc"),
        (vec!["terrain", "--input", asc, "--backend", "quad"], "--backend 'quad'"),
        (vec!["terrain", "--input", asc, "--max-error", "-1"], "--max-error"),
        (vec!["terrain", "--input", asc, "--out", "x.gif"], ".gif"),
    ] {
        let o = ptri(&args, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(err(&o).contains(want), "{args:?}: {}", err(&o));
    }
    let bad = dir.join("bad.asc");
    std::fs::write(&bad, "ncols 3\nnrows 2\n1 2 3\n4 x 6\n").unwrap();
    let o = ptri(&["terrain", "--input", bad.to_str().unwrap()], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("line 4"), "{}", err(&o));
}

/// Triangles (by exact vertex coordinates) that close a solid: every directed edge once, its
/// reverse once, and a positive signed volume (faces turned outward).
fn closed_and_outward(tris: &[[[f32; 3]; 3]]) {
    use std::collections::HashMap;
    let key = |p: [f32; 3]| p.map(f32::to_bits);
    let mut edges: HashMap<([u32; 3], [u32; 3]), usize> = HashMap::new();
    let mut volume = 0.0f64;
    for t in tris {
        for e in 0..3 {
            *edges.entry((key(t[e]), key(t[(e + 1) % 3]))).or_default() += 1;
        }
        let [a, b, c] = t.map(|p| p.map(f64::from));
        volume += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0]);
    }
    for (&(a, b), &n) in &edges {
        assert_eq!(n, 1, "an edge used twice in one direction");
        assert_eq!(edges.get(&(b, a)), Some(&1), "an open edge: the solid is not closed");
    }
    assert!(volume > 0.0, "faces turned inward (signed volume {volume})");
}

/// `ptri experiments` writes its figures and report; Figures 7-8 draw a 1,000-point version of a
/// DEM, one polygon per triangle of that version.
#[test]
fn experiments_write_the_figures_and_draw_a_thousand_point_tin() {
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../ptri-terrain/tests/data");
    let dir = std::env::temp_dir().join(format!("ptri-exp-{}", std::process::id()));
    let md = dir.join("report.md");
    let out = dir.join("figs");
    let o = ptri(
        &[
            "experiments",
            "--out",
            out.to_str().unwrap(),
            "--markdown",
            md.to_str().unwrap(),
            "--max-n",
            "1024",
            "--data",
            data,
        ],
        None,
    );
    assert!(o.status.success(), "{}", err(&o));
    let report = std::fs::read_to_string(&md).unwrap();
    for f in ["fig4.svg", "fig5.svg", "fig6.svg", "fig6_trace.svg", "fig7.svg", "fig9.svg"] {
        assert!(out.join(f).exists(), "{f} missing");
        assert!(report.contains(&format!("figs/{f}")), "the report does not show {f}");
    }
    // Figure 6 by the paper's method: every replay ends at the hull (the run checks the face
    // count), and the table has a row with the trace's size
    let trace = std::fs::read_to_string(out.join("fig6_trace.csv")).unwrap();
    let row: Vec<&str> = trace.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(row[0], "1024");
    assert!(row[1].parse::<u64>().unwrap() > 2 * 1020, "{trace}");
    assert_eq!(row[2], "1020", "one replacement per step: {trace}");
    assert!(report.contains("The paper's finding: the complex's operations"), "{report}");
    let svg = std::fs::read_to_string(out.join("fig7.svg")).unwrap();
    let title = svg.lines().find(|l| l.starts_with("<title>")).unwrap();
    assert!(title.contains("jacksboro.asc: 1000 points"), "{title}");
    let triangles: usize = title.split(" points, ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    assert_eq!(svg.matches("<polygon").count(), triangles);
    // a triangulation of the rectangle with 1,000 points: T = 2n - b - 2, so between n and 2n
    assert!(triangles > 1000 && triangles < 2000, "{triangles} triangles");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn delaunay_is_verified_exactly_on_the_four_families() {
    for fam in ["uniform", "gaussian", "grid", "degenerate"] {
        let o = ptri(&["delaunay", "--dist", fam, "-n", "5000", "--verify", "--stats"], None);
        assert!(o.status.success(), "{fam}: {}", err(&o));
        let (n, t) = triangles(&text(&o));
        assert_eq!(n, t.len());
        let stats: serde_json::Value = serde_json::from_str(err(&o).trim()).unwrap();
        assert_eq!(stats["triangles"].as_u64().unwrap() as usize, n, "{fam}");
        // Euler on a triangulated convex polygon: T = 2V - h - 2
        let v = t.iter().flatten().collect::<BTreeSet<_>>().len();
        let h = stats["hull_vertices"].as_u64().unwrap() as usize;
        assert_eq!(n, 2 * v - h - 2, "{fam}");
    }
}

#[test]
fn delaunay_reads_files_writes_past_versions_and_names_bad_input() {
    let square = "2\n5\n0 0\n1 0\n1 1\n0 1\n0.5 0.25\n";
    let o = ptri(&["delaunay", "--input", "-", "--format", "json", "--verify"], Some(square));
    assert!(o.status.success(), "{}", err(&o));
    let j: serde_json::Value = serde_json::from_str(text(&o).trim()).unwrap();
    assert_eq!(j["versions"], 3);
    assert_eq!(j["triangles"].as_array().unwrap().len(), 4);
    assert_eq!(j["hull"].as_array().unwrap().len(), 4);
    let o = ptri(&["delaunay", "--input", "-", "--step", "0", "--verify"], Some(square));
    assert!(o.status.success(), "{}", err(&o));
    assert_eq!(triangles(&text(&o)).0, 1, "version 0 is the first triangle");
    // a line: no triangle, dimension 1
    let o = ptri(&["delaunay", "--input", "-", "--format", "json"], Some("0 0\n1 1\n3 3\n2 2\n"));
    assert!(o.status.success(), "{}", err(&o));
    let j: serde_json::Value = serde_json::from_str(text(&o).trim()).unwrap();
    assert_eq!(j["dimension"], 1);
    assert_eq!(j["vertices"], serde_json::json!([0, 1, 3, 2]));
    for (input, want) in [
        ("0 0\n1 x\n", "line 2: 'x' is not a number"),
        ("0 0\n1 2 3\n", "line 2: 3 numbers, expected 2"),
        ("0 0\nnan 1\n", "line 2: 'nan' is not finite"),
        ("2\n3\n0 0\n1 1\n", "the header says 3 points, the file has 2"),
        ("3\n1\n0 0\n", "dimension 3, expected 2"),
    ] {
        let o = ptri(&["delaunay", "--input", "-"], Some(input));
        assert_eq!(o.status.code(), Some(2), "{input}");
        assert!(err(&o).contains(want), "{input}: {}", err(&o));
    }
    let o = ptri(&["delaunay", "--input", "-", "--step", "9"], Some(square));
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("step 9"), "{}", err(&o));
}

#[test]
fn delaunay_in_general_position_is_spades_triangulation() {
    use ptri_delaunay::{Built, Family, build};
    use spade::{DelaunayTriangulation, Point2, Triangulation};
    for fam in [Family::Uniform, Family::Gaussian] {
        let pts = fam.points(20_000, 11);
        let Built::Planar(d) = build(pts.clone(), ptri_hull::Retention::None).unwrap() else { panic!() };
        let ours: BTreeSet<[u32; 3]> = d.last().triangles().into_iter().collect();
        let s: DelaunayTriangulation<Point2<f64>> =
            DelaunayTriangulation::bulk_load(pts.iter().map(|p| Point2::new(p[0], p[1])).collect()).unwrap();
        // spade's bulk load numbers its vertices its own way: back to input indices by position
        let index: std::collections::HashMap<(u64, u64), u32> =
            pts.iter().enumerate().map(|(i, p)| ((p[0].to_bits(), p[1].to_bits()), i as u32)).collect();
        let theirs: BTreeSet<[u32; 3]> = s
            .inner_faces()
            .map(|f| {
                let v = f.vertices().map(|v| {
                    let p = v.position();
                    index[&(p.x.to_bits(), p.y.to_bits())]
                });
                // smallest first, keeping the counter-clockwise order
                let k = (0..3).min_by_key(|&k| v[k]).unwrap();
                [v[k], v[(k + 1) % 3], v[(k + 2) % 3]]
            })
            .collect();
        assert_eq!(ours.len(), theirs.len(), "{fam:?}");
        let differ = ours.symmetric_difference(&theirs).count();
        assert_eq!(differ, 0, "{fam:?}: random points have one Delaunay triangulation");
    }
}

#[test]
fn terrain_method_lift_and_circumcenter_insertion_on_a_bundled_dem() {
    let asc = concat!(env!("CARGO_MANIFEST_DIR"), "/../ptri-terrain/tests/data/jacksboro.asc");
    let run = |extra: &[&str]| {
        let mut args = vec!["terrain", "--input", asc, "--max-points", "2000", "--stats"];
        args.extend_from_slice(extra);
        let o = ptri(&args, None);
        assert!(o.status.success(), "{extra:?}: {}", err(&o));
        serde_json::from_str::<serde_json::Value>(err(&o).trim()).unwrap()
    };
    let flip = run(&["--backend", "reference"]);
    let lift = run(&["--method", "lift", "--verify"]);
    let circ = run(&["--insert", "circumcenter", "--verify"]);
    // the default build does the paper's method; the reference build the same steps
    assert_eq!(lift["backend"], "persistent");
    let lift_ref = run(&["--method", "lift", "--backend", "reference"]);
    let circ_ref = run(&["--insert", "circumcenter", "--backend", "reference"]);
    for key in ["points", "triangles", "max_error", "orient_tests", "incircle_tests", "circumcenters"] {
        assert_eq!(lift[key], lift_ref[key], "lift {key}");
        assert_eq!(circ[key], circ_ref[key], "circumcenter {key}");
    }
    assert_eq!((lift["method"].as_str(), lift["flips"].as_u64()), (Some("lift"), Some(0)));
    assert!(flip["flips"].as_u64().unwrap() > 0);
    assert_eq!(lift["points"], 2000);
    assert_eq!(circ["method"], "lift");
    assert!(circ["circumcenters"].as_u64().unwrap() > 1000, "{circ}");
    assert_ne!(circ["max_error"], lift["max_error"]);
    for (args, want) in [
        (vec!["--method", "bend"], "method 'bend': expected 'flip' or 'lift'"),
        (vec!["--insert", "centroid"], "insert 'centroid': expected 'sample' or 'circumcenter'"),
        (vec!["--method", "lift", "--backend", "spade"], "the spade baseline inserts by its own flips"),
    ] {
        let mut a = vec!["terrain", "--input", asc, "--max-points", "100"];
        a.extend_from_slice(&args);
        let o = ptri(&a, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(err(&o).contains(want), "{args:?}: {}", err(&o));
    }
}

/// Every hull format read back: its vertices are input points, exactly (text doubles round-trip),
/// and its faces, mapped back to input indices, are `qhull-i`'s with the same orientation; STL's
/// normals are unit and point outward.
#[test]
fn every_hull_format_reads_back_as_the_hull() {
    let pts_text = text(&ptri(&["points", "--dist", "in-ball", "-n", "300", "--seed", "4"], None));
    let pts: Vec<[f64; 3]> = pts_text
        .lines()
        .skip(2)
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    assert_eq!(pts.len(), 300);
    let index = |p: [f64; 3]| -> u32 {
        pts.iter()
            .position(|q| q.iter().zip(&p).all(|(a, b)| a.to_bits() == b.to_bits()))
            .unwrap_or_else(|| panic!("{p:?} is no input point")) as u32
    };
    let want: BTreeSet<[u32; 3]> =
        triangles(&text(&ptri(&["hull", "--input", "-", "--format", "qhull-i"], Some(&pts_text))))
            .1
            .into_iter()
            .map(canon)
            .collect();
    assert!(want.len() > 100);
    let hull = |format: &str| text(&ptri(&["hull", "--input", "-", "--format", format], Some(&pts_text)));
    let floats = |l: &str| -> Vec<f64> { l.split_whitespace().map(|x| x.parse().unwrap()).collect() };
    let p3 = |v: &[f64]| [v[0], v[1], v[2]];
    // OBJ: v lines, then 1-based f lines
    let obj = hull("obj");
    let verts: Vec<u32> = obj.lines().filter_map(|l| l.strip_prefix("v ")).map(|l| index(p3(&floats(l)))).collect();
    let faces: BTreeSet<[u32; 3]> = obj
        .lines()
        .filter_map(|l| l.strip_prefix("f "))
        .map(|l| {
            let f: Vec<usize> = l.split_whitespace().map(|x| x.parse::<usize>().unwrap() - 1).collect();
            canon([verts[f[0]], verts[f[1]], verts[f[2]]])
        })
        .collect();
    assert_eq!(faces, want, "obj");
    // OFF and PLY: counts, vertices, then faces (PLY's with a count first, OFF's too)
    for (format, header) in [("off", 2usize), ("ply", 9)] {
        let s = hull(format);
        let lines: Vec<&str> = s.lines().collect();
        let (nv, nf) = if format == "off" {
            let c: Vec<usize> = lines[1].split_whitespace().map(|x| x.parse().unwrap()).collect();
            (c[0], c[1])
        } else {
            let count =
                |p: &str| lines.iter().find_map(|l| l.strip_prefix(p)).unwrap().trim().parse::<usize>().unwrap();
            (count("element vertex "), count("element face "))
        };
        let verts: Vec<u32> = lines[header..header + nv].iter().map(|l| index(p3(&floats(l)))).collect();
        let faces: BTreeSet<[u32; 3]> = lines[header + nv..header + nv + nf]
            .iter()
            .map(|l| {
                let f: Vec<usize> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
                assert_eq!(f[0], 3, "{format}: a face of {} corners", f[0]);
                canon([verts[f[1]], verts[f[2]], verts[f[3]]])
            })
            .collect();
        assert_eq!(faces, want, "{format}");
    }
    // STL: each facet's corners and an outward unit normal
    let stl = hull("stl");
    let centre = pts.iter().fold([0.0; 3], |c, p| [c[0] + p[0] / 300.0, c[1] + p[1] / 300.0, c[2] + p[2] / 300.0]);
    let mut faces = BTreeSet::new();
    let lines: Vec<&str> = stl.lines().map(str::trim).collect();
    for (i, l) in lines.iter().enumerate() {
        let Some(n) = l.strip_prefix("facet normal ") else { continue };
        let n = p3(&floats(n));
        let c: Vec<[f64; 3]> = (0..3).map(|k| p3(&floats(lines[i + 2 + k].strip_prefix("vertex ").unwrap()))).collect();
        assert!(
            ((n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt() - 1.0).abs() < 1e-12,
            "a normal of length other than 1"
        );
        let out = (0..3).map(|k| n[k] * (c[0][k] - centre[k])).sum::<f64>();
        assert!(out > 0.0, "a normal pointing inward");
        faces.insert(canon([index(c[0]), index(c[1]), index(c[2])]));
    }
    assert_eq!(faces, want, "stl");
}

/// Every finite coordinate, exactly, from the command line: the sliver with no double point inside
/// its first tetrahedron, point sets mixing 1e-300 and 1e300 (hull and Delaunay, each checked by
/// `--verify`), the Delaunay 2^-161 repro, and a grid of such heights.
#[test]
fn every_finite_coordinate_is_exact_from_the_command_line() {
    let sliver = "0 1 1\n0 0.3333333333333333 0\n890.51 -2 -812.17\n0 -1 -2\n";
    let o = ptri(&["hull", "--verify"], Some(sliver));
    assert!(o.status.success(), "{}", err(&o));
    assert_eq!(triangles(&text(&o)).1.len(), 4, "the sliver's four faces");
    let wide3 = "1e-300 0 0\n0 1e300 0\n0 0 -1e300\n1 1 1\n-1e300 -1e300 1e300\n5e-324 0 1\n0 -1.7976931348623157e308 0\n0.5 0.5 0.5\n";
    let o = ptri(&["hull", "--verify", "--format", "json"], Some(wide3));
    assert!(o.status.success(), "{}", err(&o));
    let wide2 = "1e-300 1e-300\n1e300 0\n0 1e300\n-1e300 -1e300\n1e-300 -1e-300\n0 0\n1 1\n5e-324 0\n";
    let o = ptri(&["delaunay", "--verify"], Some(wide2));
    assert!(o.status.success(), "{}", err(&o));
    let t = "0 0\n1 0\n0 1\n3.4211388289180104e-49 3.4211388289180104e-49\n";
    let o = ptri(&["delaunay", "--verify"], Some(t));
    assert!(o.status.success(), "{}", err(&o));
    assert_eq!(triangles(&text(&o)).1.len(), 3);
    // heights mixing every magnitude: a TIN of every sample (max error 0), its figures finite
    let dir = std::env::temp_dir().join(format!("ptri-wide-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let vals = ["1e300", "-1e300", "1e-300", "0", "5e-324", "1.7976931348623157e308", "2.5", "-1"];
    let mut asc = String::from("ncols 12\nnrows 9\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n");
    for r in 0..9 {
        let row: Vec<&str> = (0..12).map(|c| vals[(r * 7 + c * 3) % vals.len()]).collect();
        asc.push_str(&row.join(" "));
        asc.push('\n');
    }
    let f = dir.join("wide.asc");
    std::fs::write(&f, asc).unwrap();
    let o = ptri(&["terrain", "--input", f.to_str().unwrap(), "--stats"], None);
    assert!(o.status.success(), "{}", err(&o));
    let j: serde_json::Value = serde_json::from_str(err(&o).trim().lines().last().unwrap()).unwrap();
    assert!(j["max_error"].as_f64().is_some_and(f64::is_finite), "{j}");
    assert!(j["points"].as_u64().unwrap() > 4, "{j}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `ptri hull --step K` writes version K (as `ptri delaunay --step K` does): the first
/// tetrahedron at 0, the same file whatever is kept (a version not kept is replayed) and on every
/// store, each light rule its own steps; `--verify` checks it; a step past the last is refused.
/// `ptri delaunay --threads 2` (each insertion planned on a mirror, made on the store by a thread
/// apart) writes the one-thread build's versions and saves the same history (but its build time).
#[test]
fn delaunay_on_two_threads_writes_the_one_thread_versions() {
    let run = |extra: &[&str]| {
        let mut args = vec!["delaunay", "--dist", "degenerate", "-n", "4000", "--seed", "3", "--verify"];
        args.extend_from_slice(extra);
        let o = ptri(&args, None);
        assert!(o.status.success(), "{extra:?}: {}", String::from_utf8_lossy(&o.stderr));
        (String::from_utf8(o.stdout).unwrap(), String::from_utf8(o.stderr).unwrap())
    };
    for step in ["0", "17", "900", "2735"] {
        let one = run(&["--step", step, "--threads", "1"]).0;
        assert_eq!(run(&["--step", step, "--threads", "2"]).0, one, "step {step}");
        assert_eq!(run(&["--step", step, "--threads", "2", "--history", "every:7"]).0, one, "step {step}");
    }
    assert_ne!(run(&["--step", "900"]).0, run(&["--step", "901"]).0);
    // every counter the same (the build time aside)
    let counts = |e: &str| {
        let mut j: serde_json::Value = serde_json::from_str(e.trim()).unwrap();
        j.as_object_mut().unwrap().remove("build_ms");
        j
    };
    let (a, b) = (run(&["--format", "none", "--stats"]).1, run(&["--format", "none", "--stats", "--threads", "2"]).1);
    assert!(counts(&a)["incircle_tests"].as_u64().unwrap() > 0);
    assert_eq!(counts(&a), counts(&b));
    let zero = ptri(&["delaunay", "--dist", "uniform", "-n", "300", "--threads", "0", "--format", "none"], None);
    assert_eq!(zero.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&zero.stderr).contains("--threads 0"));
}

#[test]
fn hull_step_writes_that_version() {
    let run = |extra: &[&str]| {
        let mut args = vec!["hull", "--dist", "in-ball", "-n", "3000", "--seed", "4", "--format", "off", "--verify"];
        args.extend_from_slice(extra);
        let o = ptri(&args, None);
        assert!(o.status.success(), "{extra:?}: {}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).unwrap()
    };
    let faces = |off: &str| off.lines().nth(1).and_then(|l| l.split_whitespace().nth(1)).unwrap().to_string();
    assert_eq!(faces(&run(&["--step", "0"])), "4");
    let k = run(&["--step", "40"]);
    assert_eq!(run(&["--step", "40", "--history", "none"]), k);
    assert_eq!(run(&["--step", "40", "--history", "every:7"]), k);
    assert_eq!(run(&["--step", "40", "--backend", "rbtree"]), k);
    assert_ne!(run(&["--step", "41"]), k);
    assert_ne!(run(&["--step", "40", "--light", "priority"]), k);
    assert_ne!(run(&[]), k, "the last version is another");
    // two threads (the store written apart; or rounds of steps) write the one-thread build's versions
    for step in ["40", "200"] {
        let one = run(&["--step", step, "--light", "priority", "--threads", "1"]);
        assert_eq!(run(&["--step", step, "--light", "priority", "--threads", "2"]), one, "step {step}");
        assert_eq!(run(&["--step", step, "--light", "priority", "--threads", "2", "--rounds"]), one, "step {step}");
        assert_eq!(
            run(&["--step", step, "--light", "priority", "--threads", "3", "--rounds", "--history", "none"]),
            one
        );
        assert_eq!(run(&["--step", step, "--threads", "2"]), run(&["--step", step]), "step {step}, random light");
        assert_eq!(
            run(&["--step", step, "--threads", "2", "--light", "furthest", "--history", "none"]),
            run(&["--step", step, "--light", "furthest"])
        );
    }
    let bad = ptri(&["hull", "--dist", "in-ball", "-n", "300", "--threads", "2", "--rounds", "--format", "none"], None);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("only --light priority"));
    let zero = ptri(&["hull", "--dist", "in-ball", "-n", "300", "--threads", "0", "--format", "none"], None);
    assert_eq!(zero.status.code(), Some(2));
    let far = ptri(&["hull", "--dist", "in-ball", "-n", "3000", "--step", "100000", "--format", "none"], None);
    assert_eq!(far.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&far.stderr).contains("step 100000 is out of range"));
}
