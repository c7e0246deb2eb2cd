//! Evolution (docs/model.md sections 4, 5), bottom to top:
//! - [`trial`]: what a trial takes (its settings) and gives (its outcome);
//! - [`engine`]: the lockstep lane pool that runs trials of one type;
//! - [`evaluate`]: one batch of genomes through a pool;
//! - [`ga`]: the distributed steady-state GA (population, tournaments, mutation);
//! - [`state`]: one run's state between batches and when it is written;
//! - [`decision`]: what a command does with a run folder, decided on a snapshot of it;
//! - [`run`]: one run's folder (result files, checkpoint, locks, --force) as a transaction;
//! - [`pipeline`]: out-of-order exact scheduling of a run's evaluations;
//! - [`study`]: many runs sharing pools, resumable and shardable.

pub mod decision;
pub mod engine;
pub mod evaluate;
pub mod ga;
pub mod pipeline;
pub mod run;
pub mod state;
pub mod study;
pub mod trial;
