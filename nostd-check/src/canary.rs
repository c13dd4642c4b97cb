//! Deliberately needs an allocator, to prove the no-allocator gate fails when it should.

extern crate alloc;

/// Allocates a box.
#[unsafe(no_mangle)]
pub extern "C" fn nostd_check_alloc_canary(value: u32) -> u32 {
    *alloc::boxed::Box::new(value)
}
