//! cargo fuzz target: arbitrary bytes as a point file (qhull/rbox or plain `x y z`). The reader
//! returns points or an error naming a line within the file; never panics. Points it accepts are
//! finite, and writing them and reading them back gives the same bits.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ptri_hull::input::{format_points, parse_points};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    match parse_points(&text) {
        Ok(pts) => {
            assert!(pts.iter().flatten().all(|x| x.is_finite()), "a non-finite coordinate was accepted");
            let again = parse_points(&format_points(&pts)).expect("what was written reads back");
            let bits = |p: &[[f64; 3]]| p.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&again), bits(&pts), "the round trip changed a coordinate");
        }
        Err(e) => {
            let lines = text.lines().count().max(1);
            assert!(e.line >= 1 && e.line <= lines + 1, "error at line {} of a {lines}-line file", e.line);
            assert!(!e.what.is_empty());
        }
    }
});
