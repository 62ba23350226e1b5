//! The command lines of the longer subcommands; clap lives only here and in `main.rs`.

pub mod experiment;
pub mod identify;
pub mod isolate;
