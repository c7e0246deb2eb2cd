//! Everything gaswalk reads from the process environment, read here and nowhere else. Only
//! the CLI asks (the shard of a Slurm array, resolved into a plan); the library below it takes
//! what it needs as arguments, so a test or the Python module behaves the same whatever the
//! environment holds.

/// A variable of a Slurm job array (`SLURM_ARRAY_TASK_ID`, `_COUNT`, `_MIN`;
/// docs/distributed.md), read by the CLI to pick a shard when `--shard` is not given.
pub fn slurm_array_variable(name: &str) -> Option<String> {
    debug_assert!(name.starts_with("SLURM_ARRAY_TASK_"), "{name}");
    std::env::var(name).ok()
}

/// The test hook of `files::rename`: `GASWALK_ABORT_AT_RENAME=N` aborts the process just
/// before its N-th rename (tests/misuse.rs kills a command at every step that way).
pub(crate) fn abort_at_rename() -> Option<u64> {
    std::env::var("GASWALK_ABORT_AT_RENAME")
        .ok()
        .and_then(|v| v.parse().ok())
}
