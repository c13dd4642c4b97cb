//! Writes the memory layout as `memory.x` where cortex-m-rt's link.x finds it: the
//! STM32F4-like part's (memory/stm32f4.x), or QEMU's mps2-an386 board's with the `qemu`
//! feature (memory/qemu-mps2-an386.x). The layouts live in memory/, not next to Cargo.toml,
//! because the linker looks in the package directory before this search path. With the
//! `defmt` feature it also links defmt's `defmt.x`.

use std::env;
use std::fs;
use std::path::PathBuf;

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let layout: &[u8] = if env::var_os("CARGO_FEATURE_QEMU").is_some() {
        include_bytes!("memory/qemu-mps2-an386.x")
    } else {
        include_bytes!("memory/stm32f4.x")
    };
    fs::write(out.join("memory.x"), layout).expect("write memory.x");
    println!("cargo:rustc-link-search={}", out.display());
    // defmt's linker script (its log strings' section), for the `defmt` feature.
    if env::var_os("CARGO_FEATURE_DEFMT").is_some() {
        println!("cargo:rustc-link-arg=-Tdefmt.x");
    }
    println!("cargo:rerun-if-changed=memory");
    println!("cargo:rerun-if-changed=build.rs");
}
