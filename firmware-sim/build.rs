//! Puts `memory.x` on the linker's search path for the thumb target, and links
//! defmt's script into the one program that logs with defmt.

use std::env;
use std::fs;
use std::path::PathBuf;

fn main() {
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed=build.rs");
    if env::var("CARGO_CFG_TARGET_OS").as_deref() != Ok("none") {
        return;
    }
    let out = PathBuf::from(env::var_os("OUT_DIR").unwrap_or_default());
    if let Err(e) = fs::copy("memory.x", out.join("memory.x")) {
        println!(
            "cargo:warning=cannot copy memory.x to {}: {e}",
            out.display()
        );
    }
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rustc-link-arg-bin=defmt-smoke=-Tdefmt.x");
}
