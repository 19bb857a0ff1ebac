//! Finding and reading `resources/model.json` from the importer's
//! `fmuResourceLocation` URI.

use std::path::PathBuf;

use crate::error::{FmuError, Result};
use crate::settings::Package;

/// File name of the packaged model inside `resources/`.
pub const MODEL_FILE: &str = "model.json";

/// The local directory of a resource-location URI: `file:///abs/dir`,
/// `file:/abs/dir`, `file://localhost/abs/dir` (percent-encoding decoded,
/// e.g. `%20` → space) or a plain absolute path. Errors for another
/// scheme or host, or a bad percent escape.
pub fn resource_directory(location: &str) -> Result<PathBuf> {
    let bad = |message: &str| FmuError::Resource {
        path: location.into(),
        message: message.into(),
    };
    let path = if let Some(rest) = location.strip_prefix("file://") {
        if rest.starts_with('/') {
            rest
        } else if rest.starts_with("localhost/") {
            &rest["localhost".len()..]
        } else {
            return Err(bad("file URI with a remote host"));
        }
    } else if let Some(rest) = location.strip_prefix("file:") {
        rest
    } else if location.starts_with('/') {
        location
    } else {
        return Err(bad("not a file: URI or an absolute path"));
    };
    let bytes = path.as_bytes();
    let mut decoded = Vec::with_capacity(bytes.len());
    let mut k = 0;
    while k < bytes.len() {
        if bytes[k] == b'%' {
            let hex = bytes
                .get(k + 1..k + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| bad("bad percent escape"))?;
            decoded.push(hex);
            k += 3;
        } else {
            decoded.push(bytes[k]);
            k += 1;
        }
    }
    let text = String::from_utf8(decoded).map_err(|_| bad("not UTF-8 after decoding"))?;
    Ok(PathBuf::from(text))
}

/// Reads the package `model.json` under the resource location.
pub fn load_package(location: &str) -> Result<Package> {
    let file = resource_directory(location)?.join(MODEL_FILE);
    let name = file.display().to_string();
    let text = std::fs::read_to_string(&file).map_err(|e| FmuError::ResourceAccess {
        path: name.clone(),
        source: Box::new(e),
    })?;
    Package::from_json(&text, &name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_of_every_accepted_shape_decode_to_the_same_path() {
        let want = PathBuf::from("/tmp/my fmu/resources");
        for uri in [
            "file:///tmp/my%20fmu/resources",
            "file:/tmp/my%20fmu/resources",
            "file://localhost/tmp/my%20fmu/resources",
            "/tmp/my fmu/resources",
        ] {
            assert_eq!(resource_directory(uri).unwrap(), want, "{uri}");
        }
        for bad in [
            "http://x/y",
            "file://host/x",
            "file:///a%2",
            "file:///a%zz",
            "rel/path",
        ] {
            assert!(resource_directory(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_missing_model_file_names_the_file() {
        let err = load_package("file:///nonexistent-dexhand-dir").unwrap_err();
        assert!(
            err.to_string()
                .contains("nonexistent-dexhand-dir/model.json"),
            "{err}"
        );
    }
}
