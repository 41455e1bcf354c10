//! cargo fuzz target: arbitrary bytes into every DEM reader. A typed error is fine; a panic is not.
//! A small grid that parses is also built and checked.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ptri_terrain::{Limits, PngEncoding, Terrain, read_asc, read_png};
use std::sync::Arc;

fuzz_target!(|data: &[u8]| {
    for enc in [PngEncoding::Gray, PngEncoding::TerrainRgb, PngEncoding::Terrarium] {
        let _ = read_png(data, enc);
    }
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(g) = read_asc(text)
        && g.width * g.height <= 4096
    {
        let t = Terrain::build(Arc::new(g), Limits::default());
        ptri_terrain::verify::check_version(&t, t.len() - 1).expect("exact terrain");
    }
});
