//! The divide and conquer must agree with the brute force as a set of pairs.

use super::divide::divide_and_conquer;
use super::{dominance_pairs, dominance_pairs_brute};
use proptest::prelude::*;

/// Reported `(point, threshold)` pairs.
type Pairs = Vec<(u32, u32)>;

/// The divide and conquer's and the brute force's outputs, sorted, after checking that
/// the former has no duplicates and that the public entry point agrees.
fn both(points: &[[f64; 3]], thresholds: &[[f64; 3]]) -> (Pairs, Pairs) {
    let mut fast = Vec::new();
    divide_and_conquer(points, thresholds, &mut fast);
    let mut public = Vec::new();
    dominance_pairs(points, thresholds, &mut public);
    public.sort_unstable();
    let mut slow = Vec::new();
    dominance_pairs_brute(points, thresholds, &mut slow);
    fast.sort_unstable();
    slow.sort_unstable();
    let reported = fast.len();
    fast.dedup();
    assert_eq!(fast.len(), reported, "a pair was reported twice");
    assert_eq!(
        public, fast,
        "dominance_pairs differs from the divide and conquer"
    );
    (fast, slow)
}

fn small_int_points(max_len: usize) -> impl Strategy<Value = Vec<[f64; 3]>> {
    prop::collection::vec(
        prop::array::uniform3((0i32..4).prop_map(f64::from)),
        0..max_len,
    )
}

fn special(v: u8) -> f64 {
    [
        0.0,
        -0.0,
        1.0,
        -1.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ][v as usize % 7]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn agrees_with_brute_on_ties(p in small_int_points(200), t in small_int_points(200)) {
        let (fast, slow) = both(&p, &t);
        prop_assert_eq!(fast, slow);
    }

    #[test]
    fn agrees_with_brute_on_reals(
        p in prop::collection::vec(prop::array::uniform3(-1e3f64..1e3), 0..150),
        t in prop::collection::vec(prop::array::uniform3(-1e3f64..1e3), 0..150),
    ) {
        let (fast, slow) = both(&p, &t);
        prop_assert_eq!(fast, slow);
    }

    #[test]
    fn agrees_with_brute_on_special_values(
        p in prop::collection::vec(prop::array::uniform3(any::<u8>().prop_map(special)), 0..80),
        t in prop::collection::vec(prop::array::uniform3(any::<u8>().prop_map(special)), 0..80),
    ) {
        let (fast, slow) = both(&p, &t);
        prop_assert_eq!(fast, slow);
    }

    #[test]
    fn agrees_with_brute_on_any_f64(
        p in prop::collection::vec(prop::array::uniform3(any::<f64>()), 0..60),
        t in prop::collection::vec(prop::array::uniform3(any::<f64>()), 0..60),
    ) {
        let (fast, slow) = both(&p, &t);
        prop_assert_eq!(fast, slow);
    }
}

#[test]
fn empty_inputs_report_nothing() {
    let some = [[1.0, 2.0, 3.0]];
    for (p, t) in [
        (&[][..], &some[..]),
        (&some[..], &[][..]),
        (&[][..], &[][..]),
    ] {
        let mut out = vec![(9, 9)];
        dominance_pairs(p, t, &mut out);
        divide_and_conquer(p, t, &mut out);
        assert_eq!(out, vec![(9, 9)]);
    }
}

#[test]
fn all_equal_duplicates_give_every_pair() {
    let p = vec![[0.5, 0.5, 0.5]; 70];
    let t = vec![[0.5, 0.5, 0.5]; 60];
    let (fast, slow) = both(&p, &t);
    assert_eq!(fast.len(), 70 * 60);
    assert_eq!(fast, slow);
}

#[test]
fn negative_zero_equals_zero() {
    let (fast, _) = both(&[[-0.0, 0.0, -0.0]], &[[0.0, -0.0, 0.0]]);
    assert_eq!(fast, vec![(0, 0)]);
}

#[test]
fn large_tie_heavy_set_matches() {
    // Deterministic pseudo-random coordinates from {0, 1, 2}: deep recursion, many ties.
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % 3) as f64
    };
    let p: Vec<[f64; 3]> = (0..900).map(|_| [next(), next(), next()]).collect();
    let t: Vec<[f64; 3]> = (0..700).map(|_| [next(), next(), next()]).collect();
    let (fast, slow) = both(&p, &t);
    assert_eq!(fast, slow);
}

#[test]
fn lopsided_inputs_match() {
    let p = vec![[1.0, 1.0, 1.0], [0.0, 0.0, 0.0]];
    let t: Vec<[f64; 3]> = (0..3000)
        .map(|i| [f64::from(i % 3), 0.5, f64::from(i % 2)])
        .collect();
    let (fast, slow) = both(&p, &t);
    assert_eq!(fast, slow);
    let (fast, slow) = both(&t, &p);
    assert_eq!(fast, slow);
}
