//! `fmuResourceLocation` → a path. The URI forms masters pass (RFC 8089 and
//! the older spellings FMI tools use):
//!
//! | URI | Unix | Windows |
//! |---|---|---|
//! | `file:///dir/x`, `file:/dir/x`, `file://localhost/dir/x` | `/dir/x` | refused: no drive |
//! | `file:///C:/dir/x`, `file:/C:/dir/x`, `file://localhost/C:/dir/x`, `file:///C|/dir/x` | `/C:/dir/x` | `C:\dir\x` |
//! | `file://server/share/dir` | refused: remote host | `\\server\share\dir` (UNC) |
//!
//! Percent-escapes are decoded on both (`%20` → space, `%25` → `%`). The
//! parsing is a pure function of the string ([`parse`], then
//! [`FileUri::unix_path`] or [`FileUri::windows_path`]), so every form is
//! tested on every host; [`resource_path`] picks the platform's form.

use std::path::PathBuf;

/// A parsed `file:` URI: the host (None for the local machine) and the
/// percent-decoded path, which starts with `/`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FileUri {
    /// The authority, if it names another machine (not empty, not `localhost`).
    pub host: Option<String>,
    /// The decoded path bytes, starting with `/`.
    pub path: Vec<u8>,
}

/// Parses a `file:` URI (see the module documentation for the forms).
pub fn parse(uri: &str) -> Result<FileUri, String> {
    let rest = uri.strip_prefix("file:").ok_or_else(|| format!("resource location '{uri}' is not a file: URI"))?;
    let (host, path) = match rest.strip_prefix("//") {
        Some(r) => {
            let (host, p) = r.split_at(r.find('/').unwrap_or(r.len()));
            let host = (!(host.is_empty() || host.eq_ignore_ascii_case("localhost"))).then(|| host.to_string());
            (host, p)
        }
        None => (None, rest),
    };
    if !path.starts_with('/') {
        return Err(format!("resource location '{uri}' is not an absolute path"));
    }
    Ok(FileUri {
        host,
        path: percent_decode(path).ok_or_else(|| format!("resource location '{uri}' has a bad percent-escape"))?,
    })
}

/// Decodes `%XX` escapes; None for a `%` not followed by two hex digits.
fn percent_decode(s: &str) -> Option<Vec<u8>> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes.get(i + 1..i + 3).and_then(|h| std::str::from_utf8(h).ok())?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Some(out)
}

impl FileUri {
    /// The path on a Unix system: the decoded bytes as they are. A remote host
    /// is refused (Unix has no standard way to name one in a path).
    pub fn unix_path(&self, uri: &str) -> Result<Vec<u8>, String> {
        if let Some(host) = &self.host {
            return Err(format!("resource location '{uri}' names a remote host '{host}'"));
        }
        if self.path.contains(&0) {
            return Err(format!("resource location '{uri}' contains a NUL byte"));
        }
        Ok(self.path.clone())
    }

    /// The path on Windows: `C:\dir\x` for a drive (`/C:/…` or `/C|/…`),
    /// `\\server\share\dir` for a host. Windows paths are Unicode, so the
    /// decoded bytes must be UTF-8.
    pub fn windows_path(&self, uri: &str) -> Result<String, String> {
        let path = std::str::from_utf8(&self.path)
            .map_err(|_| format!("resource location '{uri}' does not decode to UTF-8 text"))?;
        if path.contains('\0') {
            return Err(format!("resource location '{uri}' contains a NUL byte"));
        }
        if let Some(host) = &self.host {
            let share = path.trim_start_matches('/');
            if share.is_empty() {
                return Err(format!("resource location '{uri}' names the host '{host}' but no share"));
            }
            return Ok(format!(r"\\{host}\{}", share.replace('/', r"\")));
        }
        let b = path.as_bytes();
        let drive = b.len() >= 3 && b[1].is_ascii_alphabetic() && (b[2] == b':' || b[2] == b'|');
        if !drive || !(b.len() == 3 || b[3] == b'/') {
            return Err(format!("resource location '{uri}' names no drive (expected file:///C:/...)"));
        }
        let rest = &path[3..];
        Ok(format!("{}:{}", &path[1..2], if rest.is_empty() { r"\".to_string() } else { rest.replace('/', r"\") }))
    }
}

/// Parses a `resourceLocation` URI into a path of this platform (see the
/// module documentation for the accepted forms).
pub fn resource_path(uri: &str) -> Result<PathBuf, String> {
    let parsed = parse(uri)?;
    #[cfg(windows)]
    {
        parsed.windows_path(uri).map(PathBuf::from)
    }
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStringExt;
        parsed.unix_path(uri).map(|b| PathBuf::from(std::ffi::OsString::from_vec(b)))
    }
    #[cfg(not(any(unix, windows)))]
    {
        let bytes = parsed.unix_path(uri)?;
        String::from_utf8(bytes)
            .map(PathBuf::from)
            .map_err(|_| format!("resource location '{uri}' does not decode to UTF-8 text"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unix(uri: &str) -> Result<String, String> {
        parse(uri).and_then(|p| p.unix_path(uri)).map(|b| String::from_utf8(b).unwrap())
    }

    fn windows(uri: &str) -> Result<String, String> {
        parse(uri).and_then(|p| p.windows_path(uri))
    }

    #[test]
    fn unix_forms() {
        for uri in ["file:///tmp/res", "file:/tmp/res", "file://localhost/tmp/res", "file://LOCALHOST/tmp/res"] {
            assert_eq!(unix(uri).unwrap(), "/tmp/res", "{uri}");
        }
        assert_eq!(unix("file:///tmp/a%20b/%25x").unwrap(), "/tmp/a b/%x");
        assert_eq!(unix("file:///C:/dir").unwrap(), "/C:/dir");
        assert_eq!(unix("file:///caf%C3%A9").unwrap(), "/café");
    }

    #[test]
    fn windows_forms() {
        assert_eq!(windows("file:///C:/dir/x").unwrap(), r"C:\dir\x");
        assert_eq!(windows("file:/C:/dir").unwrap(), r"C:\dir");
        assert_eq!(windows("file://localhost/d:/My%20FMUs/r").unwrap(), r"d:\My FMUs\r");
        assert_eq!(windows("file:///C|/dir/").unwrap(), r"C:\dir\");
        assert_eq!(windows("file:///C:").unwrap(), r"C:\");
        assert_eq!(windows("file://server/share/dir").unwrap(), r"\\server\share\dir");
        assert_eq!(windows("file://srv/sh%20are/a%2Fb").unwrap(), r"\\srv\sh are\a\b");
    }

    #[test]
    fn clear_errors() {
        type Parser = fn(&str) -> Result<String, String>;
        let cases: [(&str, Parser, &str); 12] = [
            ("http://host/r", unix, "is not a file: URI"),
            ("relative", unix, "is not a file: URI"),
            ("file:relative/x", unix, "is not an absolute path"),
            ("file://far/x", unix, "names a remote host 'far'"),
            ("file:/%zz", unix, "bad percent-escape"),
            ("file:/a%2", unix, "bad percent-escape"),
            ("file:/a%00b", unix, "contains a NUL byte"),
            ("file:///dir/x", windows, "names no drive"),
            ("file:///CC:/x", windows, "names no drive"),
            ("file://server/", windows, "names the host 'server' but no share"),
            ("file:///C:/%FF", windows, "does not decode to UTF-8"),
            ("file:/%zz", windows, "bad percent-escape"),
        ];
        for (uri, f, needle) in cases {
            let e = f(uri).expect_err(uri);
            assert!(e.contains(needle) && e.contains(uri), "{uri}: {e}");
        }
    }

    #[test]
    fn this_platform() {
        #[cfg(unix)]
        assert_eq!(resource_path("file:///tmp/a%20b").unwrap(), PathBuf::from("/tmp/a b"));
        #[cfg(windows)]
        assert_eq!(resource_path("file:///C:/a%20b").unwrap(), PathBuf::from(r"C:\a b"));
    }
}
