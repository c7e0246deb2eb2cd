//! gaswalk-core: the model and the study engine of gaswalk, which reproduces McHale &
//! Husbands (see docs/model.md). (No evolved biped walks yet.) The `gaswalk` crate adds the
//! report, run archives, one plan per command and the CLI on top; this crate needs no
//! plotting, images, tarballs, compression or digests.
//!
//! Modules, one concept each, lowest layer first (ARCHITECTURE.md has the order):
//! - [`error`], [`environment`], [`files`], [`config`]: errors with exit codes, the only
//!   reader of environment variables, atomic writes and locks, input parsing;
//! - [`rng`], [`readings`], [`genome`], [`settings`]: random streams, the contested readings,
//!   network types and genomes, what decides a result (and a study's grid);
//! - [`phenotype`], [`encoding`]: a genome decoded for the kernels; genomes as points of a
//!   box, for continuous optimisers (the Python module's `Encoding`);
//! - [`records`]: every file format of a run folder;
//! - [`simulate`]: the biped alone under a schedule of rest angles;
//! - [`evolution`]: trials, lane pools, the GA, a run's state and folder, studies;
//! - [`replay`], [`trace`], [`sweep`]: one genome again and what its network did, many
//!   studies.

// Index loops are kept where they read like the equations' sums over i and j.
#![allow(clippy::needless_range_loop)]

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
pub mod rng;
pub mod settings;
pub mod simulate;
pub mod sweep;
pub mod trace;

pub use gaswalk_kernels as kernels;
// The evolution modules at the crate root as well, so `gaswalk::ga`, `gaswalk::study`, ...
// stay the public paths.
pub use evolution::{engine, evaluate, ga, pipeline, run, study};
