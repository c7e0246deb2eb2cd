//! gaswalk: evolves GasNets, CTRNNs and plastic networks as controllers of a planar biped,
//! reproducing McHale & Husbands (see docs/model.md). (No evolved biped walks yet.)
//!
//! Two crates: the model and the study engine are `gaswalk-core` (core/, re-exported here
//! module by module, so `gaswalk::genome`, `gaswalk::study`, ... are the paths); this crate
//! adds what needs plotting, images, tarballs and digests, and the commands:
//! - [`archive`]: a folder of runs as a verified archive (its manifest, `archive::manifest`);
//! - [`report`]: the study's tables, tests, verdicts and figures, and the sweep report;
//! - [`commands`]: one plan per command, checked before anything is written;
//! - [`cli`]: raw arguments into those plans.
//!
//! ARCHITECTURE.md has the layer order across both crates.

// Index loops are kept where they read like the equations' sums over i and j.
#![allow(clippy::needless_range_loop)]

pub mod archive;
pub mod cli;
pub mod commands;
pub mod report;

// the core's modules at this crate's root, so the two crates read as one library
pub use gaswalk_core::{
    config, encoding, engine, environment, error, evaluate, evolution, files, ga, genome, kernels,
    phenotype, pipeline, readings, records, replay, rng, run, say, settings, simulate, study,
    sweep, trace,
};
