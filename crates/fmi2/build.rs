//! Compiles the importer's C logger shim (`src/import/logger.c`) when the
//! `import` feature is on; without it the crate needs no C compiler.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    #[cfg(feature = "import")]
    if std::env::var_os("CARGO_FEATURE_IMPORT").is_some() {
        println!("cargo:rerun-if-changed=src/import/logger.c");
        cc::Build::new().file("src/import/logger.c").warnings(true).extra_warnings(true).compile("fmi2_import_logger");
    }
}
