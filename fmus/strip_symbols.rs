//! The build script every FMU crate names (`build = "../../strip_symbols.rs"`): the binaries a
//! user carries into other tools keep only their dynamic symbols (the FMI functions), as the
//! local symbol table is of no use to a master and is most of the file. Stated once here
//! rather than as a `[profile.release.package.<name>] strip` entry per crate in the workspace
//! manifest; a link argument for cdylibs only, so the test and tool binaries keep their
//! symbols for backtraces and valgrind.

fn main() {
    // FMU_KEEP_SYMBOLS=1 keeps them, for a profile that names functions (BENCHMARKS.md's
    // callgrind breakdown): `FMU_KEEP_SYMBOLS=1 cargo run --release -p fmu-build -- build`.
    println!("cargo:rerun-if-env-changed=FMU_KEEP_SYMBOLS");
    if std::env::var_os("FMU_KEEP_SYMBOLS").is_some_and(|v| v != "0") {
        return;
    }
    // The linker's own flag (ld, rust-lld, zig's lld): it drops .symtab and the debug sections.
    // (Not the driver's -s: through gcc with -fuse-ld=lld, rustc's default linker, it leaves
    // .symtab in place.)
    println!("cargo:rustc-cdylib-link-arg=-Wl,--strip-all");
}
