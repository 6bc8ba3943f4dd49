//! fmuResourceLocation (FMI 2.0 section 2.1.6): a file URI to the unzipped `resources/`.

use std::path::PathBuf;

/// The local path of a resource URI. Accepts `file:///p`, `file:/p` and
/// `file://localhost/p` and decodes `%XX` escapes (spaces, non-ASCII); anything else
/// (another host, another scheme, invalid UTF-8 after decoding) gives None.
pub fn resource_path(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        // An authority follows: only the empty one and localhost mean this machine.
        if let Some(p) = after.strip_prefix("localhost/") {
            format!("/{p}")
        } else if after.starts_with('/') {
            after.to_string()
        } else {
            return None;
        }
    } else if rest.starts_with('/') {
        rest.to_string()
    } else {
        return None;
    };
    let decoded = percent_encoding::percent_decode_str(&path).decode_utf8().ok()?;
    Some(PathBuf::from(decoded.into_owned()))
}

#[cfg(test)]
mod tests {
    use super::resource_path;
    use std::path::PathBuf;

    #[test]
    fn accepts_the_three_spellings() {
        for uri in ["file:///tmp/r", "file:/tmp/r", "file://localhost/tmp/r"] {
            assert_eq!(resource_path(uri), Some(PathBuf::from("/tmp/r")), "{uri}");
        }
    }

    #[test]
    fn decodes_spaces_and_non_ascii() {
        assert_eq!(
            resource_path("file:///tmp/a%20b/%C3%A9t%C3%A9/resources"),
            Some(PathBuf::from("/tmp/a b/été/resources"))
        );
    }

    #[test]
    fn rejects_other_hosts_and_schemes() {
        assert_eq!(resource_path("file://server/share"), None);
        assert_eq!(resource_path("http://x/y"), None);
        assert_eq!(resource_path("/plain/path"), None);
        assert_eq!(resource_path("file:///bad%FF"), None);
    }
}
