//! The terrain's options are parsed and checked in the core, with one typed error.

use ptri_terrain::{Grid, Limits, MeshFormat, PngEncoding, Terrain, read_dem};
use std::sync::Arc;

#[test]
fn limits_are_checked_by_their_constructor() {
    assert!(Limits::new(0.0, usize::MAX, usize::MAX).is_ok());
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let e = Limits::new(bad, 10, 10).unwrap_err();
        assert!(!e.word, "{bad}: a value out of range, not a word");
        assert_eq!(e.option, "max error");
        assert!(e.named("maxError").starts_with("maxError "), "{e}");
    }
}

#[test]
fn mesh_formats_by_name_and_by_path() {
    for (name, f) in MeshFormat::ALL {
        assert_eq!(name.parse::<MeshFormat>(), Ok(f));
        assert_eq!(MeshFormat::of_path(&format!("out/dem.{}", name.to_uppercase())), Ok(f));
    }
    let e = "gltf".parse::<MeshFormat>().unwrap_err();
    assert!(e.word);
    assert_eq!(e.to_string(), "format 'gltf': expected obj, stl, ply or glb");
    assert!(MeshFormat::of_path("dem.txt").is_err());
    assert!(MeshFormat::of_path("obj").is_ok(), "a bare name is its own extension");

    // each format writes what its own writer writes
    let heights: Vec<f64> = (0..64).map(|i| f64::from(i % 8) * f64::from(i / 8)).collect();
    let g = Arc::new(Grid::new(8, 8, heights).unwrap());
    let t = Terrain::build(g, Limits::default());
    let m = t.mesh(t.len() - 1);
    let o = ptri_terrain::export::ExportOptions::default();
    use ptri_terrain::export::{glb, obj, ply, stl};
    assert_eq!(MeshFormat::Obj.write(&m, &o), obj(&m, &o));
    assert_eq!(MeshFormat::Stl.write(&m, &o), stl(&m, &o));
    assert_eq!(MeshFormat::Ply.write(&m, &o), ply(&m, &o));
    assert_eq!(MeshFormat::Glb.write(&m, &o), glb(&m, &o));
}

#[test]
fn dems_by_signature_with_a_parsed_encoding() {
    assert_eq!("terrain-rgb".parse::<PngEncoding>(), Ok(PngEncoding::TerrainRgb));
    let e = "rgb".parse::<PngEncoding>().unwrap_err();
    assert_eq!(e.named("--encoding"), "--encoding 'rgb': expected gray, terrain-rgb or terrarium");
    let asc = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 4\n";
    let g = read_dem(asc.as_bytes(), None).unwrap();
    assert_eq!((g.width, g.height), (2, 2));
    let e = read_dem(&[0xff, 0xfe, 0x00, 0x81], None).unwrap_err();
    assert!(e.to_string().contains("neither a PNG nor a text"), "{e}");
    assert!(read_dem(b"\x89PNG\r\n\x1a\n garbage", Some(PngEncoding::Gray)).is_err());
}
