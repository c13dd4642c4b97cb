//! With the `panic-canary` feature this test holds a `#[no_panic]` function that can panic
//! (an unchecked index), so its release build must fail to link: the proof that the no-panic
//! gate still catches what it exists for. Without the feature it is an ordinary test.

#[cfg(feature = "panic-canary")]
#[no_panic::no_panic]
fn canary(values: &[u8], index: usize) -> u8 {
    values[index]
}

#[cfg(not(feature = "panic-canary"))]
fn canary(values: &[u8], index: usize) -> u8 {
    values.get(index).copied().unwrap_or(0)
}

#[test]
fn canary_reads_an_element() {
    let values = std::hint::black_box([1_u8, 2, 3]);
    assert_eq!(canary(&values, std::hint::black_box(1)), 2);
}
