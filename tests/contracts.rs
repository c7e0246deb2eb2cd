//! The contracts, as one test binary: each module is one file of tests/ (tests/folders.rs is
//! `folders`, run alone with `cargo test --release --test contracts folders::`).
//!
//! One binary, not one per file, because each test binary links the whole library with the
//! release profile's LTO: twenty binaries took most of CI's time compiling (Cargo.toml
//! `autotests = false` lists the three test targets). tests/allocations.rs stays apart (it
//! installs a counting global allocator for its whole process), and so does
//! tests/extension.rs (it needs the `example-type` feature).

mod common;

mod archives;
mod calibration;
mod census;
mod damping;
mod docs;
mod evolution;
mod folders;
mod ga_settings;
mod golden;
mod layers;
mod library;
mod misuse;
mod networks;
mod packaging;
mod physics;
mod plans;
mod planted;
mod readings;
mod records;
mod reports;
mod streams;
mod study;
mod trace;
mod trials;
mod varied;
