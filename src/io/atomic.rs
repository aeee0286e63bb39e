//! Atomic file writes: the data goes to a temporary file in the target's directory, which is then
//! renamed over the target, so a crash or a full disk never leaves a half-written file behind.
//!
//! Only regular files are replaced. A symlink is followed and its target replaced (the rename happens
//! in the target's directory, the link stays); a FIFO or a character device (`/dev/null`, a terminal)
//! is written in place, since renaming over it would replace the node; anything else is refused.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A write that failed, with the file it was meant for.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", .path.display())]
pub struct WriteError {
    pub path: PathBuf,
    #[source]
    pub source: std::io::Error,
}

/// Symlinks followed before a path is taken as a loop.
const MAX_LINKS: usize = 40;
/// What every temporary file's name carries after the target's name.
const TEMP_MARK: &str = ".wheelflat-";
const TEMP_SUFFIX: &str = ".tmp";
/// Bytes of the target's name kept in a temporary file's name (names are limited to 255 bytes).
const NAME_BYTES: usize = 100;

/// Writes the file at `path` through `fill`, atomically.
pub fn write_atomic(path: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<(), WriteError> {
    let fail = |source| WriteError {
        path: path.to_path_buf(),
        source,
    };
    let target = resolve_links(path).map_err(fail)?;
    match std::fs::metadata(&target) {
        Ok(meta) if meta.is_file() => {}
        Ok(meta) if meta.is_dir() => {
            return Err(fail(std::io::Error::new(
                std::io::ErrorKind::IsADirectory,
                "it is a directory",
            )));
        }
        Ok(meta) if writes_in_place(&meta) => return write_in_place(&target, fill).map_err(fail),
        Ok(_) => {
            return Err(fail(std::io::Error::other(
                "it is not a regular file (a block device or socket); give a file name",
            )));
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(fail(e)),
    }
    replace(&target, fill).map_err(fail)
}

/// `path` with every symlink followed (a dangling link gives the path it points to).
fn resolve_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut current = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&current) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let link = std::fs::read_link(&current)?;
                current = match current.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(current),
        }
    }
    Err(std::io::Error::other(format!(
        "more than {MAX_LINKS} symbolic links in a row (a loop?)"
    )))
}

/// A FIFO or a character device: written as it is, never replaced.
#[cfg(unix)]
fn writes_in_place(meta: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::FileTypeExt;
    meta.file_type().is_fifo() || meta.file_type().is_char_device()
}

#[cfg(not(unix))]
fn writes_in_place(_meta: &std::fs::Metadata) -> bool {
    false
}

fn write_in_place(target: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> std::io::Result<()> {
    let file = std::fs::OpenOptions::new().write(true).open(target)?;
    let mut out = BufWriter::new(file);
    fill(&mut out)?;
    out.flush()
}

/// The temporary files of `target` start with this name (in the target's directory).
fn temp_prefix(target: &Path) -> String {
    let name = target.file_name().map(|n| n.to_string_lossy()).unwrap_or_default();
    let mut end = name.len().min(NAME_BYTES);
    while !name.is_char_boundary(end) {
        end -= 1;
    }
    format!(".{}{TEMP_MARK}", &name[..end])
}

fn replace(target: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> std::io::Result<()> {
    let dir = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let prefix = temp_prefix(target);
    remove_stale_temps(dir, &prefix);
    let mut temp = tempfile::Builder::new()
        .prefix(&prefix)
        .suffix(TEMP_SUFFIX)
        .tempfile_in(dir)?;
    // Held until the file is renamed or removed: a later write sees the file is in use, not stale.
    temp.as_file().lock()?;
    {
        let mut out = BufWriter::new(temp.as_file_mut());
        fill(&mut out)?;
        out.flush()?;
    }
    // Temporary files are created owner-only; give the result the permissions a plain write would:
    // those of the file it replaces, or rw-r--r--.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(target)
            .map(|m| m.permissions().mode() & 0o7777)
            .unwrap_or(0o644);
        temp.as_file().set_permissions(std::fs::Permissions::from_mode(mode))?;
    }
    temp.as_file().sync_all()?;
    temp.persist(target).map_err(|e| e.error)?;
    // The rename itself is durable only once the directory is synced (best effort: not every
    // platform can open a directory).
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// Removes the temporary files of earlier writes to the same target that were killed before their
/// rename: regular files named for this target that no running write holds locked. Best effort.
fn remove_stale_temps(dir: &Path, prefix: &str) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let Some(rest) = name.strip_prefix(prefix) else {
            continue;
        };
        // tempfile's random part: letters and digits only, so `.a.stl.wheelflat-…` never matches
        // the temporaries of `.a` or `a.stl.wheelflat-x`.
        let Some(random) = rest.strip_suffix(TEMP_SUFFIX) else {
            continue;
        };
        if random.is_empty() || !random.chars().all(|c| c.is_ascii_alphanumeric()) {
            continue;
        }
        let path = entry.path();
        let regular = std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_file());
        if !regular {
            continue;
        }
        let Ok(file) = std::fs::OpenOptions::new().write(true).open(&path) else {
            continue;
        };
        if file.try_lock().is_ok() {
            let _ = std::fs::remove_file(&path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_fill_leaves_the_old_file_and_no_temp() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        write_atomic(&path, |w| w.write_all(b"first")).unwrap();
        let err = write_atomic(&path, |w| {
            w.write_all(b"partial")?;
            Err(std::io::Error::other("disk full"))
        })
        .unwrap_err();
        assert!(
            err.to_string().contains("out.txt") && err.to_string().contains("disk full"),
            "{err}"
        );
        assert_eq!(std::fs::read(&path).unwrap(), b"first");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "temporary file left behind"
        );
    }

    #[cfg(unix)]
    #[test]
    fn written_files_are_readable_like_plain_writes() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("plot.svg");
        write_atomic(&path, |w| w.write_all(b"x")).unwrap();
        assert_eq!(std::fs::metadata(&path).unwrap().permissions().mode() & 0o777, 0o644);
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o600)).unwrap();
        write_atomic(&path, |w| w.write_all(b"y")).unwrap();
        assert_eq!(
            std::fs::metadata(&path).unwrap().permissions().mode() & 0o777,
            0o600,
            "mode of the replaced file kept"
        );
    }

    #[test]
    fn missing_directory_is_reported_with_the_path() {
        let err = write_atomic(Path::new("/nonexistent-dir/x.stl"), |_| Ok(())).unwrap_err();
        assert!(err.to_string().contains("/nonexistent-dir/x.stl"), "{err}");
    }

    #[test]
    fn temp_names_belong_to_their_target_only() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("a.stl");
        let prefix = temp_prefix(&target);
        assert_eq!(prefix, ".a.stl.wheelflat-");
        // Another target's temporary and a file of the user's that merely looks alike stay.
        let other = dir.path().join(".b.stl.wheelflat-AbC123.tmp");
        let user = dir.path().join(".a.stl.wheelflat-notes-v2.tmp");
        let stale = dir.path().join(".a.stl.wheelflat-Q1w2E3.tmp");
        for p in [&other, &user, &stale] {
            std::fs::write(p, b"x").unwrap();
        }
        remove_stale_temps(dir.path(), &prefix);
        assert!(other.exists() && user.exists());
        assert!(!stale.exists());
    }

    #[test]
    fn a_temp_file_in_use_is_not_stale() {
        let dir = tempfile::tempdir().unwrap();
        let live = dir.path().join(".a.stl.wheelflat-Live01.tmp");
        let file = File::create(&live).unwrap();
        file.lock().unwrap();
        // A second open file description does not share the lock: like another process.
        remove_stale_temps(dir.path(), ".a.stl.wheelflat-");
        assert!(live.exists(), "a running write's temporary file was removed");
        drop(file);
        remove_stale_temps(dir.path(), ".a.stl.wheelflat-");
        assert!(!live.exists());
    }
}
