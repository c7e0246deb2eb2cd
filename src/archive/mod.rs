//! Run archives (docs/model.md section 12, "Run archives"): a folder of runs kept as one
//! xz-compressed tarball and a manifest of hashes ([`manifest`]), the way result
//! sets are published beside code. `pack` writes both; `unpack` gives the files back and checks
//! every one against the manifest; `verify` checks a folder (an extracted archive, or a rerun
//! made with any later build) against the manifest without the archive.
//!
//! The tarball is reproducible (entries sorted by path, no times, owners or modes of the
//! machine) and holds each distinct file once: a file whose bytes equal an earlier file's is
//! a tar hard link to it, which `unpack` turns into a copy.

pub mod manifest;

use crate::error::{io_err, Error, Result};
use crate::records::archived::{is_archived_file, RUN_FILES};
use crate::records::run_record::spec_of;
use crate::records::run_settings::{differences, Aside};
use manifest::{results_digest, sha256_hex, Entry, Equal, Manifest};
use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The run files under `folder`, as sorted `/`-separated relative paths. A symlink or
/// anything but a file or a folder on the way is refused: an archive holds what is there.
pub(crate) fn run_files(folder: &Path) -> Result<Vec<String>> {
    fn walk(dir: &Path, rel: &str, out: &mut Vec<String>) -> Result<()> {
        let mut names: Vec<_> = std::fs::read_dir(dir)
            .map_err(|e| io_err(dir, e))?
            .collect::<std::io::Result<Vec<_>>>()
            .map_err(|e| io_err(dir, e))?;
        names.sort_by_key(|e| e.file_name());
        for e in names {
            let name = e.file_name().to_string_lossy().into_owned();
            let path = if rel.is_empty() {
                name.clone()
            } else {
                format!("{rel}/{name}")
            };
            let kind = e.file_type().map_err(|err| io_err(&e.path(), err))?;
            // a symlinked folder would be left out silently (its files are not walked)
            if kind.is_symlink() && e.path().is_dir() {
                return Err(Error::Input(format!(
                    "{}: a symlink to a folder; archive the folder itself (copy it in place of the link)",
                    e.path().display()
                )));
            }
            if kind.is_dir() {
                walk(&e.path(), &path, out)?;
            } else if is_archived_file(&path) {
                if !kind.is_file() {
                    return Err(Error::Input(format!(
                        "{}: a run file that is not a regular file (a symlink?); archive the file itself",
                        e.path().display()
                    )));
                }
                out.push(path);
            }
        }
        Ok(())
    }
    if !folder.is_dir() {
        return Err(Error::Input(format!(
            "{}: no such folder of runs",
            folder.display()
        )));
    }
    let mut out = Vec::new();
    walk(folder, "", &mut out)?;
    out.sort();
    Ok(out)
}

/// Where `name` (a manifest's `folder` or `archive`) lies: relative to the manifest's folder.
fn beside(manifest: &Path, name: &str) -> PathBuf {
    manifest.parent().unwrap_or(Path::new(".")).join(name)
}

/// What `pack` did.
pub struct Packed {
    pub files: usize,
    pub distinct: usize,
    pub archive_bytes: u64,
}

/// A study recorded as equal to another manifest's is checked against it, file by file, and
/// left out of `files` (it is not stored again).
fn leave_out_equal_studies(
    folder: &Path,
    manifest: &Path,
    equal: &[Equal],
    files: &mut Vec<String>,
) -> Result<()> {
    for e in equal {
        let other = Manifest::read(&beside(manifest, &e.manifest))?;
        let theirs: HashMap<String, &Entry> = selected(&other, Some(e))
            .into_iter()
            .map(|(x, p)| (p, x))
            .collect();
        if theirs.is_empty() {
            return Err(Error::Input(format!(
                "--equal {}: {} lists no files under {}/",
                e.prefix, e.manifest, e.other_prefix
            )));
        }
        for path in files
            .iter()
            .filter(|p| p.starts_with(&format!("{}/", e.prefix)))
        {
            let full = folder.join(path);
            let bytes = std::fs::read(&full).map_err(|err| io_err(&full, err))?;
            if theirs
                .get(path)
                .is_none_or(|x| x.bytes != sha256_hex(&bytes))
            {
                return Err(Error::Input(format!(
                    "{}: not the file {} lists as {}/{}; the study is not equal",
                    full.display(),
                    e.manifest,
                    e.other_prefix,
                    &path[e.prefix.len() + 1..]
                )));
            }
        }
        files.retain(|p| !p.starts_with(&format!("{}/", e.prefix)));
    }
    Ok(())
}

/// Archive the run files of `folder` into `archive` and list them in `manifest`. Both are
/// written atomically; the folder is only read.
pub fn pack(folder: &Path, archive: &Path, manifest: &Path, equal: &[Equal]) -> Result<Packed> {
    if !folder.is_dir() {
        return Err(Error::Input(format!(
            "{}: no such folder of runs",
            folder.display()
        )));
    }
    // no study may be writing the folder while it is read (a study holds it shared)
    let _hold = crate::files::FolderLock::take_for_reading(folder, "archive pack")?;
    let mut files = run_files(folder)?;
    refuse_unfinished(folder, &files)?;
    leave_out_equal_studies(folder, manifest, equal, &mut files)?;
    if files
        .iter()
        .all(|f| !crate::records::archived::is_run_file(f))
    {
        return Err(Error::Input(format!(
            "{}: no run files (run.json, peak.json, final_best.json, generations.csv in seed<k> folders)",
            folder.display()
        )));
    }
    let mut tar = tar::Builder::new(Vec::new());
    let mut first_of: HashMap<String, String> = HashMap::new();
    let mut entries = Vec::with_capacity(files.len());
    for path in &files {
        let full = folder.join(path);
        let bytes = std::fs::read(&full).map_err(|e| io_err(&full, e))?;
        let digest = sha256_hex(&bytes);
        let results = results_digest(path, &bytes)
            .map_err(|e| Error::Input(format!("{}: {e}", folder.display())))?;
        let mut h = tar::Header::new_gnu();
        h.set_mode(0o644);
        h.set_mtime(0);
        h.set_uid(0);
        h.set_gid(0);
        match first_of.get(&digest) {
            Some(first) => {
                h.set_entry_type(tar::EntryType::Link);
                h.set_size(0);
                tar.append_link(&mut h, path, first)
            }
            None => {
                h.set_entry_type(tar::EntryType::Regular);
                h.set_size(bytes.len() as u64);
                first_of.insert(digest.clone(), path.clone());
                tar.append_data(&mut h, path, bytes.as_slice())
            }
        }
        .map_err(|e| io_err(archive, e))?;
        entries.push(Entry {
            bytes: digest,
            results,
            path: path.clone(),
        });
    }
    let data = tar
        .into_inner()
        .and_then(|t| {
            // xz at its strongest preset (64 MiB dictionary): the runs of a sweep repeat
            // each other's genes far apart, which gzip's 32 KiB window cannot see
            use std::io::Write;
            let mut xz =
                lzma_rust2::XzWriter::new(Vec::new(), lzma_rust2::XzOptions::with_preset(9))?;
            xz.write_all(&t)?;
            xz.finish()
        })
        .map_err(|e| io_err(archive, e))?;
    let rel = |p: &Path, what: &str| -> Result<String> {
        let dir = manifest
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let (dir, p) = (std::path::absolute(dir), std::path::absolute(p));
        let (Ok(dir), Ok(p)) = (dir, p) else {
            return Err(Error::Input(format!("{what}: cannot resolve its path")));
        };
        p.strip_prefix(&dir)
            .map(|r| r.to_string_lossy().replace('\\', "/"))
            .map_err(|_| {
                Error::Input(format!(
                    "{}: the {what} must lie in the manifest's folder or below it ({})",
                    p.display(),
                    dir.display()
                ))
            })
    };
    let m = Manifest {
        folder: rel(folder, "folder of runs")?,
        archive: rel(archive, "archive")?,
        archive_sha256: sha256_hex(&data),
        entries,
        equal: equal.to_vec(),
    };
    crate::files::write_atomic(archive, &data)?;
    crate::files::write_atomic(manifest, m.to_text().as_bytes())?;
    Ok(Packed {
        files: files.len(),
        distinct: first_of.len(),
        archive_bytes: data.len() as u64,
    })
}

/// What `unpack` did.
pub struct Unpacked {
    pub folder: PathBuf,
    pub written: usize,
    pub already: usize,
}

/// Extract the archive a manifest names into `to` (default: the manifest's folder of runs),
/// checking the archive's hash and every file's against the manifest, then each study it
/// records as equal to another manifest's from that manifest's archive. A file already
/// there with the manifest's bytes is kept; one with other bytes is refused, never
/// overwritten.
pub fn unpack(manifest_path: &Path, to: Option<&Path>) -> Result<Unpacked> {
    let m = Manifest::read(manifest_path)?;
    let folder = to.map_or_else(|| beside(manifest_path, &m.folder), Path::to_path_buf);
    // every study's files are checked against what is there before anything is written
    let mut sources = vec![(manifest_path.to_path_buf(), m.clone(), None)];
    for e in &m.equal {
        let other_path = beside(manifest_path, &e.manifest);
        let other = Manifest::read(&other_path)?;
        sources.push((other_path, other, Some(e)));
    }
    let mut already = 0;
    for (_, m, equal) in &sources {
        for (entry, path) in selected(m, *equal) {
            refuse_symlink_below(&folder, &path)?;
            already += check_present(&folder.join(&path), &entry.bytes)? as usize;
        }
    }
    // every archive read and its hash checked before anything is written
    let data: Vec<Vec<u8>> = sources
        .iter()
        .map(|(path, m, _)| read_archive(path, m))
        .collect::<Result<_>>()?;
    // all or nothing: every file is extracted and checked into a staging folder first, and
    // moved into place only when every archive has checked out
    crate::files::create_dir(&folder)?;
    remove_stale_staging(&folder);
    let staging = folder.join(format!(".unpacking{}", std::process::id()));
    if std::fs::symlink_metadata(&staging).is_ok() {
        std::fs::remove_dir_all(&staging).map_err(|e| io_err(&staging, e))?;
    }
    crate::files::create_dir(&staging)?;
    let staged = (|| -> Result<Vec<String>> {
        let mut staged = Vec::new();
        for ((path, m, equal), data) in sources.iter().zip(&data) {
            staged.extend(extract(path, m, data, &folder, &staging, |p| {
                mapped(p, *equal)
            })?);
        }
        Ok(staged)
    })();
    let moved = staged.and_then(|staged| {
        for rel in &staged {
            let to = folder.join(rel);
            if let Some(parent) = to.parent() {
                crate::files::create_dir(parent)?;
            }
            std::fs::rename(staging.join(rel), &to).map_err(|e| io_err(&to, e))?;
        }
        Ok(staged.len())
    });
    let _ = std::fs::remove_dir_all(&staging);
    Ok(Unpacked {
        folder,
        written: moved?,
        already,
    })
}

/// The staging folders of killed unpacks (`.unpacking<pid>` whose process is gone, where the
/// system says so): nothing of them was moved into place.
fn remove_stale_staging(folder: &Path) {
    let Ok(entries) = std::fs::read_dir(folder) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(pid) = name.strip_prefix(".unpacking") else {
            continue;
        };
        let gone = Path::new("/proc").is_dir() && !Path::new("/proc").join(pid).exists();
        if pid.bytes().all(|b| b.is_ascii_digit()) && gone {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

/// A file to write at `rel` under `folder` must not pass through a symlink below it (a
/// planted `6R -> elsewhere` would put the files outside the folder asked for).
fn refuse_symlink_below(folder: &Path, rel: &str) -> Result<()> {
    let mut p = folder.to_path_buf();
    for c in rel.split('/') {
        p.push(c);
        if std::fs::symlink_metadata(&p).is_ok_and(|m| m.file_type().is_symlink()) {
            return Err(Error::Input(format!(
                "{}: a symlink inside the folder to unpack into; nothing was written (unpack into a folder without symlinks)",
                p.display()
            )));
        }
    }
    Ok(())
}

/// The archive `m` names beside `manifest_path`, read and its hash checked.
fn read_archive(manifest_path: &Path, m: &Manifest) -> Result<Vec<u8>> {
    let archive = beside(manifest_path, &m.archive);
    let data = std::fs::read(&archive).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => Error::Input(format!(
            "{}: the archive {} names is not there",
            archive.display(),
            manifest_path.display()
        )),
        _ => io_err(&archive, e),
    })?;
    if sha256_hex(&data) != m.archive_sha256 {
        return Err(Error::Input(format!(
            "{}: its SHA-256 is not the one {} records; the archive is damaged or another one; nothing was written",
            archive.display(),
            manifest_path.display()
        )));
    }
    Ok(data)
}

/// Every run folder among `files` must hold all four result files: a run a study is still
/// writing, or one a killed study left, is refused by name, never packed in part.
fn refuse_unfinished(folder: &Path, files: &[String]) -> Result<()> {
    let mut runs: std::collections::BTreeMap<&str, usize> = std::collections::BTreeMap::new();
    // (the sweep file at the top is no run's)
    for f in files.iter().filter(|f| f.contains('/')) {
        let run = f.rsplit_once('/').map_or("", |(d, _)| d);
        *runs.entry(run).or_default() += 1;
    }
    let unfinished: Vec<String> = runs
        .iter()
        .filter(|(_, n)| **n < RUN_FILES.len())
        .map(|(run, _)| {
            let missing: Vec<&str> = RUN_FILES
                .iter()
                .copied()
                .filter(|f| !folder.join(run).join(f).is_file())
                .collect();
            format!("{run} (no {})", missing.join(", "))
        })
        .collect();
    if unfinished.is_empty() {
        return Ok(());
    }
    Err(Error::Input(format!(
        "{}: {} unfinished run(s): {}; finish them (`gaswalk study` again) or move them out before packing; nothing was written",
        folder.display(),
        unfinished.len(),
        unfinished.join(", ")
    )))
}

/// The path under this folder of a path under the manifest's: the same, or for a study
/// recorded as equal, its files under `other prefix/` moved to `prefix/` (the rest: None).
fn mapped(path: &str, equal: Option<&Equal>) -> Option<String> {
    match equal {
        None => Some(path.to_string()),
        Some(e) => path
            .strip_prefix(&format!("{}/", e.other_prefix))
            .map(|rest| format!("{}/{rest}", e.prefix)),
    }
}

/// A manifest's entries that land in this folder, with the paths they land at.
fn selected<'a>(m: &'a Manifest, equal: Option<&Equal>) -> Vec<(&'a Entry, String)> {
    m.entries
        .iter()
        .filter_map(|e| mapped(&e.path, equal).map(|p| (e, p)))
        .collect()
}

/// Is a file with these bytes already at `p` (true), or nothing (false)? Other bytes, or
/// something that is not a file, refuse the unpack before it writes.
fn check_present(p: &Path, bytes_sha256: &str) -> Result<bool> {
    match std::fs::symlink_metadata(p) {
        Err(_) => Ok(false),
        Ok(md) if md.file_type().is_file() => {
            let bytes = std::fs::read(p).map_err(|err| io_err(p, err))?;
            if sha256_hex(&bytes) != bytes_sha256 {
                return Err(Error::Input(format!(
                    "{}: already there with other bytes than the manifest's; nothing was written (move it away to unpack here)",
                    p.display()
                )));
            }
            Ok(true)
        }
        Ok(_) => Err(Error::Input(format!(
            "{}: there already as something other than a file; nothing was written",
            p.display()
        ))),
    }
}

/// Extract the files of `m`'s archive (its bytes `data`, already checked) that `map` places
/// in `folder` and that are not there yet, each checked against `m`, into `staging`; returns
/// their paths under the folder.
fn extract(
    manifest_path: &Path,
    m: &Manifest,
    data: &[u8],
    folder: &Path,
    staging: &Path,
    map: impl Fn(&str) -> Option<String>,
) -> Result<Vec<String>> {
    let archive = beside(manifest_path, &m.archive);
    // a cut or damaged stream is bad input naming the archive, not an I/O failure
    let stream_err = |e: std::io::Error| {
        Error::Input(format!(
            "{}: the xz stream is cut or damaged ({e}); nothing was written",
            archive.display()
        ))
    };
    let want: HashMap<&str, &Entry> = m.entries.iter().map(|e| (e.path.as_str(), e)).collect();
    let mut tar = tar::Archive::new(lzma_rust2::XzReader::new(data, false));
    // archive path -> its bytes when this folder does not take it (a later link may need
    // them), else None (read back from where it was written)
    let mut done: HashMap<String, Option<Vec<u8>>> = HashMap::new();
    let mut written = Vec::new();
    for entry in tar.entries().map_err(stream_err)? {
        let mut entry = entry.map_err(stream_err)?;
        let path = entry
            .path()
            .map_err(stream_err)?
            .to_string_lossy()
            .into_owned();
        let Some(e) = want.get(path.as_str()) else {
            return Err(Error::Input(format!(
                "{}: holds {path}, which {} does not list",
                archive.display(),
                manifest_path.display()
            )));
        };
        let bytes = match entry.header().entry_type() {
            tar::EntryType::Regular => {
                let mut b = Vec::new();
                entry.read_to_end(&mut b).map_err(stream_err)?;
                b
            }
            tar::EntryType::Link => {
                let target = entry
                    .link_name()
                    .map_err(stream_err)?
                    .map(|t| t.to_string_lossy().into_owned())
                    .filter(|t| done.contains_key(t))
                    .ok_or_else(|| {
                        Error::Input(format!(
                            "{}: {path} links to no earlier file",
                            archive.display()
                        ))
                    })?;
                match (&done[&target], map(&target)) {
                    (Some(b), _) => b.clone(),
                    (None, Some(p)) => {
                        // staged by this unpack, or there already
                        let staged = staging.join(&p);
                        let from = if staged.is_file() {
                            staged
                        } else {
                            folder.join(p)
                        };
                        std::fs::read(&from).map_err(|err| io_err(&from, err))?
                    }
                    (None, None) => unreachable!("a file not taken keeps its bytes"),
                }
            }
            other => {
                return Err(Error::Input(format!(
                    "{}: {path} is a {other:?} entry",
                    archive.display()
                )))
            }
        };
        if sha256_hex(&bytes) != e.bytes {
            return Err(Error::Input(format!(
                "{}: {path} does not have the bytes {} records",
                archive.display(),
                manifest_path.display()
            )));
        }
        match map(&path) {
            Some(p) => {
                if !folder.join(&p).is_file() && !staging.join(&p).is_file() {
                    let out = staging.join(&p);
                    if let Some(parent) = out.parent() {
                        crate::files::create_dir(parent)?;
                    }
                    crate::files::write_atomic(&out, &bytes)?;
                    written.push(p);
                }
                done.insert(path, None);
            }
            // a file this folder does not take is kept at hand, for the links to it
            None => {
                done.insert(path, Some(bytes));
            }
        }
    }
    if let Some(missing) = m.entries.iter().find(|e| !done.contains_key(&e.path)) {
        return Err(Error::Input(format!(
            "{}: lacks {}, which {} lists",
            archive.display(),
            missing.path,
            manifest_path.display()
        )));
    }
    Ok(written)
}

/// How the files of a folder compare with a manifest.
#[derive(Default, Debug)]
pub struct Verified {
    /// The manifest's bytes.
    pub identical: usize,
    /// Other bytes, the same results (a rerun by another build or record format).
    pub same_results: usize,
    /// Other results: the paths.
    pub differ: Vec<String>,
    /// Listed in the manifest, not in the folder.
    pub missing: Vec<String>,
    /// Run files in the folder that the manifest does not list.
    pub extra: Vec<String>,
}

/// Why a champion record's embedded settings are not its run's (the run.json beside it),
/// if they are not: a record edited so, or moved beside another run, replays otherwise.
/// Compared as typed settings (`records::run_settings`).
fn settings_not_its_runs(record: &Path, bytes: &[u8]) -> Option<String> {
    let j: serde_json::Value = serde_json::from_slice(bytes).ok()?;
    let settings = j.get("settings")?;
    let run_json = record.with_file_name("run.json");
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&run_json).ok()?).ok()?;
    let typed = |j: &serde_json::Value, what: &str| spec_of(j, what).map_err(|e| e.to_string());
    let diff = match (typed(settings, "its settings"), typed(&run, "its run.json")) {
        (Ok(a), Ok(b)) => differences(&a, &b, Aside::Nothing, ("record", "run.json")),
        (Err(e), _) | (_, Err(e)) => vec![e],
    };
    (!diff.is_empty()).then(|| {
        format!(
            "its settings differ from its run.json's: {}",
            diff.join("; ")
        )
    })
}

/// Compare the run files under `folder` with the manifest, file by file (a study it records
/// as equal to another manifest's, with that manifest's entries).
pub fn verify(manifest_path: &Path, folder: &Path) -> Result<Verified> {
    let m = Manifest::read(manifest_path)?;
    let files = run_files(folder)?;
    let mut listed: HashMap<String, Entry> = m
        .entries
        .iter()
        .map(|e| (e.path.clone(), e.clone()))
        .collect();
    for e in &m.equal {
        let other = Manifest::read(&beside(manifest_path, &e.manifest))?;
        for (x, p) in selected(&other, Some(e)) {
            listed.insert(p, x.clone());
        }
    }
    let mut v = Verified::default();
    for path in &files {
        let Some(e) = listed.get(path.as_str()) else {
            v.extra.push(path.clone());
            continue;
        };
        let full = folder.join(path);
        let bytes = std::fs::read(&full).map_err(|err| io_err(&full, err))?;
        if sha256_hex(&bytes) == e.bytes {
            v.identical += 1;
        } else if results_digest(path, &bytes).is_ok_and(|r| r == e.results) {
            // the results digest leaves out a champion record's embedded settings (a record
            // of format 1 has none): they must still be its run's, or it no longer replays
            match settings_not_its_runs(&full, &bytes) {
                Some(why) => v.differ.push(format!("{path} ({why})")),
                None => v.same_results += 1,
            }
        } else {
            v.differ.push(path.clone());
        }
    }
    let here: std::collections::HashSet<&str> = files.iter().map(String::as_str).collect();
    v.missing = listed
        .keys()
        .filter(|p| !here.contains(p.as_str()))
        .cloned()
        .collect();
    v.missing.sort();
    Ok(v)
}
