//! The commands of the `kiln` binary, one file each; each parses nothing itself (clap does, in
//! `main.rs`) and calls the library's stages. `bench` and `accuracy` are library modules
//! (`kiln::bench`, `kiln::accuracy`) called directly.

pub mod bond;
pub mod check;
pub mod export;
pub mod info;
pub mod poincare;
pub mod render;
pub mod repose;
pub mod run;
pub mod study;
pub mod sweep;
