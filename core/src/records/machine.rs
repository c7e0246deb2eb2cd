//! machine.json: what ran a run (the build, the CPU, threads, lane width). Not a result:
//! results are the same bits on every machine.

use serde_json::{json, Value as Json};

/// The file's name in a run folder.
pub(crate) const FILE: &str = "machine.json";

/// machine.json of this process.
pub(crate) fn machine_json(threads: usize, lane_width: usize) -> Json {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|c| {
            c.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into());
    let mut features = Vec::new();
    if cfg!(target_feature = "sse4.2") {
        features.push("sse4.2");
    }
    if cfg!(target_feature = "avx2") {
        features.push("avx2");
    }
    if cfg!(target_feature = "fma") {
        features.push("fma");
    }
    if cfg!(target_feature = "avx512f") {
        features.push("avx512f");
    }
    json!({
        "made_by": crate::records::MadeBy::this_build(),
        "cpu": cpu,
        "threads": threads,
        "lane_width": lane_width,
        "target_features": features,
        "arch": std::env::consts::ARCH,
        "os": std::env::consts::OS,
    })
}
