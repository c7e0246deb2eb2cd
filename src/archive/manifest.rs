//! The manifest of a run archive (docs/model.md section 12, "Run archives"): one line per
//! run file of a folder of runs, with the SHA-256 of its bytes (what an extracted archive must
//! give back) and the SHA-256 of its results (what a rerun must give back: the same file with
//! who-made-it left out, so a rerun by a later build checks bit for bit against a result made
//! by an earlier one).
//!
//! ```text
//! # gaswalk run manifest, format 1
//! folder runs
//! archive runs.tar.xz 3f1c...
//! <bytes sha256> <results sha256> t80-c20/1R/seed0/final_best.json
//! ```
//!
//! `folder` and `archive` are relative to the manifest's own folder; lines are sorted by
//! path, so a diff of two manifests shows which runs changed.

use crate::error::{Error, Result};
use crate::records::archived::is_archived_file;
use crate::records::PROVENANCE_KEYS;
use serde_json::Value as Json;
use sha2::{Digest, Sha256};
use std::path::Path;

/// Keys a champion record of format 2 carries about its run (docs/model.md section 12):
/// the run's own run.json holds them, so they are not results of the champion file.
const CHAMPION_CONTEXT_KEYS: [&str; 4] = ["record", "type", "seed", "settings"];
const HEADER: &str = "# gaswalk run manifest, format 1";

/// One run file: where it is under the folder and its two digests (lowercase hex).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Entry {
    pub bytes: String,
    pub results: String,
    /// Relative to the folder, `/`-separated.
    pub path: String,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Manifest {
    /// The folder of runs, relative to the manifest's folder.
    pub folder: String,
    /// The archive and the SHA-256 of its bytes.
    pub archive: String,
    pub archive_sha256: String,
    /// Sorted by path.
    pub entries: Vec<Entry>,
    /// Studies of the folder that equal a study another manifest lists, file for file:
    /// recorded here, stored once, in the other archive.
    pub equal: Vec<Equal>,
}

/// `equal <prefix> <manifest> <other prefix>`: the files under `prefix/` of this folder are
/// those under `other prefix/` of the other manifest's folder (its path relative to this
/// manifest's folder).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Equal {
    pub prefix: String,
    pub manifest: String,
    pub other_prefix: String,
}

/// Lowercase hex SHA-256 of `bytes`.
pub(crate) fn sha256_hex(bytes: &[u8]) -> String {
    use std::fmt::Write;
    Sha256::digest(bytes)
        .iter()
        .fold(String::with_capacity(64), |mut s, b| {
            let _ = write!(s, "{b:02x}");
            s
        })
}

/// The SHA-256 of what a run file holds as results: for the JSON records, the record without
/// its provenance ([`PROVENANCE_KEYS`]) and, for a champion, without the run context it repeats
/// from run.json, written with sorted keys and no spaces; for generations.csv, its bytes.
/// So a file of record format 1 and the same result written in format 2 have one digest.
pub fn results_digest(path: &str, bytes: &[u8]) -> Result<String> {
    let name = path.rsplit('/').next().unwrap_or(path);
    if !name.ends_with(".json") {
        return Ok(sha256_hex(bytes));
    }
    let mut j: Json = serde_json::from_slice(bytes)
        .map_err(|e| Error::Input(format!("{path}: not a JSON record ({e})")))?;
    let Some(map) = j.as_object_mut() else {
        return Err(Error::Input(format!(
            "{path}: not a JSON record (no object)"
        )));
    };
    for key in PROVENANCE_KEYS {
        map.remove(key);
    }
    if name != "run.json" {
        for key in CHAMPION_CONTEXT_KEYS {
            map.remove(key);
        }
    }
    Ok(sha256_hex(canonical(&j).as_bytes()))
}

/// JSON with every object's keys sorted, no whitespace; numbers as serde_json writes them
/// (the shortest text that reads back to the same f64).
fn canonical(j: &Json) -> String {
    match j {
        Json::Object(m) => {
            let mut keys: Vec<&String> = m.keys().collect();
            keys.sort();
            let inner: Vec<String> = keys
                .iter()
                .map(|k| {
                    format!(
                        "{}:{}",
                        Json::String((*k).clone()),
                        canonical(&m[k.as_str()])
                    )
                })
                .collect();
            format!("{{{}}}", inner.join(","))
        }
        Json::Array(a) => format!(
            "[{}]",
            a.iter().map(canonical).collect::<Vec<_>>().join(",")
        ),
        other => other.to_string(),
    }
}

impl Manifest {
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "{HEADER}\n# columns: SHA-256 of the file's bytes, SHA-256 of its results (docs/model.md section 12), path under the folder\nfolder {}\narchive {} {}\n",
            self.folder, self.archive, self.archive_sha256
        );
        for e in &self.equal {
            s.push_str(&format!(
                "equal {} {} {}\n",
                e.prefix, e.manifest, e.other_prefix
            ));
        }
        for e in &self.entries {
            s.push_str(&format!("{} {} {}\n", e.bytes, e.results, e.path));
        }
        s
    }

    pub fn parse(text: &str, ctx: &Path) -> Result<Manifest> {
        let bad = |line: usize, what: &str| {
            Error::Input(format!(
                "{}:{line}: {what}; a manifest is written by `gaswalk archive pack`",
                ctx.display()
            ))
        };
        let mut lines = text.lines().enumerate().map(|(k, l)| (k + 1, l));
        if lines.next().map(|l| l.1) != Some(HEADER) {
            return Err(bad(
                1,
                &format!("not a gaswalk run manifest (expected `{HEADER}`)"),
            ));
        }
        let (mut folder, mut archive) = (None, None);
        let mut entries: Vec<Entry> = Vec::new();
        let mut equal: Vec<Equal> = Vec::new();
        let hex =
            |s: &str| s.len() == 64 && s.bytes().all(|b| matches!(b, b'0'..=b'9' | b'a'..=b'f'));
        for (k, line) in lines {
            if line.starts_with('#') || line.trim().is_empty() {
                continue;
            }
            let words: Vec<&str> = line.splitn(3, ' ').collect();
            // a manifest may come from someone else: it never names where files go, or
            // what is read, outside the manifest's own folder
            let below = |p: &str| {
                !p.is_empty()
                    && !p.starts_with('/')
                    && !p.contains('\\')
                    && p.split('/').all(|c| !c.is_empty() && c != "." && c != "..")
            };
            match words[..] {
                ["folder", f] if below(f) => folder = Some(f.to_string()),
                ["folder", f] => {
                    return Err(bad(k, &format!("the folder `{f}` is not a relative path below the manifest's folder (no `..`, not absolute); nothing was read or written")))
                }
                ["archive", a, h] if hex(h) && below(a) => {
                    archive = Some((a.to_string(), h.to_string()))
                }
                ["archive", a, h] if hex(h) => {
                    return Err(bad(k, &format!("the archive `{a}` is not a relative path below the manifest's folder (no `..`, not absolute); nothing was read or written")))
                }
                ["equal", rest, ..] => {
                    let w: Vec<&str> = line.split(' ').collect();
                    let plain =
                        |c: &str| !c.is_empty() && c != "." && c != ".." && !c.contains('/');
                    match w[..] {
                        [_, prefix, m, other] if plain(prefix) && plain(other) => equal.push(Equal {
                            prefix: prefix.into(),
                            manifest: m.into(),
                            other_prefix: other.into(),
                        }),
                        _ => return Err(bad(k, &format!("expected `equal <prefix> <manifest> <other prefix>`, got `{line}` ({rest}...)"))),
                    }
                }
                [b, r, p] if hex(b) && hex(r) => {
                    if !is_archived_file(p)
                        || p.split('/').any(|c| c.is_empty() || c == "." || c == "..")
                    {
                        return Err(bad(k, &format!("`{p}` is not a run file under the folder")));
                    }
                    if entries.last().is_some_and(|e| e.path.as_str() >= p) {
                        return Err(bad(k, &format!("`{p}` is out of order or twice")));
                    }
                    entries.push(Entry {
                        bytes: b.into(),
                        results: r.into(),
                        path: p.into(),
                    });
                }
                _ => return Err(bad(k, "expected `<sha256> <sha256> <path>`")),
            }
        }
        let folder = folder.ok_or_else(|| bad(1, "no `folder` line"))?;
        let (archive, archive_sha256) = archive.ok_or_else(|| bad(1, "no `archive` line"))?;
        Ok(Manifest {
            folder,
            archive,
            archive_sha256,
            entries,
            equal,
        })
    }

    pub fn read(path: &Path) -> Result<Manifest> {
        let what =
            "give the manifest (<folder>.manifest, a text file written by `gaswalk archive pack`)";
        if !path.exists() {
            return Err(Error::Input(format!(
                "{}: no such manifest; {what}",
                path.display()
            )));
        }
        if path.is_dir() {
            return Err(Error::Input(format!(
                "{}: a folder, not a manifest; {what}",
                path.display()
            )));
        }
        let bytes = std::fs::read(path).map_err(|e| crate::error::io_err(path, e))?;
        let text = String::from_utf8(bytes).map_err(|_| {
            Error::Input(format!(
                "{}: not a manifest (not text: the archive itself?); {what}",
                path.display()
            ))
        })?;
        Manifest::parse(&text, path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_format_2_record_has_the_results_digest_of_its_format_1_original() {
        let old = br#"{"fitness": 1.5, "generation": 3, "genome": {"type": "6R", "nodes": [{"x": 0.25}]}}"#;
        let new =
            br#"{"format": 2, "made_by": {"gaswalk": "0.3.0", "model_version": 3, "commit": "x"},
            "record": "peak", "type": "6R", "seed": 0, "settings": {"generations": 200},
            "genome": {"nodes": [{"x": 0.25}], "type": "6R"}, "generation": 3, "fitness": 1.5}"#;
        let a = results_digest("6R/seed0/peak.json", old).unwrap();
        assert_eq!(a, results_digest("6R/seed0/peak.json", new).unwrap());
        // another fitness is another result
        let other = br#"{"fitness": 1.25, "generation": 3, "genome": {"type": "6R", "nodes": [{"x": 0.25}]}}"#;
        assert_ne!(a, results_digest("6R/seed0/peak.json", other).unwrap());
        // run.json keeps type and seed: they are its results
        let run0 = results_digest("6R/seed0/run.json", br#"{"type": "6R", "seed": 0}"#).unwrap();
        let run1 = results_digest("6R/seed0/run.json", br#"{"type": "6R", "seed": 1}"#).unwrap();
        assert_ne!(run0, run1);
    }

    #[test]
    fn a_manifest_reads_back_and_malformed_ones_are_refused() {
        let h = sha256_hex(b"x");
        let m = Manifest {
            folder: "runs".into(),
            archive: "runs.tar.xz".into(),
            archive_sha256: h.clone(),
            entries: vec![
                Entry {
                    bytes: h.clone(),
                    results: h.clone(),
                    path: "a/6R/seed0/peak.json".into(),
                },
                Entry {
                    bytes: h.clone(),
                    results: h.clone(),
                    path: "a/6R/seed0/run.json".into(),
                },
            ],
            equal: vec![Equal {
                prefix: "default".into(),
                manifest: "../calibration/runs.manifest".into(),
                other_prefix: "t80-c20".into(),
            }],
        };
        let text = m.to_text();
        assert!(text.contains("\nequal default ../calibration/runs.manifest t80-c20\n"));
        let bad_equal = text.replace("equal default ", "equal ../x ");
        assert!(Manifest::parse(&bad_equal, Path::new("m")).is_err());
        assert_eq!(Manifest::parse(&text, Path::new("m")).unwrap(), m);
        let swapped = text.replace("seed0/peak.json", "seed0/zz.json");
        assert!(Manifest::parse(&swapped, Path::new("m")).is_err());
        let escaping = text.replace("a/6R/seed0/peak.json", "../6R/seed0/peak.json");
        assert!(Manifest::parse(&escaping, Path::new("m")).is_err());
        let twice = format!("{text}{h} {h} a/6R/seed0/run.json\n");
        assert!(Manifest::parse(&twice, Path::new("m")).is_err());
        assert!(Manifest::parse("not a manifest", Path::new("m")).is_err());
    }
}
