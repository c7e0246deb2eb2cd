//! Atomic file writes: results are written to a temporary file in the same folder and renamed
//! into place, so an interrupted run never leaves a half-written result.

use crate::error::{io_err, Error, Result};
use std::io::Write;
use std::path::Path;

/// `std::fs::rename`, the one step that makes every write of gaswalk take effect. For the
/// misuse tests (tests/misuse.rs) the environment variable `GASWALK_ABORT_AT_RENAME=N`
/// makes the process abort, as a kill would, just before its N-th rename (1-based); unset,
/// it costs one atomic increment.
pub fn rename(from: &Path, to: &Path) -> std::io::Result<()> {
    use std::sync::atomic::{AtomicU64, Ordering};
    use std::sync::OnceLock;
    static ABORT_AT: OnceLock<Option<u64>> = OnceLock::new();
    static RENAMES: AtomicU64 = AtomicU64::new(0);
    let at = ABORT_AT.get_or_init(crate::environment::abort_at_rename);
    if let Some(n) = at {
        if RENAMES.fetch_add(1, Ordering::SeqCst) + 1 == *n {
            std::process::abort();
        }
    }
    std::fs::rename(from, to)
}

pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    if path.is_dir() {
        return Err(Error::Input(format!(
            "{}: is a folder; give a file path",
            path.display()
        )));
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| path_err(dir, e))?;
    let name = path
        .file_name()
        .ok_or_else(|| Error::Run(format!("{}: not a file path", path.display())))?;
    remove_stale_temporaries(dir, &name.to_string_lossy());
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let written = (|| {
        // a leftover of an earlier process with this pid (dead: ours is the live one) goes;
        // then the temporary is created exclusively, never opened through a planted link
        let _ = std::fs::remove_file(&tmp);
        let mut o = std::fs::OpenOptions::new();
        o.write(true).create_new(true);
        no_follow(&mut o);
        let mut f = o.open(&tmp).map_err(|e| path_err(dir, e))?;
        // a failure here (a full disk) names the file meant, not its temporary (removed below)
        f.write_all(bytes).map_err(|e| io_err(path, e))?;
        f.sync_all().map_err(|e| io_err(path, e))?;
        drop(f);
        rename(&tmp, path).map_err(|e| io_err(path, e))
    })();
    if written.is_err() {
        // no temporary file outlives a failed write
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// Create a folder the user asked for: a path that cannot be one (under a regular file, no
/// permission) is an input error (exit 2) saying so; other failures stay run errors.
pub fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| path_err(dir, e))
}

fn dangling_err(link: &Path) -> Error {
    Error::Input(format!(
        "{}: a symlink to nothing (its target is gone); remove it or point it at a folder",
        link.display()
    ))
}

/// Whether files can be made in `dir` (a run folder a command is about to change): a
/// probe file is made exclusively and removed again. Checked for every folder before the
/// first is changed, so that one read-only folder refuses the command while none is touched.
pub(crate) fn check_writable(dir: &Path) -> Result<()> {
    let probe = dir.join(format!(".write-probe.tmp{}", std::process::id()));
    let mut o = std::fs::OpenOptions::new();
    o.write(true).create_new(true);
    no_follow(&mut o);
    match o.open(&probe) {
        Ok(_) => std::fs::remove_file(&probe).map_err(|e| io_err(&probe, e)),
        Err(e) => Err(Error::Input(format!(
            "{}: cannot write there ({e}); nothing was changed in any folder: make it writable, or use another --out",
            dir.display()
        ))),
    }
}

/// The first component of `path` that is a symlink to nothing (a dangling link), where a
/// folder is to be made: creating through it fails with a bare "File exists".
fn dangling_link_on(path: &Path) -> Option<&Path> {
    path.ancestors().find(|p| {
        std::fs::symlink_metadata(p).is_ok_and(|m| m.file_type().is_symlink()) && !p.exists()
    })
}

/// A path the user gave that cannot be written (a file where a folder is wanted, no
/// permission): an input error (exit 2) saying what was expected; other I/O failures while
/// running (a full disk) stay run errors.
fn path_err(dir: &Path, e: std::io::Error) -> Error {
    use std::io::ErrorKind::*;
    if let Some(link) = dangling_link_on(dir) {
        return dangling_err(link);
    }
    match e.kind() {
        // NotFound: a folder that cannot be made where it was asked (/proc/x, a vanished mount)
        PermissionDenied | NotADirectory | AlreadyExists | ReadOnlyFilesystem | NotFound => {
            Error::Input(format!(
                "{}: cannot write there ({e}); give a path to a writable folder",
                dir.display()
            ))
        }
        _ => io_err(dir, e),
    }
}

/// Remove the temporary files of `name` (`.<name>.tmp<pid>`, or `.<name>.tmp<pid>.png` for
/// a figure) that a killed writer left in `dir`: only those whose process is gone (no
/// `/proc/<pid>`), so a live writer of the same file keeps its own. Where `/proc` does not
/// exist nothing is removed.
pub(crate) fn remove_stale_temporaries(dir: &Path, name: &str) {
    let prefix = format!(".{name}.tmp");
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let file = e.file_name();
        let Some(pid) = file
            .to_str()
            .and_then(|f| f.strip_prefix(&prefix))
            .map(|rest| rest.strip_suffix(".png").unwrap_or(rest))
        else {
            continue;
        };
        if pid.parse::<u32>().is_ok() && !Path::new("/proc").join(pid).exists() {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// The topmost folder on `path` that does not exist yet (the first one `create_dir_all`
/// would make), if any.
pub fn first_missing(path: &Path) -> Option<std::path::PathBuf> {
    let mut missing = None;
    for a in path.ancestors().filter(|a| !a.as_os_str().is_empty()) {
        if a.exists() {
            break;
        }
        missing = Some(a.to_path_buf());
    }
    missing
}

/// Undo the folders a refused command made, while it still holds `leaf`'s lock: `leaf`
/// if it holds nothing but its `.lock`, then every folder above it up to `top` that is
/// empty. A folder holding anything else is left as it is.
pub fn remove_made_folders(leaf: &Path, top: &Path) {
    let only_lock = std::fs::read_dir(leaf)
        .map(|entries| entries.flatten().all(|e| e.file_name() == ".lock"))
        .unwrap_or(false);
    if !only_lock {
        return;
    }
    let _ = std::fs::remove_file(leaf.join(".lock"));
    for a in leaf.ancestors() {
        if std::fs::remove_dir(a).is_err() || a == top {
            break;
        }
    }
}

/// Is this a temporary file of [`write_atomic`] (`.<name>.tmp<pid>`)?
pub(crate) fn is_temporary(name: &str) -> bool {
    name.starts_with('.') && name.contains(".tmp")
}

/// Remove the temporary files a killed writer left in `dir` (call only where this command
/// is the folder's one writer).
pub fn remove_temporaries(dir: &Path) {
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            if is_temporary(&e.file_name().to_string_lossy()) {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
}

/// A lock file opened for reading and writing, made if missing, never truncated (its text
/// names the holder). It is opened without following a symlink (`O_NOFOLLOW`), and anything
/// but a regular file where a lock belongs (a symlink, a folder, a FIFO, a device) is
/// refused naming it: a lock file planted in a shared results folder can never redirect
/// gaswalk's writes into another file (ARCHITECTURE.md, "File safety").
fn open_lock_file(path: &Path) -> std::io::Result<std::fs::File> {
    refuse_non_regular(path)?;
    let mut o = std::fs::OpenOptions::new();
    o.read(true).write(true).create(true).truncate(false);
    no_follow(&mut o);
    let f = o.open(path)?;
    let md = f.metadata()?;
    if !md.is_file() {
        return Err(not_regular(path));
    }
    // a hard link to another file (ln precious.txt run/.lock) would have that file
    // truncated to the holder's PID: a lock gaswalk made has one name
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if md.nlink() > 1 {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!(
                    "{} has {} names (a hard link to another file where gaswalk keeps its lock); remove it",
                    path.display(),
                    md.nlink()
                ),
            ));
        }
    }
    Ok(f)
}

/// Open without following a final symlink, where the platform can.
fn no_follow(o: &mut std::fs::OpenOptions) {
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        o.custom_flags(libc::O_NOFOLLOW);
    }
    #[cfg(not(unix))]
    let _ = o;
}

fn not_regular(path: &Path) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        format!(
            "{} is not a regular file (a symlink or another kind of file where gaswalk keeps its own file); remove it",
            path.display()
        ),
    )
}

/// An error if `path` exists and is anything but a regular file (checked without
/// following a symlink).
fn refuse_non_regular(path: &Path) -> std::io::Result<()> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if !m.file_type().is_file() => Err(not_regular(path)),
        _ => Ok(()),
    }
}

/// A path gaswalk writes into a results folder (a result, a mark, a lock) that is there
/// already as anything but a regular file: an input error (exit 2) naming it.
pub(crate) fn check_own_file(path: &Path) -> Result<()> {
    refuse_non_regular(path).map_err(|e| Error::Input(e.to_string()))
}

/// A folder gaswalk makes inside a results folder (`.replaced/`) that is there already as
/// anything but a real folder (a file, a symlink to elsewhere): an input error naming it.
pub(crate) fn check_own_folder(path: &Path) -> Result<()> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if !m.file_type().is_dir() => Err(Error::Input(format!(
            "{} is not a folder (a file or a symlink where gaswalk keeps its own folder); remove it",
            path.display()
        ))),
        _ => Ok(()),
    }
}

/// An OS file lock on a folder (`<folder>/.lock`), held until dropped; the kernel releases
/// it when the process ends, so a lock left by a killed process is taken over at once.
pub struct FolderLock {
    _file: std::fs::File,
}

impl FolderLock {
    /// The sweep folder's claim: an exclusive lock on `<folder>/.claim.lock`, waited for
    /// (it is held only while a sweep compares and writes its `sweep.toml`), so that two
    /// sweeps starting at once on one folder check and write that file one after the other.
    pub fn wait_for_claim(folder: &Path) -> Result<FolderLock> {
        let path = folder.join(".claim.lock");
        let file = open_lock_file(&path).map_err(|e| lock_err(&path, e))?;
        file.lock().map_err(|e| io_err(&path, e))?;
        Ok(FolderLock { _file: file })
    }

    /// Exclusive (`shared = false`: one writer of a run folder, or a report) or shared (a
    /// study's hold on its results folder, which other studies may share). A lock held by
    /// another process is an input error naming the folder and that process.
    pub fn take(folder: &Path, shared: bool, what: &str) -> Result<FolderLock> {
        std::fs::create_dir_all(folder).map_err(|e| match dangling_link_on(folder) {
            Some(link) => dangling_err(link),
            None => Error::Input(format!(
                "{}: cannot create the folder ({e}); give a writable folder path",
                folder.display()
            )),
        })?;
        let path = folder.join(".lock");
        let file = open_lock_file(&path).map_err(|e| lock_err(&path, e))?;
        let got = if shared {
            file.try_lock_shared()
        } else {
            file.try_lock()
        };
        match got {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                let holder = std::fs::read_to_string(&path).unwrap_or_default();
                let holder = holder.trim();
                return Err(Error::Input(format!(
                    "{}: in use by {} ({what} refused); wait for it to finish, or use another folder",
                    folder.display(),
                    if holder.is_empty() {
                        "another gaswalk process".to_string()
                    } else {
                        format!("gaswalk process {holder}")
                    }
                )));
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(io_err(&path, e)),
        }
        if !shared {
            // who holds it, for the message of the next one (advisory only)
            let _ = file.set_len(0);
            let _ = (&file).write_all(format!("{}\n", std::process::id()).as_bytes());
        }
        Ok(FolderLock { _file: file })
    }

    /// A reader's hold on a folder (a report on a results folder): exclusive, as
    /// [`FolderLock::take`], but a folder this process cannot write (a read-only mount, no
    /// permission) is read without creating anything in it: its `.lock`, if there is one, is
    /// locked through a read-only handle (a writer holding it is refused as before); without
    /// one no gaswalk process can be writing there, so there is nothing to hold.
    pub fn take_for_reading(folder: &Path, what: &str) -> Result<Option<FolderLock>> {
        use std::io::ErrorKind::{PermissionDenied, ReadOnlyFilesystem};
        if !folder.is_dir() {
            return Err(Error::Input(format!(
                "{}: no such folder",
                folder.display()
            )));
        }
        let path = folder.join(".lock");
        let writable = open_lock_file(&path);
        match writable {
            Ok(f) => drop(f),
            Err(e) if e.kind() == std::io::ErrorKind::InvalidInput || is_symlink_loop(&e) => {
                return Err(lock_err(&path, e))
            }
            Err(e) if matches!(e.kind(), PermissionDenied | ReadOnlyFilesystem) => {
                if !path.exists() {
                    return Ok(None);
                }
                let mut o = std::fs::OpenOptions::new();
                o.read(true);
                no_follow(&mut o);
                let file = o.open(&path).map_err(|e| lock_err(&path, e))?;
                return match file.try_lock() {
                    Ok(()) => Ok(Some(FolderLock { _file: file })),
                    Err(std::fs::TryLockError::WouldBlock) => Err(Error::Input(format!(
                        "{}: in use by another gaswalk process ({what} refused); wait for it to finish",
                        folder.display()
                    ))),
                    Err(std::fs::TryLockError::Error(e)) => Err(io_err(&path, e)),
                };
            }
            Err(_) => {}
        }
        FolderLock::take(folder, false, what).map(Some)
    }
}

/// `O_NOFOLLOW` on a symlink fails with ELOOP.
fn is_symlink_loop(e: &std::io::Error) -> bool {
    #[cfg(unix)]
    {
        e.raw_os_error() == Some(libc::ELOOP)
    }
    #[cfg(not(unix))]
    {
        let _ = e;
        false
    }
}

/// A lock file that cannot be opened: an input error (exit 2) naming it.
fn lock_err(path: &Path, e: std::io::Error) -> Error {
    if is_symlink_loop(&e) || e.kind() == std::io::ErrorKind::InvalidInput {
        Error::Input(format!(
            "{}: a symlink, another kind of file or a hard link to another file where gaswalk keeps its lock file; refused (remove it, and check who made it)",
            path.display()
        ))
    } else {
        Error::Input(format!(
            "{}: cannot open this lock file ({e}); give a writable folder",
            path.display()
        ))
    }
}

/// Refuse an output path that is one of the command's inputs (the same file by any
/// spelling or link), before anything is written.
pub fn refuse_overwriting_input(out: &Path, inputs: &[&Path]) -> Result<()> {
    let same = |a: &Path, b: &Path| match (std::fs::metadata(a), std::fs::metadata(b)) {
        #[cfg(unix)]
        (Ok(x), Ok(y)) => {
            use std::os::unix::fs::MetadataExt;
            x.dev() == y.dev() && x.ino() == y.ino()
        }
        #[cfg(not(unix))]
        (Ok(_), Ok(_)) => a.canonicalize().ok() == b.canonicalize().ok(),
        _ => false,
    };
    match inputs.iter().find(|i| same(out, i)) {
        Some(i) => Err(Error::Input(format!(
            "--out {}: is the input {}; give another output path",
            out.display(),
            i.display()
        ))),
        None => Ok(()),
    }
}

pub fn read_to_string(path: &Path) -> Result<String> {
    std::fs::read_to_string(path)
        .map_err(|e| Error::Input(format!("cannot read {}: {e}", path.display())))
}

/// A CSV file built record by record with the csv crate (quoting where a field needs it),
/// written atomically.
pub struct CsvFile(csv::Writer<Vec<u8>>);

impl CsvFile {
    pub fn new(header: &[&str]) -> CsvFile {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(header).expect("writing to memory");
        CsvFile(w)
    }
    /// One record; every field as a person reads it (numbers in Rust's shortest form).
    pub fn row<I, S>(&mut self, fields: I)
    where
        I: IntoIterator<Item = S>,
        S: AsRef<[u8]>,
    {
        self.0.write_record(fields).expect("writing to memory");
    }
    /// The table as CSV text.
    pub fn into_bytes(self) -> Vec<u8> {
        self.0.into_inner().expect("writing to memory")
    }
    pub fn write(self, path: &Path) -> Result<()> {
        write_atomic(path, &self.into_bytes())
    }
}

/// Write text to standard output (a closed pipe is an error naming `<stdout>`).
pub fn print_stdout(text: &str) -> Result<()> {
    std::io::stdout()
        .write_all(text.as_bytes())
        .map_err(|e| io_err(Path::new("<stdout>"), e))
}
