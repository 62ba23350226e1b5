//! Unpacking an `.fmu` (a zip archive) into a private temporary directory, and
//! the `file:` URI of a directory.

use std::fs::{self, File};
use std::io::{self, Read, Write};
use std::path::{Component, Path, PathBuf};

use tempfile::TempDir;

use super::error::ImportError;
use super::limits::Limits;

/// Where the FMU's files are: an extracted archive (removed when `temp` drops)
/// or a directory the user gave.
pub(crate) struct Unpacked {
    /// Absolute path of the FMU's top-level directory.
    pub dir: PathBuf,
    /// The temporary directory, for an archive.
    pub temp: Option<TempDir>,
}

/// Unpacks `path` (an `.fmu` file) into a fresh temporary directory, or takes
/// `path` as it is when it is a directory.
pub(crate) fn unpack(path: &Path, limits: &Limits) -> Result<Unpacked, ImportError> {
    let io_err = |action, source| ImportError::Io { path: path.to_path_buf(), action, source };
    let meta = fs::metadata(path).map_err(|e| io_err("open", e))?;
    if meta.is_dir() {
        let dir = path.canonicalize().map_err(|e| io_err("resolve", e))?;
        return Ok(Unpacked { dir, temp: None });
    }
    let temp = tempfile::Builder::new().prefix("fmi2-import-").tempdir().map_err(|e| ImportError::Io {
        path: std::env::temp_dir(),
        action: "create a temporary directory in",
        source: e,
    })?;
    let dir = temp.path().canonicalize().map_err(|e| ImportError::Io {
        path: temp.path().to_path_buf(),
        action: "resolve",
        source: e,
    })?;
    extract(path, &dir, limits)?;
    Ok(Unpacked { dir, temp: Some(temp) })
}

/// Extracts every entry of the zip archive `path` below `dest`, refusing the
/// whole archive if an entry would land outside `dest` or is a symbolic link,
/// or if it exceeds `limits` (sizes counted while inflating, never trusted
/// from the headers).
pub(crate) fn extract(path: &Path, dest: &Path, limits: &Limits) -> Result<(), ImportError> {
    let mut file =
        File::open(path).map_err(|e| ImportError::Io { path: path.to_path_buf(), action: "open", source: e })?;
    let mut magic = [0u8; 4];
    let n = read_up_to(&mut file, &mut magic).map_err(|e| ImportError::Io {
        path: path.to_path_buf(),
        action: "read",
        source: e,
    })?;
    // Local file header or (for an empty archive) end of central directory.
    if n < 4 || (magic != *b"PK\x03\x04" && magic != *b"PK\x05\x06") {
        return Err(ImportError::NotAZip { path: path.to_path_buf() });
    }
    let bad = |reason: String| ImportError::BadZip { path: path.to_path_buf(), reason };
    let mut archive = zip::ZipArchive::new(file).map_err(|e| bad(e.to_string()))?;
    let exceeded = |what: String, limit: String| ImportError::LimitExceeded { path: path.to_path_buf(), what, limit };
    if archive.len() > limits.max_entries {
        return Err(exceeded(
            format!("the number of entries ({})", archive.len()),
            format!("{} (Limits::max_entries)", limits.max_entries),
        ));
    }
    let mut buf = vec![0u8; 64 * 1024];
    let mut total: u64 = 0;
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).map_err(|e| bad(format!("entry {i}: {e}")))?;
        let name = entry.name().to_owned();
        let compressed = entry.compressed_size().max(1);
        let is_description = name == "modelDescription.xml";
        if entry.is_symlink() {
            return Err(ImportError::UnsafeEntry {
                path: path.to_path_buf(),
                entry: name,
                reason: "it is a symbolic link",
            });
        }
        let Some(relative) = enclosed_path(&name) else {
            return Err(ImportError::UnsafeEntry {
                path: path.to_path_buf(),
                entry: name,
                reason: "its path leaves the extraction directory",
            });
        };
        if relative.as_os_str().is_empty() {
            continue;
        }
        let target = dest.join(&relative);
        let io_err = |action, source| ImportError::Io { path: target.clone(), action, source };
        if entry.is_dir() {
            fs::create_dir_all(&target).map_err(|e| io_err("create", e))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            fs::create_dir_all(parent).map_err(|e| io_err("create the folder of", e))?;
        }
        let mut out = File::create(&target).map_err(|e| io_err("create", e))?;
        let mut written: u64 = 0;
        loop {
            // Read errors are the archive's fault (truncated data, bad CRC),
            // write errors the file system's.
            let n = match entry.read(&mut buf) {
                Ok(0) => break,
                Ok(n) => n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(bad(format!("entry '{name}': {e}"))),
            };
            written += n as u64;
            total += n as u64;
            if total > limits.max_unpacked_bytes {
                return Err(exceeded(
                    format!("the unpacked size (more than {total} bytes at entry '{name}')"),
                    format!("{} bytes (Limits::max_unpacked_bytes)", limits.max_unpacked_bytes),
                ));
            }
            if written > limits.ratio_floor_bytes && written / compressed > limits.max_compression_ratio {
                return Err(exceeded(
                    format!(
                        "the compression ratio of entry '{name}' (more than {written} bytes from {compressed}: {}:1)",
                        written / compressed
                    ),
                    format!("{}:1 (Limits::max_compression_ratio)", limits.max_compression_ratio),
                ));
            }
            if is_description && written > limits.max_model_description_bytes {
                return Err(exceeded(
                    format!("the size of modelDescription.xml (more than {written} bytes)"),
                    format!("{} bytes (Limits::max_model_description_bytes)", limits.max_model_description_bytes),
                ));
            }
            out.write_all(&buf[..n]).map_err(|e| io_err("write", e))?;
        }
        out.flush().map_err(|e| io_err("write", e))?;
    }
    Ok(())
}

fn read_up_to(r: &mut impl Read, buf: &mut [u8]) -> io::Result<usize> {
    let mut filled = 0;
    while filled < buf.len() {
        match r.read(&mut buf[filled..]) {
            Ok(0) => break,
            Ok(n) => filled += n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(filled)
}

/// The relative path of a zip entry name, or `None` if the name is absolute,
/// contains `..`, a NUL byte or a drive prefix. Backslashes count as separators.
pub(crate) fn enclosed_path(name: &str) -> Option<PathBuf> {
    if name.contains('\0') {
        return None;
    }
    let name = name.replace('\\', "/");
    // A Windows drive ("C:") is not caught by Path on Unix.
    if name.as_bytes().get(1) == Some(&b':') {
        return None;
    }
    let mut out = PathBuf::new();
    for c in Path::new(&name).components() {
        match c {
            Component::Normal(part) => out.push(part),
            Component::CurDir => {}
            Component::ParentDir | Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    Some(out)
}

/// The `file:` URI of an absolute path, every byte outside the unreserved set
/// and `/` percent-escaped: `file:///tmp/a%20b/resources`.
/// The path part of a `file:` URI for a Windows path: forward slashes, the
/// verbatim prefixes of a canonicalized path removed (`\\?\C:\x` is
/// `/C:/x`, `\\?\UNC\server\share` and `\\server\share` are
/// `server/share`, so the URI is `file://server/share`).
#[cfg_attr(unix, allow(dead_code))]
pub(crate) fn windows_uri_path(path: &str) -> String {
    let s = path.replace('\\', "/");
    if let Some(unc) = s.strip_prefix("//?/UNC/") {
        return unc.to_owned();
    }
    let s = s.strip_prefix("//?/").map(str::to_owned).unwrap_or(s);
    if let Some(unc) = s.strip_prefix("//") {
        return unc.to_owned(); // \\server\share
    }
    if s.starts_with('/') { s } else { format!("/{s}") }
}

pub(crate) fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    #[cfg(unix)]
    let bytes = {
        use std::os::unix::ffi::OsStrExt;
        path.as_os_str().as_bytes().to_vec()
    };
    #[cfg(not(unix))]
    let bytes = windows_uri_path(&path.to_string_lossy()).into_bytes();
    for b in bytes {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) || (cfg!(not(unix)) && b == b':') {
            uri.push(char::from(b));
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri
}
