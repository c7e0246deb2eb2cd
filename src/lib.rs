//! gaswalk: evolves GasNets, CTRNNs and plastic networks to make a planar biped walk,
//! reproducing McHale & Husbands (see docs/model.md).
//!
//! Modules, one concept each:
//! - [`genome`], [`phenotype`], [`readings`], [`rng`]: genomes, their decoding, the contested
//!   readings and the random streams; [`encoding`]: genomes as points of a box, for
//!   continuous optimisers (the Python module's `Encoding`);
//! - [`evolution`]: trials, lane pools, the GA, runs and studies;
//! - [`sweep`], [`report`], [`replay`]: many studies, their tables and figures, one genome again;
//! - [`simulate`]: the biped alone under a schedule of rest angles;
//! - [`config`], [`files`], [`error`]: input parsing, atomic writes, errors with exit codes;
//! - [`cli`]: raw arguments into one validated plan per command.

// Index loops are kept where they read like the equations' sums over i and j.
#![allow(clippy::needless_range_loop)]

pub mod archive;
pub mod cli;
pub mod config;
pub mod encoding;
pub mod environment;
pub mod error;
pub mod evolution;
pub mod files;
pub mod genome;
pub mod phenotype;
pub mod readings;
pub mod records;
pub mod replay;
pub mod report;
pub mod rng;
pub mod settings;
pub mod simulate;
pub mod sweep;

pub use gaswalk_kernels as kernels;
// The evolution modules at the crate root as well, so `gaswalk::ga`, `gaswalk::study`, ...
// stay the public paths.
pub use evolution::{engine, evaluate, ga, pipeline, run, study};
