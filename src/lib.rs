//! gaswalk: evolves GasNets, CTRNNs and plastic networks to make a planar biped walk,
//! reproducing McHale & Husbands (see SPEC.md and docs/model.md).
//!
//! Modules, one concept each:
//! - [`simulate`]: the biped alone under a schedule of rest angles;
//! - [`config`], [`files`], [`error`]: input parsing, atomic writes, errors with exit codes;
//! - [`cli`]: raw arguments into one validated plan per command.

// Index loops are kept where they read like the equations' sums over i and j.
#![allow(clippy::needless_range_loop)]

pub mod cli;
pub mod config;
pub mod engine;
pub mod error;
pub mod evaluate;
pub mod files;
pub mod ga;
pub mod genome;
pub mod phenotype;
pub mod pipeline;
pub mod readings;
pub mod replay;
pub mod report;
pub mod rng;
pub mod run;
pub mod settings;
pub mod simulate;
pub mod study;
pub mod sweep;

pub use gaswalk_kernels as kernels;
