//! The `counters` feature both ways: with it (the default), a complex operation counts; without it
//! (`cargo test -p ptri-complex --no-default-features --test counters`, run by `npm test`), every
//! reading is zero and the complex works the same.

use ptri_complex::counters::{Counts, measure};
use ptri_complex::{Complex, Simplex, Vertex};

#[test]
fn counts_with_the_feature_and_zeros_without() {
    let [a, b, c] = [0, 1, 2].map(Vertex::from_id);
    let (k, n) = measure(|| {
        let k: Complex<u8> = Complex::empty().add(&Simplex::triangle(a, b, c).unwrap(), 7).unwrap();
        k.find_edge(b, c).map(|(x, &d)| (x, d))
    });
    assert_eq!(k, Some((a, 7)));
    if cfg!(feature = "counters") {
        assert!(n.dict_ops > 0 && n.key_comparisons > 0, "{n:?}");
    } else {
        assert_eq!(n, Counts::default());
    }
}
