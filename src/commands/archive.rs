//! `archive pack | unpack | verify`: a folder of runs <-> a verified tarball and manifest.

use crate::archive;
use crate::archive::manifest::Equal;
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// `--equal PREFIX=MANIFEST:OTHER` of `archive pack`.
pub fn parse_equal(x: &str) -> Result<Equal> {
    let bad = || {
        Error::Input(format!(
            "--equal {x}: use PREFIX=MANIFEST:OTHER, e.g. default=../calibration/runs.manifest:t80-c20"
        ))
    };
    let (prefix, rest) = x.split_once('=').ok_or_else(bad)?;
    let (manifest, other) = rest.rsplit_once(':').ok_or_else(bad)?;
    let plain = |c: &str| !c.is_empty() && c != "." && c != ".." && !c.contains('/');
    if !plain(prefix) || !plain(other) || manifest.is_empty() {
        return Err(bad());
    }
    Ok(Equal {
        prefix: prefix.into(),
        manifest: manifest.into(),
        other_prefix: other.into(),
    })
}

/// `archive pack`: the archive and manifest default to `<folder>.tar.xz` and
/// `<folder>.manifest`; returns the line to print.
pub fn pack(
    folder: &Path,
    archive_path: Option<PathBuf>,
    manifest: Option<PathBuf>,
    equal: &[String],
) -> Result<String> {
    let with = |ext: &str| {
        let mut name = folder.as_os_str().to_owned();
        name.push(ext);
        PathBuf::from(name)
    };
    let a = archive_path.unwrap_or_else(|| with(".tar.xz"));
    let m = manifest.unwrap_or_else(|| with(".manifest"));
    let equal = equal
        .iter()
        .map(|x| parse_equal(x))
        .collect::<Result<Vec<_>>>()?;
    let p = archive::pack(folder, &a, &m, &equal)?;
    Ok(format!(
        "packed {} run files ({} distinct) into {} ({:.1} MB); manifest {}",
        p.files,
        p.distinct,
        a.display(),
        p.archive_bytes as f64 / 1e6,
        m.display()
    ))
}

/// `archive unpack`; returns the line to print.
pub fn unpack(manifest: &Path, to: Option<&Path>) -> Result<String> {
    let u = archive::unpack(manifest, to)?;
    Ok(format!(
        "{}: {} run files written, {} already there; every file has the bytes {} records",
        u.folder.display(),
        u.written,
        u.already,
        manifest.display()
    ))
}

/// `archive verify`: the lines to print, then Err when a file differs (or, unless
/// `partial`, one is missing).
pub fn verify(manifest: &Path, folder: &Path, partial: bool) -> Result<(Vec<String>, Result<()>)> {
    let v = archive::verify(manifest, folder)?;
    let mut lines = Vec::new();
    let mut show = |what: &str, paths: &[String]| {
        for p in paths.iter().take(20) {
            lines.push(format!("  {what}: {p}"));
        }
        if paths.len() > 20 {
            lines.push(format!("  ... and {} more", paths.len() - 20));
        }
    };
    show("differs", &v.differ);
    show("missing", &v.missing);
    show("not in the manifest", &v.extra);
    lines.push(format!(
        "{}: {} identical, {} with the same results in other bytes, {} differ, {} missing, {} not in the manifest",
        folder.display(),
        v.identical,
        v.same_results,
        v.differ.len(),
        v.missing.len(),
        v.extra.len()
    ));
    let outcome = if !v.differ.is_empty() || (!partial && !v.missing.is_empty()) {
        Err(Error::Run(format!(
            "{} does not match {}{}",
            folder.display(),
            manifest.display(),
            if v.differ.is_empty() {
                " (files missing; --partial checks only those there)"
            } else {
                ""
            }
        )))
    } else {
        Ok(())
    };
    Ok((lines, outcome))
}
