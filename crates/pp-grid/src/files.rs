//! File helpers shared by the format modules: read whole files under a size cap, write
//! them, and walk folders without following symlink cycles. I/O failures become
//! [`GridError::Io`] naming the file.

use crate::{GridError, GridLimits};
use std::io::Read as _;
use std::path::{Path, PathBuf};

/// Reads a whole file as UTF-8 text, refusing it past `limits.max_file_bytes`.
pub(crate) fn read_text(path: &Path, limits: GridLimits) -> Result<String, GridError> {
    let bytes = read_bytes(path, limits)?;
    String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = 1 + valid.iter().filter(|&&b| b == b'\n').count();
        GridError::parse(path, line, "expected UTF-8 text, found an invalid byte sequence")
    })
}

/// Reads a whole file as bytes: regular files and pipes only (a device such as
/// `/dev/zero` never ends), at most `limits.max_file_bytes` of them.
pub(crate) fn read_bytes(path: &Path, limits: GridLimits) -> Result<Vec<u8>, GridError> {
    read_capped(path, limits.max_file_bytes, true)
}

/// Reads at most `cap` bytes of a file, for headers. Never an error for a longer file.
pub(crate) fn read_head(path: &Path, cap: u64) -> Result<Vec<u8>, GridError> {
    read_capped(path, cap, false)
}

fn read_capped(path: &Path, cap: u64, whole: bool) -> Result<Vec<u8>, GridError> {
    let file = std::fs::File::open(path).map_err(|e| GridError::io(path, &e))?;
    let meta = file.metadata().map_err(|e| GridError::io(path, &e))?;
    let kind = meta.file_type();
    if kind.is_dir() {
        return Err(GridError::Io { file: path.to_path_buf(), message: "is a folder, expected a file".into() });
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if kind.is_char_device() || kind.is_block_device() || kind.is_socket() {
            return Err(GridError::Io {
                file: path.to_path_buf(),
                message: "is a device or socket, expected a regular file".into(),
            });
        }
    }
    let too_long = |len: u64| GridError::LimitExceeded {
        file: path.to_path_buf(),
        line: 0,
        what: format!("the file has {len} bytes"),
        limit: cap,
        field: "max_file_bytes",
    };
    if whole && kind.is_file() && cap < meta.len() {
        return Err(too_long(meta.len()));
    }
    let mut bytes = Vec::with_capacity(if kind.is_file() { meta.len().min(cap) as usize } else { 0 });
    // One byte past the cap tells a file that is too long (or grew) from one that fits.
    file.take(cap.saturating_add(1)).read_to_end(&mut bytes).map_err(|e| GridError::io(path, &e))?;
    if cap < bytes.len() as u64 {
        if whole {
            return Err(too_long(bytes.len() as u64));
        }
        bytes.truncate(cap as usize);
    }
    Ok(bytes)
}

/// Writes a whole file.
pub(crate) fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), GridError> {
    std::fs::write(path, bytes).map_err(|e| GridError::io(path, &e))
}

/// Lines of a text with their 1-based numbers, `\r` stripped (CRLF files).
pub(crate) fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines().enumerate().map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
}

/// A short quotation of a line for error messages (at most 40 characters).
pub(crate) fn quote(line: &str) -> String {
    let mut s: String = line.chars().take(40).collect();
    if line.chars().count() > 40 {
        s.push('…');
    }
    format!("{s:?}")
}

/// Deepest folder nesting [`find_files`] descends into.
pub const MAX_WALK_DEPTH: usize = 64;

/// Every file under `dir` (recursively) for which `keep` is true, sorted.
///
/// Symbolic links are followed, but each real folder is entered once and each real file
/// listed once (identified by its canonical path), so a link to a parent folder, a
/// self-link or two links to the same folder neither loop nor list a file twice. Folders
/// nested deeper than [`MAX_WALK_DEPTH`] are an error; unreadable entries (a dangling
/// link) are skipped.
///
/// # Errors
/// [`GridError::Io`] naming `dir` when it cannot be read, or the folder past the depth
/// limit.
///
/// ```
/// let dir = std::env::temp_dir().join(format!("pp_grid_doc_walk_{}", std::process::id()));
/// std::fs::create_dir_all(dir.join("sub")).unwrap();
/// std::fs::write(dir.join("sub/a.map"), "").unwrap();
/// std::fs::write(dir.join("b.txt"), "").unwrap();
/// #[cfg(unix)]
/// std::os::unix::fs::symlink(&dir, dir.join("sub/loop")).unwrap(); // a cycle
/// let maps = pp_grid::find_files(&dir, |p| p.extension().is_some_and(|e| e == "map")).unwrap();
/// assert_eq!(maps, vec![dir.join("sub/a.map")]);
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn find_files(dir: &Path, keep: impl Fn(&Path) -> bool) -> Result<Vec<PathBuf>, GridError> {
    let mut seen_dirs = std::collections::HashSet::new();
    let mut seen_files = std::collections::HashSet::new();
    let mut out = Vec::new();
    let root = dir.canonicalize().map_err(|e| GridError::io(dir, &e))?;
    seen_dirs.insert(root);
    let mut stack = vec![(dir.to_path_buf(), 0usize)];
    while let Some((folder, depth)) = stack.pop() {
        let entries = std::fs::read_dir(&folder).map_err(|e| GridError::io(&folder, &e))?;
        let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
        paths.sort();
        // Sub-folders go on the stack in reverse so they are walked in sorted order.
        let mut subdirs = Vec::new();
        for path in paths {
            let Ok(real) = path.canonicalize() else { continue };
            let Ok(meta) = std::fs::metadata(&real) else { continue };
            if meta.is_dir() {
                if seen_dirs.insert(real) {
                    if MAX_WALK_DEPTH <= depth {
                        return Err(GridError::Io {
                            file: path,
                            message: format!("folders nested deeper than {MAX_WALK_DEPTH} levels"),
                        });
                    }
                    subdirs.push(path);
                }
            } else if keep(&path) && seen_files.insert(real) {
                out.push(path);
            }
        }
        stack.extend(subdirs.into_iter().rev().map(|p| (p, depth + 1)));
    }
    out.sort();
    Ok(out)
}
