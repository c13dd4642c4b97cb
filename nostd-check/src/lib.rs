//! Links every library crate into a bare-metal static library with no global allocator.
//!
//! On `thumbv7em-none-eabihf` this crate is `#![no_std]` with its own panic handler and no
//! `#[global_allocator]`. If any crate it links needs `alloc`, rustc refuses to build it
//! ("no global memory allocator found"), and CI's symbol check finds no `__rust_alloc` in an
//! unoptimised build. The exported functions call each crate's per-frame entry points so
//! that their code is really in the archive. On a host the crate builds as an ordinary,
//! empty-handed library, so `cargo test --workspace` and clippy can include it.
//!
//! The `alloc-canary` feature deliberately allocates: with it, the bare-metal build must fail.
#![cfg_attr(target_os = "none", no_std)]

#[cfg(target_os = "none")]
mod bare_metal;

#[cfg(all(target_os = "none", feature = "alloc-canary"))]
mod canary;
