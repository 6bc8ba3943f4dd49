//! Builds the simavr half (csrc/rig_sim_avr.c) where simavr's development files are installed
//! (Debian: simavr, libsimavr-dev, libsimavrparts1, libelf-dev; tests/run.sh installs them).
//! Elsewhere rig-sim builds as a binary that says what to install, so that `cargo build
//! --workspace` never needs more than the Rust toolchain.

use std::path::Path;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(simavr)");
    println!("cargo::rerun-if-changed=csrc/rig_sim_avr.c");
    let include = Path::new("/usr/include/simavr");
    let lib = ["/usr/lib/x86_64-linux-gnu/libsimavr.a", "/usr/lib/libsimavr.a", "/usr/local/lib/libsimavr.a"]
        .into_iter()
        .map(Path::new)
        .find(|p| p.exists());
    let (Some(lib), true) = (lib, include.join("sim_avr.h").exists()) else {
        println!(
            "cargo::warning=simavr's development files are not installed: rig-sim is built without the AVR simulator \
             (apt-get install simavr libsimavr-dev libsimavrparts1 libelf-dev, then rebuild)"
        );
        return;
    };
    cc::Build::new()
        .file("csrc/rig_sim_avr.c")
        .include(include)
        .warnings(true)
        .flag_if_supported("-Wextra")
        .compile("rig_sim_avr");
    if let Some(dir) = lib.parent() {
        println!("cargo::rustc-link-search=native={}", dir.display());
    }
    println!("cargo::rustc-link-lib=static=simavr");
    println!("cargo::rustc-link-lib=dylib=elf");
    println!("cargo::rustc-cfg=simavr");
}
