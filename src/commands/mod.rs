//! One plan per command. Each plan is built from typed input by a constructor that does
//! every check and writes nothing; its `run` carries it out and returns what it wrote, for
//! the caller to print. The CLI (`cli.rs`) and the Python module only build plans and run
//! them, so that both give the same files.

pub mod archive;
pub mod genome_tools;
pub mod listing;
pub mod replay;
pub mod report;
pub mod simulate;
pub mod study;
pub mod sweep;
